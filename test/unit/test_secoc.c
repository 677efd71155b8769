/* SPDX-License-Identifier: Apache-2.0 */
#define _GNU_SOURCE /* mkstemp */
#include <stdlib.h>
/* SecOC (firmware_sim/secoc.c): AES-128-CMAC against RFC 4493, the key file rules, and the
 * receive rules on one host group: a good cycle passes, forged, wrong-MAC, replayed and
 * stale cycles do not, an earlier trip's sync is rejected, a flood of authenticators
 * changes nothing. The MACs here are built with this file's own layout code (the Python
 * signer is checked against lcp-ecu in test/py/test_secoc.py). */
#include "test_util.h"

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "e2e.h"
#include "lcp_dbc.h"
#include "lcp_dbc_meta.h"
#include "rx.h"
#include "secoc.h"

static const uint8_t k_rfc_key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                      0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

static void unhex(const char *s, uint8_t *out, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        unsigned b = 0;
        sscanf(s + 2 * i, "%2x", &b);
        out[i] = (uint8_t)b;
    }
}

/* RFC 4493 section 4, examples 1-4. */
static void test_cmac_rfc4493(void **state)
{
    (void)state;
    static const char *msg_hex = "6bc1bee22e409f96e93d7e117393172aae2d8a571e03ac9c9eb76fac45af8e51"
                                 "30c81c46a35ce411e5fbc1191a0a52eff69f2445df4f9b17ad2b417be66c3710";
    static const struct {
        size_t len;
        const char *mac;
    } k_vec[] = {
        {0, "bb1d6929e95937287fa37d129b756746"},
        {16, "070a16b46b4d4144f79bdd9dd04a287c"},
        {40, "dfa66747de9ae63030ca32611497c827"},
        {64, "51f0bebf7e3b9d92fc49741779363cfe"},
    };
    uint8_t msg[64];
    unhex(msg_hex, msg, sizeof msg);
    lcp_secoc_t s;
    assert_int_equal(lcp_secoc_init(&s, k_rfc_key, 0), 0);
    for (size_t i = 0; i < sizeof k_vec / sizeof k_vec[0]; ++i) {
        uint8_t mac[16], want[16];
        unhex(k_vec[i].mac, want, 16);
        assert_int_equal(lcp_secoc_cmac(&s, msg, k_vec[i].len, mac), 0);
        assert_memory_equal(mac, want, 16);
    }
    lcp_secoc_free(&s);
    uint8_t mac[16];
    assert_int_equal(lcp_secoc_cmac(&s, msg, 16, mac), -1); /* freed: off */
}

static int write_file(const char *path, const char *text, mode_t mode)
{
    unlink(path);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return -1;
    }
    fputs(text, f);
    fclose(f);
    return chmod(path, mode);
}

static void test_key_file(void **state)
{
    (void)state;
    char path[] = "/tmp/lcp_secoc_keyXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    uint8_t key[16];
    char msg[256];
    assert_int_equal(write_file(path, "2b7e151628aed2a6abf7158809cf4f3c\n", 0600), 0);
    assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), 0);
    assert_memory_equal(key, k_rfc_key, 16);
    assert_int_equal(write_file(path, "2B7E151628AED2A6ABF7158809CF4F3C", 0400), 0);
    assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), 0);
    assert_memory_equal(key, k_rfc_key, 16);
    /* Group or world access: rejected, and the message never shows the key. */
    assert_int_equal(write_file(path, "2b7e151628aed2a6abf7158809cf4f3c\n", 0644), 0);
    assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "chmod 600"));
    assert_null(strstr(msg, "2b7e"));
    assert_int_equal(write_file(path, "2b7e151628aed2a6abf7158809cf4f3c\n", 0640), 0);
    assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), -1);
    static const char *const bad[] = {"2b7e151628aed2a6abf7158809cf4f3\n", "2b7e151628aed2a6abf7158809cf4f3c0\n",
                                      "2b7e151628aed2a6abf7158809cf4f3g\n", "2b7e151628aed2a6abf7158809cf4f3c\n\n",
                                      ""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        assert_int_equal(write_file(path, bad[i], 0600), 0);
        assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), -1);
        assert_non_null(strstr(msg, "32 hex digits"));
        assert_null(strstr(msg, "2b7e"));
    }
    unlink(path);
    assert_int_equal(lcp_secoc_load_key(path, key, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "cannot open"));
}

/* ---- the receive rules, on the host group ---- */

