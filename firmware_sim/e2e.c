/* SPDX-License-Identifier: Apache-2.0 */
/* CRC-8 SAE J1850 and the alive-counter check. */
#include "e2e.h"

uint8_t lcp_e2e_crc8_j1850(const uint8_t *data, size_t n)
{
    uint8_t crc = 0xFFu;
    for (size_t i = 0; i < n; ++i) {
        crc = (uint8_t)(crc ^ data[i]);
        for (unsigned b = 0; b < 8u; ++b) {
            unsigned c2 = (unsigned)crc << 1;
            crc = (uint8_t)((crc & 0x80u) ? (c2 ^ 0x1Du) : c2);
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

uint8_t lcp_e2e_frame_crc(uint16_t data_id, const uint8_t frame[8])
{
    uint8_t buf[9];
    buf[0] = (uint8_t)(data_id & 0xFFu);
    buf[1] = (uint8_t)(data_id >> 8);
    for (unsigned i = 1; i < 8u; ++i) {
        buf[i + 1u] = frame[i];
    }
    return lcp_e2e_crc8_j1850(buf, sizeof buf);
}

void lcp_e2e_protect(uint16_t data_id, uint8_t counter, uint8_t frame[8])
{
    frame[1] = (uint8_t)((frame[1] & 0xF0u) | (counter & 0x0Fu));
    frame[0] = lcp_e2e_frame_crc(data_id, frame);
}

lcp_e2e_status_t lcp_e2e_check(lcp_e2e_rx_t *st, uint16_t data_id, const uint8_t frame[8])
{
    if (lcp_e2e_frame_crc(data_id, frame) != frame[0]) {
        return LCP_E2E_BAD_CRC;
    }
    uint8_t c = (uint8_t)(frame[1] & 0x0Fu);
    lcp_e2e_status_t s = LCP_E2E_OK;
    if (st->have_counter) {
        uint8_t delta = (uint8_t)((c - st->last_counter) & 0x0Fu);
        if (delta == 0u) {
            s = LCP_E2E_REPEATED;
        } else if (delta != 1u) {
            s = LCP_E2E_SKIPPED;
        }
    }
    st->have_counter = 1;
    st->last_counter = c;
    return s;
}
