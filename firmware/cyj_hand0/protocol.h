/* Message handling (docs/protocol.md, sections 3-6). */
#ifndef CYJ_PROTOCOL_H
#define CYJ_PROTOCOL_H

#include <stdint.h>

enum {
    MSG_HELLO = 0x01, MSG_HEARTBEAT = 0x02, MSG_LOAD_BEGIN = 0x03, MSG_LOAD = 0x04,
    MSG_START = 0x05, MSG_STOP = 0x06, MSG_QUERY = 0x07, MSG_SET_POSITIONS = 0x08,
    MSG_HELLO_ACK = 0x81, MSG_ACK = 0x82, MSG_NACK = 0x83, MSG_STATUS = 0x84,
};

enum {
    NACK_BAD_FRAME = 1, NACK_UNKNOWN_TYPE = 2, NACK_BAD_LENGTH = 3, NACK_NOT_CONNECTED = 4,
    NACK_BAD_SEQ = 5, NACK_BAD_STATE = 6, NACK_BAD_OFFSET = 7, NACK_BUFFER_FULL = 8,
    NACK_BAD_EVENTS = 9, NACK_BAD_PARAMS = 10, NACK_POSITION_MISMATCH = 11,
    NACK_STREAM_OVERRUN = 12,
};

void protocol_init(uint8_t reset_cause);

/* Feed one received byte (the frame decoder runs in the main loop). */
void protocol_byte(uint8_t byte);

/* Periodic work of the main loop: telemetry. */
void protocol_poll(void);

#endif
