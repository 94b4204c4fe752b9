/* Frame decoder and message handling. Every received byte goes through protocol_byte();
 * nothing is interpreted before a frame's COBS and CRC have passed. */
#include "protocol.h"

#include <string.h>
#include <util/atomic.h>

#include "config.h"
#include "executor.h"
#include "frame.h"
#include "outputs.h"
#include "uart.h"

/* ---- little-endian fields ------------------------------------------------------------ */

static uint16_t get16(const uint8_t *p) { return (uint16_t)(p[0] | ((uint16_t)p[1] << 8)); }

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)get16(p) | ((uint32_t)get16(p + 2) << 16);
}

static uint8_t *put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    return p + 2;
}

static uint8_t *put32(uint8_t *p, uint32_t v)
{
    p = put16(p, (uint16_t)v);
    return put16(p, (uint16_t)(v >> 16));
}

/* ---- session ------------------------------------------------------------------------- */

static uint8_t frame[CYJ_MAX_ENCODED];
static uint8_t frame_len;
static uint8_t frame_overlong;

static uint8_t last_seq;
static uint8_t reset_cause;
static uint16_t telemetry_period;
static uint32_t telemetry_last;
static uint8_t telemetry_seq;
static uint16_t frame_errors;
static uint32_t device_hash;
static uint8_t reply[180];

static const int32_t TRAVEL_MIN_UM = CYJ_TRAVEL_MIN_NM / 1000;
static const int32_t TRAVEL_MAX_UM = CYJ_TRAVEL_MAX_NM / 1000;

/* From the receive interrupt: a valid STOP frame switches every output off at once, before
 * the main loop reaches it (it may be composing telemetry for a millisecond); the main loop
 * then handles the same frame as any STOP (on_stop: the stream cleared, the ACK). */
static void stop_at_once(const uint8_t *wire)
{
    uint8_t body[UART_SHORT_FRAME];
    for (uint8_t i = 0; i < UART_SHORT_FRAME; i++)
        body[i] = wire[i];
    if (cobs_decode(body, UART_SHORT_FRAME) != 4 || body[0] != MSG_STOP
        || crc16_ccitt_false(body, 2) != get16(body + 2))
        return;
    uint8_t was = state;
    executor_abort(was == STATE_RUNNING || was == STATE_LOADING ? OUTCOME_STOPPED
                                                                : OUTCOME_NONE);
}

void protocol_init(uint8_t cause)
{
    reset_cause = cause;
    device_hash = pin_map_hash();
    uart_on_short_frame(stop_at_once);
}

static void add_flags(uint16_t bits)
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        flags |= bits;
    }
}

static void frame_error(void)
{
    if (frame_errors != 0xFFFF)
        frame_errors++;
    add_flags(FLAG_FRAME_ERROR);
}

static void send_nack(uint8_t type, uint8_t seq, uint8_t reason, uint16_t detail)
{
    uint8_t p[4] = { type, reason, (uint8_t)detail, (uint8_t)(detail >> 8) };
    frame_send(MSG_NACK, seq, p, sizeof p);
}

/* The brief status (ACK payload), taken in one atomic snapshot. */
static void send_ack(uint8_t type, uint8_t seq)
{
    uint8_t *p = reply;
    *p++ = type;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        *p++ = state;
        *p++ = outcome;
        p = put16(p, flags);
        p = put16(p, executor_free());
        p = put32(p, received);
        p = put32(p, executed);
        p = put32(p, schedule_ms);
    }
    frame_send(MSG_ACK, seq, reply, (uint8_t)(p - reply));
}

