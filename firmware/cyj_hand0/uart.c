/* UART0 at 115200 baud with a receive ring (filled by the RX interrupt) and a transmit ring
 * (drained by the data-register-empty interrupt). */
#include "uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "config.h"

#define RX_MASK (CYJ_RX_SIZE - 1)
#define TX_MASK (CYJ_TX_SIZE - 1)

static volatile uint8_t rx_ring[CYJ_RX_SIZE];
static volatile uint8_t rx_head; /* written by the ISR */
static volatile uint8_t rx_tail; /* written by the main loop */
static volatile uint8_t rx_overflow;

/* The last frame's bytes while it is 5 long (the length of a STOP: type, seq and CRC in
 * COBS), for the receive interrupt's early look at it (uart_on_short_frame). */
static uint8_t recent[UART_SHORT_FRAME];
static uint8_t since_zero;
static void (*volatile short_frame_hook)(const uint8_t *wire);

static volatile uint8_t tx_ring[CYJ_TX_SIZE];
static volatile uint16_t tx_head; /* main loop */
static volatile uint16_t tx_tail; /* ISR */

void uart_init(void)
{
    /* U2X and the frame format before UBRR: simavr derives its byte time when UBRR is
     * written (the hardware does not care about the order) */
    UCSR0A = (1 << U2X0);
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00); /* 8N1 */
    UBRR0H = (uint8_t)(CYJ_UBRR >> 8);
    UBRR0L = (uint8_t)CYJ_UBRR;
    UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
}

ISR(USART0_RX_vect)
{
    uint8_t status = UCSR0A;
    uint8_t byte = UDR0;
    uint8_t next = (uint8_t)((rx_head + 1) & RX_MASK);
    if (status & (1 << DOR0))
        rx_overflow = 1;
    if (next == rx_tail) {
        rx_overflow = 1;               /* ring full: the byte is lost, the CRC will tell */
        return;
    }
    rx_ring[rx_head] = byte;
    rx_head = next;
    if (byte != 0) {
        if (since_zero < UART_SHORT_FRAME)
            recent[since_zero] = byte;
        if (since_zero <= UART_SHORT_FRAME)
            since_zero++;
        return;
    }
    void (*hook)(const uint8_t *) = short_frame_hook;
    if (since_zero == UART_SHORT_FRAME && hook)
        hook(recent);
    since_zero = 0;
}

void uart_on_short_frame(void (*hook)(const uint8_t *wire))
{
    short_frame_hook = hook;
}

uint8_t uart_read(uint8_t *out)
{
    uint8_t tail = rx_tail;
    if (tail == rx_head)
        return 0;
    *out = rx_ring[tail];
    rx_tail = (uint8_t)((tail + 1) & RX_MASK);
    return 1;
}

uint8_t uart_rx_empty(void)
{
    return rx_tail == rx_head;
}

uint8_t uart_take_overflow(void)
{
    uint8_t was = rx_overflow;
    rx_overflow = 0;
    return was;
}

ISR(USART0_UDRE_vect)
{
    uint16_t tail = tx_tail;
    if (tail == tx_head) {
        UCSR0B &= (uint8_t)~(1 << UDRIE0);
        return;
    }
    UDR0 = tx_ring[tail];
    tx_tail = (tail + 1) & TX_MASK;
}

uint16_t uart_tx_free(void)
{
    uint16_t head, tail;
    uint8_t sreg = SREG;
    cli();
    head = tx_head;
    tail = tx_tail;
    SREG = sreg;
    return (uint16_t)(CYJ_TX_SIZE - 1 - ((head - tail) & TX_MASK));
}

void uart_tx_write(const uint8_t *bytes, uint16_t len)
{
    uint16_t head = tx_head;
    for (uint16_t i = 0; i < len; i++) {
        tx_ring[head] = bytes[i];
        head = (head + 1) & TX_MASK;
    }
    uint8_t sreg = SREG;
    cli();
    tx_head = head;
    UCSR0B |= (1 << UDRIE0);
    SREG = sreg;
}
