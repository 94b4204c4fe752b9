/* cyj_sim: run the CYJ Hand-0 firmware ELF in simavr's ATmega2560 at 16 MHz, bridge UART0
 * to a pseudo-terminal, and log every output pin change with its simulated time.
 *
 *   cyj_sim FIRMWARE.elf [--log FILE] [--link PATH] [--speed S] [--log-bytes]
 *                        [--seconds T]
 *
 * --log FILE   pin log (default stdout is not used; without --log nothing is logged)
 * --link PATH  also make PATH a symlink to the pty (like simavr's /tmp/simavr-uart0)
 * --speed S    simulated seconds per wall second; 1 (the default) throttles to real time,
 *              0 runs free (as fast as the host machine allows)
 * --log-bytes  also log every byte delivered to (R) and sent by (T) the firmware
 * --seconds T  stop after T simulated seconds
 *
 * Prints "pty <path>" on stdout once the bridge is up, then runs until SIGTERM/SIGINT.
 *
 * Log lines ("<cycle> <kind> ..."; time = cycle / 16e6 s):
 *   <cycle> P <port> <bit> <0|1>   an output changed: PORTx bit with DDRx set (an input
 *                                  counts as low: the driver boards pull their inputs low)
 *   <cycle> R <hex>                a byte reached UART0's receiver (complete one byte
 *                                  time later, when the firmware can read it)
 *   <cycle> T <hex>                the firmware wrote a byte to UDR0
 *   <cycle> X <text>               a simulator event (start, crash, end)
 *
 * The bridge runs in the simulation's own thread (simavr's uart_pty part feeds the UART
 * from a second thread, which races the core's cycle timers): the pty is polled every
 * 100 us of simulated time, and bytes are handed to the UART one byte time apart, as on a
 * wire (and not while its receive FIFO says XOFF).
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>

#define FREQUENCY 16000000UL
#define SERVICE_CYCLES 1600 /* 100 us */
#define QUEUE_SIZE (1 << 16)

static const char PORTS[] = "ABCDEFGHJKL";
#define N_PORTS 11

static volatile sig_atomic_t stop_requested;
static FILE *log_file;
static int log_bytes;
static int log_dirty;
static avr_t *avr;

/* ---- pin log ------------------------------------------------------------------------- */

static uint8_t shadow_port[N_PORTS], shadow_ddr[N_PORTS], logged[N_PORTS];

static void log_changes(int index)
{
    uint8_t now = shadow_port[index] & shadow_ddr[index];
    uint8_t diff = now ^ logged[index];
    if (!diff)
        return;
    for (int bit = 0; bit < 8; bit++)
        if (diff & (1 << bit) && log_file) {
            fprintf(log_file, "%llu P %c %d %d\n", (unsigned long long)avr->cycle,
                    PORTS[index], bit, (now >> bit) & 1);
            log_dirty = 1;
        }
    logged[index] = now;
}

static void on_port(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    int index = (int)(intptr_t)param;
    shadow_port[index] = (uint8_t)value;
    log_changes(index);
}

static void on_ddr(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    int index = (int)(intptr_t)param;
    shadow_ddr[index] = (uint8_t)value;
    log_changes(index);
}

/* Catch changes no IRQ announced (a reset clears the registers silently). */
static void sweep_ports(void)
{
    for (int i = 0; i < N_PORTS; i++) {
        avr_ioport_state_t state;
        if (avr_ioctl(avr, AVR_IOCTL_IOPORT_GETSTATE(PORTS[i]), &state) != 0)
            continue;
        if ((uint8_t)state.port != shadow_port[i] || (uint8_t)state.ddr != shadow_ddr[i]) {
            shadow_port[i] = (uint8_t)state.port;
            shadow_ddr[i] = (uint8_t)state.ddr;
            log_changes(i);
        }
    }
}

static void log_event(const char *text)
{
    if (log_file) {
        fprintf(log_file, "%llu X %s\n", (unsigned long long)avr->cycle, text);
        fflush(log_file);
    }
}

/* ---- UART bridge --------------------------------------------------------------------- */

typedef struct {
    uint8_t data[QUEUE_SIZE];
    size_t head, tail;
} queue_t;

static queue_t to_avr, from_avr;
static int uart_full;          /* the UART's receive FIFO said XOFF */
static avr_irq_t *uart_input;
static avr_cycle_count_t next_push;

static size_t queue_len(const queue_t *q) { return (q->head - q->tail) & (QUEUE_SIZE - 1); }

static void queue_put(queue_t *q, uint8_t byte)
{
    if (queue_len(q) == QUEUE_SIZE - 1)
        return; /* the host is far ahead of the firmware: drop, as a real UART would */
    q->data[q->head] = byte;
    q->head = (q->head + 1) & (QUEUE_SIZE - 1);
}