static void send_hello_ack(uint8_t seq, uint8_t result)
{
    uint8_t *p = reply;
    *p++ = result;
    *p++ = CYJ_PROTOCOL_VERSION;
    p = put32(p, device_hash);
    *p++ = CYJ_N_MOTORS;
    *p++ = CYJ_N_SMA;
    p = put16(p, CYJ_EVENT_BUFFER);
    *p++ = CYJ_MAX_PAYLOAD;
    p = put16(p, CYJ_WATCHDOG_MS);
    *p++ = reset_cause;
    uint32_t now;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        now = uptime_ms;
    }
    p = put32(p, now);
    p = put16(p, CYJ_MOTOR_SPEED_NM_PER_MS);
    p = put16(p, (uint16_t)(int16_t)TRAVEL_MIN_UM);
    p = put16(p, (uint16_t)(int16_t)TRAVEL_MAX_UM);
    p = put16(p, (uint16_t)(CYJ_SMA_TRIP_HEAT / 256));
    p = put16(p, (uint16_t)(CYJ_SMA_RELEASE_HEAT / 256));
    p = put16(p, CYJ_SMA_TAU_MS);
    memset(p, 0, 8);
    memcpy(p, CYJ_FIRMWARE_ID, sizeof CYJ_FIRMWARE_ID - 1);
    p += 8;
    frame_send(MSG_HELLO_ACK, seq, reply, (uint8_t)(p - reply));
}

/* Telemetry: each multi-byte value is read atomically on its own, so that interrupts are
 * never held off for more than a few cycles (a long atomic snapshot would delay the tick). */
static void send_status(void)
{
    uint8_t *p = reply;
    uint32_t now, at, done, got;
    uint8_t st, out;
    uint16_t fl;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        now = uptime_ms;
        at = schedule_ms;
        st = state;
        out = outcome;
        fl = flags;
        done = executed;
        got = received;
    }
    p = put32(p, now);
    p = put32(p, at);
    *p++ = st;
    *p++ = out;
    p = put16(p, fl);
    p = put32(p, done);
    p = put32(p, got);
    p = put16(p, executor_free());
    p = put16(p, frame_errors);
    for (uint8_t c = 0; c < CYJ_N_CHANNELS; c++)
        *p++ = executor_channel_state(c);
    for (uint8_t m = 0; m < CYJ_N_MOTORS; m++) {
        int32_t position;
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
            position = motors[m].position;
        }
        p = put16(p, (uint16_t)(int16_t)(position / 1000));
    }
    for (uint8_t s = 0; s < CYJ_N_SMA; s++)
        *p++ = smas[s].duty;
    for (uint8_t s = 0; s < CYJ_N_SMA; s++) {
        uint16_t on;
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
            on = smas[s].on_ms;
        }
        p = put16(p, on);
    }
    for (uint8_t s = 0; s < CYJ_N_SMA; s++) {
        uint32_t heat;
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
            heat = smas[s].heat;
        }
        p = put16(p, (uint16_t)(heat >> 8));
    }
    frame_send(MSG_STATUS, telemetry_seq++, reply, (uint8_t)(p - reply));
}

/* ---- handlers: 0 on success, else (reason << 16 | detail) ---------------------------- */

#define REFUSE(reason, detail) (((uint32_t)(reason) << 16) | (uint16_t)(detail))

static uint32_t on_load_begin(const uint8_t *p)
{
    if (state != STATE_IDLE && state != STATE_LOADING)
        return REFUSE(NACK_BAD_STATE, state);
    uint32_t n_events = get32(p), n_bytes = get32(p + 4);
    uint16_t period = get16(p + 8);
    uint8_t load_flags = p[10];
    uint16_t tolerance = get16(p + 11);
    if (n_events > n_bytes / 2 || n_events < n_bytes / 5 + (n_bytes % 5 != 0))
        return REFUSE(NACK_BAD_PARAMS, 4);
    if (period < CYJ_PWM_MIN_MS || period > CYJ_PWM_MAX_MS)
        return REFUSE(NACK_BAD_PARAMS, 8);
    if (load_flags & ~1u)
        return REFUSE(NACK_BAD_PARAMS, 10);
    if (load_flags & 1u) {
        for (uint8_t m = 0; m < CYJ_N_MOTORS; m++) {
            int32_t expected = (int32_t)(int16_t)get16(p + 13 + 2 * m) * 1000;
            int32_t estimate;
            ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
                estimate = motors[m].position;
            }
            int32_t error = estimate - expected;
            if (error < 0)
                error = -error;
            if (error > (int32_t)tolerance * 1000)
                return REFUSE(NACK_POSITION_MISMATCH, m);
        }
    }
    executor_abort(OUTCOME_NONE);
    executor_reset_stream();
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        stream_events = n_events;
        stream_bytes = n_bytes;
        pwm_period = period;
        flags = 0;
        outcome = OUTCOME_NONE;
        state = STATE_LOADING;
    }
    return 0;
}