typedef struct {
    lcp_secoc_t s;
    lcp_rx_t rx;
    uint8_t motion_ctr, lane_ctr;
} rig_t;

static void be(uint8_t *out, uint64_t v, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        out[i] = (uint8_t)(v >> (8u * (n - 1u - i)));
    }
}

/* MAC of a cycle, built here: data id | (id, 8 bytes)... | freshness, big-endian. */
static void mac_cycle(rig_t *r, uint16_t data_id, const uint32_t *ids, uint8_t (*frames)[8], unsigned n, uint64_t fv,
                      uint8_t mac[16])
{
    uint8_t buf[2 + 10 * 4 + 8];
    size_t len = 0;
    be(buf, data_id, 2);
    len = 2;
    for (unsigned i = 0; i < n; ++i) {
        be(buf + len, ids[i], 2);
        memcpy(buf + len + 2, frames[i], 8);
        len += 10;
    }
    be(buf + len, fv, 8);
    len += 8;
    assert_int_equal(lcp_secoc_cmac(&r->s, buf, len, mac), 0);
}

static void sync_frame(rig_t *r, uint16_t trip, uint32_t counter, uint8_t out[8])
{
    unsigned hi = (counter >> 8) & 0xFFFFu;
    uint8_t mac[16];
    mac_cycle(r, LCP_DBC_SECOC_SYNC_SECOC_DATA_ID, NULL, NULL, 0, ((uint64_t)trip << 24) | ((uint64_t)hi << 8), mac);
    out[0] = (uint8_t)trip;
    out[1] = (uint8_t)(trip >> 8);
    out[2] = (uint8_t)hi;
    out[3] = (uint8_t)(hi >> 8);
    memcpy(out + 4, mac, 4);
}

/* One host cycle: HOST_MOTION (speed_mps) and HOST_LANE with good E2E, and its authenticator. */
static void host_cycle(rig_t *r, double speed_mps, uint16_t trip, uint32_t counter, uint32_t ids[2],
                       uint8_t frames[2][8], uint8_t auth[8])
{
    /* HOST_MOTION.Speed: bits 12..27, 0.01 m/s (the ECU codec only decodes it) */
    unsigned speed = (unsigned)lround(speed_mps / LCP_DBC_HOST_MOTION_SPEED_SCALE);
    memset(frames, 0, 16);
    frames[0][1] = (uint8_t)((speed & 0x0Fu) << 4);
    frames[0][2] = (uint8_t)(speed >> 4);
    frames[0][3] = (uint8_t)((speed >> 12) & 0x0Fu);
    frames[1][6] = 0x3C; /* any payload: the host lane values are not looked at here */
    ids[0] = LCP_DBC_HOST_MOTION_FRAME_ID;
    ids[1] = LCP_DBC_HOST_LANE_FRAME_ID;
    lcp_e2e_protect(LCP_DBC_HOST_MOTION_E2E_DATA_ID, r->motion_ctr++, frames[0]);
    lcp_e2e_protect(LCP_DBC_HOST_LANE_E2E_DATA_ID, r->lane_ctr++, frames[1]);
    uint8_t mac[16];
    mac_cycle(r, LCP_DBC_SECOC_AUTH_HOST_SECOC_DATA_ID, ids, frames, 2, ((uint64_t)trip << 24) | counter, mac);
    auth[0] = (uint8_t)counter;
    auth[1] = (uint8_t)(counter >> 8);
    memcpy(auth + 2, mac, 6);
}

/* The frames just built never reached rx: the next ones carry the same E2E counters
 * (a forger copies the counters the sender uses next). */
static void unsent(rig_t *r)
{
    r->motion_ctr--;
    r->lane_ctr--;
}

static void send(rig_t *r, uint32_t id, const uint8_t *d)
{
    (void)lcp_secoc_frame(&r->s, &r->rx, id, 8, d, 0);
}

static int host_valid(rig_t *r)
{
    lcp_inputs_t in;
    (void)lcp_rx_fill_inputs(&r->rx, 0, 0, &in);
    return (in.valid & LCP_VALID_HOST) != 0u;
}

static void rig_init(rig_t *r)
{
    memset(r, 0, sizeof *r);
    assert_int_equal(lcp_secoc_init(&r->s, k_rfc_key, 0), 0);
    lcp_rx_init(&r->rx);
}