/* One byte time of UART0 as simavr models it (start + 8 data + parity + 1 stop bits at the
 * rate UBRR0 and U2X0 set): the bridge hands the UART one byte per byte time, like a wire. */
static avr_cycle_count_t uart_byte_cycles(void)
{
    unsigned ubrr = avr->data[0xC4] | ((avr->data[0xC5] & 0x0F) << 8); /* UBRR0L, UBRR0H */
    unsigned per_bit = (ubrr + 1) * ((avr->data[0xC0] & (1 << 1)) ? 8 : 16); /* U2X0 */
    return (avr_cycle_count_t)per_bit * 11;
}

static void feed_uart(void)
{
    if (uart_full || queue_len(&to_avr) == 0 || avr->cycle < next_push)
        return;
    if (!(avr->data[0xC1] & (1 << 4))) /* UCSR0B.RXEN0 off: the byte would be lost */
        return;
    uint8_t byte = to_avr.data[to_avr.tail];
    to_avr.tail = (to_avr.tail + 1) & (QUEUE_SIZE - 1);
    next_push = avr->cycle + uart_byte_cycles();
    if (log_file && log_bytes) {
        fprintf(log_file, "%llu R %02x\n", (unsigned long long)avr->cycle, byte);
        log_dirty = 1;
    }
    avr_raise_irq(uart_input, byte);
}

static void on_uart_out(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    queue_put(&from_avr, (uint8_t)value);
    if (log_file && log_bytes) {
        fprintf(log_file, "%llu T %02x\n", (unsigned long long)avr->cycle, value & 0xFF);
        log_dirty = 1;
    }
}

static void on_xoff(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    uart_full = value != 0;
}

static void service_pty(int master)
{
    uint8_t buffer[512];
    for (;;) {
        ssize_t n = read(master, buffer, sizeof buffer);
        if (n <= 0)
            break; /* EAGAIN: nothing; EIO: no host has the pty open right now */
        for (ssize_t i = 0; i < n; i++)
            queue_put(&to_avr, buffer[i]);
    }
    while (queue_len(&from_avr)) {
        size_t tail = from_avr.tail;
        size_t end = from_avr.head > tail ? from_avr.head : QUEUE_SIZE;
        ssize_t n = write(master, from_avr.data + tail, end - tail);
        if (n <= 0)
            break;
        from_avr.tail = (tail + (size_t)n) & (QUEUE_SIZE - 1);
    }
    feed_uart();
}

/* ---- simavr 1.6 quirk ---------------------------------------------------------------- */

/* simavr 1.6 polls a level-sensed external interrupt pin every cycle while it is low, even
 * with the interrupt disabled, and does not stop when the firmware switches the pin to edge
 * sensing. D2/D3 (INT4/INT5) are SMA relays, low most of the time: that poll made the
 * simulation 5x slower than real time. The firmware leaves INT0..7 disabled, so cancelling
 * the poll changes nothing it can observe. A poll's context starts with {uint32_t eint_no;
 * avr_extint_t *extint;}: its timer is the one whose param points back at the extint
 * module. */
static avr_io_t *extint_module;

static void cancel_extint_polls(void)
{
    if (!extint_module)
        return;
    avr_cycle_timer_t timers[MAX_CYCLE_TIMERS];
    void *params[MAX_CYCLE_TIMERS];
    int n = 0;
    for (avr_cycle_timer_slot_p slot = avr->cycle_timers.timer; slot && n < MAX_CYCLE_TIMERS;
         slot = slot->next) {
        if (slot->param && *(void **)((char *)slot->param + 8) == (void *)extint_module) {
            timers[n] = slot->timer;
            params[n++] = slot->param;
        }
    }
    for (int i = 0; i < n; i++)
        avr_cycle_timer_cancel(avr, timers[i], params[i]);
}

static void find_extint(void)
{
    for (avr_io_t *io = avr->io_port; io; io = io->next)
        if (io->kind && !strcmp(io->kind, "extint"))
            extint_module = io;
}

/* ---- main ---------------------------------------------------------------------------- */

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static uint64_t wall_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000ULL + (uint64_t)ts.tv_nsec;
}

/* simavr's default sleep callback usleeps for the time the MCU sleeps; the harness does its
 * own throttling (and must be able to run free), so the MCU's sleep costs no wall time here. */
static void sleep_nothing(avr_t *core, avr_cycle_count_t cycles)
{
    (void)core;
    (void)cycles;
}

static void usage(void)
{
    fprintf(stderr, "usage: cyj_sim FIRMWARE.elf [--log FILE] [--link PATH] [--speed S] "
                    "[--log-bytes] [--seconds T]\n");
    exit(2);
}

