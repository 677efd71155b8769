/* SPDX-License-Identifier: Apache-2.0 */
/* Output checks shared by the fuzz targets: every output frame decodes with the DBC's
 * generated codec, carries a valid E2E CRC, and lies inside the planner's envelope. A
 * violation aborts (libFuzzer records the input as a crash). */
#ifndef LCP_FUZZ_CHECK_H
#define LCP_FUZZ_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "e2e.h"
#include "lcp/lcp.h"
#include "lcp_dbc.h"
#include "lcp_dbcchk.h"
#include "lcp_dbc_meta.h"
#include "tx.h"

#define FUZZ_REQUIRE(cond, what)                                                    \
    do {                                                                            \
        if (!(cond)) {                                                              \
            fprintf(stderr, "fuzz check failed: %s (%s:%d)\n", what, __FILE__, __LINE__); \
            abort();                                                                \
        }                                                                           \
    } while (0)

/* One tick's frames from lcp_ecu_tick / lcp_tx_build. a_prev: the last command's
 * acceleration (NAN before the first); dt_s: the tick. */
static inline void fuzz_check_frames(const lcp_tx_frame_t *out, unsigned n, const lcp_config_t *cfg, double dt_s,
                                     double *a_prev)
{
    FUZZ_REQUIRE(n >= 3u && n <= LCP_TX_MAX_FRAMES, "frame count");
    for (unsigned i = 0; i < n; ++i) {
        const uint8_t *d = out[i].data;
        switch (out[i].id) {
        case LCP_DBC_LCP_COMMAND_FRAME_ID: {
            struct lcp_dbcchk_lcp_command_t m;
            FUZZ_REQUIRE(lcp_dbcchk_lcp_command_unpack(&m, d, 8) == 0, "COMMAND decodes");
            FUZZ_REQUIRE(lcp_e2e_frame_crc(LCP_DBC_LCP_COMMAND_E2E_DATA_ID, d) == d[0], "COMMAND CRC");
            double a = lcp_dbcchk_lcp_command_target_accel_decode(m.target_accel);
            double k = lcp_dbcchk_lcp_command_target_curvature_decode(m.target_curvature);
            FUZZ_REQUIRE(isfinite(a) && a >= -cfg->decel_max_mps2 - 1e-9 && a <= cfg->a_max_mps2 + 1e-9, "accel envelope");
            FUZZ_REQUIRE(isfinite(k) && fabs(k) <= cfg->a_lat_max_mps2 / 25.0 + 1e-6, "curvature envelope");
            if (!isnan(*a_prev)) {
                FUZZ_REQUIRE(fabs(a - *a_prev) <= cfg->jerk_max_mps3 * dt_s + 1e-9, "jerk on the bus");
            }
            *a_prev = a;
            break;
        }
        case LCP_DBC_LCP_STATUS_FRAME_ID: {
            struct lcp_dbcchk_lcp_status_t m;
            FUZZ_REQUIRE(lcp_dbcchk_lcp_status_unpack(&m, d, 8) == 0, "STATUS decodes");
            FUZZ_REQUIRE(lcp_e2e_frame_crc(LCP_DBC_LCP_STATUS_E2E_DATA_ID, d) == d[0], "STATUS CRC");
            FUZZ_REQUIRE(m.segment < LCP_SEG_COUNT_ && m.behaviour < LCP_BEH_COUNT_ && m.reason < LCP_REASON_COUNT_ &&
                             m.category < LCP_CAT_COUNT_ && m.side < LCP_SIDE_COUNT_ && m.gap < LCP_GAP_COUNT_,
                         "STATUS enums in range");
            break;
        }
        default:
            break;
        }
    }
}

#endif
