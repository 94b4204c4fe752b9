/* Channel outputs: PORT registers resolved once from the generated pin table. */
#include "outputs.h"

#include <avr/io.h>
#include <avr/pgmspace.h>

static const cyj_motor_pins_t MOTOR_PINS[CYJ_N_MOTORS] PROGMEM = CYJ_MOTOR_PINS;
static const cyj_pin_t SMA_PINS[CYJ_N_SMA] PROGMEM = CYJ_SMA_PINS;

/* PORTx registers in CYJ_PORT_* order; DDRx is the register just below PORTx. */
static volatile uint8_t *const PORTS[CYJ_PORT_COUNT] = {
    &PORTA, &PORTB, &PORTC, &PORTD, &PORTE, &PORTF, &PORTG, &PORTH, &PORTJ, &PORTK, &PORTL,
};

cyj_out_t motor_forward[CYJ_N_MOTORS];
cyj_out_t motor_reverse[CYJ_N_MOTORS];
cyj_out_t sma_relay[CYJ_N_SMA];

static cyj_pin_t read_pin(const cyj_pin_t *flash)
{
    cyj_pin_t pin;
    memcpy_P(&pin, flash, sizeof pin);
    return pin;
}

cyj_out_t out_resolve(cyj_pin_t pin)
{
    cyj_out_t out = { PORTS[pin.port], (uint8_t)(1u << pin.bit) };
    return out;
}

void out_write(cyj_out_t out, uint8_t high)
{
    uint8_t sreg = SREG;
    __asm__ __volatile__("cli" ::: "memory");
    if (high)
        *out.port |= out.mask;
    else
        *out.port &= (uint8_t)~out.mask;
    SREG = sreg;
}

static void make_output(cyj_out_t out)
{
    out_write(out, 0);                 /* PORT low first: no glitch high */
    volatile uint8_t *ddr = out.port - 1;
    *ddr |= out.mask;
}

void outputs_init(void)
{
    for (uint8_t i = 0; i < CYJ_N_MOTORS; i++) {
        motor_forward[i] = out_resolve(read_pin(&MOTOR_PINS[i].forward));
        motor_reverse[i] = out_resolve(read_pin(&MOTOR_PINS[i].reverse));
        make_output(motor_forward[i]);
        make_output(motor_reverse[i]);
    }
    for (uint8_t i = 0; i < CYJ_N_SMA; i++) {
        sma_relay[i] = out_resolve(read_pin(&SMA_PINS[i]));
        make_output(sma_relay[i]);
    }
    CYJ_LED_PORT &= (uint8_t)~CYJ_LED_MASK;
    CYJ_LED_DDR |= CYJ_LED_MASK;
    /* INT0..INT7 are unused (EIMSK stays 0). Their sense is set to "any edge" instead of
     * the reset default "low level": no effect on the hardware, but simavr 1.6 polls a
     * level-sensed INT pin every cycle while it is low, and D2/D3 (INT4/INT5) are relays. */
    EICRA = 0x55;
    EICRB = 0x55;
}

void led_write(uint8_t on)
{
    uint8_t sreg = SREG;
    __asm__ __volatile__("cli" ::: "memory");
    if (on)
        CYJ_LED_PORT |= CYJ_LED_MASK;
    else
        CYJ_LED_PORT &= (uint8_t)~CYJ_LED_MASK;
    SREG = sreg;
}

static uint32_t crc32_byte(uint32_t crc, uint8_t byte)
{
    crc ^= byte;
    for (uint8_t k = 0; k < 8; k++)
        crc = (crc >> 1) ^ (0xEDB88320UL & (uint32_t)-(int32_t)(crc & 1));
    return crc;
}

uint32_t pin_map_hash(void)
{
    uint32_t crc = 0xFFFFFFFFUL;
    for (uint8_t i = 0; i < CYJ_N_MOTORS; i++) {
        crc = crc32_byte(crc, pgm_read_byte(&MOTOR_PINS[i].forward.arduino));
        crc = crc32_byte(crc, pgm_read_byte(&MOTOR_PINS[i].reverse.arduino));
    }
    for (uint8_t i = 0; i < CYJ_N_SMA; i++) {
        crc = crc32_byte(crc, pgm_read_byte(&SMA_PINS[i].arduino));
        crc = crc32_byte(crc, 0xFF);
    }
    return crc ^ 0xFFFFFFFFUL;
}