int main(int argc, char **argv)
{
    const char *firmware_path = NULL, *log_path = NULL, *link_path = NULL;
    double speed = 1.0, seconds = 0.0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--log") && i + 1 < argc)
            log_path = argv[++i];
        else if (!strcmp(argv[i], "--link") && i + 1 < argc)
            link_path = argv[++i];
        else if (!strcmp(argv[i], "--speed") && i + 1 < argc)
            speed = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc)
            seconds = atof(argv[++i]);
        else if (!strcmp(argv[i], "--log-bytes"))
            log_bytes = 1;
        else if (argv[i][0] == '-')
            usage();
        else
            firmware_path = argv[i];
    }
    if (!firmware_path || speed < 0)
        usage();
    prctl(PR_SET_PDEATHSIG, SIGTERM); /* never outlive the test (or host) that started us */

    elf_firmware_t firmware;
    memset(&firmware, 0, sizeof firmware);
    if (elf_read_firmware(firmware_path, &firmware) != 0) {
        fprintf(stderr, "cyj_sim: cannot read %s\n", firmware_path);
        return 2;
    }
    strcpy(firmware.mmcu, "atmega2560");
    firmware.frequency = FREQUENCY;
    avr = avr_make_mcu_by_name("atmega2560");
    if (!avr) {
        fprintf(stderr, "cyj_sim: simavr has no atmega2560 core\n");
        return 2;
    }
    avr_init(avr);
    avr->frequency = FREQUENCY;
    avr->sleep = sleep_nothing;
    avr_load_firmware(avr, &firmware);
    find_extint();

    if (log_path) {
        log_file = fopen(log_path, "w");
        if (!log_file) {
            fprintf(stderr, "cyj_sim: cannot write %s: %s\n", log_path, strerror(errno));
            return 2;
        }
        fprintf(log_file, "# cyj_sim frequency=%lu firmware=%s\n", FREQUENCY, firmware_path);
    }

    for (int i = 0; i < N_PORTS; i++) {
        avr_irq_t *port = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(PORTS[i]),
                                        IOPORT_IRQ_REG_PORT);
        avr_irq_t *ddr = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(PORTS[i]),
                                       IOPORT_IRQ_DIRECTION_ALL);
        if (port)
            avr_irq_register_notify(port, on_port, (void *)(intptr_t)i);
        if (ddr)
            avr_irq_register_notify(ddr, on_ddr, (void *)(intptr_t)i);
    }

    uint32_t uart_flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &uart_flags);
    uart_flags &= ~(uint32_t)(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &uart_flags);
    uart_input = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_out, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                            on_xoff, NULL);

    int master, slave;
    char slave_name[256];
    if (openpty(&master, &slave, slave_name, NULL, NULL) < 0) {
        fprintf(stderr, "cyj_sim: openpty: %s\n", strerror(errno));
        return 2;
    }
    struct termios tio;
    tcgetattr(slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave, TCSANOW, &tio);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    /* keep `slave` open: the pty survives hosts opening and closing it */
    if (link_path) {
        unlink(link_path);
        if (symlink(slave_name, link_path) != 0)
            fprintf(stderr, "cyj_sim: cannot link %s: %s\n", link_path, strerror(errno));
    }

    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    sigaction(SIGTERM, &action, NULL);
    sigaction(SIGINT, &action, NULL);
    signal(SIGPIPE, SIG_IGN);

    printf("pty %s\n", slave_name);
    fflush(stdout);
    log_event("start");

    const avr_cycle_count_t limit =
        seconds > 0 ? (avr_cycle_count_t)(seconds * FREQUENCY) : (avr_cycle_count_t)-1;
    const uint64_t start = wall_ns();
    avr_cycle_count_t next_service = 0;
    int status = 0;
    while (!stop_requested) {
        int state = avr_run(avr);
        if (state == cpu_Done || state == cpu_Crashed) {
            char text[64];
            snprintf(text, sizeof text, "%s pc=0x%x", state == cpu_Done ? "done" : "crashed",
                     avr->pc);
            log_event(text);
            fprintf(stderr, "cyj_sim: firmware %s\n", text);
            status = 3;
            break;
        }
        feed_uart();
        if (avr->cycle < next_service)
            continue;
        next_service = avr->cycle + SERVICE_CYCLES;
        service_pty(master);
        sweep_ports();
        cancel_extint_polls();
        if (log_dirty) {
            fflush(log_file);
            log_dirty = 0;
        }
        if (avr->cycle >= limit)
            break;
        if (speed > 0) { /* throttle: never run ahead of the wall clock by more than 0.5 ms */
            double sim = (double)avr->cycle / FREQUENCY / speed;
            double wall = (double)(wall_ns() - start) * 1e-9;
            if (sim > wall + 0.5e-3) {
                double ahead = sim - wall;
                struct timespec ts = { (time_t)ahead, (long)((ahead - (time_t)ahead) * 1e9) };
                nanosleep(&ts, NULL);
            }
        }
    }
    if (!status)
        log_event("end");
    if (log_file)
        fclose(log_file);
    if (link_path)
        unlink(link_path);
    close(master);
    close(slave);
    return status;
}
