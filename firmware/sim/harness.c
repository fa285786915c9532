/*
 * harness.c - firmware-in-the-loop: runs the real RoboBK firmware ELF on simavr.
 *
 *   robobk-sim FIRMWARE.elf [--clock realtime|free|manual|lockstep] [--speed X]
 *              [--link PATH] [--limit-at AXIS=STEPS]... [--clock-file PATH]
 *              [--eeprom-file PATH]
 *
 * UART0 is bridged to a pseudo-terminal (its name is printed as "pty /dev/pts/N" on stdout,
 * and symlinked to PATH with --link).  The harness counts step pulses per axis with their
 * direction (X/Y/Z from the step/dir pins, joint 4 from the 28BYJ-48 coil sequence), reads
 * the driver enable pin, models the normally-closed limit switches (a switch is actuated
 * when the axis' physical position is at or beyond its --limit-at value, in the homing
 * direction: at or below a negative value, at or above a positive one; actuated, its NC
 * contact opens and the pull-up drives the input high), the NC e-stop circuit (A0 high when
 * pressed), the motor-power contactor that the e-stop circuit drops (its feedback contact on
 * A5, following the circuit after CONTACTOR_MS), the hold/resume buttons (A1/A2, low when
 * pressed), cut wires (an NC input then reads high for good), and the EEPROM.  Injected pin levels are also declared as the port's
 * "external" state (AVR_IOCTL_IOPORT_SET_EXTERNAL) so a later PORT write by the firmware
 * does not overwrite them with the pull-up level.
 *
 * Control: one command per line on stdin, one reply line on stdout ("ok ..." or "err ...").
 *   status | abort 0|1 | limit AXIS 0|1|auto | limit_at AXIS N|none | reset | run CYCLES
 *   cut estop|power|X|Y|Z 0|1 | contactor auto|weld|drop | button hold|resume 0|1
 *   eeprom_read ADDR N | eeprom_write ADDR HEX | inject HEX | mark A [B] | stats_reset | quit
 *   hx711 COUNTS | hx711_mode ok|dead|stuck
 * The spoon's HX711 (hx711.c) sits on A3 (DOUT) and A4 (PD_SCK): "hx711 COUNTS" sets the
 * bridge's reading for the next conversions (the host side turns the load on the spoon and the
 * contact force into counts); status reports hx_samples/hx_reads/hx_bad/hx_sck_max/hx_pd/
 * hx_last_read, and isr_lat_max, the longest delay of the step interrupt from pending to
 * running (what the HX711's bit-banging with interrupts masked costs it).
 * Joint 4's IN3 and IN4 are modelled as the 74HC02 makes them: NOR(IN1, EN) and NOR(IN2, EN).
 * "mark A [B]" (byte addresses of instructions) times the main context from each arrival at A
 * to the next arrival at B (default A: the period between arrivals, e.g. a main loop pass);
 * status reports mark_n/mark_sum/mark_min/mark_max in cycles, stats_reset clears them;
 * en_change is the cycle the drivers' enable pin last changed; rx_isr_max the longest UART
 * receive interrupt (vector to RETI, cleared by stats_reset).
 * Clocks: realtime (default) keeps simulated time at --speed x wall time; free runs as fast
 * as it can; manual advances only on "run"; lockstep runs as fast as it can up to the cycle
 * the host grants in the clock file.  --clock-file PATH: a file of two little-endian u64,
 * the harness writes the current cycle into the first after every slice, the host writes the
 * granted cycle into the second (lockstep only): the host reads the plant's time there.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <simavr/avr_eeprom.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_interrupts.h>
#include <simavr/sim_irq.h>

#include "../robobk/src/protocol_gen.h"   /* RBK_F_CPU: the one source */
#include "hx711.h"

