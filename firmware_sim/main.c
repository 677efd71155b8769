/* SPDX-License-Identifier: Apache-2.0 */
/* lcp-ecu: the ECU-sim host process. Owns sockets, timers, signals and logs; calls lib/.
 *
 *   lcp-ecu --iface vcan0 [--clock realtime|bus] [--period-ms 20] [--config FILE] [--log FILE]
 *   lcp-ecu --stream IN --out OUT [--format candump|binary] [--clock bus|trace] [--period-ms 20]
 *           [--config FILE] [--log FILE]
 *   either with [--record-inputs FILE]: each tick's planner inputs (docs/recorded-inputs.md)
 *
 * Exit codes: 0 clean stop (SIGINT/SIGTERM or end of stream), 1 bad config file,
 * 2 missing/down interface or no CAN in the kernel, 3 I/O error, 64 bad usage.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <math.h>
#include <unistd.h>

#include <mbedtls/platform_util.h>

#include "config_file.h"
#include "ecu.h"
#include "input_record.h"
#include "transport.h"

#define EXIT_CONFIG 1
#define EXIT_IFACE 2
#define EXIT_IO 3
#define EXIT_USAGE 64

typedef struct {
    const char *iface, *stream_in, *stream_out, *config, *log, *record_inputs;
    const char *clock; /* realtime | bus | trace */
    unsigned period_ms;
    int period_given;
    int print_config;
    int binary; /* --format binary: binary records on the stream (transport.h) */
} options_t;

/* Trace clock: ticks run for one forward jump of the trace timestamps at most (1 s of
 * 20 ms ticks); beyond it the clock moves on, so a jump of hours costs 50 ticks, not
 * millions, and SIGINT/SIGTERM are seen within one tick. */
#define LCP_TRACE_MAX_CATCHUP_TICKS 50u

/* Heartbeat period of LCP_ALIVE (its DBC cycle time). */
#define LCP_ALIVE_PERIOD_MS ((int)LCP_DBC_LCP_ALIVE_CYCLE_TIME_MS)

static lcp_ecu_t g_ecu; /* planner + rx/tx state, sizeof ~60 KiB with 32 objects: static, not on the stack */
static FILE *g_log;
static FILE *g_record;  /* --record-inputs */
static int g_record_failed;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: lcp-ecu --iface IFACE [--clock realtime|bus] [--period-ms N] [--config FILE] [--log FILE]\n"
            "       lcp-ecu --stream IN --out OUT [--format candump|binary] [--clock bus|trace] [--period-ms N]\n"
            "               [--config FILE] [--log FILE]\n"
            "  --iface IFACE   SocketCAN interface (CAN_RAW), e.g. vcan0\n"
            "  --stream IN     read candump -l lines from IN ('-' = stdin) instead of a socket\n"
            "  --out OUT       write output frames as candump -l lines to OUT ('-' = stdout)\n"
            "  --format F      stream format, both directions: candump (default) or binary: a header, then\n"
            "                  24-byte frame records (docs/bus.md, \"Binary stream\")\n"
            "  --clock C       realtime: tick every period (timerfd); bus: one tick per SIM_SYNC frame\n"
            "                  (default); trace (stream only): tick every period on the trace timestamps\n"
            "  --period-ms N   tick period, 5..100 ms (default 20)\n"
            "  --config FILE   planner overrides, 'key = value' lines (see firmware_sim/config_file.h);\n"
            "                  secoc.key_file = KEYFILE requires authenticated inputs (docs/secoc.md)\n"
            "  --log FILE      event log (changes of segment, reason, limiting rule, check, faults)\n"
            "  --record-inputs FILE  write the config and each tick's time and planner inputs to FILE\n"
            "                  (binary, versioned: docs/recorded-inputs.md; tools/lcptools/recorded_inputs.py)\n"
            "  --print-config  print the planner config in effect (defaults + --config) as a config file\n"
            "  --version       print the version (the repository's VERSION file) and exit\n");
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void log_events(uint64_t now_us, const lcp_outputs_t *o, uint8_t faults)
{
    static int last_seg = -1, last_reason = -1, last_faults = -1, last_rule = -1, last_check = -1;
    if (g_log == NULL) {
        return;
    }
    if ((int)o->segment != last_seg || (int)o->reason != last_reason || (int)faults != last_faults ||
        (int)o->limiting_rule != last_rule || (int)o->check_rule != last_check) {
        fprintf(g_log,
                "%" PRIu64 ".%06" PRIu64 " tick=%" PRIu32 " segment=%s behaviour=%s reason=%s rule=%s check=%s faults=0x%02x\n",
                now_us / 1000000u, now_us % 1000000u, o->tick, lcp_segment_name(o->segment),
                lcp_behaviour_name(o->behaviour), lcp_reason_name(o->reason), lcp_rule_name(o->limiting_rule),
                lcp_veto_name(o->check_rule), faults);
        fflush(g_log);
        last_seg = (int)o->segment;
        last_reason = (int)o->reason;
        last_faults = (int)faults;
        last_rule = (int)o->limiting_rule;
        last_check = (int)o->check_rule;
    }
}