/* A good cycle after the trip's sync: released, host valid at the sent speed. */
static void good_cycle(rig_t *r, uint16_t trip, uint32_t counter, double speed_mps)
{
    uint32_t ids[2];
    uint8_t f[2][8], auth[8];
    host_cycle(r, speed_mps, trip, counter, ids, f, auth);
    send(r, ids[0], f[0]);
    send(r, ids[1], f[1]);
    send(r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, auth);
}

static void test_receive_rules(void **state)
{
    (void)state;
    static rig_t r;
    rig_init(&r);
    uint8_t sy[8], f[2][8], auth[8];
    uint32_t ids[2];
    /* Before any sync there is no freshness: a signed cycle is not taken. */
    host_cycle(&r, 20.0, 3, 0, ids, f, auth);
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    send(&r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, auth);
    send(&r, LCP_DBC_SIM_SYNC_FRAME_ID, (const uint8_t[8]){0}); /* ends the cycle */
    assert_false(host_valid(&r));
    assert_int_equal(r.s.cycles_ok, 0);
    assert_int_equal(r.s.cycles_rejected, 1);
    /* Sync of trip 3, then good cycles. */
    sync_frame(&r, 3, 1, sy);
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    assert_int_equal(r.s.syncs, 1);
    good_cycle(&r, 3, 1, 20.0);
    assert_int_equal(r.s.cycles_ok, 1);
    assert_true(host_valid(&r));
    ASSERT_NEAR(r.rx.host.speed_mps, 20.0, 0.01);
    good_cycle(&r, 3, 2, 21.0);
    ASSERT_NEAR(r.rx.host.speed_mps, 21.0, 0.01);

    /* Forged: good CRC and counter, no authenticator; the cycle ends at SIM_SYNC. */
    host_cycle(&r, 30.0, 3, 3, ids, f, auth);
    unsent(&r);
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    send(&r, LCP_DBC_SIM_SYNC_FRAME_ID, (const uint8_t[8]){0});
    assert_false(host_valid(&r));
    ASSERT_NEAR(r.rx.host.speed_mps, 21.0, 0.01);
    assert_int_equal(r.s.cycles_rejected, 2);
    assert_int_equal(r.s.frames_dropped, 4);
    /* The next good cycle makes it valid again. */
    good_cycle(&r, 3, 4, 22.0);
    assert_true(host_valid(&r));

    /* Wrong MAC (one bit): rejected; after LCP_SECOC_MAX_TRIES the cycle is dropped. */
    host_cycle(&r, 31.0, 3, 5, ids, f, auth);
    unsent(&r);
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    auth[7] ^= 0x01;
    for (unsigned i = 0; i < LCP_SECOC_MAX_TRIES; ++i) {
        assert_int_equal(lcp_secoc_frame(&r.s, &r.rx, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, 8, auth, 0),
                         LCP_RX_AUTH_REJECTED);
    }
    assert_int_equal(r.s.bad_mac, LCP_SECOC_MAX_TRIES);
    assert_false(host_valid(&r));
    ASSERT_NEAR(r.rx.host.speed_mps, 22.0, 0.01);

    /* A wrong authenticator before the right one: the cycle still passes. */
    host_cycle(&r, 23.0, 3, 6, ids, f, auth);
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    uint8_t bad[8];
    memcpy(bad, auth, 8);
    bad[3] ^= 0x80;
    send(&r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, bad);
    send(&r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, auth);
    assert_true(host_valid(&r));
    ASSERT_NEAR(r.rx.host.speed_mps, 23.0, 0.01);

    /* Replay of the last cycle (right MAC, old freshness): stale. */
    uint32_t stale0 = r.s.stale + r.s.bad_mac;
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    send(&r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, auth);
    assert_true(r.s.stale + r.s.bad_mac > stale0);
    send(&r, LCP_DBC_SIM_SYNC_FRAME_ID, (const uint8_t[8]){0});
    assert_false(host_valid(&r));
    /* Freshness beyond the window: stale. */
    host_cycle(&r, 24.0, 3, 6 + LCP_SECOC_WINDOW + 1u, ids, f, auth);
    unsent(&r);
    uint32_t st0 = r.s.stale;
    send(&r, ids[0], f[0]);
    send(&r, ids[1], f[1]);
    send(&r, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, auth);
    assert_int_equal(r.s.stale, st0 + 1u);
    send(&r, LCP_DBC_SIM_SYNC_FRAME_ID, (const uint8_t[8]){0});
    good_cycle(&r, 3, 7, 25.0);
    assert_true(host_valid(&r));

    /* A flood of authenticators with nothing held: counted, nothing changes. */
    uint32_t seed = 7u;
    for (unsigned i = 0; i < 10000u; ++i) {
        uint8_t junk[8];
        for (unsigned b = 0; b < 8u; ++b) {
            junk[b] = (uint8_t)(test_rand(&seed) * 256.0);
        }
        send(&r, i % 2u ? LCP_DBC_SECOC_AUTH_HOST_FRAME_ID : LCP_DBC_SECOC_SYNC_FRAME_ID, junk);
    }
    assert_true(host_valid(&r));
    assert_int_equal(r.s.trip, 3);
    good_cycle(&r, 3, 8, 26.0);
    ASSERT_NEAR(r.rx.host.speed_mps, 26.0, 0.01);

    /* A new trip: counters start again; the earlier trip is rejected from then on. */
    sync_frame(&r, 4, 0, sy);
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    assert_int_equal(r.s.trip, 4);
    good_cycle(&r, 4, 0, 27.0);
    ASSERT_NEAR(r.rx.host.speed_mps, 27.0, 0.01);
    uint32_t sr0 = r.s.syncs_rejected;
    sync_frame(&r, 3, 9, sy);
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    assert_int_equal(r.s.syncs_rejected, sr0 + 1u);
    uint32_t ok0 = r.s.cycles_ok;
    good_cycle(&r, 3, 9, 40.0); /* a trip-3 cycle (a replay from the earlier trip) */
    assert_int_equal(r.s.cycles_ok, ok0);
    send(&r, LCP_DBC_SIM_SYNC_FRAME_ID, (const uint8_t[8]){0});
    assert_false(host_valid(&r));
    ASSERT_NEAR(r.rx.host.speed_mps, 27.0, 0.01);
    lcp_secoc_free(&r.s);
}

