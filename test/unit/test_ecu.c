/* SPDX-License-Identifier: Apache-2.0 */
#define _GNU_SOURCE /* pipe2 */
#include <fcntl.h>
#include <unistd.h>

/* ECU side (firmware_sim): E2E vectors, validity logic, clamp-before-encode, output gate,
 * config file parsing, candump lines. */
#include "test_util.h"

#include <string.h>

#include "config_file.h"
#include "e2e.h"
#include "ecu.h"
#include "gate.h"
#include "lcp_dbc.h"
#include "rx.h"
#include "transport.h"
#include "tx.h"
#include "lcp_dbc_meta.h"
#include "planner_state.h"

#include <stdlib.h>
#include <strings.h>

/* Vectors computed with the Python reference crccheck.crc.Crc8SaeJ1850 (see
 * test/py/test_e2e.py, which recomputes them). */
/* The planner's enum names (X-macro lists) are the DBC's VAL_ names, lower case. */
static void test_dbc_names_are_the_planner_names(void **state)
{
    (void)state;
    static const char *const beh[] = LCP_DBC_LCP_STATUS_BEHAVIOUR_NAMES;
    static const char *const seg[] = LCP_DBC_LCP_STATUS_SEGMENT_NAMES;
    static const char *const side[] = LCP_DBC_LCP_STATUS_SIDE_NAMES;
    static const char *const gap[] = LCP_DBC_LCP_STATUS_GAP_NAMES;
    static const char *const reason[] = LCP_DBC_LCP_STATUS_REASON_NAMES;
    static const char *const cat[] = LCP_DBC_LCP_STATUS_CATEGORY_NAMES;
    for (unsigned v = 0; v < (unsigned)LCP_BEH_COUNT_; ++v) assert_int_equal(strcasecmp(beh[v], lcp_behaviour_name((lcp_behaviour_t)v)), 0);
    for (unsigned v = 0; v < (unsigned)LCP_SEG_COUNT_; ++v) assert_int_equal(strcasecmp(seg[v], lcp_segment_name((lcp_segment_t)v)), 0);
    for (unsigned v = 0; v < (unsigned)LCP_SIDE_COUNT_; ++v) assert_int_equal(strcasecmp(side[v], lcp_side_name((lcp_side_t)v)), 0);
    for (unsigned v = 0; v < (unsigned)LCP_GAP_COUNT_; ++v) assert_int_equal(strcasecmp(gap[v], lcp_gap_name((lcp_gap_t)v)), 0);
    for (unsigned v = 0; v < (unsigned)LCP_REASON_COUNT_; ++v) assert_int_equal(strcasecmp(reason[v], lcp_reason_name((lcp_reason_t)v)), 0);
    /* Categories: the planner prints "-" for none. */
    assert_string_equal(cat[0], "NONE");
    assert_string_equal(lcp_category_name(LCP_CAT_NONE), "-");
    for (unsigned v = 1; v < (unsigned)LCP_CAT_COUNT_; ++v) assert_string_equal(cat[v], lcp_category_name((lcp_category_t)v));
    assert_string_equal(lcp_reason_name(LCP_REASON_COUNT_), "?");
}

/* The planner's input ranges (inputs.c) are the DBC's signal ranges: whatever the bus can
 * carry is accepted, nothing it cannot carry is assumed. */
