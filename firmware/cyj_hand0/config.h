/* Build-time constants of the CYJ Hand-0 firmware (protocol: docs/protocol.md). */
#ifndef CYJ_CONFIG_H
#define CYJ_CONFIG_H

#include <stdint.h>

#include "limits.h"
#include "pinmap.h"

#define CYJ_PROTOCOL_VERSION 1
#define CYJ_FIRMWARE_ID "cyjfw1"

/* UART0 at 115200 baud: U2X, UBRR = 16 (117647 baud, +2.1 %, as Arduino does). */
#define CYJ_UBRR 16

/* Frames (docs/protocol.md, section 2). */
#define CYJ_MAX_PAYLOAD 200
#define CYJ_MAX_BODY (CYJ_MAX_PAYLOAD + 4)
#define CYJ_MAX_ENCODED (CYJ_MAX_BODY + 2) /* COBS code bytes, without the 0x00 */

/* Buffers: sizes are powers of two (index masking). */
#define CYJ_RX_SIZE 256
#define CYJ_TX_SIZE 512
#define CYJ_EVENT_BUFFER 4096

/* Host watchdog: outputs off at most this long after the last valid frame. */
#define CYJ_WATCHDOG_MS 200
#define CYJ_TELEMETRY_MIN_MS 20

/* SMA software PWM period range [ms]: duty x period fits 16 bits up to 256; at 255 ms a
 * duty k/255 is exactly k ticks high. */
#define CYJ_PWM_MIN_MS 10
#define CYJ_PWM_MAX_MS 255

/* Status LED: Arduino pin 13 = PB7, on while a schedule runs. */
#define CYJ_LED_PORT PORTB
#define CYJ_LED_DDR DDRB
#define CYJ_LED_MASK (1 << 7)

#endif