static uint32_t on_load(const uint8_t *p, uint8_t len)
{
    if (state != STATE_LOADING && state != STATE_RUNNING)
        return REFUSE(NACK_BAD_STATE, state);
    uint32_t offset = get32(p);
    const uint8_t *data = p + 4;
    uint8_t n = (uint8_t)(len - 4);
    uint32_t have;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        have = received;
    }
    if (offset <= have && n <= have - offset)
        return 0;                      /* a copy of a chunk already stored */
    if (offset != have)
        return REFUSE(NACK_BAD_OFFSET, (uint16_t)have);
    if (n > stream_bytes - offset)     /* offset == have <= stream_bytes */
        return REFUSE(NACK_STREAM_OVERRUN, 0);
    int16_t count = executor_validate(data, n);
    if (count < 0)
        return REFUSE(NACK_BAD_EVENTS, (uint16_t)(-count - 1));
    if (events_received + (uint32_t)count > stream_events)
        return REFUSE(NACK_STREAM_OVERRUN, 0);
    uint16_t room = executor_free();
    if (n > room)
        return REFUSE(NACK_BUFFER_FULL, room);
    executor_append(data, n, (uint8_t)count);
    return 0;
}

static uint32_t on_set_positions(const uint8_t *p)
{
    if (state != STATE_IDLE)
        return REFUSE(NACK_BAD_STATE, state);
    for (uint8_t m = 0; m < CYJ_N_MOTORS; m++) {
        int16_t um = (int16_t)get16(p + 2 * m);
        if (um < TRAVEL_MIN_UM || um > TRAVEL_MAX_UM)
            return REFUSE(NACK_BAD_PARAMS, 2 * m);
    }
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        for (uint8_t m = 0; m < CYJ_N_MOTORS; m++) {
            motors[m].position = (int32_t)(int16_t)get16(p + 2 * m) * 1000;
            motors[m].declared = motors[m].position;
            motors[m].limited = 0;
        }
    }
    return 0;
}

static void on_hello(uint8_t seq, const uint8_t *p)
{
    uint8_t result = 0;
    if (p[0] != CYJ_PROTOCOL_VERSION)
        result = 1;
    else if (get32(p + 1) != device_hash)
        result = 2;
    uint16_t period = get16(p + 5);
    if (period != 0 && period < CYJ_TELEMETRY_MIN_MS)
        period = CYJ_TELEMETRY_MIN_MS;
    executor_abort(OUTCOME_NONE);
    executor_reset_stream();
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        flags = 0;
        outcome = OUTCOME_NONE;
        quiet_ms = 0;
        state = result == 0 ? STATE_IDLE : STATE_DISCONNECTED;
        telemetry_last = uptime_ms;
    }
    telemetry_period = result == 0 ? period : 0;
    last_seq = seq;
    send_hello_ack(seq, result);
}

static void on_stop(uint8_t seq)
{
    uint8_t was = state;
    executor_abort(was == STATE_RUNNING || was == STATE_LOADING ? OUTCOME_STOPPED
                                                                : OUTCOME_NONE);
    executor_reset_stream();
    if (was != STATE_DISCONNECTED && seq == (uint8_t)(last_seq + 1))
        last_seq = seq;
    send_ack(MSG_STOP, seq);
}