#define F_CPU RBK_F_CPU
#define E2END_328P 1023   /* the ATmega328P's last EEPROM address */
#define CONTACTOR_MS 10   /* the contactor drops out (or pulls in) this long after the circuit */
#define PORTB_ADDR 0x25
#define DDRB_ADDR 0x24
#define PORTD_ADDR 0x2B
#define VEC_TIMER1_COMPA 11
#define VEC_USART_RX 18

enum { SIMCLK_REALTIME, SIMCLK_FREE, SIMCLK_MANUAL, SIMCLK_LOCKSTEP };
static volatile uint64_t *clockmap;   /* [0] cycle (ours), [1] granted cycle (the host's) */

static avr_t *avr;
static int pty_master = -1, pty_slave = -1;
static int clock_mode = SIMCLK_REALTIME;
static double speed = 1.0;

/* measurements */
static long long steps[4], pos[4];
static uint64_t last_step_cycle, pulse_start[3], pulse_min = UINT64_MAX;
static int step_level[3];
static int j4_phase = -1;
static uint64_t isr_start, isr_n, isr_sum, isr_max, isr_pending, isr_lat_max;
static uint64_t rx_count, rx_last_cycle, tx_count, tx_last_cycle;
static uint64_t en_change_cycle;   /* the last change of the drivers' enable pin (PB0) */
/* "mark A B": spans of main-context time from reaching the instruction at byte address A to
 * the next arrival at B (A = B: the period between arrivals, e.g. one main loop pass) */
static uint32_t mark_a, mark_b, main_pc;
static int mark_on;
static uint64_t mark_t0, mark_n, mark_sum, mark_max, mark_min = UINT64_MAX;

/* inputs */
static int limit_force[3] = {-1, -1, -1};   /* -1 auto, 0 open, 1 closed */
static long long limit_at[3];
static int limit_has[3];
static int abort_pressed;
static int cut_estop, cut_power, cut_limit[3];
static int contactor_mode;            /* 0 follows the e-stop circuit, 1 welded on, 2 dropped */
static int power_on = 1, power_level = -1;
static uint64_t circuit_changed;      /* cycle of the last e-stop circuit change */
static int hold_pressed, resume_pressed;
static uint8_t ext_mask[3], ext_value[3];    /* ports B, C, D */
static avr_irq_t *uart_in;
static int uart_xoff;
static uint8_t inq[4096];
static size_t inq_head, inq_tail;

static void set_input(char port, int bit, int level) {
    int k = port - 'B';
    ext_mask[k] |= (uint8_t)(1 << bit);
    if (level) ext_value[k] |= (uint8_t)(1 << bit);
    else ext_value[k] &= (uint8_t)~(1 << bit);
    avr_ioport_external_t e;
    e.name = port;
    e.mask = ext_mask[k];
    e.value = ext_value[k];
    avr_ioctl(avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(port), &e);
    avr_irq_t *irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit);
    /* IRQs filter repeated values; after a reset cleared PINx the pin must be re-driven, so
     * raise the opposite level first (both in the same cycle: the firmware never sees it) */
    avr_raise_irq(irq, (uint32_t)!level);
    avr_raise_irq(irq, (uint32_t)level);
}

static int circuit_open(void) { return abort_pressed || cut_estop; }

/* A5: the contactor's auxiliary NC contact to GND: low while released (power off). */
static void update_power(void) {
    int want = contactor_mode == 1 ? 1 : contactor_mode == 2 ? 0 : !circuit_open();
    if (want != power_on && (contactor_mode || avr->cycle - circuit_changed >= F_CPU / 1000 * CONTACTOR_MS))
        power_on = want;
    int level = cut_power ? 1 : power_on;
    if (level != power_level) {
        power_level = level;
        set_input('C', 5, level);
    }
}

static void update_estop(void) {
    set_input('C', 0, circuit_open() ? 1 : 0);   /* NC to GND: open circuit = high */
    circuit_changed = avr->cycle;
}

