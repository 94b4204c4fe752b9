/* UART0: interrupt-driven receive and transmit rings. */
#ifndef CYJ_UART_H
#define CYJ_UART_H

#include <stdint.h>

void uart_init(void);

/* Receive: 1 and the byte in *out if one was waiting, else 0. */
uint8_t uart_read(uint8_t *out);
uint8_t uart_rx_empty(void);
/* 1 once if the receive ring or the UART overflowed since the last call. */
uint8_t uart_take_overflow(void);

/* A frame of UART_SHORT_FRAME bytes before its 0x00 (a STOP's length) is passed to hook, from
 * the receive interrupt, as its delimiter arrives; it stays in the ring for the main loop. */
#define UART_SHORT_FRAME 5
void uart_on_short_frame(void (*hook)(const uint8_t *wire));

/* Transmit ring: bytes free, and queueing (the caller checks the room first). */
uint16_t uart_tx_free(void);
/* Queue len bytes at once (published to the interrupt together). */
void uart_tx_write(const uint8_t *bytes, uint16_t len);

#endif
