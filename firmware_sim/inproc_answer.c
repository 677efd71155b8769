/* SPDX-License-Identifier: Apache-2.0 */
/* The in-process ECU's answer decoded where it is sent: the frames of the messages a
 * co-simulation reads become physical values here, as lcptools.fastcodec's unpackers
 * decode them (raw = the bits at start, sign-extended when signed; value = raw * scale +
 * offset for a linear signal, raw otherwise), and every E2E-protected frame's CRC is
 * checked. The caller then reads a tick's values without a frame record or a decoding
 * call per frame (lcp_inproc_answer, inproc.h). */
#include <string.h>

#include "inproc.h"
#include "inproc_answer.h"

typedef struct {
    int used;
    uint32_t frame_id;
    int data_id; /* E2E data id, -1: unprotected */
    unsigned nsig;
    uint8_t start[LCP_INPROC_ANSWER_SIGNALS];
    uint8_t length[LCP_INPROC_ANSWER_SIGNALS];
    uint8_t is_signed[LCP_INPROC_ANSWER_SIGNALS];
    uint8_t linear[LCP_INPROC_ANSWER_SIGNALS];
    double scale[LCP_INPROC_ANSWER_SIGNALS];
    double offset[LCP_INPROC_ANSWER_SIGNALS];
} answer_layout_t;

static answer_layout_t s_ans_lay[LCP_INPROC_ANSWER_LAYOUTS];
static unsigned s_ans_nlay;
static double s_ans_vals[LCP_INPROC_ANSWER_LAYOUTS][LCP_INPROC_ANSWER_SIGNALS];
static uint32_t s_ans_seen; /* bit i: layout i's frame was sent since the last lcp_inproc_answer */
static uint32_t s_ans_bad;  /* bit i: ... and one of them failed its CRC check */

#if LCP_INPROC_ANSWER_LAYOUTS > 32
#error "LCP_INPROC_ANSWER_LAYOUTS: the seen and bad masks are 32-bit"
#endif

void lcp_inproc_answer_reset(void)
{
    memset(s_ans_lay, 0, sizeof s_ans_lay);
    memset(s_ans_vals, 0, sizeof s_ans_vals);
    s_ans_nlay = 0;
    s_ans_seen = 0;
    s_ans_bad = 0;
}

int lcp_inproc_answer_layout(unsigned idx, uint32_t frame_id, int data_id, unsigned nsig, const uint8_t *start,
                             const uint8_t *length, const uint8_t *is_signed, const uint8_t *linear,
                             const double *scale, const double *offset)
{
    if (idx >= LCP_INPROC_ANSWER_LAYOUTS || nsig > LCP_INPROC_ANSWER_SIGNALS || data_id > 0xFFFF) {
        return -1;
    }
    for (unsigned k = 0; k < s_ans_nlay; ++k) {
        if (k != idx && s_ans_lay[k].used && s_ans_lay[k].frame_id == frame_id) {
            return -1; /* one layout per frame id */
        }
    }
    answer_layout_t *l = &s_ans_lay[idx];
    memset(l, 0, sizeof *l);
    l->frame_id = frame_id;
    l->data_id = data_id;
    for (unsigned i = 0; i < nsig; ++i) {
        /* at most 53 bits: every raw value is exact as a double */
        if (length[i] == 0u || length[i] > 53u || start[i] + length[i] > 64u) {
            memset(l, 0, sizeof *l);
            return -1;
        }
        l->start[i] = start[i];
        l->length[i] = length[i];
        l->is_signed[i] = is_signed[i];
        l->linear[i] = linear[i];
        l->scale[i] = scale[i];
        l->offset[i] = offset[i];
    }
    l->nsig = nsig;
    l->used = 1;
    if (idx >= s_ans_nlay) {
        s_ans_nlay = idx + 1u;
    }
    return 0;
}

/* lcptools.dbc.check: CRC-8 over the data id (low byte, high byte) and bytes 1..7, in byte 0. */
static int crc_ok(unsigned did, const uint8_t data[8], const uint8_t crc8[256])
{
    uint8_t x = crc8[crc8[0xFFu ^ (did & 0xFFu)] ^ (did >> 8)];
    for (unsigned k = 1; k < 8u; ++k) {
        x = crc8[x ^ data[k]];
    }
    uint8_t crc = (uint8_t)(x ^ 0xFFu);
    return crc == data[0];
}

void lcp_inproc_answer_frame(uint32_t id, const uint8_t data[8], const uint8_t crc8[256])
{
    for (unsigned k = 0; k < s_ans_nlay; ++k) {
        const answer_layout_t *l = &s_ans_lay[k];
        if (!l->used || l->frame_id != id) {
            continue;
        }
        s_ans_seen |= 1u << k;
        if (l->data_id >= 0 && !crc_ok((unsigned)l->data_id, data, crc8)) {
            s_ans_bad |= 1u << k;
            return;
        }
        uint64_t w = 0;
        for (unsigned b = 0; b < 8u; ++b) {
            unsigned shift = 8u * b;
            w |= (uint64_t)data[b] << shift;
        }
        for (unsigned i = 0; i < l->nsig; ++i) {
            uint64_t mask = ((uint64_t)1 << l->length[i]) - 1u;
            uint64_t u = (w >> l->start[i]) & mask;
            int64_t raw = (int64_t)u;
            if (l->is_signed[i] != 0u && (u >> (l->length[i] - 1u)) != 0u) {
                raw = -(int64_t)(((uint64_t)1 << l->length[i]) - u); /* u - 2^length, two's complement */
            }
            double r = (double)raw;
            s_ans_vals[k][i] = l->linear[i] != 0u ? r * l->scale[i] + l->offset[i] : r;
        }
        return;
    }
}

long lcp_inproc_answer(double *vals, size_t nvals, uint32_t *bad)
{
    size_t at = 0;
    for (unsigned k = 0; k < s_ans_nlay && at < nvals; ++k) {
        for (unsigned i = 0; i < s_ans_lay[k].nsig && at < nvals; ++i) {
            vals[at++] = s_ans_vals[k][i];
        }
    }
    uint32_t seen = s_ans_seen;
    *bad = s_ans_bad;
    s_ans_seen = 0;
    s_ans_bad = 0;
    return (long)seen;
}