static int limit_closed(int axis) {
    if (limit_force[axis] >= 0) return limit_force[axis];
    if (!limit_has[axis]) return 0;
    return limit_at[axis] < 0 ? pos[axis] <= limit_at[axis] : pos[axis] >= limit_at[axis];
}

static int limit_level[3] = {-1, -1, -1};
static void update_limits(void) {
    for (int i = 0; i < 3; i++) {
        int level = limit_closed(i) || cut_limit[i] ? 1 : 0;   /* NC to GND: actuated = high */
        if (level != limit_level[i]) {
            limit_level[i] = level;
            set_input('B', 1 + i, level);
        }
    }
}

static void on_step(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    int axis = (int)(intptr_t)param;
    int v = value ? 1 : 0;
    if (v == step_level[axis]) return;
    step_level[axis] = v;
    if (v) {
        int minus = (avr->data[PORTD_ADDR] >> (5 + axis)) & 1;
        steps[axis]++;
        pos[axis] += minus ? -1 : 1;
        last_step_cycle = avr->cycle;
        pulse_start[axis] = avr->cycle;
        update_limits();
    } else {
        uint64_t w = avr->cycle - pulse_start[axis];
        if (w < pulse_min) pulse_min = w;
    }
}

static void on_coil(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)value; (void)param;
    uint8_t b = avr->data[PORTB_ADDR];
    int en_high = b & 1;   /* the 74HC02: IN3 = NOR(IN1, EN), IN4 = NOR(IN2, EN) */
    int in1 = (b >> 4) & 1, in2 = (b >> 5) & 1, in3 = !(in1 | en_high), in4 = !(in2 | en_high);
    int pat = (in1 << 3) | (in2 << 2) | (in3 << 1) | in4;
    int ph;
    switch (pat) {
    case 0xC: ph = 0; break;
    case 0x6: ph = 1; break;
    case 0x3: ph = 2; break;
    case 0x9: ph = 3; break;
    default: return;   /* all off, or between the two port writes */
    }
    if (j4_phase >= 0 && ph != j4_phase) {
        int d = (ph - j4_phase + 4) & 3;
        if (d == 1) { pos[3]++; steps[3]++; }
        else if (d == 3) { pos[3]--; steps[3]++; }
        last_step_cycle = avr->cycle;
    }
    j4_phase = ph;
}

static void on_isr_pending(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    if (value) isr_pending = avr->cycle;
}

static void on_isr(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    if (value) {
        isr_start = avr->cycle;
        if (isr_pending && avr->cycle - isr_pending > isr_lat_max) isr_lat_max = avr->cycle - isr_pending;
        isr_pending = 0;
    } else if (isr_start) {
        uint64_t d = avr->cycle - isr_start;
        isr_n++; isr_sum += d;
        if (d > isr_max) isr_max = d;
        isr_start = 0;
    }
}

static void on_enable_pin(struct avr_irq_t *irq, uint32_t value, void *param) {
    en_change_cycle = avr->cycle;
    on_coil(irq, value, param);   /* the enable line gates joint 4's IN3/IN4 */
}

static void hx_dout(int level) { set_input('C', 3, level); }

static uint64_t rx_isr_start, rx_isr_max;
static void on_rx_isr(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    if (value) {
        rx_count++;
        rx_last_cycle = rx_isr_start = avr->cycle;
    } else if (rx_isr_start && avr->cycle - rx_isr_start > rx_isr_max) {
        rx_isr_max = avr->cycle - rx_isr_start;
    }
}

static uint8_t outbuf[8192];
static size_t out_n;
static void on_uart_out(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    tx_count++;
    tx_last_cycle = avr->cycle;
    if (out_n < sizeof outbuf) outbuf[out_n++] = (uint8_t)value;
}
static void on_xon(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)value; (void)param; uart_xoff = 0;
}
static void on_xoff(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)value; (void)param; uart_xoff = 1;
}

