/* SPDX-License-Identifier: Apache-2.0 */
/* Frenet-frame polynomial prediction of neighbours (sec. II-E). */
#include "world/predict.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"
#include "math/lsq.h"

/* Fit abscissae are scaled so the cubic's columns are of similar size. */
#define PRED_X_SCALE_M LCP_R(50.0)

/* A relative lane index held in [-8, 8]. */
static int8_t lane_within(int lane)
{
    return (int8_t)(lane < -8 ? -8 : (lane > 8 ? 8 : lane));
}

void lcp_object_extent(const lcp_object_t *o, lcp_real_t *length_m, lcp_real_t *width_m)
{
    lcp_real_t c = lcp_fabs(lcp_cos(o->heading_rad));
    lcp_real_t s = lcp_fabs(lcp_sin(o->heading_rad));
    *length_m = o->length_m * c + o->width_m * s;
    *width_m = o->width_m * c + o->length_m * s;
}

lcp_err_t lcp_predict_fit(const lcp_config_t *cfg, const lcp_object_t *obj, const lcp_track_t *track, lcp_real_t host_speed_mps,
                          lcp_real_t host_s_road_m, lcp_real_t host_lane_d_m, lcp_real_t host_offset_m,
                          lcp_real_t lane_width_m, lcp_prediction_t *out)
{
    lcp_real_t x[LCP_PRED_ROWS];
    lcp_real_t y[LCP_PRED_ROWS];
    lcp_real_t w[LCP_PRED_ROWS];
    unsigned n = 0;

    memset(out, 0, sizeof *out);
    out->id = obj->id;
    out->s0_m = obj->rel_s_m;
    out->s_poly0_m = obj->rel_s_m;
    out->v0_mps = lcp_fmax(LCP_R(0.0), host_speed_mps + obj->rel_vs_mps);
    out->a_mps2 = obj->accel_mps2;
    out->v_pace_mps = out->v0_mps; /* the track's pace is the caller's (lcp_world_tracks_update) */
    lcp_object_extent(obj, &out->length_m, &out->width_m);

    /* Object d in the tick frame (from the host lane centre). */
    lcp_real_t d0 = obj->rel_d_m + host_offset_m;
    int lane_rel = (int)lcp_lround(d0 / lane_width_m);
    int lane_end = lane_rel;
    if (obj->behaviour == LCP_OBJ_CHANGE_LEFT) {
        lane_end = lane_rel + 1;
    } else if (obj->behaviour == LCP_OBJ_CHANGE_RIGHT) {
        lane_end = lane_rel - 1;
    }
    out->lane_rel = lane_within(lane_rel);
    out->lane_rel_end = lane_within(lane_end);
    out->d_end_m = (lcp_real_t)lane_end * lane_width_m;

    /* Current position. */
    x[n] = LCP_R(0.0);
    y[n] = d0;
    w[n] = cfg->pred_w_now;
    ++n;
    /* History, newest first, converted to the tick frame. */
    if (track != NULL) {
        for (unsigned k = 0; k < track->count && n < 1u + LCP_HISTORY_LEN; ++k) {
            unsigned idx = (track->head + LCP_HISTORY_LEN - k) % LCP_HISTORY_LEN;
            lcp_real_t s_rel = track->hist[idx].s_m - host_s_road_m;
            x[n] = (s_rel - out->s0_m) / PRED_X_SCALE_M;
            y[n] = track->hist[idx].d_m - host_lane_d_m;
            w[n] = cfg->pred_w_history;
            ++n;
        }
    }
    /* Lane-centre anchors ahead: 2, 3, 4 s of travel, at least 10, 15, 20 m. */
    lcp_real_t v = out->v0_mps;
    for (unsigned k = 0; k < LCP_PRED_ANCHORS; ++k) {
        lcp_real_t ds = lcp_fmax(LCP_R(10.0) + LCP_R(5.0) * (lcp_real_t)k, v * (LCP_R(2.0) + (lcp_real_t)k));
        x[n] = ds / PRED_X_SCALE_M;
        y[n] = out->d_end_m;
        w[n] = cfg->pred_w_anchor;
        ++n;
        out->s_span_m = ds;
    }
    lcp_real_t coef[LCP_PRED_DEGREE + 1];
    lcp_err_t err = lcp_lsq_poly_fit(x, y, w, n, LCP_PRED_DEGREE, coef);
    out->d_of_s.n = LCP_PRED_DEGREE + 1;
    if (err != LCP_OK) {
        /* Fall back to the straight continuation: d stays where it is. */
        memset(&out->d_of_s, 0, sizeof out->d_of_s);
        out->d_of_s.n = 1;
        out->d_of_s.c[0] = d0;
        out->d_end_m = d0;
        return err;
    }
    /* Undo the abscissa scaling: c_k / scale^k. */
    lcp_real_t sc = LCP_R(1.0);
    for (unsigned k = 0; k <= LCP_PRED_DEGREE; ++k) {
        out->d_of_s.c[k] = coef[k] / sc;
        sc *= PRED_X_SCALE_M;
    }
    return LCP_OK;
}

