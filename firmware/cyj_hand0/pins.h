/* Output pins: a port (by index) and a bit. The table of channels is in pinmap.h. */
#ifndef CYJ_PINS_H
#define CYJ_PINS_H

#include <stdint.h>

/* ATmega2560 ports in register order; there is no port I. */
enum {
    CYJ_PORT_A, CYJ_PORT_B, CYJ_PORT_C, CYJ_PORT_D, CYJ_PORT_E, CYJ_PORT_F,
    CYJ_PORT_G, CYJ_PORT_H, CYJ_PORT_J, CYJ_PORT_K, CYJ_PORT_L, CYJ_PORT_COUNT
};

typedef struct {
    uint8_t arduino; /* Arduino Mega pin number (for the pin-map hash) */
    uint8_t port;    /* CYJ_PORT_* */
    uint8_t bit;     /* 0..7 */
} cyj_pin_t;

typedef struct {
    cyj_pin_t forward;
    cyj_pin_t reverse;
} cyj_motor_pins_t;

#endif
