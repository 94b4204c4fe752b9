/* The schedule executor: event buffer, 1 ms tick, motors, SMA PWM, on-device safety. */
#ifndef CYJ_EXECUTOR_H
#define CYJ_EXECUTOR_H

#include <stdint.h>

#include "config.h"

enum { STATE_DISCONNECTED = 0, STATE_IDLE = 1, STATE_LOADING = 2, STATE_RUNNING = 3 };

enum {
    OUTCOME_NONE = 0, OUTCOME_RUNNING = 1, OUTCOME_COMPLETED = 2,
    OUTCOME_STOPPED = 3, OUTCOME_WATCHDOG = 4, OUTCOME_UNDERRUN = 5, OUTCOME_FAULT = 6,
};

enum {
    FLAG_MOTOR_LIMIT = 1 << 0,
    FLAG_SMA_LOCKOUT = 1 << 1,
    FLAG_RX_OVERFLOW = 1 << 2,
    FLAG_FRAME_ERROR = 1 << 3,
    FLAG_WATCHDOG = 1 << 4,
    FLAG_REFUSED_EVENT = 1 << 5,
    /* faults: every output off, the run ends with OUTCOME_FAULT */
    FLAG_MOTOR_RUN = 1 << 6,           /* continuous forward drive over its limit */
    FLAG_MOTOR_ADVANCE = 1 << 7,       /* forward beyond the declared position + its limit */
    FLAG_SMA_BUDGET = 1 << 8,          /* an SMA's on-time budget exhausted */
};

enum { ACTION_OFF = 0, ACTION_FWD = 1, ACTION_REV = 2, ACTION_ON = 3 };

/* Per-channel telemetry bits (STATUS channel_state). */
enum { CHANNEL_HIGH = 1 << 2, CHANNEL_LIMITED = 1 << 3 };

typedef struct {
    uint8_t command;   /* ACTION_OFF / FWD / REV */
    uint8_t limited;   /* stopped at a travel limit, or its fault */
    uint16_t run_ms;   /* continuous forward drive so far, saturating */
    int32_t position;  /* [nm], dead reckoning */
    int32_t declared;  /* [nm], the position last declared (SET_POSITIONS; 0 at boot) */
} motor_t;

typedef struct {
    uint8_t command;   /* ACTION_OFF / ON */
    uint8_t duty;      /* 0..255 */
    uint8_t high;      /* relay pin now */
    uint8_t locked;    /* thermal lockout */
    uint8_t cooling;   /* forced cool-down after a budget fault: until budget is 0 */
    uint16_t on_ticks; /* ticks high in the current PWM period */
    uint16_t phase;    /* tick within the PWM period */
    uint16_t carry;    /* duty x period not yet given [1/255 tick]: dithers on_ticks */
    uint16_t on_ms;    /* since commanded on, saturating */
    uint32_t heat;     /* [1/256 ms of full-power heating] */
    uint32_t budget;   /* on-time budget used [1/4096 ms] */
} sma_t;

/* Shared with the tick interrupt: the main loop changes these only with interrupts off. */
extern volatile uint8_t state;
extern volatile uint8_t outcome;
extern volatile uint16_t flags;
extern volatile uint32_t uptime_ms;
extern volatile uint32_t schedule_ms;
extern volatile uint32_t executed;
extern volatile uint16_t quiet_ms;
extern motor_t motors[CYJ_N_MOTORS];
extern sma_t smas[CYJ_N_SMA];

/* The stream being loaded (main loop only, read by the tick with interrupts off). */
extern uint32_t stream_events;   /* n_events of LOAD_BEGIN */
extern uint32_t stream_bytes;    /* n_bytes */
extern volatile uint32_t received;        /* bytes accepted */
extern uint32_t events_received; /* events accepted */
extern uint16_t pwm_period;

void executor_init(void);

/* Every output off, LED off; the schedule (if any) ends with this outcome (unless NONE). */
void executor_abort(uint8_t new_outcome);

/* Empty the event buffer and reset the stream counters (LOAD_BEGIN, HELLO). */
void executor_reset_stream(void);

/* Event-buffer space left [bytes]. */
uint16_t executor_free(void);

/* Check that data is a sequence of whole valid events. Returns the number of events, or
 * -(1 + index of the first bad event). */
int16_t executor_validate(const uint8_t *data, uint8_t len);

/* Append validated events (caller checked the room). */
void executor_append(const uint8_t *data, uint8_t len, uint8_t n_events);

/* Schedule time 0 is the next tick. */
void executor_start(void);

/* A valid frame arrived: restart the host watchdog. */
void executor_host_alive(void);

/* Channel state byte for telemetry. */
uint8_t executor_channel_state(uint8_t channel);

#endif
