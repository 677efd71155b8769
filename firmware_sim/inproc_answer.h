/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file inproc_answer.h
 * @brief inproc.c's side of the decoded answer (inproc_answer.c): each frame the
 *        in-process ECU sends is offered to it. Internal to liblcp_ecu_inproc.so.
 */
#ifndef LCP_INPROC_ANSWER_H
#define LCP_INPROC_ANSWER_H

#include <stdint.h>

/**
 * A frame the ECU sent: decoded into its answer layout's values when one is defined for
 * its id, its E2E CRC checked with crc8 (the table lcp_inproc_pack_crc set).
 * Cost: O(signals of the layout) after a scan of the defined layouts; no allocation.
 */
void lcp_inproc_answer_frame(uint32_t id, const uint8_t data[8], const uint8_t crc8[256]);

#endif
