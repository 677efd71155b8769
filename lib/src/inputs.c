/* Input validation: everything the planner reads is checked before use. */
#include "planner_internal.h"

#include <math.h>
#include <string.h>

static int in_range(double x, double lo, double hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

static void note(lcp_err_t *first, lcp_err_t e)
{
    if (*first == LCP_OK) {
        *first = e;
    }
}

static lcp_err_t value_error(double x)
{
    return isfinite(x) ? LCP_ERR_RANGE : LCP_ERR_NOT_FINITE;
}

static int object_ok(const lcp_object_t *o, lcp_err_t *err)
{
    const double v[7] = {o->rel_s_m, o->rel_d_m, o->rel_vs_mps, o->rel_vd_mps, o->accel_mps2, o->length_m, o->width_m};
    const double lo[7] = {-250.0, -20.0, -70.0, -10.0, -15.0, 0.5, 0.3};
    const double hi[7] = {250.0, 20.0, 70.0, 10.0, 15.0, 30.0, 4.0};
    for (unsigned k = 0; k < 7; ++k) {
        if (!in_range(v[k], lo[k], hi[k])) {
            *err = value_error(v[k]);
            return 0;
        }
    }
    if ((unsigned)o->behaviour > (unsigned)LCP_OBJ_CHANGE_RIGHT) {
        *err = LCP_ERR_RANGE;
        return 0;
    }
    return 1;
}

lcp_err_t lcp_inputs_sanitize(const lcp_inputs_t *in, lcp_inputs_t *out, uint32_t *dropped)
{
    lcp_err_t first = LCP_OK;
    *out = *in;
    out->valid = (uint8_t)(in->valid & LCP_VALID_ALL);
    const lcp_host_t *h = &in->host;

    if (!in_range(h->speed_mps, 0.0, 70.0) || !in_range(h->accel_mps2, -15.0, 15.0) ||
        !in_range(h->yaw_rate_radps, -2.0, 2.0) || !in_range(h->steer_angle_rad, -1.0, 1.0)) {
        double bad = !in_range(h->speed_mps, 0.0, 70.0) ? h->speed_mps
                     : !in_range(h->accel_mps2, -15.0, 15.0) ? h->accel_mps2
                     : !in_range(h->yaw_rate_radps, -2.0, 2.0) ? h->yaw_rate_radps : h->steer_angle_rad;
        note(&first, value_error(bad));
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_HOST);
        out->host.speed_mps = 0.0;
        out->host.accel_mps2 = 0.0;
        out->host.yaw_rate_radps = 0.0;
        out->host.steer_angle_rad = 0.0;
    }
    int lane_ok = in_range(h->lane_width_m, 2.5, 5.5) && in_range(h->heading_err_rad, -0.5, 0.5) &&
                  in_range(h->curvature_1pm, -0.02, 0.02);
    if (lane_ok && !in_range(h->lat_offset_m, -h->lane_width_m, h->lane_width_m)) {
        lane_ok = 0;
    }
    if (!lane_ok) {
        double bad = !in_range(h->lane_width_m, 2.5, 5.5) ? h->lane_width_m
                     : !in_range(h->heading_err_rad, -0.5, 0.5) ? h->heading_err_rad
                     : !in_range(h->curvature_1pm, -0.02, 0.02) ? h->curvature_1pm : h->lat_offset_m;
        note(&first, value_error(bad));
    } else if (h->lane_count < 1u || h->lane_count > 8u || h->lane_index >= h->lane_count) {
        note(&first, LCP_ERR_LANE);
        lane_ok = 0;
    }
    if (!lane_ok) {
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_LANE);
        out->host.lat_offset_m = 0.0;
        out->host.heading_err_rad = 0.0;
        out->host.lane_width_m = 3.5;
        out->host.curvature_1pm = 0.0;
        out->host.lane_index = 0;
        out->host.lane_count = 1;
    }

    const lcp_request_t *r = &in->request;
    int req_ok = (unsigned)r->direction <= (unsigned)LCP_SIDE_RIGHT;
    if (req_ok && r->has_end) {
        req_ok = in_range(r->dist_to_end_m, 0.0, 5000.0) && in_range(r->time_to_end_s, 0.0, 600.0);
    }
    if (!req_ok) {
        note(&first, LCP_ERR_RANGE);
        out->valid = (uint8_t)(out->valid & ~LCP_VALID_REQUEST);
        memset(&out->request, 0, sizeof out->request);
    }

    unsigned n = in->object_count;
    if (n > LCP_MAX_OBJECTS) {
        note(&first, LCP_ERR_TOO_MANY_OBJECTS);
        *dropped += n - LCP_MAX_OBJECTS;
        n = LCP_MAX_OBJECTS;
    }
    unsigned kept = 0;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_object_t *o = &in->objects[i];
        lcp_err_t e = LCP_OK;
        if (!object_ok(o, &e)) {
            note(&first, e);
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
            note(&first, LCP_ERR_DUPLICATE_ID);
            (*dropped)++;
            continue;
        }
        out->objects[kept++] = *o;
    }
    out->object_count = (uint8_t)kept;
    if (!(out->valid & LCP_VALID_OBJECTS)) {
        out->object_count = 0; /* stale object list: nothing to plan against, and no change */
    }
    return first;
}