static uint64_t tx_lost;
static void flush_out(void) {
    size_t done = 0;
    while (done < out_n) {
        ssize_t w = write(pty_master, outbuf + done, out_n - done);
        if (w <= 0) break;   /* nobody reading: the bytes are lost, as on a real line */
        done += (size_t)w;
    }
    tx_lost += out_n - done;
    out_n = 0;
}

static void feed_uart(void) {
    /* one byte at a time while the UART's receive FIFO has room; simavr paces them */
    while (inq_head != inq_tail && !uart_xoff) {
        avr_raise_irq(uart_in, inq[inq_tail]);
        inq_tail = (inq_tail + 1) % sizeof inq;
    }
}

static void enqueue(const uint8_t *b, size_t n) {
    for (size_t i = 0; i < n; i++) {
        size_t next = (inq_head + 1) % sizeof inq;
        if (next == inq_tail) break;
        inq[inq_head] = b[i];
        inq_head = next;
    }
}

static int enabled_pin(void) {
    /* drivers enabled = EN (PB0) driven low */
    return (avr->data[DDRB_ADDR] & 1) && !(avr->data[PORTB_ADDR] & 1);
}

static void reply_status(void) {
    printf("ok cycle=%llu en=%d steps=%lld,%lld,%lld,%lld pos=%lld,%lld,%lld,%lld "
           "lim=%d%d%d abort=%d last_step=%llu pulse_min=%llu isr_n=%llu isr_sum=%llu "
           "isr_max=%llu rx=%llu rx_last=%llu tx=%llu tx_last=%llu pending=%zu power=%d tx_lost=%llu "
           "mark_n=%llu mark_sum=%llu mark_min=%llu mark_max=%llu en_change=%llu rx_isr_max=%llu "
           "hx_samples=%llu hx_reads=%llu hx_bad=%llu hx_sck_max=%llu hx_pd=%llu hx_last_read=%llu "
           "isr_lat_max=%llu\n",
           (unsigned long long)avr->cycle, enabled_pin(), steps[0], steps[1], steps[2], steps[3],
           pos[0], pos[1], pos[2], pos[3], limit_closed(0), limit_closed(1), limit_closed(2),
           circuit_open(), (unsigned long long)last_step_cycle,
           (unsigned long long)(pulse_min == UINT64_MAX ? 0 : pulse_min),
           (unsigned long long)isr_n, (unsigned long long)isr_sum, (unsigned long long)isr_max,
           (unsigned long long)rx_count,
           (unsigned long long)rx_last_cycle, (unsigned long long)tx_count,
           (unsigned long long)tx_last_cycle,
           (inq_head + sizeof inq - inq_tail) % sizeof inq, power_level,
           (unsigned long long)tx_lost, (unsigned long long)mark_n,
           (unsigned long long)mark_sum,
           (unsigned long long)(mark_min == UINT64_MAX ? 0 : mark_min),
           (unsigned long long)mark_max, (unsigned long long)en_change_cycle,
           (unsigned long long)rx_isr_max, (unsigned long long)hx711.samples,
           (unsigned long long)hx711.reads, (unsigned long long)hx711.bad,
           (unsigned long long)hx711.sck_high_max, (unsigned long long)hx711.powerdowns,
           (unsigned long long)hx711.last_read, (unsigned long long)isr_lat_max);
}

static int run_cycles(uint64_t n);

static int axis_of(const char *s) {
    if (!s) return -1;
    switch (s[0]) {
    case 'X': case 'x': case '0': return 0;
    case 'Y': case 'y': case '1': return 1;
    case 'Z': case 'z': case '2': return 2;
    }
    return -1;
}

/* Hex digits to bytes (at most cap); returns the count. */
static size_t parse_hex(const char *hex, uint8_t *b, size_t cap) {
    size_t n = 0;
    for (const char *p = hex; p[0] && p[1] && n < cap; p += 2) {
        unsigned v;
        if (sscanf(p, "%2x", &v) != 1) break;
        b[n++] = (uint8_t)v;
    }
    return n;
}

