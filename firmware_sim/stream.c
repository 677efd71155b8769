/* SPDX-License-Identifier: Apache-2.0 */
/* candump -l line format: "(1436509053.850870) vcan0 123#DEADBEEF". */
#include <ctype.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "transport.h"

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

int lcp_stream_parse(const char *line, lcp_frame_t *f, uint64_t *t_us, char *iface, size_t iface_len)
{
    memset(f, 0, sizeof *f);
    const char *p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p++ != '(') return -1;
    char *end;
    if (!isdigit((unsigned char)*p)) return -1; /* strtoull would take a sign or spaces */
    unsigned long long sec = strtoull(p, &end, 10);
    /* Saturated (ERANGE) or beyond what microseconds in 64 bits hold: malformed. */
    if (end == p || *end != '.' || sec > LCP_STREAM_MAX_SEC) return -1;
    p = end + 1;
    const char *frac = p;
    if (!isdigit((unsigned char)*p)) return -1;
    unsigned long long usec = strtoull(p, &end, 10);
    if (end - frac != 6 || *end != ')') return -1;
    *t_us = (uint64_t)sec * 1000000u + (uint64_t)usec;
    p = end + 1;
    while (*p == ' ') ++p;
    size_t k = 0;
    while (*p != '\0' && *p != ' ' && k + 1 < iface_len) iface[k++] = *p++;
    iface[k] = '\0';
    if (*p != ' ') return -1;
    while (*p == ' ') ++p;
    const char *idstart = p;
    unsigned long id = strtoul(p, &end, 16);
    if (end == p || *end != '#') return -1;
    size_t idlen = (size_t)(end - idstart);
    if (idlen == 8) {
        f->flags |= LCP_FRAME_EFF;
        if (id & 0x20000000ul) f->flags |= LCP_FRAME_ERR;
        id &= 0x1FFFFFFFul;
    } else if (idlen != 3 || id > 0x7FFul) {
        return -1;
    }
    f->id = (uint32_t)id;
    p = end + 1;
    size_t max = 8;
    if (*p == '#') { /* CAN FD: ##<flags nibble><data> */
        f->flags |= LCP_FRAME_FD;
        ++p;
        if (hexval(*p) < 0) return -1;
        ++p;
        max = 64;
    } else if (*p == 'R' || *p == 'r') {
        f->flags |= LCP_FRAME_RTR;
        return 0;
    }
    size_t n = 0;
    while (isxdigit((unsigned char)p[0])) {
        if (!isxdigit((unsigned char)p[1]) || n >= max) return -1;
        f->data[n++] = (uint8_t)(hexval(p[0]) * 16 + hexval(p[1]));
        p += 2;
        if (*p == '.') ++p; /* candump's optional byte separators */
    }
    while (*p == ' ' || *p == '\t') ++p;
    /* Optional direction flag of candump -x / python-can: R (received) or T (sent). */
    if ((*p == 'R' || *p == 'T') && (p[1] == '\0' || p[1] == '\n' || p[1] == '\r' || p[1] == ' ')) ++p;
    while (*p == ' ' || *p == '\r' || *p == '\n' || *p == '\t') ++p;
    if (*p != '\0') return -1;
    f->dlc = (uint8_t)n;
    return 0;
}

int lcp_stream_format(char *buf, size_t n, uint64_t t_us, const char *iface, const lcp_frame_t *f)
{
    int k = snprintf(buf, n, "(%010" PRIu64 ".%06" PRIu64 ") %s %03" PRIX32 "#", t_us / 1000000u, t_us % 1000000u,
                     iface, f->id);
    for (unsigned i = 0; i < f->dlc && k > 0 && (size_t)k + 3 < n; ++i) {
        k += snprintf(buf + k, n - (size_t)k, "%02X", f->data[i]);
    }
    if (k > 0 && (size_t)k + 2 < n) {
        buf[k++] = '\n';
        buf[k] = '\0';
    }
    return k;
}

/* ---- binary records ---- */

static void put_le(uint8_t *p, uint64_t v, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        const unsigned shift = 8u * i;
        p[i] = (uint8_t)(v >> shift);
    }
}

static uint64_t get_le(const uint8_t *p, unsigned n)
{
    uint64_t v = 0;
    for (unsigned i = 0; i < n; ++i) {
        const unsigned shift = 8u * i;
        v |= (uint64_t)p[i] << shift;
    }
    return v;
}

void lcp_bin_header(uint8_t *h)
{
    memcpy(h, LCP_BIN_MAGIC, 4);
    put_le(h + 4, LCP_BIN_VERSION, 2);
    put_le(h + 6, LCP_BIN_RECORD_BYTES, 2);
}

int lcp_bin_check_header(const uint8_t *h)
{
    return memcmp(h, LCP_BIN_MAGIC, 4) == 0 && get_le(h + 4, 2) == LCP_BIN_VERSION &&
                   get_le(h + 6, 2) == LCP_BIN_RECORD_BYTES
               ? 0
               : -1;
}

int lcp_bin_decode(const uint8_t *rec, lcp_frame_t *f, uint64_t *t_us)
{
    memset(f, 0, sizeof *f);
    *t_us = get_le(rec, 8);
    uint32_t id = (uint32_t)get_le(rec + 8, 4);
    uint8_t dlc = rec[12], flags = rec[13];
    const unsigned known = LCP_FRAME_EFF | LCP_FRAME_RTR | LCP_FRAME_ERR;
    if (dlc > 8u || (flags & ~known) != 0u || rec[14] != 0u || rec[15] != 0u) return -1;
    if (id > ((flags & LCP_FRAME_EFF) ? 0x1FFFFFFFu : 0x7FFu)) return -1;
    f->id = id;
    f->dlc = dlc;
    f->flags = flags;
    memcpy(f->data, rec + 16, dlc);
    return 0;
}

void lcp_bin_encode(uint8_t *rec, uint64_t t_us, const lcp_frame_t *f)
{
    memset(rec, 0, LCP_BIN_RECORD_BYTES);
    uint8_t dlc = f->dlc > 8u ? 8u : f->dlc;
    put_le(rec, t_us, 8);
    put_le(rec + 8, f->id, 4);
    rec[12] = dlc;
    rec[13] = (uint8_t)(f->flags & (LCP_FRAME_EFF | LCP_FRAME_RTR | LCP_FRAME_ERR));
    memcpy(rec + 16, f->data, dlc);
}
