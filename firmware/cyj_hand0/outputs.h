/* The 47 channel outputs and the status LED: the only code that writes PORT registers. */
#ifndef CYJ_OUTPUTS_H
#define CYJ_OUTPUTS_H

#include <stdint.h>

#include "config.h"
#include "pins.h"

typedef struct {
    volatile uint8_t *port;
    uint8_t mask;
} cyj_out_t;

/* All channel pins low, then outputs. Call once at boot, before interrupts. */
void outputs_init(void);

/* Drive one resolved pin; safe from any context (saves SREG, cli). */
void out_write(cyj_out_t out, uint8_t high);

/* Resolve a table entry to its PORT register and mask. */
cyj_out_t out_resolve(cyj_pin_t pin);

void led_write(uint8_t on);

/* CRC-32 of the pin table (docs/protocol.md, section 8). */
uint32_t pin_map_hash(void);

extern cyj_out_t motor_forward[CYJ_N_MOTORS];
extern cyj_out_t motor_reverse[CYJ_N_MOTORS];
extern cyj_out_t sma_relay[CYJ_N_SMA];

#endif