static int16_t expected_length(uint8_t type)
{
    switch (type) {
    case MSG_HELLO: return 7;
    case MSG_HEARTBEAT: return 0;
    case MSG_LOAD_BEGIN: return 43;
    case MSG_LOAD: return -1;          /* 5..200 */
    case MSG_START: return 0;
    case MSG_STOP: return 0;
    case MSG_QUERY: return 0;
    case MSG_SET_POSITIONS: return 30;
    default: return -2;
    }
}

static void handle(const uint8_t *body, uint8_t len)
{
    uint8_t type = body[0], seq = body[1];
    const uint8_t *p = body + 2;
    uint8_t n = (uint8_t)(len - 4);
    if (state != STATE_DISCONNECTED)
        executor_host_alive();         /* any valid frame proves the host is there */

    if (type == MSG_STOP) {            /* never refused, whatever its length or seq */
        on_stop(seq);
        return;
    }
    int16_t want = expected_length(type);
    if (want == -2) {
        send_nack(type, seq, NACK_UNKNOWN_TYPE, type);
        return;
    }
    if ((want >= 0 && n != want) || (want == -1 && (n < 5 || n > CYJ_MAX_PAYLOAD))) {
        if (type != MSG_HEARTBEAT)
            send_nack(type, seq, NACK_BAD_LENGTH, n);
        return;
    }
    if (type == MSG_HELLO) {
        on_hello(seq, p);
        return;
    }
    if (type == MSG_HEARTBEAT)
        return;
    if (state == STATE_DISCONNECTED) {
        send_nack(type, seq, NACK_NOT_CONNECTED, 0);
        return;
    }
    if (seq == last_seq) {             /* a retransmission: answer, do not execute again */
        send_ack(type, seq);
        return;
    }
    if (seq != (uint8_t)(last_seq + 1)) {
        send_nack(type, seq, NACK_BAD_SEQ, (uint8_t)(last_seq + 1));
        return;
    }
    uint32_t refused = 0;
    switch (type) {
    case MSG_LOAD_BEGIN: refused = on_load_begin(p); break;
    case MSG_LOAD: refused = on_load(p, n); break;
    case MSG_START:
        if (state == STATE_LOADING)
            executor_start();
        else
            refused = REFUSE(NACK_BAD_STATE, state);
        break;
    case MSG_QUERY: break;
    case MSG_SET_POSITIONS: refused = on_set_positions(p); break;
    }
    if (refused) {
        send_nack(type, seq, (uint8_t)(refused >> 16), (uint16_t)refused);
        return;
    }
    last_seq = seq;
    send_ack(type, seq);
}

static void end_of_frame(void)
{
    int16_t n = cobs_decode(frame, frame_len);
    if (n < 4 || crc16_ccitt_false(frame, (uint16_t)(n - 2)) != get16(frame + n - 2)) {
        frame_error();
        send_nack(0, 0, NACK_BAD_FRAME, 0);
        return;
    }
    handle(frame, (uint8_t)n);
}

void protocol_byte(uint8_t byte)
{
    if (byte != 0) {
        if (frame_len < sizeof frame)
            frame[frame_len++] = byte;
        else
            frame_overlong = 1;
        return;
    }
    if (frame_overlong) {
        frame_error();
        send_nack(0, 0, NACK_BAD_FRAME, 0);
    } else if (frame_len > 0) {
        end_of_frame();
    }
    frame_len = 0;
    frame_overlong = 0;
}

void protocol_poll(void)
{
    uint32_t now;
    uint8_t connected;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        now = uptime_ms;
        connected = state != STATE_DISCONNECTED;
    }
    if (!connected || telemetry_period == 0 || now - telemetry_last < telemetry_period)
        return;
    /* best effort: only when an ACK would still fit behind it */
    if (uart_tx_free() >= FRAME_WIRE_SIZE(171) + 64)
        send_status();
    telemetry_last = now;
}
