/* SPDX-License-Identifier: Apache-2.0 */
/* SecOC-style authentication of input cycles: hold, verify (AES-128-CMAC, mbedTLS), release. */
#define _GNU_SOURCE
#include "secoc.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mbedtls/cmac.h>
#include <mbedtls/platform_util.h>

#include "lcp_dbc.h"

_Static_assert(LCP_DBC_SECOC_AUTH_HOST_SECOC_DATA_ID <= 0xFFFFu && LCP_DBC_SECOC_SYNC_SECOC_DATA_ID <= 0xFFFFu,
               "SecOC data ids are 16 bits");

/* Per group: its authenticator frame, data id and the rx messages it makes invalid. */
typedef struct {
    uint32_t auth_id;
    uint16_t data_id;
    unsigned rx_mask;
} group_rule_t;

static const group_rule_t k_groups[LCP_SECOC_GROUPS] = {
    [LCP_SECOC_HOST] = {LCP_DBC_SECOC_AUTH_HOST_FRAME_ID, LCP_DBC_SECOC_AUTH_HOST_SECOC_DATA_ID,
                        (1u << (unsigned)LCP_RX_HOST_MOTION) | (1u << (unsigned)LCP_RX_HOST_LANE)},
    [LCP_SECOC_REQ] = {LCP_DBC_SECOC_AUTH_REQ_FRAME_ID, LCP_DBC_SECOC_AUTH_REQ_SECOC_DATA_ID,
                       1u << (unsigned)LCP_RX_REQUEST},
    [LCP_SECOC_OBJ] = {LCP_DBC_SECOC_AUTH_OBJ_FRAME_ID, LCP_DBC_SECOC_AUTH_OBJ_SECOC_DATA_ID,
                       1u << (unsigned)LCP_RX_OBJ_HEADER},
};

/* The group of an input frame; LCP_SECOC_GROUPS: not an authenticated input. */
static lcp_secoc_group_t input_group(uint32_t id)
{
    if (id == LCP_DBC_HOST_MOTION_FRAME_ID || id == LCP_DBC_HOST_LANE_FRAME_ID) {
        return LCP_SECOC_HOST;
    }
    if (id == LCP_DBC_LC_REQUEST_FRAME_ID) {
        return LCP_SECOC_REQ;
    }
    if (id == LCP_DBC_OBJ_HEADER_FRAME_ID ||
        (id >= LCP_DBC_OBJ_A_FIRST_ID && id < LCP_DBC_OBJ_A_FIRST_ID + LCP_DBC_OBJ_SLOTS) ||
        (id >= LCP_DBC_OBJ_B_FIRST_ID && id < LCP_DBC_OBJ_B_FIRST_ID + LCP_DBC_OBJ_SLOTS)) {
        return LCP_SECOC_OBJ;
    }
    return LCP_SECOC_GROUPS;
}

static int auth_group(uint32_t id)
{
    for (unsigned g = 0; g < LCP_SECOC_GROUPS; ++g) {
        if (k_groups[g].auth_id == id) {
            return (int)g;
        }
    }
    return -1;
}

void lcp_secoc_init_off(lcp_secoc_t *s)
{
    memset(s, 0, sizeof *s);
    mbedtls_cipher_init(&s->cmac);
}

int lcp_secoc_init(lcp_secoc_t *s, const uint8_t key[LCP_SECOC_KEY_BYTES], uint16_t min_trip)
{
    lcp_secoc_init_off(s);
    const mbedtls_cipher_info_t *info = mbedtls_cipher_info_from_type(MBEDTLS_CIPHER_AES_128_ECB);
    if (info == NULL || mbedtls_cipher_setup(&s->cmac, info) != 0 ||
        mbedtls_cipher_cmac_starts(&s->cmac, key, 8u * LCP_SECOC_KEY_BYTES) != 0) {
        mbedtls_cipher_free(&s->cmac);
        lcp_secoc_init_off(s);
        return -1;
    }
    s->required = 1;
    s->min_trip = min_trip;
    return 0;
}

void lcp_secoc_free(lcp_secoc_t *s)
{
    mbedtls_cipher_free(&s->cmac); /* zeroises the context, key schedule included */
    lcp_secoc_init_off(s);
}

static void be16(uint8_t out[2], unsigned v)
{
    out[0] = (uint8_t)(v >> 8);
    out[1] = (uint8_t)v;
}

static void be64(uint8_t out[8], uint64_t v)
{
    for (unsigned i = 0; i < 8u; ++i) {
        unsigned shift = 56u - 8u * i;
        out[i] = (uint8_t)(v >> shift);
    }
}

