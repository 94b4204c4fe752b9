/* CYJ Hand-0 controller firmware for the Arduino Mega 2560 (ATmega2560, 16 MHz).
 *
 * Drives 15 motor controllers (two direction pins each) and 17 SMA relays from schedules
 * a host streams over UART0 (docs/protocol.md). The main loop decodes frames and sends
 * telemetry; the 1 kHz timer interrupt executes the schedule (executor.c).
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "config.h"
#include "executor.h"
#include "protocol.h"
#include "uart.h"

/* The reset cause, saved before anything clears it; the watchdog is stopped early because
 * it stays enabled (at its shortest period) after a watchdog reset. */
static uint8_t boot_mcusr __attribute__((section(".noinit")));

void early_init(void) __attribute__((naked, used, section(".init3")));
void early_init(void)
{
    boot_mcusr = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

int main(void)
{
    executor_init();                   /* outputs low, then the 1 kHz tick */
    uart_init();
    protocol_init(boot_mcusr);
    wdt_enable(WDTO_120MS);
    set_sleep_mode(SLEEP_MODE_IDLE);
    sei();
    for (;;) {
        wdt_reset();
        uint8_t byte;
        while (uart_read(&byte))
            protocol_byte(byte);
        if (uart_take_overflow()) {
            uint8_t sreg = SREG;
            cli();
            flags |= FLAG_RX_OVERFLOW;
            SREG = sreg;
        }
        protocol_poll();
        cli();
        if (uart_rx_empty()) {         /* sleep until the next tick or byte */
            sleep_enable();
            sei();
            sleep_cpu();
            sleep_disable();
        }
        sei();
    }
}