void lcp_predict_at(const lcp_prediction_t *p, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *d_m, lcp_real_t *v_mps)
{
    lcp_real_t ta = t < LCP_PRED_ACCEL_S ? t : LCP_PRED_ACCEL_S; /* not fmin(): a libm call on the hot path */
    lcp_real_t a = p->a_mps2;
    lcp_real_t ds;
    lcp_real_t v;
    /* Never reverse: with a < 0 the object stops at v0 / -a. */
    if (a < LCP_R(0.0) && p->v0_mps + a * ta < LCP_R(0.0)) {
        lcp_real_t t_stop = p->v0_mps / -a;
        ds = LCP_R(0.5) * p->v0_mps * t_stop;
        v = LCP_R(0.0);
    } else {
        lcp_real_t v1 = p->v0_mps + a * ta;
        ds = p->v0_mps * ta + LCP_R(0.5) * a * ta * ta + v1 * (t - ta);
        v = v1;
    }
    lcp_real_t x = p->s0_m + ds - p->s_poly0_m;
    lcp_real_t d = x <= p->s_span_m ? lcp_poly_eval(&p->d_of_s, x) : p->d_end_m;
    *s_m = p->s0_m + ds;
    *d_m = d;
    *v_mps = v;
}

/* The statements of lcp_predict_at without d (a call from one to the other costs the
 * scene's sampling more than it saves; test_predict checks that the bits agree). */
void lcp_predict_lon_at(const lcp_prediction_t *p, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *v_mps)
{
    lcp_real_t ta = t < LCP_PRED_ACCEL_S ? t : LCP_PRED_ACCEL_S;
    lcp_real_t a = p->a_mps2;
    if (a < LCP_R(0.0) && p->v0_mps + a * ta < LCP_R(0.0)) {
        lcp_real_t t_stop = p->v0_mps / -a;
        *s_m = p->s0_m + LCP_R(0.5) * p->v0_mps * t_stop;
        *v_mps = LCP_R(0.0);
    } else {
        lcp_real_t v1 = p->v0_mps + a * ta;
        *s_m = p->s0_m + (p->v0_mps * ta + LCP_R(0.5) * a * ta * ta + v1 * (t - ta));
        *v_mps = v1;
    }
}

lcp_real_t lcp_predict_d_of_s(const lcp_prediction_t *p, lcp_real_t s_m)
{
    lcp_real_t x = s_m - p->s_poly0_m;
    return x <= p->s_span_m ? lcp_poly_eval(&p->d_of_s, x) : p->d_end_m;
}

/* The longitudinal part of lcp_predict_at on the scene's sample grid, with the
 * prediction in locals (the float stores of the samples could alias it): from
 * LCP_PRED_ACCEL_S on (ta constant) the terms of ta are the same every sample, computed
 * once by the same operations. */
typedef struct {
    lcp_real_t s0, v0, a, base_l, v1_l;
    int stop_l;
} sample_lon_t;