static void test_input_ranges_are_the_dbc_ranges(void **state)
{
    (void)state;
    static const struct {
        const char *field;
        double lo, hi;
    } k_dbc[] = {
        {"speed_mps", LCP_DBC_HOST_MOTION_SPEED_MIN, LCP_DBC_HOST_MOTION_SPEED_MAX},
        {"accel_mps2", LCP_DBC_HOST_MOTION_ACCEL_MIN, LCP_DBC_HOST_MOTION_ACCEL_MAX},
        {"yaw_rate_radps", LCP_DBC_HOST_MOTION_YAW_RATE_MIN, LCP_DBC_HOST_MOTION_YAW_RATE_MAX},
        {"steer_angle_rad", LCP_DBC_HOST_MOTION_STEER_ANGLE_MIN, LCP_DBC_HOST_MOTION_STEER_ANGLE_MAX},
        {"lane_width_m", LCP_DBC_HOST_LANE_LANE_WIDTH_MIN, LCP_DBC_HOST_LANE_LANE_WIDTH_MAX},
        {"heading_err_rad", LCP_DBC_HOST_LANE_HEADING_ERR_MIN, LCP_DBC_HOST_LANE_HEADING_ERR_MAX},
        {"curvature_1pm", LCP_DBC_HOST_LANE_CURVATURE_MIN, LCP_DBC_HOST_LANE_CURVATURE_MAX},
        {"rel_s_m", LCP_DBC_OBJ_A_00_REL_S_MIN, LCP_DBC_OBJ_A_00_REL_S_MAX},
        {"rel_d_m", LCP_DBC_OBJ_A_00_REL_D_MIN, LCP_DBC_OBJ_A_00_REL_D_MAX},
        {"rel_vs_mps", LCP_DBC_OBJ_A_00_REL_VS_MIN, LCP_DBC_OBJ_A_00_REL_VS_MAX},
        {"rel_vd_mps", LCP_DBC_OBJ_B_00_REL_VD_MIN, LCP_DBC_OBJ_B_00_REL_VD_MAX},
        {"accel_mps2", LCP_DBC_OBJ_B_00_ACCEL_MIN, LCP_DBC_OBJ_B_00_ACCEL_MAX},
        {"length_m", LCP_DBC_OBJ_B_00_LENGTH_MIN, LCP_DBC_OBJ_B_00_LENGTH_MAX},
        {"width_m", LCP_DBC_OBJ_B_00_WIDTH_MIN, LCP_DBC_OBJ_B_00_WIDTH_MAX},
        {"heading_rad", LCP_DBC_OBJ_B_00_HEADING_MIN, LCP_DBC_OBJ_B_00_HEADING_MAX},
    };
    unsigned k = 0;
    for (unsigned g = LCP_INPUT_MOTION; g <= LCP_INPUT_OBJECT; ++g) {
        unsigned n = 0;
        const lcp_input_range_t *r = lcp_input_ranges((lcp_input_group_t)g, &n);
        for (unsigned i = 0; i < n; ++i, ++k) {
            assert_true(k < sizeof k_dbc / sizeof k_dbc[0]);
            assert_string_equal(r[i].name, k_dbc[k].field);
            ASSERT_NEAR(r[i].lo, k_dbc[k].lo, 0.0);
            ASSERT_NEAR(r[i].hi, k_dbc[k].hi, 0.0);
        }
    }
    assert_int_equal(k, sizeof k_dbc / sizeof k_dbc[0]);
}

static void test_crc_vectors(void **state)
{
    (void)state;
    assert_int_equal(lcp_e2e_crc8_j1850((const uint8_t *)"", 0), 0x00);
    assert_int_equal(lcp_e2e_crc8_j1850((const uint8_t *)"\x00", 1), 0x3B);
    assert_int_equal(lcp_e2e_crc8_j1850((const uint8_t *)"123456789", 9), 0x4B); /* the check value */
    const uint8_t a[9] = {0x10, 0x01, 0x02, 0, 0, 0, 0, 0, 0};
    assert_int_equal(lcp_e2e_crc8_j1850(a, 9), 0x87);
    const uint8_t b[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    assert_int_equal(lcp_e2e_crc8_j1850(b, 9), 0x21);
    uint8_t ff[9];
    memset(ff, 0xFF, sizeof ff);
    assert_int_equal(lcp_e2e_crc8_j1850(ff, 9), 0xD7);
    /* Frame CRC = CRC over (id lo, id hi, bytes 1..7) = CRC of 10 01 01 02 00 00 00 00 00. */
    uint8_t f[8] = {0, 0x01, 0x02, 0, 0, 0, 0, 0};
    assert_int_equal(lcp_e2e_frame_crc(0x0110, f), 0xEC);
}

static void test_counter_logic(void **state)
{
    (void)state;
    lcp_e2e_rx_t st = {0, 0};
    uint8_t f[8] = {0};
    lcp_e2e_protect(0x110, 5, f);
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_OK);   /* first frame */
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_REPEATED);
    lcp_e2e_protect(0x110, 6, f);
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_OK);
    lcp_e2e_protect(0x110, 8, f);
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_SKIPPED);
    lcp_e2e_protect(0x110, 9, f);
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_OK);   /* resynchronised */
    lcp_e2e_protect(0x110, 10, f);
    f[4] ^= 1;
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_BAD_CRC);
    lcp_e2e_protect(0x111, 10, f);                                 /* right bytes, wrong data id */
    assert_int_equal(lcp_e2e_check(&st, 0x110, f), LCP_E2E_BAD_CRC);
    /* wrap 15 -> 0 */
    lcp_e2e_rx_t w = {1, 15};
    lcp_e2e_protect(0x110, 0, f);
    assert_int_equal(lcp_e2e_check(&w, 0x110, f), LCP_E2E_OK);
}