/* returns 0 to quit */
static int command(char *line) {
    char *cmd = strtok(line, " \t\r\n");
    if (!cmd) return 1;
    char *a1 = strtok(NULL, " \t\r\n"), *a2 = strtok(NULL, " \t\r\n");
    if (!strcmp(cmd, "status")) {
        reply_status();
    } else if (!strcmp(cmd, "abort") && a1) {
        abort_pressed = atoi(a1) != 0;
        update_estop();
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "limit") && a1 && a2 && axis_of(a1) >= 0) {
        limit_force[axis_of(a1)] = !strcmp(a2, "auto") ? -1 : atoi(a2) != 0;
        update_limits();
        printf("ok\n");
    } else if (!strcmp(cmd, "limit_at") && a1 && a2 && axis_of(a1) >= 0) {
        int ax = axis_of(a1);
        limit_has[ax] = strcmp(a2, "none") != 0;
        limit_at[ax] = atoll(a2);
        update_limits();
        printf("ok\n");
    } else if (!strcmp(cmd, "reset")) {
        avr_reset(avr);
        for (int i = 0; i < 3; i++) limit_level[i] = -1;
        uint8_t m[3] = {ext_mask[0], ext_mask[1], ext_mask[2]};
        for (int k = 0; k < 3; k++) {
            avr_ioport_external_t e;
            e.name = (char)('B' + k);
            e.mask = m[k];
            e.value = ext_value[k];
            avr_ioctl(avr, AVR_IOCTL_IOPORT_SET_EXTERNAL('B' + k), &e);
        }
        update_estop();
        power_level = -1;
        update_power();
        set_input('C', 1, !hold_pressed);
        set_input('C', 2, !resume_pressed);
        update_limits();
        hx711_after_reset();
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (hx711_command(cmd, a1)) {
        /* answered */
    } else if (!strcmp(cmd, "run") && a1) {
        if (!run_cycles(strtoull(a1, NULL, 10))) return 0;
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "inject") && a1) {
        uint8_t b[512];
        size_t n = parse_hex(a1, b, sizeof b);
        unsigned long long rx0 = rx_count + (inq_head + sizeof inq - inq_tail) % sizeof inq;
        enqueue(b, n);
        feed_uart();
        printf("ok cycle=%llu n=%zu rx_before=%llu\n", (unsigned long long)avr->cycle, n, rx0);
    } else if (!strcmp(cmd, "cut") && a1 && a2) {
        int v = atoi(a2) != 0;
        if (!strcmp(a1, "estop")) { cut_estop = v; update_estop(); }
        else if (!strcmp(a1, "power")) cut_power = v;
        else if (axis_of(a1) >= 0) cut_limit[axis_of(a1)] = v;
        else { printf("err cut what? %s\n", a1); fflush(stdout); return 1; }
        update_power();
        update_limits();
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "contactor") && a1) {
        contactor_mode = !strcmp(a1, "weld") ? 1 : !strcmp(a1, "drop") ? 2 : 0;
        update_power();
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "button") && a1 && a2) {
        int v = atoi(a2) != 0;
        if (!strcmp(a1, "hold")) { hold_pressed = v; set_input('C', 1, !v); }
        else { resume_pressed = v; set_input('C', 2, !v); }
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "eeprom_read") && a1 && a2) {
        uint8_t b[1024];
        avr_eeprom_desc_t d = {.ee = b, .offset = (uint16_t)atoi(a1), .size = (uint32_t)atoi(a2)};
        /* simavr's eeprom ioctl returns -1 when it succeeds too: check the bounds here */
        if (d.size > sizeof b || d.offset + d.size > E2END_328P + 1) {
            printf("err eeprom_read out of range\n");
        } else {
            avr_ioctl(avr, AVR_IOCTL_EEPROM_GET, &d);
            printf("ok data=");
            for (uint32_t i = 0; i < d.size; i++) printf("%02x", b[i]);
            printf("\n");
        }
    } else if (!strcmp(cmd, "eeprom_write") && a1 && a2) {
        uint8_t b[1024];
        size_t n = parse_hex(a2, b, sizeof b);
        avr_eeprom_desc_t d = {.ee = b, .offset = (uint16_t)atoi(a1), .size = (uint32_t)n};
        if (!n || d.offset + n > E2END_328P + 1) {
            printf("err eeprom_write out of range\n");
        } else {
            avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &d);
            printf("ok n=%zu\n", n);
        }
    } else if (!strcmp(cmd, "mark") && a1) {
        mark_a = (uint32_t)strtoul(a1, NULL, 0);
        mark_b = a2 ? (uint32_t)strtoul(a2, NULL, 0) : mark_a;
        mark_on = 1;
        mark_t0 = mark_n = mark_sum = mark_max = 0;
        mark_min = UINT64_MAX;
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "stats_reset")) {
        isr_n = isr_sum = isr_max = rx_isr_max = isr_lat_max = 0;
        hx711_stats_reset();
        pulse_min = UINT64_MAX;
        mark_t0 = mark_n = mark_sum = mark_max = 0;
        mark_min = UINT64_MAX;
        printf("ok cycle=%llu\n", (unsigned long long)avr->cycle);
    } else if (!strcmp(cmd, "quit")) {
        printf("ok\n");
        fflush(stdout);
        return 0;
    } else {
        printf("err unknown command %s\n", cmd);
    }
    fflush(stdout);
    return 1;
}

