/* SPDX-License-Identifier: Apache-2.0 */
/* firmware_sim's input paths, line by line: every way a candump line can be malformed
 * (and the forms that are not), every config file error with its message, rx's
 * malformed / ignored / headerless frames, NaN before an encode. (The object list's
 * consistency faults are driven through lcp-ecu in test/py/test_faults.py.) */
#include "test_util.h"

#include <string.h>

#include "config_file.h"
#include "e2e.h"
#include "lcp_dbc.h"
#include "lcp_dbc_meta.h"
#include "rx.h"
#include "transport.h"
#include "tx.h"
#include "gate.h"
#include "util.h"

static int parse(const char *line, lcp_frame_t *f)
{
    uint64_t t;
    char iface[16];
    return lcp_stream_parse(line, f, &t, iface, sizeof iface);
}

static void test_stream_lines(void **state)
{
    (void)state;
    lcp_frame_t f;
    static const char *const bad[] = {
        "", "vcan0 123#00", "(x.000000) vcan0 123#00", "(-1.000000) vcan0 123#00", "(1.00000) vcan0 123#00",
        "(1.000000 vcan0 123#00", "(1.000000)vcan0", "(1.000000) vcan0 12#00", "(1.000000) vcan0 1234#00",
        "(1.000000) vcan0 800#00", "(1.000000) vcan0 123#0", "(1.000000) vcan0 123#001122334455667788",
        "(1.000000) vcan0 123##", "(1.000000) vcan0 123##X00", "(1.000000) vcan0 123#00 junk",
        "(1.000000) vcan0 123", "(1.000000) vcan0 #00", "(1.000000) vcan0 123#00 RX",
        "(99999999999.000000) vcan0 123#00", "(1.+00000) vcan0 123#00", "(1.000000) averyveryverylongiface 123#00",
    };
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        if (parse(bad[i], &f) != -1) {
            fail_msg("accepted a malformed line: '%s'", bad[i]);
        }
    }
    assert_int_equal(parse("  (1.500000) vcan0 1A2#DEADBEEF\n", &f), 0);
    assert_int_equal(f.id, 0x1A2u);
    assert_int_equal(f.dlc, 4);
    assert_int_equal(f.data[3], 0xEF);
    assert_int_equal(parse("(1.000000) vcan0 123#de.ad.be.ef R\r\n", &f), 0); /* separators, direction */
    assert_int_equal(f.dlc, 4);
    assert_int_equal(parse("(1.000000) vcan0 123#00 T", &f), 0);
    assert_int_equal(parse("(1.000000) vcan0 123#R", &f), 0);
    assert_true(f.flags & LCP_FRAME_RTR);
    assert_int_equal(parse("(1.000000) vcan0 12345678#11", &f), 0);
    assert_true(f.flags & LCP_FRAME_EFF);
    assert_int_equal(f.id, 0x12345678u);
    assert_int_equal(parse("(1.000000) vcan0 20000080#0000000000000000", &f), 0);
    assert_true(f.flags & LCP_FRAME_ERR);
    assert_int_equal(parse("(1.000000) vcan0 123##1" "00112233445566778899AABBCCDDEEFF", &f), 0);
    assert_true(f.flags & LCP_FRAME_FD);
    assert_int_equal(f.dlc, 16);
    char buf[LCP_STREAM_LINE_MAX];
    f.dlc = 2;
    f.id = 0x7FF;
    f.data[0] = 0xAB;
    f.data[1] = 0x01;
    lcp_stream_format(buf, sizeof buf, 12000001u, "lcp0", &f);
    assert_string_equal(buf, "(0000000012.000001) lcp0 7FF#AB01\n");
}