static void sample_lon_init(const lcp_prediction_t *p, sample_lon_t *q)
{
    const lcp_real_t ta_l = LCP_PRED_ACCEL_S;
    q->s0 = p->s0_m;
    q->v0 = p->v0_mps;
    q->a = p->a_mps2;
    q->stop_l = q->a < LCP_R(0.0) && q->v0 + q->a * ta_l < LCP_R(0.0);
    q->v1_l = q->v0 + q->a * ta_l;
    q->base_l = q->stop_l ? LCP_R(0.5) * q->v0 * (q->v0 / -q->a) : q->v0 * ta_l + LCP_R(0.5) * q->a * ta_l * ta_l;
}

/* sample_ds before LCP_PRED_ACCEL_S (t < LCP_PRED_ACCEL_S). */
static inline lcp_real_t sample_ds_accel(const sample_lon_t *q, lcp_real_t t)
{
    const lcp_real_t v0 = q->v0;
    const lcp_real_t a = q->a;
    if (a < LCP_R(0.0) && v0 + a * t < LCP_R(0.0)) {
        lcp_real_t t_stop = v0 / -a;
        return LCP_R(0.5) * v0 * t_stop;
    }
    lcp_real_t v1 = v0 + a * t;
    return v0 * t + LCP_R(0.5) * a * t * t + v1 * (t - t);
}

/* ds of lcp_predict_at at t (the same bits). */
static lcp_real_t sample_ds(const sample_lon_t *q, lcp_real_t t)
{
    const lcp_real_t v0 = q->v0;
    const lcp_real_t a = q->a;
    if (!(t < LCP_PRED_ACCEL_S)) {
        return q->stop_l ? q->base_l : q->base_l + q->v1_l * (t - LCP_PRED_ACCEL_S);
    }
    if (a < LCP_R(0.0) && v0 + a * t < LCP_R(0.0)) {
        lcp_real_t t_stop = v0 / -a;
        return LCP_R(0.5) * v0 * t_stop;
    }
    lcp_real_t v1 = v0 + a * t;
    return v0 * t + LCP_R(0.5) * a * t * t + v1 * (t - t);
}

void lcp_predict_samples_s(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned ns, float *s_m)
{
    sample_lon_t q;
    sample_lon_init(p, &q);
    /* sample_ds at each sample, its branch on t taken once: the sample times do not
     * decrease, so the samples before LCP_PRED_ACCEL_S come first; the ones from it on
     * are all the stopped position, or the constant-speed line. */
    unsigned k = 0;
    for (; k < ns; ++k) {
        const lcp_real_t t = dt_s * (lcp_real_t)k;
        if (!(t < LCP_PRED_ACCEL_S)) {
            break;
        }
        s_m[k] = (float)(q.s0 + sample_ds_accel(&q, t));
    }
    if (q.stop_l) {
        const float s_stop = (float)(q.s0 + q.base_l);
        for (; k < ns; ++k) {
            s_m[k] = s_stop;
        }
    }
    for (; k < ns; ++k) {
        s_m[k] = (float)(q.s0 + (q.base_l + q.v1_l * (dt_s * (lcp_real_t)k - LCP_PRED_ACCEL_S)));
    }
}

float lcp_predict_sample_d(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned k)
{
    sample_lon_t q;
    sample_lon_init(p, &q);
    lcp_real_t x = q.s0 + sample_ds(&q, dt_s * (lcp_real_t)k) - p->s_poly0_m;
    lcp_real_t d = p->d_end_m;
    if (x <= p->s_span_m) {
        d = LCP_R(0.0);
        for (unsigned i = p->d_of_s.n; i-- > 0;) {
            d = d * x + p->d_of_s.c[i];
        }
    }
    return (float)d;
}

void lcp_predict_samples(const lcp_prediction_t *p, lcp_real_t dt_s, unsigned ns, float *s_m, float *d_m)
{
    lcp_predict_samples_s(p, dt_s, ns, s_m);
    for (unsigned k = 0; k < ns; ++k) {
        d_m[k] = lcp_predict_sample_d(p, dt_s, k);
    }
}
