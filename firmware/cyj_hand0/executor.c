/* The schedule executor.
 *
 * Timer1 (CTC, prescaler 8, OCR1A = 1999) interrupts at exactly 1 kHz. Each tick:
 *   1. integrates the millisecond that just ended (motor dead reckoning, SMA heat),
 *   2. applies the limits (travel window, SMA trip / release) and the faults (forward
 *      drive, SMA on-time budget: every output off, the run ends with OUTCOME_FAULT),
 *   3. advances the SMA software PWM,
 *   4. executes the events that are due (in stream order),
 *   5. runs the host watchdog.
 * A completed run leaves its SMA relays at their last PWM levels (a held grasp, finish()).
 * The tick re-enables interrupts at once (ISR_NOBLOCK) so that UART reception is never
 * delayed by it. The main loop changes shared state only with interrupts off, so it never
 * sees half a tick and the tick never sees half a command.
 */
#include "executor.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "outputs.h"

#define EVENT_MASK (CYJ_EVENT_BUFFER - 1)

volatile uint8_t state = STATE_DISCONNECTED;
volatile uint8_t outcome = OUTCOME_NONE;
volatile uint16_t flags;
volatile uint32_t uptime_ms;
volatile uint32_t schedule_ms;
volatile uint32_t executed;
volatile uint16_t quiet_ms;
motor_t motors[CYJ_N_MOTORS];
sma_t smas[CYJ_N_SMA];

uint32_t stream_events;
uint32_t stream_bytes;
volatile uint32_t received;
uint32_t events_received;
uint16_t pwm_period = 100;

static uint8_t events[CYJ_EVENT_BUFFER];
static uint16_t event_head;            /* main loop: next byte to write */
static uint16_t event_tail;            /* tick: next byte to read */
static volatile uint16_t event_used;   /* both, main with interrupts off */

/* The next event, decoded from the buffer by the tick. */
static uint8_t have_next;
static uint32_t next_time;             /* absolute schedule time [ms] */
static uint8_t next_op;
static uint8_t next_duty;
static uint8_t run_started;            /* schedule time 0 has passed */
static volatile uint8_t in_tick;
volatile uint16_t missed_ticks;

static const int32_t advance_max[CYJ_N_MOTORS] = CYJ_MOTOR_ADVANCE_MAX_NM;
static const uint16_t run_max[CYJ_N_MOTORS] = CYJ_MOTOR_RUN_MAX_MS;

/* ---- outputs of one channel ---------------------------------------------------------- */

static void motor_pins(uint8_t m, uint8_t action)
{
    /* Break before make: the other pin goes low first, in its own write. */
    if (action != ACTION_FWD)
        out_write(motor_forward[m], 0);
    if (action != ACTION_REV)
        out_write(motor_reverse[m], 0);
    if (action == ACTION_FWD)
        out_write(motor_forward[m], 1);
    else if (action == ACTION_REV)
        out_write(motor_reverse[m], 1);
    if (action != ACTION_FWD)
        motors[m].run_ms = 0;
    motors[m].command = action;
}

static void relay(uint8_t s, uint8_t high)
{
    if (smas[s].high != high) {
        out_write(sma_relay[s], high);
        smas[s].high = high;
    }
}

static void sma_off(uint8_t s)
{
    relay(s, 0);
    smas[s].command = ACTION_OFF;
    smas[s].duty = 0;
    smas[s].on_ms = 0;
}

static void all_off(void)
{
    for (uint8_t m = 0; m < CYJ_N_MOTORS; m++)
        motor_pins(m, ACTION_OFF);
    for (uint8_t s = 0; s < CYJ_N_SMA; s++) {
        out_write(sma_relay[s], 0);    /* unconditionally, whatever the bookkeeping says */
        smas[s].high = 0;
        sma_off(s);
    }
}

/* A protection tripped: every output off at once; a running schedule ends with FAULT. */
static void fault(uint16_t flag)
{
    all_off();
    led_write(0);
    flags |= flag;
    if (state == STATE_RUNNING || state == STATE_LOADING) {
        outcome = OUTCOME_FAULT;
        state = STATE_IDLE;
    }
}