/* CMAC over data id | held frames | freshness. @return 0 or -1 (mbedTLS error). */
static int mac_of(lcp_secoc_t *s, uint16_t data_id, const lcp_secoc_held_t *held, unsigned n, uint64_t fv,
                  uint8_t mac[16])
{
    uint8_t b[10];
    int r = mbedtls_cipher_cmac_reset(&s->cmac);
    be16(b, data_id);
    r |= mbedtls_cipher_cmac_update(&s->cmac, b, 2);
    for (unsigned i = 0; i < n && r == 0; ++i) {
        be16(b, held[i].id);
        memcpy(b + 2, held[i].data, 8);
        r |= mbedtls_cipher_cmac_update(&s->cmac, b, 10);
    }
    be64(b, fv);
    r |= mbedtls_cipher_cmac_update(&s->cmac, b, 8);
    r |= mbedtls_cipher_cmac_finish(&s->cmac, mac);
    return r == 0 ? 0 : -1;
}

int lcp_secoc_cmac(lcp_secoc_t *s, const uint8_t *msg, size_t len, uint8_t mac[16])
{
    if (!s->required) {
        return -1;
    }
    int r = mbedtls_cipher_cmac_reset(&s->cmac);
    r |= mbedtls_cipher_cmac_update(&s->cmac, msg, len);
    r |= mbedtls_cipher_cmac_finish(&s->cmac, mac);
    return r == 0 ? 0 : -1;
}

/* Equal without an early exit (the time taken does not tell how many bytes matched). */
static int same(const uint8_t *a, const uint8_t *b, unsigned n)
{
    unsigned d = 0;
    for (unsigned i = 0; i < n; ++i) {
        d |= (unsigned)(a[i] ^ b[i]);
    }
    return d == 0u;
}

/* The cycle of group g ends without a good authenticator: drop it, its group is invalid. */
static void fail_cycle(lcp_secoc_t *s, lcp_rx_t *rx, unsigned g)
{
    lcp_secoc_group_state_t *G = &s->g[g];
    s->frames_dropped += G->n_held; /* the frames past an overflow were counted as they came */
    s->cycles_rejected++;
    G->n_held = 0;
    G->tries = 0;
    G->overflow = 0;
    lcp_rx_auth_fail(rx, k_groups[g].rx_mask);
}

static void hold(lcp_secoc_t *s, lcp_rx_t *rx, unsigned g, uint32_t id, const uint8_t *data)
{
    lcp_secoc_group_state_t *G = &s->g[g];
    int ends = G->n_held > 0u && id == LCP_DBC_OBJ_HEADER_FRAME_ID; /* a header starts a new list */
    for (unsigned i = 0; i < G->n_held && !ends; ++i) {
        ends = G->held[i].id == id; /* a second frame of an id: the held cycle had no authenticator */
    }
    if (ends) {
        fail_cycle(s, rx, g);
    }
    if (G->n_held >= LCP_SECOC_MAX_HELD) {
        G->overflow = 1;
        s->frames_dropped++;
        return;
    }
    G->held[G->n_held].id = (uint16_t)id;
    memcpy(G->held[G->n_held].data, data, 8);
    G->n_held++;
}

/* One more wrong authenticator for the held cycle of g. */
static lcp_rx_result_t wrong(lcp_secoc_t *s, lcp_rx_t *rx, unsigned g)
{
    if (++s->g[g].tries >= LCP_SECOC_MAX_TRIES) {
        fail_cycle(s, rx, g);
    }
    return LCP_RX_AUTH_REJECTED;
}

/* The full freshness from its low 16 bits: the next value after last with those bits. */
static uint64_t rebuild(uint64_t last, unsigned low16)
{
    uint64_t fv = (last & ~(uint64_t)0xFFFFu) | (uint64_t)low16;
    return fv <= last ? fv + 0x10000u : fv;
}

static lcp_rx_result_t authenticate(lcp_secoc_t *s, lcp_rx_t *rx, unsigned g, const uint8_t *data, uint64_t now_us)
{
    lcp_secoc_group_state_t *G = &s->g[g];
    if (G->n_held == 0u) {
        s->unexpected++; /* nothing to authenticate: no cycle to drop either */
        return LCP_RX_AUTH_REJECTED;
    }
    if (G->overflow) {
        fail_cycle(s, rx, g);
        return LCP_RX_AUTH_REJECTED;
    }
    if (!G->have_fv) {
        s->stale++; /* no freshness yet: waiting for SECOC_SYNC */
        return wrong(s, rx, g);
    }
    uint64_t fv = rebuild(G->last_fv, (unsigned)data[0] | ((unsigned)data[1] << 8));
    if (fv - G->last_fv > LCP_SECOC_WINDOW) {
        s->stale++;
        return wrong(s, rx, g);
    }
    uint8_t mac[16];
    if (mac_of(s, k_groups[g].data_id, G->held, G->n_held, fv, mac) != 0 ||
        !same(mac, data + 2, LCP_SECOC_MAC_BYTES)) {
        s->bad_mac++;
        return wrong(s, rx, g);
    }
    G->last_fv = fv;
    s->cycles_ok++;
    unsigned n = G->n_held;
    G->n_held = 0;
    G->tries = 0;
    for (unsigned i = 0; i < n; ++i) {
        (void)lcp_rx_frame(rx, G->held[i].id, 8, G->held[i].data, now_us);
    }
    return LCP_RX_ACCEPTED;
}