/* A restarted receiver resynchronises at the next sync of the running trip, and one that
 * stored trip 5 (min_trip) rejects trip 4 from the start. */
static void test_restart_and_stored_trip(void **state)
{
    (void)state;
    static rig_t r;
    rig_init(&r);
    uint8_t sy[8];
    sync_frame(&r, 2, 70000u, sy); /* mid-trip: counter bits 8.. of cycle 70000 */
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    good_cycle(&r, 2, 70000u, 20.0);
    assert_true(host_valid(&r));
    good_cycle(&r, 2, 70001u, 20.5);
    ASSERT_NEAR(r.rx.host.speed_mps, 20.5, 0.01);
    lcp_secoc_free(&r.s);

    memset(&r, 0, sizeof r);
    assert_int_equal(lcp_secoc_init(&r.s, k_rfc_key, 5), 0);
    lcp_rx_init(&r.rx);
    sync_frame(&r, 4, 0, sy);
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    assert_int_equal(r.s.syncs, 0);
    assert_int_equal(r.s.syncs_rejected, 1);
    good_cycle(&r, 4, 0, 20.0);
    assert_int_equal(r.s.cycles_ok, 0);
    sync_frame(&r, 5, 0, sy); /* the stored trip itself: a receiver restart within it */
    send(&r, LCP_DBC_SECOC_SYNC_FRAME_ID, sy);
    good_cycle(&r, 5, 1, 20.0);
    assert_int_equal(r.s.cycles_ok, 1);
    lcp_secoc_free(&r.s);
}

/* Off (no key): frames go to rx unchanged, the authenticators are not inputs. */
static void test_off_passes_through(void **state)
{
    (void)state;
    static rig_t r;
    memset(&r, 0, sizeof r);
    lcp_secoc_init_off(&r.s);
    lcp_rx_init(&r.rx);
    uint32_t ids[2];
    uint8_t f[2][8], auth[8];
    memset(f, 0, sizeof f);
    ids[0] = LCP_DBC_HOST_MOTION_FRAME_ID;
    f[0][2] = 0x10;
    lcp_e2e_protect(LCP_DBC_HOST_MOTION_E2E_DATA_ID, 0, f[0]);
    assert_int_equal(lcp_secoc_frame(&r.s, &r.rx, ids[0], 8, f[0], 0), LCP_RX_ACCEPTED);
    memset(auth, 0, sizeof auth);
    assert_int_equal(lcp_secoc_frame(&r.s, &r.rx, LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, 8, auth, 0), LCP_RX_IGNORED);
    lcp_secoc_free(&r.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cmac_rfc4493),
        cmocka_unit_test(test_key_file),
        cmocka_unit_test(test_receive_rules),
        cmocka_unit_test(test_restart_and_stored_trip),
        cmocka_unit_test(test_off_passes_through),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