static void test_config_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"no equals sign\n", "expected 'key = value'"},
        {"nosuch = 1\n", "unknown key 'nosuch'"},
        {"v_set_mps = fast\n", "not a finite number"},
        {"v_set_mps = nan\n", "not a finite number"},
        {"v_set_mps = \n", "not a finite number"},
        {"lon_dv_count = 2.5\n", "not a whole number"},
        {"lon_dv_count = -1\n", "not a whole number"},
        {"v_set_mps = 99\n", "out of its range"},
        {"gate_steer_rate_max_radps = 9\n", "gate_steer_rate_max_radps"},
        {"weights.bias = 1 2 3\n", "'weights.bias': expected 4 numbers, got 3"},
        {"weights.bias = 1 2 3 4 5\n", "expected 4 numbers, got 5"},
        {"weights.tgt_side.speed = 1 nan 3 4\n", "'weights.tgt_side.speed': value 2 is not a finite number"},
        {"weights.columns = 1 2\n", "'weights.columns': expected 14 numbers"},
        {"weights.host_speed.wait = 1x 2\n", "value 1 is not a finite number"},
        {"weights.host_speed.brake = 1\n", "unknown key 'weights.host_speed.brake'"},
        {"weights.nope = 1 2 3 4\n", "unknown key 'weights.nope'"},
        {"pattern_future = 2\n", "'pattern_future' is out of its range"},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        lcp_config_t cfg;
        lcp_config_default(&cfg);
        lcp_ecu_file_opts_t o = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
        char msg[256] = "";
        assert_int_equal(lcp_config_parse("t.cfg", cases[i].text, &cfg, &o, msg, sizeof msg), -1);
        if (strstr(msg, cases[i].want) == NULL || strstr(msg, "t.cfg") == NULL) {
            fail_msg("'%s' -> '%s', expected '%s'", cases[i].text, msg, cases[i].want);
        }
    }
    char longline[1200];
    memset(longline, 'x', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t o = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    char msg[256];
    assert_int_equal(lcp_config_parse("t.cfg", longline, &cfg, &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "line too long"));
    assert_int_equal(lcp_config_parse("t.cfg", "# comment\n\n v_set_mps = 20 # km? no, m/s\ntick_s=0.04", &cfg, &o, msg,
                                      sizeof msg), 0);
    ASSERT_NEAR(cfg.v_set_mps, 20.0, 0.0);
    assert_int_equal(o.tick_s_set, 1);
    assert_int_equal(lcp_config_load("/nonexistent/x.cfg", &cfg, &o, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "/nonexistent/x.cfg"));
}

static void test_rx_object_list_faults(void **state)
{
    (void)state;
    static lcp_rx_t rx;
    lcp_rx_init(&rx);
    uint8_t f[8] = {0};
    /* a wrong length is malformed, an id not ours is ignored */
    assert_int_equal(lcp_rx_frame(&rx, LCP_DBC_HOST_MOTION_FRAME_ID, 7, f, 0), LCP_RX_MALFORMED);
    assert_int_equal(lcp_rx_frame(&rx, 0x555, 8, f, 0), LCP_RX_IGNORED);
    assert_int_equal(rx.malformed, 1u);
    assert_int_equal(rx.ignored, 1u);
    /* a slot frame with a good CRC but no header ever: taken as a cycle of the last count
     * (0): a slot outside the announced list is a list fault */
    lcp_e2e_protect((uint16_t)LCP_DBC_OBJ_A_FIRST_ID, 0, f);
    assert_int_equal(lcp_rx_frame(&rx, LCP_DBC_OBJ_A_FIRST_ID, 8, f, 0), LCP_RX_ACCEPTED);
    assert_int_equal(rx.headers_lost, 1u);
    assert_int_equal(rx.objlist_fault, 1u);
    uint32_t ids[LCP_RX_MAX_IDS];
    unsigned n = lcp_rx_input_ids(ids, LCP_RX_MAX_IDS);
    assert_int_equal(n, LCP_RX_COUNT + 2u * LCP_DBC_OBJ_SLOTS);
    assert_int_equal(lcp_rx_input_ids(ids, 3), 3u);
}

static void test_tx_clamp_nan(void **state)
{
    (void)state;
    lcp_tx_t tx;
    lcp_tx_init(&tx);
    ASSERT_NEAR(lcp_tx_clamp(&tx, NAN, -1.0, 1.0), -1.0, 0.0);
    ASSERT_NEAR(lcp_tx_clamp(&tx, 5.0, -1.0, 1.0), 1.0, 0.0);
    ASSERT_NEAR(lcp_tx_clamp(&tx, -1.0, -1.0, 1.0), -1.0, 0.0); /* at the bound: not a clamp */
    assert_int_equal(tx.clamped, 2u);
    lcp_config_t dc;
    lcp_config_default(&dc);
    ASSERT_NEAR(LCP_GATE_V_FLOOR_MPS, dc.envelope_v_floor_mps, 0.0); /* one floor for gate and envelope */
    lcp_tx_frame_t a;
    lcp_tx_alive(&tx, LCP_ALIVE_READY, 7u, &a);
    assert_int_equal(a.id, LCP_DBC_LCP_ALIVE_FRAME_ID);
    assert_int_equal(lcp_e2e_frame_crc(LCP_DBC_LCP_ALIVE_E2E_DATA_ID, a.data), a.data[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stream_lines),
        cmocka_unit_test(test_config_errors),
        cmocka_unit_test(test_rx_object_list_faults),
        cmocka_unit_test(test_tx_clamp_nan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