/* ---- events -------------------------------------------------------------------------- */

/* A PWM period begins: its high time is duty x period, in whole ticks, the remainder
 * carried to the next period, so the relay's average duty is exactly duty / 255. */
static void start_period(uint8_t s)
{
    sma_t *sma = &smas[s];
    sma->phase = 0;
    sma->carry += (uint16_t)sma->duty * pwm_period; /* < 255 + 255 x 250: fits 16 bits */
    sma->on_ticks = sma->carry / 255;
    sma->carry -= sma->on_ticks * 255;
    relay(s, sma->on_ticks > 0);
}

static void apply_event(uint8_t op, uint8_t duty)
{
    uint8_t channel = op & 0x1F;
    uint8_t action = op >> 5;
    if (channel < CYJ_N_MOTORS) {
        motor_t *motor = &motors[channel];
        if ((action == ACTION_FWD && motor->position >= CYJ_TRAVEL_MAX_NM)
            || (action == ACTION_REV && motor->position <= CYJ_TRAVEL_MIN_NM)) {
            motor_pins(channel, ACTION_OFF);
            motor->limited = 1;
            flags |= FLAG_REFUSED_EVENT;
            return;
        }
        if (action == ACTION_FWD && motor->position - motor->declared >= advance_max[channel]) {
            motor->limited = 1;        /* already at its advance limit: a fault at once */
            fault(FLAG_MOTOR_ADVANCE);
            return;
        }
        motor->limited = 0;
        motor_pins(channel, action);
        return;
    }
    uint8_t s = (uint8_t)(channel - CYJ_N_MOTORS);
    sma_t *sma = &smas[s];
    if (action == ACTION_OFF) {
        sma_off(s);
        return;
    }
    if (sma->locked || sma->cooling) {
        flags |= FLAG_REFUSED_EVENT;
        return;
    }
    sma->duty = duty;
    if (sma->command == ACTION_ON)
        return;                        /* a new duty takes effect with the next period */
    sma->command = ACTION_ON;
    sma->on_ms = 0;
    sma->carry = 127;                  /* round to nearest, then dither */
    start_period(s);
}

static uint8_t pop(void)
{
    uint8_t byte = events[event_tail];
    event_tail = (event_tail + 1) & EVENT_MASK;
    event_used--;
    return byte;
}

static void fetch_next(void)
{
    uint32_t dt = 0;
    uint8_t shift = 0, byte;
    do {
        byte = pop();
        dt |= (uint32_t)(byte & 0x7F) << shift;
        shift += 7;
    } while (byte & 0x80);
    next_time += dt;
    next_op = pop();
    next_duty = ((next_op >> 5) == ACTION_ON) ? pop() : 0;
    have_next = 1;
}

/* The run is over. A completed run keeps its SMA relays' last PWM levels (a grasp holds:
 * the schedule's validator checked that every duty still on is steady-state safe, and the
 * heat estimate and on-time budget keep running); the motors stop (their screws
 * self-lock). Any other end switches every output off. The hold ends with every output off
 * at the next LOAD_BEGIN, STOP or HELLO, a fault, or the host watchdog. */
static void finish(uint8_t new_outcome)
{
    if (new_outcome == OUTCOME_COMPLETED) {
        for (uint8_t m = 0; m < CYJ_N_MOTORS; m++)
            motor_pins(m, ACTION_OFF);
    } else {
        all_off();
    }
    led_write(0);
    outcome = new_outcome;
    state = STATE_IDLE;
}

static void run_tick(void)
{
    if (run_started) {
        schedule_ms++;
    } else {
        run_started = 1;
        led_write(1);
    }
    for (;;) {
        if (!have_next) {
            if (event_used == 0)
                break;
            fetch_next();
        }
        if (next_time > schedule_ms)
            break;
        apply_event(next_op, next_duty);
        executed++;
        have_next = 0;
        if (state != STATE_RUNNING)
            return;                    /* a fault ended the run: nothing more this tick */
    }
    if (!have_next && event_used == 0)
        finish(received == stream_bytes ? OUTCOME_COMPLETED : OUTCOME_UNDERRUN);
}