static char ctl[1 << 16];
static size_t ctl_n;
static int in_run;   /* do not nest control commands inside "run" */

/* Service the pty and stdin without blocking; 0 when the harness must stop. */
static int poll_io(void) {
    fd_set rf;
    struct timeval tv = {0, 0};
    FD_ZERO(&rf);
    FD_SET(pty_master, &rf);
    if (!in_run) FD_SET(0, &rf);
    if (select(pty_master + 1, &rf, NULL, NULL, &tv) > 0) {
        if (FD_ISSET(pty_master, &rf)) {
            uint8_t b[256];
            ssize_t r = read(pty_master, b, sizeof b);
            if (r > 0) enqueue(b, (size_t)r);
        }
        if (!in_run && FD_ISSET(0, &rf)) {
            ssize_t r = read(0, ctl + ctl_n, sizeof ctl - ctl_n - 1);
            if (r <= 0) return 0;   /* controller gone */
            ctl_n += (size_t)r;
            char *nl;
            while ((nl = memchr(ctl, '\n', ctl_n))) {
                *nl = 0;
                size_t len = (size_t)(nl - ctl) + 1;
                char line[sizeof ctl];
                memcpy(line, ctl, len);
                memmove(ctl, ctl + len, ctl_n - len);
                ctl_n -= len;
                if (!command(line)) return 0;
            }
        }
    }
    feed_uart();
    flush_out();
    return 1;
}

/* After each instruction: an arrival of the main context at a marked address (an interrupt
 * returning to the address it left is not a new arrival). */
static inline void mark_check(void) {
    if (avr->interrupts.running_ptr) return;
    uint32_t pc = avr->pc;
    if (pc == main_pc) return;
    main_pc = pc;
    if (pc == mark_b && mark_t0) {
        uint64_t d = avr->cycle - mark_t0;
        mark_n++; mark_sum += d;
        if (d > mark_max) mark_max = d;
        if (d < mark_min) mark_min = d;
        mark_t0 = 0;
    }
    if (pc == mark_a) mark_t0 = avr->cycle;
}

static int step_avr(uint64_t n) {
    uint64_t end = avr->cycle + n;
    while (avr->cycle < end) {
        int st = avr_run(avr);
        if (mark_on) mark_check();
        update_power();
        if (st == cpu_Done || st == cpu_Crashed) {
            printf("err firmware stopped (state %d) at cycle %llu\n", st,
                   (unsigned long long)avr->cycle);
            fflush(stdout);
            return 0;
        }
    }
    return 1;
}

