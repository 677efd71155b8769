/* SPDX-License-Identifier: Apache-2.0 */
/* Recorded planner inputs: see input_record.h and docs/recorded-inputs.md. Plain C11 with
 * stdio only, so the bare-metal bench (semihosting) reads recordings with the same code. */
#include "input_record.h"

#include <string.h>

void lcp_inrec_header(lcp_inrec_header_t *h)
{
    memset(h, 0, sizeof *h);
    memcpy(h->magic, LCP_INREC_MAGIC, 8u);
    h->version = LCP_INREC_VERSION;
    h->header_bytes = LCP_INREC_HEADER_BYTES;
    h->real_bytes = (uint32_t)sizeof(lcp_real_t);
    h->max_objects = (uint32_t)LCP_MAX_OBJECTS;
    h->config_bytes = (uint32_t)sizeof(lcp_config_t);
    h->inputs_bytes = (uint32_t)sizeof(lcp_inputs_t);
}

int lcp_inrec_check(const lcp_inrec_header_t *h, char *msg, size_t msg_len)
{
    lcp_inrec_header_t want;
    lcp_inrec_header(&want);
    if (memcmp(h->magic, want.magic, 8u) != 0) {
        snprintf(msg, msg_len, "not a recording of planner inputs (no LCPINREC magic)");
    } else if (h->version != want.version || h->header_bytes != want.header_bytes) {
        snprintf(msg, msg_len, "recording version %u, this build reads version %u", (unsigned)h->version,
                 (unsigned)want.version);
    } else if (h->real_bytes != want.real_bytes || h->max_objects != want.max_objects) {
        snprintf(msg, msg_len, "recorded with %u-byte reals and %u objects, this build has %u-byte reals and %u",
                 (unsigned)h->real_bytes, (unsigned)h->max_objects, (unsigned)want.real_bytes,
                 (unsigned)want.max_objects);
    } else if (h->config_bytes != want.config_bytes || h->inputs_bytes != want.inputs_bytes) {
        snprintf(msg, msg_len, "recorded structs of %u/%u bytes (config/inputs), this build's are %u/%u",
                 (unsigned)h->config_bytes, (unsigned)h->inputs_bytes, (unsigned)want.config_bytes,
                 (unsigned)want.inputs_bytes);
    } else {
        return 0;
    }
    return -1;
}

int lcp_inrec_begin(FILE *f, const lcp_config_t *cfg)
{
    lcp_inrec_header_t h;
    lcp_inrec_header(&h);
    if (fwrite(&h, sizeof h, 1u, f) != 1u || fwrite(cfg, sizeof *cfg, 1u, f) != 1u) {
        return -1;
    }
    return 0;
}

int lcp_inrec_write(FILE *f, uint64_t now_us, const lcp_inputs_t *in)
{
    return fwrite(&now_us, sizeof now_us, 1u, f) == 1u && fwrite(in, sizeof *in, 1u, f) == 1u ? 0 : -1;
}