/* ---- the tick ------------------------------------------------------------------------ */

/* Forward drive of the millisecond that ended: the travel window stops the motor; too
 * long a continuous drive or too far beyond the declared position is a fault. */
static void motor_forward_tick(uint8_t m)
{
    motor_t *motor = &motors[m];
    motor->position += CYJ_MOTOR_SPEED_NM_PER_MS;
    if (motor->run_ms != 0xFFFF)
        motor->run_ms++;
    if (motor->position >= CYJ_TRAVEL_MAX_NM) {
        motor->position = CYJ_TRAVEL_MAX_NM;
        motor_pins(m, ACTION_OFF);
        motor->limited = 1;
        flags |= FLAG_MOTOR_LIMIT;
    }
    uint16_t fault_flag = 0;
    if (motor->run_ms > run_max[m])
        fault_flag = FLAG_MOTOR_RUN;
    else if (motor->position - motor->declared > advance_max[m])
        fault_flag = FLAG_MOTOR_ADVANCE;
    if (fault_flag) {
        motor->limited = 1;
        fault(fault_flag);
    }
}

static void motors_tick(void)
{
    for (uint8_t m = 0; m < CYJ_N_MOTORS; m++) {
        motor_t *motor = &motors[m];
        if (motor->command == ACTION_FWD) {
            motor_forward_tick(m);
        } else if (motor->command == ACTION_REV) {
            motor->position -= CYJ_MOTOR_SPEED_NM_PER_MS;
            if (motor->position <= CYJ_TRAVEL_MIN_NM) {
                motor->position = CYJ_TRAVEL_MIN_NM;
                motor_pins(m, ACTION_OFF);
                motor->limited = 1;
                flags |= FLAG_MOTOR_LIMIT;
            }
        }
    }
}

static void smas_tick(void)
{
    for (uint8_t s = 0; s < CYJ_N_SMA; s++) {
        sma_t *sma = &smas[s];
        /* heat of the millisecond that ended: H += u, H -= H / tau (fixed point, 1/256 ms) */
        if (sma->high) {
            sma->heat += 256;
            sma->budget += 4096;
        }
        sma->heat -= (sma->heat * CYJ_SMA_DECAY_K) >> 24;
        sma->budget = sma->budget > CYJ_SMA_BUDGET_REFILL ? sma->budget - CYJ_SMA_BUDGET_REFILL
                                                          : 0;
        if (sma->cooling && sma->budget == 0)
            sma->cooling = 0;
        else if (!sma->cooling && sma->budget >= CYJ_SMA_BUDGET) {
            sma->cooling = 1;
            fault(FLAG_SMA_BUDGET);
        }
        if (sma->command == ACTION_ON && sma->on_ms != 0xFFFF)
            sma->on_ms++;
        if (sma->locked) {
            if (sma->heat < CYJ_SMA_RELEASE_HEAT)
                sma->locked = 0;
        } else if (sma->heat >= CYJ_SMA_TRIP_HEAT) {
            sma->locked = 1;
            sma_off(s);
            flags |= FLAG_SMA_LOCKOUT;
        }
        if (sma->command == ACTION_ON) {
            if (++sma->phase >= pwm_period)
                start_period(s);
            else
                relay(s, sma->phase < sma->on_ticks);
        }
    }
}

