/* SPDX-License-Identifier: Apache-2.0 */
/* Input validation: everything the planner reads is checked before use. */
#include "planner_state.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

/* Physical ranges of the inputs (the same as the comments of lcp_types.h; the DBC's
 * signal ranges lie inside them, checked by test_ecu). One row per field, in the order
 * the first error is reported. */
#define HOST(field, lo, hi) {offsetof(lcp_host_t, field), #field, (lo), (hi)}
static const lcp_input_range_t k_motion[] = {
    HOST(speed_mps, LCP_R(0.0), LCP_R(70.0)), HOST(accel_mps2, -LCP_R(15.0), LCP_R(15.0)), HOST(yaw_rate_radps, -LCP_R(2.0), LCP_R(2.0)),
    HOST(steer_angle_rad, -LCP_R(1.0), LCP_R(1.0)),
};
/* lat_offset_m is checked against the lane width after these. */
static const lcp_input_range_t k_lane[] = {
    HOST(lane_width_m, LCP_R(2.5), LCP_R(5.5)), HOST(heading_err_rad, -LCP_R(0.5), LCP_R(0.5)), HOST(curvature_1pm, -LCP_R(0.02), LCP_R(0.02)),
};
#undef HOST
#define OBJ(field, lo, hi) {offsetof(lcp_object_t, field), #field, (lo), (hi)}
static const lcp_input_range_t k_object[] = {
    OBJ(rel_s_m, -LCP_R(250.0), LCP_R(250.0)), OBJ(rel_d_m, -LCP_R(20.0), LCP_R(20.0)), OBJ(rel_vs_mps, -LCP_R(70.0), LCP_R(70.0)),
    OBJ(rel_vd_mps, -LCP_R(10.0), LCP_R(10.0)), OBJ(accel_mps2, -LCP_R(15.0), LCP_R(15.0)), OBJ(length_m, LCP_R(0.5), LCP_R(30.0)),
    OBJ(width_m, LCP_R(0.3), LCP_R(4.0)), OBJ(heading_rad, -LCP_R(2.0), LCP_R(2.0)),
};
#undef OBJ
#define LANE_COUNT_MAX 8u
#define END_DIST_MAX_M LCP_R(5000.0)
#define END_TIME_MAX_S LCP_R(600.0)

static int in_range(lcp_real_t x, lcp_real_t lo, lcp_real_t hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

static lcp_err_t value_error(lcp_real_t x)
{
    return isfinite(x) ? LCP_ERR_RANGE : LCP_ERR_NOT_FINITE;
}

/* The error of the first field of `rec` outside its row of `t`, LCP_OK if none. */
static lcp_err_t check_rows(const void *rec, const lcp_input_range_t *t, unsigned n)
{
    for (unsigned k = 0; k < n; ++k) {
        lcp_real_t v = *(const lcp_real_t *)(const void *)((const char *)rec + t[k].offset);
        if (!in_range(v, t[k].lo, t[k].hi)) {
            return value_error(v);
        }
    }
    return LCP_OK;
}

#define ROWS(t) (unsigned)(sizeof(t) / sizeof((t)[0]))

const lcp_input_range_t *lcp_input_ranges(lcp_input_group_t group, unsigned *count)
{
    switch (group) {
    case LCP_INPUT_MOTION:
        *count = ROWS(k_motion);
        return k_motion;
    case LCP_INPUT_LANE:
        *count = ROWS(k_lane);
        return k_lane;
    default:
        *count = ROWS(k_object);
        return k_object;
    }
}

static void note(lcp_err_t *first, lcp_err_t e)
{
    if (*first == LCP_OK) {
        *first = e;
    }
}

static int object_ok(const lcp_object_t *o, lcp_err_t *err)
{
    *err = check_rows(o, k_object, ROWS(k_object));
    if (*err != LCP_OK) {
        return 0;
    }
    if ((unsigned)o->behaviour >= (unsigned)LCP_OBJ_COUNT_) {
        *err = LCP_ERR_RANGE;
        return 0;
    }
    return 1;
}

/* The objects of in that pass their checks, each id once, into out (at most
 * LCP_MAX_OBJECTS); the others counted in *dropped, the first error noted in *first. */
static void sanitize_objects(const lcp_inputs_t *in, lcp_inputs_t *out, uint32_t *dropped, lcp_err_t *first)
{
    unsigned n = in->object_count;
    if (n > LCP_MAX_OBJECTS) {
        note(first, LCP_ERR_TOO_MANY_OBJECTS);
        *dropped += n - LCP_MAX_OBJECTS;
        n = LCP_MAX_OBJECTS;
    }
    unsigned kept = 0;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_object_t *o = &in->objects[i];
        lcp_err_t e = LCP_OK;
        if (!object_ok(o, &e)) {
            note(first, e);
            (*dropped)++;
            continue;
        }
        int dup = 0;
        for (unsigned j = 0; j < kept; ++j) {
            if (out->objects[j].id == o->id) {
                dup = 1;
                break;
            }
        }
        if (dup) {
            note(first, LCP_ERR_DUPLICATE_ID);
            (*dropped)++;
            continue;
        }
        out->objects[kept++] = *o;
    }
    out->object_count = (uint8_t)kept;
}