static void motion_frame(uint8_t counter, double speed, uint8_t out[8])
{
    /* HOST_MOTION is receive-only for the ECU codec: pack by hand from the DBC layout
     * (Speed: 16 bits from bit 12, scale 0.01). */
    uint16_t raw = (uint16_t)lround(speed / 0.01);
    memset(out, 0, 8);
    out[1] = (uint8_t)((raw & 0x0Fu) << 4);
    out[2] = (uint8_t)(raw >> 4);
    out[3] = (uint8_t)(raw >> 12);
    lcp_e2e_protect(0x110, counter, out);
}

static void test_rx_timeout_and_bucket(void **state)
{
    (void)state;
    static lcp_rx_t rx;
    lcp_rx_init(&rx);
    uint8_t f[8];
    lcp_inputs_t in;
    motion_frame(0, 20.0, f);
    assert_int_equal(lcp_rx_frame(&rx, 0x110, 8, f, 0), LCP_RX_ACCEPTED);
    ASSERT_NEAR(rx.host.speed_mps, 20.0, 0.005);
    assert_true(lcp_rx_fill_inputs(&rx, 100000, 0, &in) == (LCP_FAULT_LANE | LCP_FAULT_OBJECTS | LCP_FAULT_REQUEST));
    assert_true(in.valid & LCP_VALID_HOST);
    /* Timeout = 5 cycles of 20 ms. */
    assert_true(lcp_rx_fill_inputs(&rx, 100000, 0, &in) & LCP_FAULT_LANE);
    assert_false(lcp_rx_fill_inputs(&rx, 100000, 0, &in) & LCP_FAULT_HOST);
    assert_true(lcp_rx_fill_inputs(&rx, 100001, 0, &in) & LCP_FAULT_HOST);
    assert_int_equal(rx.timeouts, 1);
    /* A bad CRC keeps the last good value. */
    motion_frame(1, 30.0, f);
    f[0] ^= 0xFF;
    assert_int_equal(lcp_rx_frame(&rx, 0x110, 8, f, 120000), LCP_RX_BAD_CRC);
    ASSERT_NEAR(rx.host.speed_mps, 20.0, 0.005);
    assert_true(lcp_rx_fill_inputs(&rx, 120000, 0, &in) & LCP_FAULT_CRC);
    /* Repeated counters fill the leaky bucket until the input is invalid though fresh. */
    motion_frame(1, 30.0, f);
    assert_int_equal(lcp_rx_frame(&rx, 0x110, 8, f, 140000), LCP_RX_ACCEPTED);
    for (unsigned k = 0; k < 4; ++k) {
        assert_int_equal(lcp_rx_frame(&rx, 0x110, 8, f, 140000), LCP_RX_BAD_COUNTER);
    }
    assert_true(lcp_rx_fill_inputs(&rx, 140000, 0, &in) & LCP_FAULT_HOST);
    /* Good frames drain it again. */
    for (uint8_t c = 2; c < 8; ++c) {
        motion_frame(c, 30.0, f);
        assert_int_equal(lcp_rx_frame(&rx, 0x110, 8, f, 150000), LCP_RX_ACCEPTED);
    }
    assert_false(lcp_rx_fill_inputs(&rx, 150000, 0, &in) & LCP_FAULT_HOST);
    /* Wrong length and unknown ids. */
    assert_int_equal(lcp_rx_frame(&rx, 0x110, 4, f, 150000), LCP_RX_MALFORMED);
    assert_int_equal(lcp_rx_frame(&rx, 0x7AB, 8, f, 150000), LCP_RX_IGNORED);
    assert_int_equal(rx.malformed, 1);
}