ISR(TIMER1_COMPA_vect, ISR_NOBLOCK)
{
    if (in_tick) {                     /* never expected: a tick takes < 0.3 ms */
        missed_ticks++;
        return;
    }
    in_tick = 1;
    uptime_ms++;
    motors_tick();
    smas_tick();
    if (state == STATE_RUNNING)
        run_tick();
    if (quiet_ms < 0xFFFF)
        quiet_ms++;
    if (state != STATE_DISCONNECTED && quiet_ms >= CYJ_WATCHDOG_MS - 1) {
        if (state == STATE_RUNNING || state == STATE_LOADING)
            outcome = OUTCOME_WATCHDOG;
        all_off();
        led_write(0);
        flags |= FLAG_WATCHDOG;
        state = STATE_DISCONNECTED;
    }
    in_tick = 0;
}

/* ---- main-loop side ------------------------------------------------------------------ */

void executor_init(void)
{
    outputs_init();
    TCCR1A = 0;
    TCCR1B = (1 << WGM12) | (1 << CS11); /* CTC on OCR1A, clk / 8 */
    OCR1A = (uint16_t)(F_CPU / 8 / 1000 - 1);
    TIMSK1 = (1 << OCIE1A);
}

void executor_abort(uint8_t new_outcome)
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        all_off();
        led_write(0);
        if (new_outcome != OUTCOME_NONE)
            outcome = new_outcome;
        if (state != STATE_DISCONNECTED)
            state = STATE_IDLE;
    }
}

void executor_reset_stream(void)
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        event_head = event_tail = 0;
        event_used = 0;
        have_next = 0;
        next_time = 0;
        run_started = 0;
        schedule_ms = 0;
        executed = 0;
        received = 0;
        events_received = 0;
        stream_events = 0;
        stream_bytes = 0;
    }
}

uint16_t executor_free(void)
{
    uint16_t used;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        used = event_used;
    }
    return (uint16_t)(CYJ_EVENT_BUFFER - used);
}

int16_t executor_validate(const uint8_t *data, uint8_t len)
{
    uint8_t i = 0;
    int16_t count = 0;
    while (i < len) {
        uint8_t n = 0, byte;
        do {                           /* dt: at most 3 LEB128 bytes */
            if (i >= len || n == 3)
                return (int16_t)-(1 + count);
            byte = data[i++];
            n++;
        } while (byte & 0x80);
        if (i >= len)
            return (int16_t)-(1 + count);
        uint8_t op = data[i++];
        uint8_t channel = op & 0x1F, action = op >> 5;
        uint8_t motor = channel < CYJ_N_MOTORS;
        if (channel >= CYJ_N_CHANNELS)
            return (int16_t)-(1 + count);
        if (motor ? action > ACTION_REV : (action != ACTION_OFF && action != ACTION_ON))
            return (int16_t)-(1 + count);
        if (action == ACTION_ON) {
            if (i >= len || data[i] == 0)
                return (int16_t)-(1 + count);
            i++;
        }
        count++;
    }
    return count;
}

void executor_append(const uint8_t *data, uint8_t len, uint8_t n_events)
{
    uint16_t head = event_head;        /* the tick reads only [tail, tail + used) */
    for (uint8_t i = 0; i < len; i++) {
        events[head] = data[i];
        head = (head + 1) & EVENT_MASK;
    }
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        event_head = head;
        event_used += len;
        received += len;
        events_received += n_events;
    }
}

void executor_start(void)
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        schedule_ms = 0;
        run_started = 0;
        outcome = OUTCOME_RUNNING;
        state = STATE_RUNNING;
    }
}

void executor_host_alive(void)
{
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        quiet_ms = 0;
    }
}

uint8_t executor_channel_state(uint8_t channel)
{
    uint8_t value;
    if (channel < CYJ_N_MOTORS) {
        motor_t *motor = &motors[channel];
        value = motor->command;
        if (motor->command != ACTION_OFF)
            value |= CHANNEL_HIGH;
        if (motor->limited)
            value |= CHANNEL_LIMITED;
    } else {
        sma_t *sma = &smas[channel - CYJ_N_MOTORS];
        value = sma->command == ACTION_ON ? 1 : 0;
        if (sma->high)
            value |= CHANNEL_HIGH;
        if (sma->locked || sma->cooling)
            value |= CHANNEL_LIMITED;
    }
    return value;
}
