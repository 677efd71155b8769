/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the planner with adversarial inputs. The bytes are a sequence of
 * ticks: a time step and every input field as raw bytes (NaN, Inf, huge, negative, bad
 * enums, duplicate ids, too many objects). Every output must be finite and enveloped. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_check.h"

static lcp_planner_t g_planner;

typedef struct {
    const uint8_t *p;
    size_t n;
} cursor_t;

static int take(cursor_t *c, void *dst, size_t k)
{
    if (c->n < k) {
        return 0;
    }
    memcpy(dst, c->p, k);
    c->p += k;
    c->n -= k;
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    if (lcp_planner_init(&g_planner, &cfg) != LCP_OK) {
        abort();
    }
    cursor_t c = {data, size};
    uint64_t now = 1000000u;
    uint64_t last = 0;
    double a_prev = NAN;
    lcp_inputs_t in;
    lcp_outputs_t out;
    for (unsigned tick = 0; tick < 400u; ++tick) {
        int16_t step;
        uint8_t n_obj;
        memset(&in, 0, sizeof in);
        if (!take(&c, &step, sizeof step) || !take(&c, &in.host, sizeof in.host) ||
            !take(&c, &in.request, sizeof in.request) || !take(&c, &in.valid, 1) || !take(&c, &n_obj, 1)) {
            break;
        }
        in.object_count = n_obj;
        for (unsigned i = 0; i < n_obj && i < LCP_MAX_OBJECTS; ++i) {
            if (!take(&c, &in.objects[i], sizeof in.objects[i])) {
                break;
            }
        }
        /* mostly forward by about a tick, sometimes backwards or a jump */
        now = step < 0 ? now - (uint64_t)(-(int32_t)step) : now + (uint64_t)step * 10u;
        (void)lcp_planner_tick(&g_planner, now, &in, &out);
        FUZZ_REQUIRE(isfinite(out.accel_mps2) && isfinite(out.curvature_1pm) && isfinite(out.steer_angle_rad),
                     "outputs finite");
        FUZZ_REQUIRE(out.accel_mps2 >= -cfg.decel_max_mps2 && out.accel_mps2 <= cfg.a_max_mps2, "accel envelope");
        FUZZ_REQUIRE(fabs(out.curvature_1pm) <= cfg.a_lat_max_mps2 / 25.0 + 1e-12, "curvature envelope");
        double dt = (last != 0u && now > last && now - last <= LCP_MAX_TICK_GAP_US) ? (double)(now - last) * 1e-6
                                                                                    : cfg.tick_s;
        if (!isnan(a_prev)) {
            FUZZ_REQUIRE(fabs(out.accel_mps2 - a_prev) <= cfg.jerk_max_mps3 * dt + 1e-9, "jerk envelope");
        }
        FUZZ_REQUIRE(out.segment < LCP_SEG_COUNT_ && out.reason < LCP_REASON_COUNT_, "enums in range");
        for (unsigned i = 0; i < LCP_PREVIEW_POINTS; ++i) {
            FUZZ_REQUIRE(isfinite(out.preview[i].s_m) && isfinite(out.preview[i].d_m), "preview finite");
        }
        a_prev = out.accel_mps2;
        last = now;
    }
    return 0;
}