static void test_clamp_before_encode(void **state)
{
    (void)state;
    lcp_tx_t tx;
    lcp_tx_init(&tx);
    ASSERT_NEAR(lcp_tx_clamp(&tx, 5.0, -3.5, 2.0), 2.0, 0);
    ASSERT_NEAR(lcp_tx_clamp(&tx, -9.0, -3.5, 2.0), -3.5, 0);
    ASSERT_NEAR(lcp_tx_clamp(&tx, NAN, -3.5, 2.0), -3.5, 0);
    ASSERT_NEAR(lcp_tx_clamp(&tx, 1.0, -3.5, 2.0), 1.0, 0);
    assert_int_equal(tx.clamped, 3);
    /* Through the frame builder: an out-of-range command lands on the range end, not
     * on a wrapped raw value. */
    lcp_outputs_t o;
    memset(&o, 0, sizeof o);
    o.accel_mps2 = 40.0;
    o.curvature_1pm = -1.0;
    lcp_tx_frame_t fr[LCP_TX_MAX_FRAMES];
    lcp_tx_diag_t d;
    memset(&d, 0, sizeof d);
    unsigned n = lcp_tx_build(&tx, &o, 0, 7, &d, 1, fr);
    assert_int_equal(n, 3 + 2 + 0 + 1 + 4); /* no preview points in o */
    /* unpack by hand: TargetAccel is 11 bits signed from bit 12 */
    int raw = (int)((fr[0].data[1] >> 4) | ((unsigned)fr[0].data[2] << 4) | (((unsigned)fr[0].data[3] & 0x7u) << 12));
    raw = (raw & 0x400) ? raw - 0x800 : raw;
    ASSERT_NEAR(raw * 0.005, 2.0, 0.005);
    assert_int_equal(fr[0].id, 0x180);
    assert_int_equal(lcp_e2e_frame_crc(0x180, fr[0].data), fr[0].data[0]);
}

static void test_gate(void **state)
{
    (void)state;
    lcp_gate_t g;
    lcp_gate_init(&g);
    lcp_gate_cfg_t c = {-3.5, 2.0, 2.5, 2.0, 0.5, 2.8, 0.0};
    double a = 1.0, k = 0.0, s = 0.0;
    lcp_gate_apply(&g, &c, 30.0, 0.02, &a, &k, &s);
    ASSERT_NEAR(a, 1.0, 0);
    a = -3.0; /* jerk limited: 1.0 - 2.5 * 0.02 */
    lcp_gate_apply(&g, &c, 30.0, 0.02, &a, &k, &s);
    ASSERT_NEAR(a, 0.95, 1e-12);
    a = NAN;
    k = INFINITY;
    lcp_gate_apply(&g, &c, 30.0, 0.02, &a, &k, &s);
    assert_true(isfinite(a) && isfinite(k) && isfinite(s));
    assert_int_equal(g.not_finite, 2);
    /* Curvature bound a_lat / v^2 and the steering rate. */
    lcp_gate_init(&g);
    a = 0;
    k = 0.1;
    lcp_gate_apply(&g, &c, 20.0, 0.02, &a, &k, &s);
    ASSERT_NEAR(k, 2.0 / 400.0, 1e-15);
    k = -0.005; /* steer from +0.014 to -0.014 rad exceeds 0.5 rad/s * 20 ms */
    lcp_gate_apply(&g, &c, 20.0, 0.02, &a, &k, &s);
    ASSERT_NEAR(s, atan(2.8 * 0.005) - 0.01, 1e-12);
    assert_true(g.clipped >= 2);
}

/* F7: on the bus grid (0.005 m/s^2), the gate's step is a whole number of LSBs per tick
 * and its value encodes unchanged, so the jerk on the bus never exceeds the bound. */
static void test_gate_on_the_bus_grid(void **state)
{
    (void)state;
    lcp_gate_t g;
    lcp_gate_init(&g);
    lcp_gate_cfg_t c = {-3.5, 2.0, 2.5, 2.0, 0.5, 2.8, 0.005};
    uint32_t rng = 99u;
    double a_prev = 0.0;
    double k = 0.0, s = 0.0;
    for (unsigned i = 0; i < 5000u; ++i) {
        double a = -3.5 + 5.5 * test_rand(&rng);
        lcp_gate_apply(&g, &c, 30.0, 0.02, &a, &k, &s);
        double lsb = a / 0.005;
        ASSERT_NEAR(lsb, round(lsb), 1e-9);                    /* on the grid */
        long step = lround(a / 0.005) - lround(a_prev / 0.005); /* what the encoder sends */
        assert_true(i == 0u || labs(step) <= 10);             /* 2.5 m/s^3 * 20 ms = 10 LSB (from the 2nd) */
        assert_true(a >= -3.5 - 1e-12 && a <= 2.0 + 1e-12);
        a_prev = a;
    }
}