static int run_cycles(uint64_t n) {
    in_run = 1;
    uint64_t end = avr->cycle + n;
    while (avr->cycle < end) {
        uint64_t chunk = end - avr->cycle < 4000 ? end - avr->cycle : 4000;
        if (!step_avr(chunk)) return 0;
        if (clockmap) clockmap[0] = avr->cycle;
        poll_io();
    }
    in_run = 0;
    return 1;
}

static double wall(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
    const char *elf = NULL, *link = NULL, *eeprom_file = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--clock") && i + 1 < argc) {
            const char *m = argv[++i];
            clock_mode = !strcmp(m, "free") ? SIMCLK_FREE : !strcmp(m, "manual") ? SIMCLK_MANUAL
                         : !strcmp(m, "lockstep") ? SIMCLK_LOCKSTEP : SIMCLK_REALTIME;
        } else if (!strcmp(argv[i], "--eeprom-file") && i + 1 < argc) {
            eeprom_file = argv[++i];
        } else if (!strcmp(argv[i], "--clock-file") && i + 1 < argc) {
            const char *path = argv[++i];
            int fd = open(path, O_RDWR | O_CREAT, 0600);
            if (fd < 0 || ftruncate(fd, 16)) { perror("robobk-sim: clock file"); return 2; }
            void *m = mmap(NULL, 16, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
            close(fd);
            if (m == MAP_FAILED) { perror("robobk-sim: mmap"); return 2; }
            clockmap = (volatile uint64_t *)m;
            clockmap[0] = 0;
        } else if (!strcmp(argv[i], "--speed") && i + 1 < argc) {
            speed = atof(argv[++i]);
        } else if (!strcmp(argv[i], "--link") && i + 1 < argc) {
            link = argv[++i];
        } else if (!strcmp(argv[i], "--limit-at") && i + 1 < argc) {
            char *s = argv[++i], *eq = strchr(s, '=');
            int ax = axis_of(s);
            if (!eq || ax < 0) { fprintf(stderr, "robobk-sim: bad --limit-at %s\n", s); return 2; }
            limit_has[ax] = 1;
            limit_at[ax] = atoll(eq + 1);
        } else if (argv[i][0] != '-' && !elf) {
            elf = argv[i];
        } else {
            fprintf(stderr, "usage: robobk-sim FIRMWARE.elf [--clock realtime|free|manual|lockstep] "
                            "[--speed X] [--link PATH] [--limit-at AXIS=STEPS] [--clock-file PATH]\n");
            return 2;
        }
    }
    if (!elf) { fprintf(stderr, "robobk-sim: no firmware ELF given\n"); return 2; }
    if (clock_mode == SIMCLK_LOCKSTEP && !clockmap) {
        fprintf(stderr, "robobk-sim: --clock lockstep needs --clock-file\n");
        return 2;
    }
    /* simavr chats on stdout while loading; stdout is the control channel */
    fflush(stdout);
    int saved_stdout = dup(1);
    dup2(2, 1);
    elf_firmware_t f;
    memset(&f, 0, sizeof f);
    if (elf_read_firmware(elf, &f) != 0) {
        fprintf(stderr, "robobk-sim: cannot read %s\n", elf);
        return 2;
    }
    strcpy(f.mmcu, "atmega328p");
    f.frequency = F_CPU;
    avr = avr_make_mcu_by_name(f.mmcu);
    if (!avr) { fprintf(stderr, "robobk-sim: no atmega328p core in simavr\n"); return 2; }
    avr_init(avr);
    avr->log = 0;
    avr_load_firmware(avr, &f);
    if (eeprom_file) {
        static uint8_t ee[1024];
        FILE *fp = fopen(eeprom_file, "rb");
        size_t n = fp ? fread(ee, 1, sizeof ee, fp) : 0;
        if (fp) fclose(fp);
        avr_eeprom_desc_t d = {.ee = ee, .offset = 0, .size = (uint32_t)n};
        if (!n || n > E2END_328P + 1) {
            fprintf(stderr, "robobk-sim: cannot preload the EEPROM from %s\n", eeprom_file);
            return 2;
        }
        avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &d);   /* while stdout still goes to stderr */
    }
    fflush(stdout);
    dup2(saved_stdout, 1);
    close(saved_stdout);

    pty_master = posix_openpt(O_RDWR | O_NOCTTY);
    if (pty_master < 0 || grantpt(pty_master) || unlockpt(pty_master)) {
        perror("robobk-sim: pty");
        return 2;
    }
    const char *slave = ptsname(pty_master);
    pty_slave = open(slave, O_RDWR | O_NOCTTY);   /* kept open: raw mode, no EIO on master */
    struct termios t;
    tcgetattr(pty_slave, &t);
    cfmakeraw(&t);
    tcsetattr(pty_slave, TCSANOW, &t);
    fcntl(pty_master, F_SETFL, fcntl(pty_master, F_GETFL) | O_NONBLOCK);
    if (link) {
        unlink(link);
        if (symlink(slave, link)) perror("robobk-sim: symlink");
    }

    uint32_t fl = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &fl);
    fl &= ~AVR_UART_FLAG_STDIO;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &fl);
    uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_out, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                            on_xon, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                            on_xoff, NULL);
    for (int i = 0; i < 3; i++)
        avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('D'), 2 + i), on_step,
                                (void *)(intptr_t)i);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 0), on_enable_pin, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 4), on_coil, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 5), on_coil, NULL);
    avr_irq_register_notify(avr_get_interrupt_irq(avr, VEC_TIMER1_COMPA) + AVR_INT_IRQ_RUNNING,
                            on_isr, NULL);
    avr_irq_register_notify(avr_get_interrupt_irq(avr, VEC_TIMER1_COMPA) + AVR_INT_IRQ_PENDING,
                            on_isr_pending, NULL);
    avr_irq_register_notify(avr_get_interrupt_irq(avr, VEC_USART_RX) + AVR_INT_IRQ_RUNNING,
                            on_rx_isr, NULL);
    update_estop();         /* e-stop circuit closed */
    circuit_changed = 0;
    update_power();
    set_input('C', 1, 1);   /* buttons released */
    set_input('C', 2, 1);
    update_limits();
    hx711_attach(avr, 'C', 4, hx_dout);   /* PD_SCK A4 (PC4), DOUT A3 (PC3) */

    printf("pty %s\n", slave);
    fflush(stdout);

    double t0 = wall();
    uint64_t c0 = avr->cycle;
    for (;;) {
        if (clock_mode == SIMCLK_LOCKSTEP && avr->cycle >= clockmap[1]) {
            struct timespec ts = {0, 100000};
            nanosleep(&ts, NULL);
        } else if (clock_mode != SIMCLK_MANUAL) {
            uint64_t n = 4000;
            if (clock_mode == SIMCLK_LOCKSTEP && clockmap[1] - avr->cycle < n) n = clockmap[1] - avr->cycle;
            if (!step_avr(n)) return 1;
            if (clockmap) clockmap[0] = avr->cycle;
            if (clock_mode == SIMCLK_REALTIME && speed > 0) {
                double ahead = (double)(avr->cycle - c0) / (F_CPU * speed) - (wall() - t0);
                if (ahead > 0.002) {
                    struct timespec ts = {0, (long)(ahead * 1e9)};
                    nanosleep(&ts, NULL);
                } else if (ahead < -0.5) {   /* fell behind (a loaded host): do not sprint */
                    t0 = wall();
                    c0 = avr->cycle;
                }
            }
        } else {
            struct timespec ts = {0, 200000};
            nanosleep(&ts, NULL);
        }
        if (!poll_io()) break;
    }
    if (link) unlink(link);
    return 0;
}