lcp_err_t lcp_inputs_sanitize(const lcp_inputs_t *in, lcp_inputs_t *out, uint32_t *dropped, uint8_t *bad)
{
    lcp_err_t first = LCP_OK;
    *bad = 0;
    *out = *in;
    out->valid = (uint8_t)(in->valid & LCP_VALID_ALL);
    const lcp_host_t *h = &in->host;

    lcp_err_t e = check_rows(h, k_motion, ROWS(k_motion));
    if (e != LCP_OK) {
        note(&first, e);
        *bad = (uint8_t)(*bad | LCP_VALID_HOST);
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_HOST);
        out->host.speed_mps = LCP_R(0.0);
        out->host.accel_mps2 = LCP_R(0.0);
        out->host.yaw_rate_radps = LCP_R(0.0);
        out->host.steer_angle_rad = LCP_R(0.0);
    }
    e = check_rows(h, k_lane, ROWS(k_lane));
    if (e == LCP_OK && !in_range(h->lat_offset_m, -h->lane_width_m, h->lane_width_m)) {
        e = value_error(h->lat_offset_m);
    }
    if (e == LCP_OK && (h->lane_count < 1u || h->lane_count > LANE_COUNT_MAX || h->lane_index >= h->lane_count)) {
        e = LCP_ERR_LANE;
    }
    if (e != LCP_OK) {
        note(&first, e);
        *bad = (uint8_t)(*bad | LCP_VALID_LANE);
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_LANE);
        out->host.lat_offset_m = LCP_R(0.0);
        out->host.heading_err_rad = LCP_R(0.0);
        out->host.lane_width_m = LCP_R(3.5);
        out->host.curvature_1pm = LCP_R(0.0);
        out->host.lane_index = 0;
        out->host.lane_count = 1;
    }

    const lcp_request_t *r = &in->request;
    int req_ok = (unsigned)r->direction < (unsigned)LCP_SIDE_COUNT_ && r->has_end <= 1u && r->mandatory <= 1u &&
                 r->lane_ends <= 1u && (r->lane_ends == 0u || r->has_end != 0u); /* a lane end has a distance */
    if (req_ok && r->has_end) {
        req_ok = in_range(r->dist_to_end_m, LCP_R(0.0), END_DIST_MAX_M) && in_range(r->time_to_end_s, LCP_R(0.0), END_TIME_MAX_S);
    }
    if (!req_ok) {
        note(&first, LCP_ERR_RANGE);
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_REQUEST);
        memset(&out->request, 0, sizeof out->request);
    }

    sanitize_objects(in, out, dropped, &first);
    if (!(out->valid & LCP_VALID_OBJECTS)) {
        out->object_count = 0; /* stale object list: nothing to plan against, and no change */
    }
    return first;
}
