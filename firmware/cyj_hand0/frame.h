/* Frames: COBS + CRC-16/CCITT-FALSE (docs/protocol.md, section 2). */
#ifndef CYJ_FRAME_H
#define CYJ_FRAME_H

#include <stdint.h>

uint16_t crc16_ccitt_false(const uint8_t *data, uint16_t len);

/* Decode a COBS block (without its 0x00) in place; the decoded length, or -1 if invalid. */
int16_t cobs_decode(uint8_t *buf, uint16_t len);

/* Queue one frame (type, seq, payload) on the UART; 0 if the transmit ring had no room
 * (the frame is dropped whole, never in part). */
uint8_t frame_send(uint8_t type, uint8_t seq, const uint8_t *payload, uint8_t len);

/* Encoded size of a frame with this payload length, delimiter included (worst case). */
#define FRAME_WIRE_SIZE(len) ((uint16_t)(len) + 4 + 2 + 1)

#endif