static void test_config_parse(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t o = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    char msg[256];
    assert_int_equal(lcp_config_parse("t.cfg", "d_min_m = 7.5\n  # c\nlon_dv_count=5\n", &cfg, &o, msg, sizeof msg), 0);
    ASSERT_NEAR(cfg.d_min_m, 7.5, 0);
    assert_int_equal(cfg.lon_dv_count, 5);
    assert_int_equal(lcp_config_parse("t.cfg", "\nnope = 1\n", &cfg, &o, msg, sizeof msg), -1);
    assert_string_equal(msg, "t.cfg:2: unknown key 'nope'");
    assert_int_equal(lcp_config_parse("t.cfg", "lon_dv_count = 2.5\n", &cfg, &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "whole number"));
    assert_int_equal(lcp_config_parse("t.cfg", "a_max_mps2 = 9\n", &cfg, &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "'a_max_mps2' is out of its range"));
    assert_int_equal(lcp_config_parse("t.cfg", "novalue\n", &cfg, &o, msg, sizeof msg), -1);
}

/* W through the config file: the factored form is row x column kernel, computed here
 * from the default factors; the full form sets one row; print -> parse is the identity. */
static void test_config_weights(void **state)
{
    (void)state;
    static lcp_config_t cfg, back;
    double rows[LCP_PATTERN_ROWS][LCP_BEHAVIOURS], cols[LCP_PATTERN_COLS];
    lcp_config_weight_factors_default(rows, cols);
    double ksum = 0.0;
    for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) ksum += cols[c];
    ASSERT_NEAR(ksum, 1.0, 1e-12); /* history 1/2 + future 1/2 */
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t o = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    char msg[256];
    assert_int_equal(lcp_config_parse("w.cfg", "weights.tgt_side.lat = 0.5, -1, 0, 2\n", &cfg, &o, msg, sizeof msg), 0);
    const double want[4] = {0.5, -1.0, 0.0, 2.0};
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned c = 0; c < LCP_PATTERN_COLS; ++c) {
            ASSERT_NEAR(cfg.weights[b][LCP_PR_LAT(LCP_PC_TGT_SIDE)][c], want[b] * cols[c], 1e-15);
            /* untouched rows keep their defaults */
            ASSERT_NEAR(cfg.weights[b][LCP_PR_OCC(LCP_PC_TGT_SIDE)][c], rows[LCP_PR_OCC(LCP_PC_TGT_SIDE)][b] * cols[c], 1e-15);
        }
    }
    assert_int_equal(lcp_config_parse("w.cfg",
                                      "weights.columns = 0 0 0 0 0 0 0 0 0 0 1 0 0 0\n"
                                      "weights.host_speed.acc = 1 2 3 4 5 6 7 8 9 10 11 12 13 14\n"
                                      "pattern_future = 0\n",
                                      &cfg, &o, msg, sizeof msg), 0);
    assert_int_equal(cfg.pattern_future, 0);
    ASSERT_NEAR(cfg.weights[LCP_BEH_WAIT][LCP_PR_BIAS][10], rows[LCP_PR_BIAS][LCP_BEH_WAIT], 0);
    ASSERT_NEAR(cfg.weights[LCP_BEH_WAIT][LCP_PR_BIAS][9], 0.0, 0);
    ASSERT_NEAR(cfg.weights[LCP_BEH_ACCELERATE][LCP_PR_HOST_SPEED][13], 14.0, 0);
    ASSERT_NEAR(cfg.weights[LCP_BEH_DECELERATE][LCP_PR_HOST_SPEED][10], rows[LCP_PR_HOST_SPEED][LCP_BEH_DECELERATE], 0);
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(lcp_config_print(f, &cfg, &o), 0);
    long len = ftell(f);
    assert_true(len > 0);
    static char text[65536];
    rewind(f);
    size_t n = fread(text, 1, sizeof text - 1u, f);
    fclose(f);
    text[n] = '\0';
    lcp_config_default(&back);
    assert_int_equal(lcp_config_parse("printed", text, &back, &o, msg, sizeof msg), 0);
    assert_memory_equal(&back, &cfg, sizeof cfg);
}