static lcp_rx_result_t freshness_sync(lcp_secoc_t *s, const uint8_t *data)
{
    uint16_t trip = (uint16_t)(data[0] | (data[1] << 8));
    unsigned hi = (unsigned)data[2] | ((unsigned)data[3] << 8);
    if (trip == 0u || trip < s->min_trip || (s->have_trip && trip < s->trip)) {
        s->syncs_rejected++; /* an earlier trip (or none): a replay */
        return LCP_RX_AUTH_REJECTED;
    }
    uint64_t fv = ((uint64_t)trip << LCP_SECOC_COUNTER_BITS) | ((uint64_t)hi << 8);
    uint8_t mac[16];
    if (mac_of(s, LCP_DBC_SECOC_SYNC_SECOC_DATA_ID, NULL, 0, fv, mac) != 0 ||
        !same(mac, data + 4, LCP_SECOC_SYNC_MAC_BYTES)) {
        s->syncs_rejected++;
        return LCP_RX_AUTH_REJECTED;
    }
    s->syncs++;
    s->trip = trip;
    s->have_trip = 1;
    for (unsigned g = 0; g < LCP_SECOC_GROUPS; ++g) {
        lcp_secoc_group_state_t *G = &s->g[g];
        if (!G->have_fv || G->last_fv < fv - 1u) { /* only ever forward */
            G->last_fv = fv - 1u;
            G->have_fv = 1;
        }
    }
    return LCP_RX_ACCEPTED;
}

lcp_rx_result_t lcp_secoc_frame(lcp_secoc_t *s, lcp_rx_t *rx, uint32_t id, uint8_t dlc, const uint8_t *data,
                                uint64_t now_us)
{
    if (!s->required) {
        return lcp_rx_frame(rx, id, dlc, data, now_us);
    }
    int ga = auth_group(id);
    if (ga >= 0 || id == LCP_DBC_SECOC_SYNC_FRAME_ID) {
        if (dlc != 8u) {
            rx->malformed++;
            return LCP_RX_MALFORMED;
        }
        return ga >= 0 ? authenticate(s, rx, (unsigned)ga, data, now_us) : freshness_sync(s, data);
    }
    lcp_secoc_group_t gi = input_group(id);
    if (gi != LCP_SECOC_GROUPS && dlc == 8u) {
        hold(s, rx, (unsigned)gi, id, data);
        return LCP_RX_ACCEPTED;
    }
    if (id == LCP_DBC_SIM_SYNC_FRAME_ID) {
        /* The tick's inputs are complete: a cycle still held had no good authenticator. */
        for (unsigned g = 0; g < LCP_SECOC_GROUPS; ++g) {
            if (s->g[g].n_held > 0u || s->g[g].overflow) {
                fail_cycle(s, rx, g);
            }
        }
    }
    return lcp_rx_frame(rx, id, dlc, data, now_us);
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

int lcp_secoc_load_key(const char *path, uint8_t key[LCP_SECOC_KEY_BYTES], char *msg, size_t msg_len)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(msg, msg_len, "secoc.key_file %s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(msg, msg_len, "secoc.key_file %s: not a regular file", path);
        (void)close(fd);
        return -1;
    }
    if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0u) {
        snprintf(msg, msg_len, "secoc.key_file %s: mode %04o gives group or others access; chmod 600 it", path,
                 (unsigned)(st.st_mode & 07777u));
        (void)close(fd);
        return -1;
    }
    char buf[40];
    ssize_t n = read(fd, buf, sizeof buf);
    (void)close(fd);
    size_t len = n > 0 ? (size_t)n : 0u;
    if (len > 32u && buf[len - 1u] == '\n') {
        --len;
        if (len > 32u && buf[len - 1u] == '\r') {
            --len;
        }
    }
    int ok = n > 0 && len == 32u;
    for (unsigned i = 0; ok && i < LCP_SECOC_KEY_BYTES; ++i) {
        int h = hex_digit(buf[2u * i]);
        int l = hex_digit(buf[2u * i + 1u]);
        ok = h >= 0 && l >= 0;
        key[i] = ok ? (uint8_t)(((unsigned)h << 4) | (unsigned)l) : 0u;
    }
    mbedtls_platform_zeroize(buf, sizeof buf);
    if (!ok) {
        mbedtls_platform_zeroize(key, LCP_SECOC_KEY_BYTES);
        snprintf(msg, msg_len, "secoc.key_file %s: must hold one line of 32 hex digits (a 128-bit key)", path);
        return -1;
    }
    return 0;
}