/* secoc.state_file: the last trip accepted, kept across restarts (a replay of an earlier
 * trip is rejected after a restart too). */
static const char *g_state_file;
static uint16_t g_state_trip;

/* Read the stored trip: a missing file is trip 0. @return 0, or -1 with msg set. */
static int read_state(const char *path, uint16_t *trip, char *msg, size_t msg_len)
{
    *trip = 0;
    if (access(path, F_OK) != 0) {
        return 0; /* no state yet: the first run */
    }
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(msg, msg_len, "secoc.state_file %s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    unsigned long v = 0;
    char extra;
    int n = fscanf(f, "%lu %c", &v, &extra);
    fclose(f);
    if (n != 1 || v > 0xFFFFu) {
        snprintf(msg, msg_len, "secoc.state_file %s: must hold one trip number 0..65535", path);
        return -1;
    }
    *trip = (uint16_t)v;
    return 0;
}

/* Store a newly accepted trip (write a temporary file, then rename: never half a file). */
static void store_trip(void)
{
    if (g_state_file == NULL || g_ecu.secoc.trip <= g_state_trip) {
        return;
    }
    char tmp[LCP_CONFIG_PATH_MAX + 8];
    snprintf(tmp, sizeof tmp, "%s.tmp", g_state_file);
    FILE *f = fopen(tmp, "w");
    int ok = f != NULL && fprintf(f, "%u\n", (unsigned)g_ecu.secoc.trip) > 0;
    ok = f != NULL && fclose(f) == 0 && ok && rename(tmp, g_state_file) == 0;
    if (!ok) {
        fprintf(stderr, "lcp-ecu: secoc.state_file %s: cannot write: %s\n", g_state_file, strerror(errno));
        g_state_file = NULL; /* reported once; authentication goes on in memory */
        return;
    }
    g_state_trip = g_ecu.secoc.trip;
}

static void summary(void)
{
    lcp_ecu_summary(stderr, &g_ecu);
}

/* Run one tick and hand its frames to `emit`. Timing figures only where `timed`. */
typedef int (*emit_fn)(void *ctx, uint64_t t_us, const lcp_tx_frame_t *f);

/* The frames of the last tick, for answering a repeated SIM_SYNC again unchanged. */
static lcp_tx_frame_t g_last[LCP_TX_MAX_FRAMES];
static unsigned g_last_n;
static uint64_t g_last_t_us;

static int emit_all(const lcp_tx_frame_t *out, unsigned n, uint64_t now_us, emit_fn emit, void *ctx)
{
    for (unsigned i = 0; i < n; ++i) {
        int r = emit(ctx, now_us, &out[i]);
        if (r < 0) {
            return -1;
        }
        if (r == 0) {
            g_ecu.frames_out++;
        }
    }
    return 0;
}

/* A repeated SIM_SYNC: the peer missed our answer; send the same frames again (no tick,
 * so lockstep stays idempotent). */
static int answer_again(emit_fn emit, void *ctx)
{
    return emit_all(g_last, g_last_n, g_last_t_us, emit, ctx);
}

static int do_tick(uint64_t now_us, uint32_t tick, int timed, emit_fn emit, void *ctx)
{
    lcp_tx_frame_t *out = g_last;
    uint64_t t0 = timed ? mono_us() : 0u;
    unsigned n = lcp_ecu_tick(&g_ecu, now_us, tick, out);
    g_last_n = n;
    g_last_t_us = now_us;
    if (timed) {
        uint64_t dt = mono_us() - t0;
        g_ecu.last_tick_us = (uint32_t)(dt > 0xFFFFFFFFu ? 0xFFFFFFFFu : dt);
        /* cppcheck-suppress knownConditionTrueFalse ; both are set across ticks */
        if (g_ecu.last_tick_us > g_ecu.worst_tick_us) {
            g_ecu.worst_tick_us = g_ecu.last_tick_us;
        }
        if (dt > g_ecu.period_us) {
            g_ecu.deadline_misses++;
        }
    }
    log_events(now_us, &g_ecu.out, g_ecu.last_faults);
    if (g_record != NULL && !g_record_failed && lcp_inrec_write(g_record, now_us, &g_ecu.in) != 0) {
        g_record_failed = 1; /* reported once at exit; the ECU keeps running */
        fprintf(stderr, "lcp-ecu: writing --record-inputs: %s\n", strerror(errno));
    }
    return emit_all(out, n, now_us, emit, ctx);
}

/* An encoded output frame (8 bytes, 11-bit id) as a transport frame. */
static void to_frame(const lcp_tx_frame_t *f, lcp_frame_t *fr)
{
    memset(fr, 0, sizeof *fr);
    fr->id = f->id;
    fr->dlc = 8;
    memcpy(fr->data, f->data, 8);
}

/* Report a failed system call in one line (which call, why); returns -1. */
static int sys_fail(const char *call)
{
    fprintf(stderr, "lcp-ecu: %s: %s\n", call, strerror(errno));
    return -1;
}

static void close_fds(int a, int b, int c, int d)
{
    const int fds[4] = {a, b, c, d};
    for (unsigned i = 0; i < 4u; ++i) {
        if (fds[i] >= 0) {
            (void)close(fds[i]);
        }
    }
}

/* ---- stream mode ---- */

typedef struct {
    FILE *out;
    char iface[32];
    int binary; /* binary records (transport.h) instead of candump -l lines */
} stream_ctx_t;

static int stream_emit(void *vctx, uint64_t t_us, const lcp_tx_frame_t *f)
{
    stream_ctx_t *c = vctx;
    lcp_frame_t fr;
    to_frame(f, &fr);
    int ok;
    if (c->binary) {
        uint8_t rec[LCP_BIN_RECORD_BYTES];
        lcp_bin_encode(rec, t_us, &fr);
        ok = fwrite(rec, sizeof rec, 1, c->out) == 1;
    } else {
        char line[LCP_STREAM_LINE_MAX];
        lcp_stream_format(line, sizeof line, t_us, c->iface, &fr);
        ok = fputs(line, c->out) != EOF;
    }
    if (!ok) {
        fprintf(stderr, "lcp-ecu: write error on output: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

static volatile sig_atomic_t g_stop;
static void on_signal(int s)
{
    (void)s;
    g_stop = 1;
}

/* Where the next frame is read from, and how far the reader is (for messages). */
typedef struct {
    FILE *in;
    const char *name;
    unsigned long pos; /* line (candump) or record (binary) number */
} stream_in_t;

/* Next candump line. @return 1 frame, 0 line skipped (reported), -1 end of input. */
static int read_line(stream_in_t *s, lcp_frame_t *f, uint64_t *t_us)
{
    char line[LCP_STREAM_LINE_MAX * 2];
    if (g_stop || fgets(line, sizeof line, s->in) == NULL) {
        return -1;
    }
    ++s->pos;
    if (strchr(line, '\n') == NULL && !feof(s->in)) {
        /* Longer than the buffer: one malformed line, the rest of it is skipped too
         * (a frame hidden in its tail is not a frame of its own). */
        int c;
        while ((c = fgetc(s->in)) != EOF && c != '\n') {
        }
        fprintf(stderr, "lcp-ecu: %s:%lu: line longer than %u characters, skipped\n", s->name, s->pos,
                (unsigned)sizeof line - 2u);
        g_ecu.rx_errors++;
        return 0;
    }
    if (line[0] == '\n' || line[0] == '#') {
        return 0;
    }
    char iface[32];
    if (lcp_stream_parse(line, f, t_us, iface, sizeof iface) != 0) {
        fprintf(stderr, "lcp-ecu: %s:%lu: malformed candump line, skipped: %.60s", s->name, s->pos, line);
        if (strchr(line, '\n') == NULL) {
            fputc('\n', stderr);
        }
        g_ecu.rx_errors++;
        return 0;
    }
    return 1;
}

/* Next binary record. @return 1 frame, 0 record skipped (reported), -1 end of input (a
 * partial record at the end is reported and counted as an rx error). */
static int read_record(stream_in_t *s, lcp_frame_t *f, uint64_t *t_us)
{
    uint8_t rec[LCP_BIN_RECORD_BYTES];
    size_t n = g_stop ? 0u : fread(rec, 1, sizeof rec, s->in);
    if (n != sizeof rec) {
        if (n > 0u) {
            fprintf(stderr, "lcp-ecu: %s: record %lu: %zu of %u bytes at the end of the stream, ignored\n", s->name,
                    s->pos + 1u, n, (unsigned)sizeof rec);
            g_ecu.rx_errors++;
        }
        return -1;
    }
    ++s->pos;
    if (lcp_bin_decode(rec, f, t_us) != 0) {
        fprintf(stderr, "lcp-ecu: %s: record %lu: malformed (dlc, flags or id), skipped\n", s->name, s->pos);
        g_ecu.rx_errors++;
        return 0;
    }
    return 1;
}

static int run_stream(const options_t *o)
{
    FILE *in = strcmp(o->stream_in, "-") == 0 ? stdin : fopen(o->stream_in, "r");
    if (in == NULL) {
        fprintf(stderr, "lcp-ecu: cannot open %s: %s\n", o->stream_in, strerror(errno));
        return EXIT_IO;
    }
    stream_ctx_t ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.out = strcmp(o->stream_out, "-") == 0 ? stdout : fopen(o->stream_out, "w");
    if (ctx.out == NULL) {
        fprintf(stderr, "lcp-ecu: cannot open %s: %s\n", o->stream_out, strerror(errno));
        return EXIT_IO;
    }
    strcpy(ctx.iface, "lcp0");
    stream_in_t src = {.in = in, .name = o->stream_in, .pos = 0};
    ctx.binary = o->binary;
    if (o->binary) {
        /* Our header first (the peer may wait for it), then the peer's. */
        uint8_t h[LCP_BIN_HEADER_BYTES];
        lcp_bin_header(h);
        if (fwrite(h, sizeof h, 1, ctx.out) != 1 || fflush(ctx.out) != 0) {
            sys_fail("writing the binary header");
            return EXIT_IO;
        }
        size_t n = fread(h, 1, sizeof h, in);
        if (n == 0u && feof(in)) {
            return 0; /* empty input: nothing to do */
        }
        if (n != sizeof h || lcp_bin_check_header(h) != 0) {
            fprintf(stderr, "lcp-ecu: %s: not a binary stream of version %u (header \"%s\", version, record size "
                    "%u expected)\n", o->stream_in, (unsigned)LCP_BIN_VERSION, LCP_BIN_MAGIC,
                    (unsigned)LCP_BIN_RECORD_BYTES);
            return EXIT_IO;
        }
    }
    int trace_clock = strcmp(o->clock, "trace") == 0;
    const uint64_t period = (uint64_t)o->period_ms * 1000u;
    uint64_t next_tick_us = 0;
    uint32_t tick = 0;
    uint32_t last_sync = 0;
    int have_sync = 0;
    for (;;) {
        lcp_frame_t f;
        uint64_t t_us;
        int got = o->binary ? read_record(&src, &f, &t_us) : read_line(&src, &f, &t_us);
        if (got < 0) {
            break;
        }
        if (got == 0) {
            continue;
        }
        if (trace_clock) {
            if (next_tick_us == 0u) {
                next_tick_us = t_us;
            }
            if (t_us >= next_tick_us + LCP_TRACE_MAX_CATCHUP_TICKS * period) {
                /* A forward jump of the trace clock: run at most the bounded catch-up,
                 * then move the clock on (the planner sees the gap as a time fault). */
                uint64_t skip = (t_us - next_tick_us) / period - LCP_TRACE_MAX_CATCHUP_TICKS + 1u;
                fprintf(stderr, "lcp-ecu: %s:%lu: trace time jumps forward %.3f s; %u catch-up ticks, %" PRIu64
                        " skipped\n", o->stream_in, src.pos, (double)(t_us - next_tick_us) * 1e-6,
                        (unsigned)LCP_TRACE_MAX_CATCHUP_TICKS, skip);
                next_tick_us += skip * period;
            }
            while (t_us >= next_tick_us && !g_stop) {
                if (do_tick(next_tick_us, tick++, 0, stream_emit, &ctx) < 0) {
                    return EXIT_IO;
                }
                next_tick_us += period;
            }
        }
        if (f.flags & (LCP_FRAME_ERR | LCP_FRAME_FD | LCP_FRAME_RTR | LCP_FRAME_EFF)) {
            if (f.flags & LCP_FRAME_ERR) {
                g_ecu.rx_errors++;
            }
            continue;
        }
        /* Bus clock: frames belong to the tick of the next sync; time = tick * period. */
        uint64_t now = trace_clock ? t_us : (have_sync ? (uint64_t)(last_sync + 1u) * period : 0u);
        lcp_rx_result_t r = lcp_ecu_on_frame(&g_ecu, f.id, f.dlc, f.data, now);
        store_trip();
        if (r == LCP_RX_SYNC_REPEAT && !trace_clock) {
            if (answer_again(stream_emit, &ctx) < 0 || fflush(ctx.out) != 0) {
                return EXIT_IO;
            }
        }
        if (r == LCP_RX_SYNC_TICK && !trace_clock) {
            uint32_t st = g_ecu.rx.sync_tick;
            if (!have_sync) {
                /* First sync: the frames seen before it get this tick's time. */
                lcp_rx_rebase(&g_ecu.rx, (uint64_t)st * period);
                have_sync = 1;
            }
            last_sync = st;
            if (do_tick((uint64_t)st * period, st, 0, stream_emit, &ctx) < 0) {
                return EXIT_IO;
            }
            if (fflush(ctx.out) != 0) { /* lockstep peers wait for this tick's frames */
                sys_fail("fflush(output)");
                return EXIT_IO;
            }
        }
    }
    if (ferror(in) && !g_stop) { /* a signal interrupting the read is a stop, not an error */
        fprintf(stderr, "lcp-ecu: read error on %s: %s\n", o->stream_in, strerror(errno));
        return EXIT_IO;
    }
    if (fflush(ctx.out) != 0 || (ctx.out != stdout && fclose(ctx.out) != 0)) {
        sys_fail("closing the output");
        return EXIT_IO;
    }
    if (in != stdin) {
        fclose(in);
    }
    return 0;
}

/* ---- SocketCAN mode ---- */

typedef struct {
    int fd;
} sc_ctx_t;

static int sc_emit(void *vctx, uint64_t t_us, const lcp_tx_frame_t *f)
{
    (void)t_us;
    sc_ctx_t *c = vctx;
    lcp_frame_t fr;
    to_frame(f, &fr);
    int r = lcp_sc_send(c->fd, &fr);
    if (r == 1) {
        g_ecu.tx_dropped++;
        return 1;
    }
    if (r < 0) {
        g_ecu.rx_errors++; /* socket error: counted, reported, the tick goes on */
        return 1;
    }
    return 0;
}

/* Signals as a file descriptor, the tick timer (period_us > 0: realtime clock) and one
 * epoll set over them and the CAN socket. Every call is checked. */
static int open_events(int can_fd, uint64_t period_us, int *sfd, int *tfd, int *ep)
{
    sigset_t mask;
    if (sigemptyset(&mask) != 0 || sigaddset(&mask, SIGINT) != 0 || sigaddset(&mask, SIGTERM) != 0) {
        return sys_fail("sigaddset");
    }
    if (sigprocmask(SIG_BLOCK, &mask, NULL) != 0) {
        return sys_fail("sigprocmask");
    }
    if ((*sfd = signalfd(-1, &mask, SFD_NONBLOCK)) < 0) {
        return sys_fail("signalfd");
    }
    if (period_us > 0u) {
        if ((*tfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK)) < 0) {
            return sys_fail("timerfd_create");
        }
        struct itimerspec its;
        memset(&its, 0, sizeof its);
        its.it_interval.tv_sec = (time_t)(period_us / 1000000u);
        its.it_interval.tv_nsec = (long)((period_us % 1000000u) * 1000u);
        its.it_value = its.it_interval;
        if (timerfd_settime(*tfd, 0, &its, NULL) != 0) {
            return sys_fail("timerfd_settime");
        }
    }
    if ((*ep = epoll_create1(0)) < 0) {
        return sys_fail("epoll_create1");
    }
    const int fds[3] = {can_fd, *sfd, *tfd};
    for (unsigned i = 0; i < 3u; ++i) {
        if (fds[i] < 0) {
            continue;
        }
        struct epoll_event ev;
        memset(&ev, 0, sizeof ev);
        ev.events = EPOLLIN;
        ev.data.fd = fds[i];
        if (epoll_ctl(*ep, EPOLL_CTL_ADD, fds[i], &ev) != 0) {
            return sys_fail("epoll_ctl(EPOLL_CTL_ADD)");
        }
    }
    return 0;
}

static int run_socketcan(const options_t *o)
{
    char msg[256];
    uint32_t ids[LCP_RX_MAX_IDS + 4u];
    unsigned n_ids = lcp_rx_input_ids(ids, LCP_RX_MAX_IDS);
    if (g_ecu.secoc.required) { /* the authenticators and the freshness sync */
        ids[n_ids++] = LCP_DBC_SECOC_SYNC_FRAME_ID;
        ids[n_ids++] = LCP_DBC_SECOC_AUTH_HOST_FRAME_ID;
        ids[n_ids++] = LCP_DBC_SECOC_AUTH_REQ_FRAME_ID;
        ids[n_ids++] = LCP_DBC_SECOC_AUTH_OBJ_FRAME_ID;
    }
    int fd = lcp_sc_open(o->iface, ids, n_ids, msg, sizeof msg);
    if (fd < 0) {
        fprintf(stderr, "lcp-ecu: %s\n", msg);
        return EXIT_IFACE;
    }
    int realtime = strcmp(o->clock, "realtime") == 0;
    const uint64_t period = (uint64_t)o->period_ms * 1000u;
    int sfd = -1;
    int tfd = -1;
    int ep = -1;
    if (open_events(fd, realtime ? period : 0u, &sfd, &tfd, &ep) != 0) {
        close_fds(fd, sfd, tfd, ep);
        return EXIT_IO;
    }
    sc_ctx_t ctx = {fd};
    const uint64_t t_start = mono_us();
    uint32_t tick = 0;
    uint32_t last_sync = 0;
    int have_sync = 0;
    int stop = 0;
    /* Ready: the socket is bound and its filters are set, so a peer that sees this frame
     * knows its frames will be received. Sent again every second while no tick runs. */
    lcp_tx_frame_t alive;
    lcp_tx_alive(&g_ecu.tx, LCP_ALIVE_READY, 0u, &alive);
    if (sc_emit(&ctx, 0u, &alive) < 0) {
        close_fds(ep, tfd, sfd, fd);
        return EXIT_IO;
    }
    fprintf(stderr, "lcp-ecu: ready on %s, %s clock, period %u ms\n", o->iface, realtime ? "realtime" : "bus",
            o->period_ms);
    while (!stop) {
        struct epoll_event evs[4];
        int n = epoll_wait(ep, evs, 4, LCP_ALIVE_PERIOD_MS);
        if (n < 0 && errno != EINTR) {
            fprintf(stderr, "lcp-ecu: epoll_wait: %s\n", strerror(errno));
            break;
        }
        if (n == 0) { /* a quiet second: heartbeat */
            lcp_tx_alive(&g_ecu.tx, have_sync || tick > 0u ? LCP_ALIVE_RUNNING : LCP_ALIVE_READY, g_ecu.ticks, &alive);
            if (sc_emit(&ctx, 0u, &alive) < 0) {
                break;
            }
        }
        for (int i = 0; i < n; ++i) {
            int efd = evs[i].data.fd;
            if (efd == sfd) {
                stop = 1;
            } else if (efd == tfd) {
                uint64_t expirations = 0;
                if (read(tfd, &expirations, sizeof expirations) == (ssize_t)sizeof expirations) {
                    if (expirations > 1u) {
                        g_ecu.deadline_misses += (uint32_t)(expirations - 1u);
                    }
                    if (do_tick(mono_us() - t_start, tick++, 1, sc_emit, &ctx) < 0) {
                        stop = 1;
                    }
                }
            } else if (efd == fd) {
                /* Drain: up to a burst per wakeup so the timer is not starved. */
                for (unsigned burst = 0; burst < 256u; ++burst) {
                    lcp_frame_t f;
                    int r = lcp_sc_recv(fd, &f);
                    if (r == 0) {
                        break;
                    }
                    if (r < 0) {
                        g_ecu.rx_errors++;
                        if (errno == ENETDOWN || errno == ENODEV) {
                            fprintf(stderr, "lcp-ecu: %s went away: %s\n", o->iface, strerror(errno));
                            stop = 1;
                        }
                        break;
                    }
                    if (f.flags & LCP_FRAME_ERR) {
                        g_ecu.rx_errors++;
                        continue;
                    }
                    if (f.flags & (LCP_FRAME_RTR | LCP_FRAME_EFF)) {
                        continue;
                    }
                    uint64_t now = realtime ? mono_us() - t_start
                                            : (have_sync ? (uint64_t)(last_sync + 1u) * period : 0u);
                    lcp_rx_result_t rr = lcp_ecu_on_frame(&g_ecu, f.id, f.dlc, f.data, now);
                    store_trip();
                    if (rr == LCP_RX_SYNC_REPEAT && !realtime && answer_again(sc_emit, &ctx) < 0) {
                        stop = 1;
                    }
                    if (rr == LCP_RX_SYNC_TICK && !realtime) {
                        if (!have_sync) {
                            lcp_rx_rebase(&g_ecu.rx, (uint64_t)g_ecu.rx.sync_tick * period);
                        }
                        have_sync = 1;
                        last_sync = g_ecu.rx.sync_tick;
                        if (do_tick((uint64_t)last_sync * period, last_sync, 1, sc_emit, &ctx) < 0) {
                            stop = 1;
                        }
                    }
                }
            }
        }
    }
    close_fds(ep, tfd, sfd, fd);
    return 0;
}

int main(int argc, char **argv)
{
    options_t o;
    memset(&o, 0, sizeof o);
    o.period_ms = 20;
    static const struct option longopts[] = {
        {"iface", required_argument, NULL, 'i'}, {"stream", required_argument, NULL, 's'},
        {"out", required_argument, NULL, 'o'},   {"clock", required_argument, NULL, 'c'},
        {"period-ms", required_argument, NULL, 'p'}, {"config", required_argument, NULL, 'f'},
        {"log", required_argument, NULL, 'l'},   {"help", no_argument, NULL, 'h'},
        {"record-inputs", required_argument, NULL, 'R'},
        {"print-config", no_argument, NULL, 'P'}, {"version", no_argument, NULL, 'V'},
        {"format", required_argument, NULL, 'F'},
        {NULL, 0, NULL, 0},
    };
    int ch;
    while ((ch = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
        switch (ch) {
        case 'i': o.iface = optarg; break;
        case 's': o.stream_in = optarg; break;
        case 'o': o.stream_out = optarg; break;
        case 'c': o.clock = optarg; break;
        case 'f': o.config = optarg; break;
        case 'l': o.log = optarg; break;
        case 'R': o.record_inputs = optarg; break;
        case 'p': {
            char *end;
            unsigned long v = strtoul(optarg, &end, 10);
            if (*end != '\0' || v < 5 || v > 100) {
                fprintf(stderr, "lcp-ecu: --period-ms must be a whole number in 5..100, got '%s'\n", optarg);
                return EXIT_USAGE;
            }
            o.period_ms = (unsigned)v;
            o.period_given = 1;
            break;
        }
        case 'h': usage(stdout); return 0;
        case 'V': printf("lcp-ecu %s\n", LCP_VERSION_STRING); return 0;
        case 'P': o.print_config = 1; break;
        case 'F':
            if (strcmp(optarg, "binary") != 0 && strcmp(optarg, "candump") != 0) {
                fprintf(stderr, "lcp-ecu: --format must be candump or binary, got '%s'\n", optarg);
                return EXIT_USAGE;
            }
            o.binary = strcmp(optarg, "binary") == 0;
            break;
        default: usage(stderr); return EXIT_USAGE;
        }
    }
    if (o.print_config && o.iface == NULL && o.stream_in == NULL) {
        o.stream_in = "-"; /* nothing runs: only the config is printed */
        o.stream_out = "-";
    }
    if (optind < argc || (o.iface == NULL) == (o.stream_in == NULL) || (o.stream_in != NULL && o.stream_out == NULL)) {
        fprintf(stderr, "lcp-ecu: give either --iface IFACE or --stream IN --out OUT\n");
        usage(stderr);
        return EXIT_USAGE;
    }
    if (o.binary && o.iface != NULL) {
        fprintf(stderr, "lcp-ecu: --format is for --stream only (a socket carries CAN frames)\n");
        return EXIT_USAGE;
    }
    if (o.clock == NULL) {
        o.clock = "bus";
    }
    int ok_clock = o.iface != NULL ? (strcmp(o.clock, "realtime") == 0 || strcmp(o.clock, "bus") == 0)
                                   : (strcmp(o.clock, "bus") == 0 || strcmp(o.clock, "trace") == 0);
    if (!ok_clock) {
        fprintf(stderr, "lcp-ecu: --clock %s is not valid here (socket: realtime|bus, stream: bus|trace)\n", o.clock);
        return EXIT_USAGE;
    }
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t fopts = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    if (o.config != NULL) {
        char msg[256];
        if (lcp_config_load(o.config, &cfg, &fopts, msg, sizeof msg) != 0) {
            fprintf(stderr, "lcp-ecu: %s\n", msg);
            return EXIT_CONFIG;
        }
    }
    if (fopts.tick_s_set) {
        /* tick_s of the file is the period unless --period-ms says otherwise. */
        unsigned from_file = (unsigned)lround(cfg.tick_s * 1000.0);
        if (o.period_given && from_file != o.period_ms) {
            fprintf(stderr, "lcp-ecu: %s: tick_s = %g conflicts with --period-ms %u\n", o.config, cfg.tick_s, o.period_ms);
            return EXIT_CONFIG;
        }
        if (fabs(cfg.tick_s * 1000.0 - (double)from_file) > 1e-9 || from_file < 5u || from_file > 100u) {
            fprintf(stderr, "lcp-ecu: %s: tick_s = %g is not a whole number of ms in 5..100\n", o.config, cfg.tick_s);
            return EXIT_CONFIG;
        }
        o.period_ms = from_file;
    }
    {
        char msg[256];
        if (lcp_ecu_check_config(&cfg, o.period_ms * 1000u, msg, sizeof msg) != 0) {
            fprintf(stderr, "lcp-ecu: %s: %s\n", o.config != NULL ? o.config : "config", msg);
            return EXIT_CONFIG;
        }
    }
    if (o.print_config) {
        cfg.tick_s = (lcp_real_t)((double)o.period_ms * 1e-3);
        return lcp_config_print(stdout, &cfg, &fopts) == 0 ? 0 : EXIT_IO;
    }
    int bus = strcmp(o.clock, "bus") == 0;
    if (lcp_ecu_init(&g_ecu, &cfg, &fopts, o.period_ms * 1000u, bus) != 0) {
        fprintf(stderr, "lcp-ecu: planner config rejected (period %u ms)\n", o.period_ms);
        return EXIT_CONFIG;
    }
    if (fopts.secoc_key_file[0] != '\0') {
        char msg[LCP_CONFIG_PATH_MAX + 128];
        uint8_t key[LCP_SECOC_KEY_BYTES];
        uint16_t min_trip = 0;
        if (fopts.secoc_state_file[0] != '\0') {
            if (read_state(fopts.secoc_state_file, &min_trip, msg, sizeof msg) != 0) {
                fprintf(stderr, "lcp-ecu: %s: %s\n", o.config, msg);
                return EXIT_CONFIG;
            }
            g_state_file = fopts.secoc_state_file;
            g_state_trip = min_trip;
        }
        if (lcp_secoc_load_key(fopts.secoc_key_file, key, msg, sizeof msg) != 0) {
            fprintf(stderr, "lcp-ecu: %s: %s\n", o.config, msg);
            return EXIT_CONFIG;
        }
        int r = lcp_ecu_set_key(&g_ecu, key, min_trip);
        mbedtls_platform_zeroize(key, sizeof key);
        if (r != 0) {
            fprintf(stderr, "lcp-ecu: mbedTLS cannot set up AES-128-CMAC\n");
            return EXIT_CONFIG;
        }
        fprintf(stderr, "lcp-ecu: input authentication required (key from %s, trips from %u)\n",
                fopts.secoc_key_file, (unsigned)min_trip);
    }
    if (o.log != NULL) {
        g_log = fopen(o.log, "w");
        if (g_log == NULL) {
            fprintf(stderr, "lcp-ecu: cannot open log %s: %s\n", o.log, strerror(errno));
            return EXIT_IO;
        }
    }
    if (o.record_inputs != NULL) {
        g_record = fopen(o.record_inputs, "wb");
        if (g_record == NULL || lcp_inrec_begin(g_record, &g_ecu.cfg) != 0) {
            fprintf(stderr, "lcp-ecu: cannot write --record-inputs %s: %s\n", o.record_inputs, strerror(errno));
            return EXIT_IO;
        }
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0 || signal(SIGPIPE, SIG_IGN) == SIG_ERR) {
        sys_fail("sigaction");
        return EXIT_IO;
    }
    int rc = o.iface != NULL ? run_socketcan(&o) : run_stream(&o);
    summary();
    lcp_ecu_free(&g_ecu);
    if (g_log != NULL && fclose(g_log) != 0) {
        sys_fail("closing the log");
        rc = rc == 0 ? EXIT_IO : rc;
    }
    if (g_record != NULL && (fclose(g_record) != 0 || g_record_failed)) {
        if (!g_record_failed) {
            sys_fail("closing --record-inputs");
        }
        rc = rc == 0 ? EXIT_IO : rc;
    }
    return rc;
}