static void test_candump_lines(void **state)
{
    (void)state;
    lcp_frame_t f;
    uint64_t t;
    char ifn[16];
    assert_int_equal(lcp_stream_parse("(1436509053.850870) vcan0 123#DEADBEEF\n", &f, &t, ifn, sizeof ifn), 0);
    assert_true(t == 1436509053850870ull);
    assert_string_equal(ifn, "vcan0");
    assert_int_equal(f.id, 0x123);
    assert_int_equal(f.dlc, 4);
    assert_int_equal(f.data[3], 0xEF);
    assert_int_equal(lcp_stream_parse("(1.000001) can0 12345678#01", &f, &t, ifn, sizeof ifn), 0);
    assert_true(f.flags & LCP_FRAME_EFF);
    assert_int_equal(lcp_stream_parse("(1.000001) can0 123#0102 R\n", &f, &t, ifn, sizeof ifn), 0);
    assert_int_equal(f.dlc, 2); /* python-can direction flag */
    assert_int_equal(lcp_stream_parse("(1.000001) can0 123#R", &f, &t, ifn, sizeof ifn), 0);
    assert_true(f.flags & LCP_FRAME_RTR);
    assert_int_equal(lcp_stream_parse("(1.1) can0 123#00", &f, &t, ifn, sizeof ifn), -1);
    assert_int_equal(lcp_stream_parse("(1.000001) can0 123#0", &f, &t, ifn, sizeof ifn), -1);
    assert_int_equal(lcp_stream_parse("(1.000001) can0 1234#00", &f, &t, ifn, sizeof ifn), -1);
    assert_int_equal(lcp_stream_parse("(1.000001) can0 123#001122334455667788", &f, &t, ifn, sizeof ifn), -1);
    char buf[LCP_STREAM_LINE_MAX];
    f.id = 0x180;
    f.dlc = 2;
    f.flags = 0;
    f.data[0] = 0xAB;
    f.data[1] = 0x01;
    lcp_stream_format(buf, sizeof buf, 2000020u, "lcp0", &f);
    assert_string_equal(buf, "(0000000002.000020) lcp0 180#AB01\n");
}

/* The transport never blocks the tick: a full transmit queue (EAGAIN/ENOBUFS) drops the
 * frame and says so. A full non-blocking pipe stands in for a full socket queue here:
 * lcp_sc_send/lcp_sc_recv are plain read()/write() on the descriptor. */
static void test_full_tx_queue_drops(void **state)
{
    (void)state;
    int fds[2];
    assert_int_equal(pipe2(fds, O_NONBLOCK), 0);
    lcp_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = 0x180;
    f.dlc = 8;
    int r;
    unsigned sent = 0;
    while ((r = lcp_sc_send(fds[1], &f)) == 0) {
        ++sent;
    }
    assert_int_equal(r, 1); /* dropped, not blocked */
    assert_true(sent > 0);
    lcp_frame_t g;
    assert_int_equal(lcp_sc_recv(fds[0], &g), 1);
    assert_int_equal(g.id, 0x180);
    assert_int_equal(g.dlc, 8);
    close(fds[1]);
    close(fds[0]);
    /* Nothing to read: 0; a truncated frame: an error. */
    assert_int_equal(pipe2(fds, O_NONBLOCK), 0);
    assert_int_equal(lcp_sc_recv(fds[0], &g), 0);
    assert_int_equal(write(fds[1], "abc", 3), 3);
    assert_int_equal(lcp_sc_recv(fds[0], &g), -1);
    close(fds[1]);
    close(fds[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dbc_names_are_the_planner_names), cmocka_unit_test(test_input_ranges_are_the_dbc_ranges),
        cmocka_unit_test(test_crc_vectors),      cmocka_unit_test(test_counter_logic),
        cmocka_unit_test(test_rx_timeout_and_bucket), cmocka_unit_test(test_clamp_before_encode),
        cmocka_unit_test(test_gate),             cmocka_unit_test(test_gate_on_the_bus_grid),             cmocka_unit_test(test_config_parse), cmocka_unit_test(test_config_weights),
        cmocka_unit_test(test_candump_lines),    cmocka_unit_test(test_full_tx_queue_drops),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
