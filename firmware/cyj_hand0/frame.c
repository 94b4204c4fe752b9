/* COBS framing and CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no xor). */
#include "frame.h"

#include <util/crc16.h>

#include "config.h"
#include "uart.h"

uint16_t crc16_ccitt_false(const uint8_t *data, uint16_t len)
{
    uint16_t crc = 0xFFFF;
    while (len--)
        crc = _crc_xmodem_update(crc, *data++); /* same register as CCITT-FALSE */
    return crc;
}

int16_t cobs_decode(uint8_t *buf, uint16_t len)
{
    uint16_t in = 0, out = 0;
    while (in < len) {
        uint8_t code = buf[in++];
        if (code == 0)
            return -1;
        uint8_t n = (uint8_t)(code - 1);
        if ((uint16_t)(in + n) > len)
            return -1;
        while (n--)
            buf[out++] = buf[in++];    /* out < in: in place is safe */
        if (code != 0xFF && in < len)
            buf[out++] = 0;
    }
    return (int16_t)out;
}

/* The frame under construction: COBS output, delimiter included. */
static uint8_t wire[CYJ_MAX_ENCODED + 1];

typedef struct {
    uint16_t code_at; /* index of the current block's code byte */
    uint16_t out;     /* next free index */
    uint8_t code;     /* 1 + bytes in the current block */
} encoder_t;

static void encode_byte(encoder_t *e, uint8_t byte)
{
    if (byte != 0) {
        wire[e->out++] = byte;
        e->code++;
    }
    if (byte == 0 || e->code == 0xFF) {
        wire[e->code_at] = e->code;   /* close the block */
        e->code_at = e->out++;
        e->code = 1;
    }
}

uint8_t frame_send(uint8_t type, uint8_t seq, const uint8_t *payload, uint8_t len)
{
    if (len > CYJ_MAX_PAYLOAD || uart_tx_free() < FRAME_WIRE_SIZE(len))
        return 0;
    encoder_t e = { 0, 1, 1 };
    uint16_t crc = 0xFFFF;
    crc = _crc_xmodem_update(crc, type);
    encode_byte(&e, type);
    crc = _crc_xmodem_update(crc, seq);
    encode_byte(&e, seq);
    for (uint8_t i = 0; i < len; i++) {
        crc = _crc_xmodem_update(crc, payload[i]);
        encode_byte(&e, payload[i]);
    }
    encode_byte(&e, (uint8_t)crc);
    encode_byte(&e, (uint8_t)(crc >> 8));
    wire[e.code_at] = e.code;          /* the last block; its implied zero is dropped */
    wire[e.out++] = 0x00;
    uart_tx_write(wire, e.out);
    return 1;
}
