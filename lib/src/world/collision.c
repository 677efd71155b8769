/* SPDX-License-Identifier: Apache-2.0 */
/* Sampled collision checking, ICS test, follower braking (sec. II-F). */
#include "world/collision.h"

#include "math/real.h"
#include <stddef.h>
#include <string.h>

#include "util.h"
#include "control/control.h"

void lcp_host_traj_at(const lcp_host_traj_t *h, lcp_real_t t, lcp_real_t *s_m, lcp_real_t *d_m,
                      lcp_real_t *v_mps, lcp_real_t *vd_mps)
{
    if (t <= h->lon_T_s) {
        *s_m = lcp_poly_eval_d(&h->lon, t, v_mps);
    } else {
        lcp_real_t vT;
        lcp_real_t sT = lcp_poly_eval_d(&h->lon, h->lon_T_s, &vT);
        *s_m = sT + vT * (t - h->lon_T_s);
        *v_mps = vT;
    }
    if (t <= h->lat_T_s) {
        *d_m = lcp_poly_eval_d(&h->lat, t, vd_mps);
    } else {
        *d_m = lcp_poly_eval(&h->lat, h->lat_T_s);
        *vd_mps = LCP_R(0.0);
    }
}

lcp_real_t lcp_host_traj_d_at(const lcp_host_traj_t *h, lcp_real_t t)
{
    return lcp_poly_eval(&h->lat, t <= h->lat_T_s ? t : h->lat_T_s);
}

void lcp_host_traj_end(const lcp_host_traj_t *h, lcp_host_end_t *e)
{
    e->s_T_m = lcp_poly_eval_d(&h->lon, h->lon_T_s, &e->v_T_mps);
    e->d_T_m = lcp_poly_eval(&h->lat, h->lat_T_s);
}

/* lcp_poly_eval of exactly 5 coefficients (a quartic speed profile), written out: the
 * same bits. */
static inline lcp_real_t eval5(const lcp_real_t *c, lcp_real_t t)
{
    return ((((LCP_R(0.0) * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

/* lcp_host_traj_pos_at, inlined into the scene check. The value of Horner's rule does not
 * depend on the derivative lcp_poly_eval_d carries along, so plain evaluation gives the
 * same bits; the planners' quartic and quintic are written out. */
static inline void host_pos_at(const lcp_host_traj_t *h, const lcp_host_end_t *e, lcp_real_t t, lcp_real_t *s_m,
                               lcp_real_t *d_m)
{
    if (t <= h->lon_T_s) {
        *s_m = h->lon.n == 5u ? eval5(h->lon.c, t) : lcp_poly_eval(&h->lon, t);
    } else {
        *s_m = e->s_T_m + e->v_T_mps * (t - h->lon_T_s);
    }
    if (t <= h->lat_T_s) {
        *d_m = h->lat.n == 6u ? lcp_poly_eval6(h->lat.c, t) : lcp_poly_eval(&h->lat, t);
    } else {
        *d_m = e->d_T_m;
    }
}

void lcp_host_traj_pos_at(const lcp_host_traj_t *h, const lcp_host_end_t *e, lcp_real_t t, lcp_real_t *s_m,
                          lcp_real_t *d_m)
{
    host_pos_at(h, e, t, s_m, d_m);
}

int lcp_collision_overlap(const lcp_config_t *cfg, lcp_real_t hs, lcp_real_t hd, const lcp_prediction_t *p,
                          lcp_real_t t)
{
    lcp_real_t os;
    lcp_real_t ov;
    /* d (a polynomial) only when s overlaps: most samples are apart along the lane */
    lcp_predict_lon_at(p, t, &os, &ov);
    lcp_real_t ls = LCP_R(0.5) * (cfg->host_length_m + p->length_m) + cfg->margin_long_m;
    if (!(lcp_fabs(hs - os) < ls)) {
        return 0;
    }
    lcp_real_t ld = LCP_R(0.5) * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m;
    return lcp_fabs(hd - lcp_predict_d_of_s(p, os)) < ld;
}

static unsigned sample_count(const lcp_config_t *cfg, lcp_real_t t0, lcp_real_t t1)
{
    lcp_real_t span = t1 - t0;
    if (!(span > LCP_R(0.0))) {
        return 1u;
    }
    lcp_real_t k = lcp_ceil(span / cfg->collision_dt_s);
    if (k > (lcp_real_t)(LCP_MAX_COLLISION_SAMPLES - 1)) {
        k = (lcp_real_t)(LCP_MAX_COLLISION_SAMPLES - 1);
    }
    return (unsigned)k + 1u;
}

int lcp_collision_ics_at(const lcp_config_t *cfg, lcp_real_t ics_decel_mps2, const lcp_host_traj_t *h,
                         lcp_real_t t_end, const lcp_prediction_t *preds, unsigned n, uint64_t mask)
{
    lcp_real_t s0;
    lcp_real_t d0;
    lcp_real_t v0;
    lcp_real_t vd0;
    lcp_host_traj_at(h, t_end, &s0, &d0, &v0, &vd0);
    lcp_real_t b = ics_decel_mps2;
    /* Look until the host has stopped, and at least ics_horizon_s. */
    lcp_real_t t_stop = v0 / b;
    lcp_real_t horizon = lcp_fmax(cfg->ics_horizon_s, t_stop);
    unsigned ns = sample_count(cfg, LCP_R(0.0), horizon);
    lcp_real_t dt = ns > 1u ? horizon / (lcp_real_t)(ns - 1u) : LCP_R(0.0);
    for (unsigned i = 0; i < n; ++i) {
        const lcp_prediction_t *p = &preds[i];
        lcp_real_t os;
        lcp_real_t od;
        lcp_real_t ov;
        if (!((mask >> i) & 1u)) {
            continue; /* judged otherwise (a committed change's followers: their braking) */
        }
        lcp_predict_at(p, t_end, &os, &od, &ov);
        if (os < s0) {
            continue; /* behind at t_end: the follower's braking bound covers it */
        }
        /* Laterally clear at both ends of the look-ahead (predicted lateral motion is
         * monotone toward its lane centre): cannot be hit by a straight braking host. */
        lcp_real_t ld = LCP_R(0.5) * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m;
        lcp_real_t os2;
        lcp_real_t od2;
        lcp_real_t ov2;
        lcp_predict_at(p, t_end + horizon, &os2, &od2, &ov2);
        if ((od - d0 >= ld && od2 - d0 >= ld) || (d0 - od >= ld && d0 - od2 >= ld)) {
            continue;
        }
        /* lcp_collision_overlap at each sample, its footprint hoisted out of the loop */
        lcp_real_t ls = LCP_R(0.5) * (cfg->host_length_m + p->length_m) + cfg->margin_long_m;
        for (unsigned k = 0; k < ns; ++k) {
            lcp_real_t tau = dt * (lcp_real_t)k;
            lcp_real_t ds = tau < t_stop ? v0 * tau - LCP_R(0.5) * b * tau * tau : LCP_R(0.5) * v0 * t_stop;
            lcp_predict_lon_at(p, t_end + tau, &os, &ov);
            if (lcp_fabs(s0 + ds - os) < ls && lcp_fabs(d0 - lcp_predict_d_of_s(p, os)) < ld) {
                return 1;
            }
        }
    }
    return 0;
}

lcp_real_t lcp_follower_brake(lcp_real_t gap_m, lcp_real_t v_follower_mps, lcp_real_t v_host_mps, lcp_real_t d_min_m)
{
    lcp_real_t dv = v_follower_mps - v_host_mps;
    if (gap_m < LCP_R(0.5) * d_min_m) {
        return LCP_BRAKE_INFEASIBLE_MPS2; /* too close whatever the speeds */
    }
    if (dv <= LCP_R(0.0)) {
        return LCP_R(0.0);
    }
    lcp_real_t room = gap_m - d_min_m;
    if (room <= LCP_R(0.0)) {
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    return dv * dv / (LCP_R(2.0) * room);
}

/* d of prediction i at sample k, taken the first time it is asked for this tick. */
static float scene_d(lcp_scene_t *scene, unsigned i, unsigned k)
{
    uint32_t *w = &scene->d_done[i][k / 32u];
    const uint32_t bit = (uint32_t)1u << (k % 32u);
    if (!(*w & bit)) {
        scene->d_m[i][k] = lcp_predict_sample_d(&scene->preds[i], scene->dt_s, k);
        *w |= bit;
    }
    return scene->d_m[i][k];
}

void lcp_scene_build(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, lcp_scene_t *scene)
{
    unsigned ns = sample_count(cfg, LCP_R(0.0), cfg->horizon_s);
    scene->n = n > LCP_MAX_OBJECTS ? LCP_MAX_OBJECTS : n;
    scene->samples = ns;
    scene->dt_s = ns > 1u ? cfg->horizon_s / (lcp_real_t)(ns - 1u) : LCP_R(0.0);
    scene->preds = preds;
    scene->sampled = 0;
    for (unsigned i = 0; i < scene->n; ++i) {
        const lcp_prediction_t *p = &preds[i];
        scene->half_len_m[i] = (float)(LCP_R(0.5) * (cfg->host_length_m + p->length_m) + cfg->margin_long_m);
        scene->half_wid_m[i] = (float)(LCP_R(0.5) * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m);
    }
}

int lcp_scene_collides(lcp_scene_t *scene, const lcp_host_traj_t *h, lcp_real_t t0, lcp_real_t t1,
                       const lcp_check_t *chk, lcp_hit_t *hit)
{
    if (hit != NULL) {
        hit->t_s = LCP_R(0.0);
        hit->index = -1;
    }
    if (scene->samples == 0u || !(scene->dt_s > LCP_R(0.0))) {
        return 0;
    }
    lcp_real_t k0d = lcp_ceil(t0 / scene->dt_s);
    lcp_real_t k1d = lcp_floor(t1 / scene->dt_s);
    unsigned k0 = k0d < LCP_R(0.0) ? 0u : (unsigned)k0d;
    unsigned k1 = k1d >= (lcp_real_t)scene->samples ? scene->samples - 1u : (k1d < LCP_R(0.0) ? 0u : (unsigned)k1d);
    /* The objects checked, in index order (the first hit is the same), as a list made
     * once, not a mask tested per sample; each sampled now if no check has looked at it
     * yet this tick. */
    uint8_t all[LCP_MAX_OBJECTS];
    lcp_real_t lim_all[LCP_MAX_OBJECTS]; /* all[j]'s along-lane bound, once per check */
    unsigned n_all = 0;
    for (unsigned i = 0; i < scene->n; ++i) {
        if ((chk->mask >> i) & 1u) {
            lim_all[n_all] = (lcp_real_t)scene->half_len_m[i] + chk->extra_long_m;
            all[n_all++] = (uint8_t)i;
            if (!((scene->sampled >> i) & 1u)) {
                lcp_predict_samples_s(&scene->preds[i], scene->dt_s, scene->samples, scene->s_m[i]);
                memset(scene->d_done[i], 0, sizeof scene->d_done[i]);
                scene->sampled |= (uint64_t)1u << i;
            }
        }
    }
    /* Followers: objects behind the host when the check of objects behind ends. From
     * then on they are not checked (their job, bounded by lcp_follower_brake): the
     * objects checked after behind_until_s. */
    uint8_t later[LCP_MAX_OBJECTS];
    lcp_real_t lim_later[LCP_MAX_OBJECTS];
    unsigned n_later = n_all;
    for (unsigned j = 0; j < n_all; ++j) {
        later[j] = all[j];
        lim_later[j] = lim_all[j];
    }
    lcp_host_end_t he;
    lcp_host_traj_end(h, &he);
    lcp_real_t kbd = lcp_floor(chk->behind_until_s / scene->dt_s);
    if (kbd < (lcp_real_t)scene->samples) {
        unsigned kb = kbd < LCP_R(0.0) ? 0u : (unsigned)kbd;
        lcp_real_t hs;
        lcp_real_t hd;
        host_pos_at(h, &he, scene->dt_s * (lcp_real_t)kb, &hs, &hd);
        n_later = 0;
        for (unsigned j = 0; j < n_all; ++j) {
            if (!((lcp_real_t)scene->s_m[all[j]][kb] < hs)) {
                lim_later[n_later] = lim_all[j];
                later[n_later++] = all[j];
            }
        }
    }
    for (unsigned k = k0; k <= k1; ++k) {
        lcp_real_t t = scene->dt_s * (lcp_real_t)k;
        lcp_real_t hs;
        lcp_real_t hd;
        host_pos_at(h, &he, t, &hs, &hd);
        const int early = t <= chk->behind_until_s;
        const uint8_t *list = early ? all : later;
        const lcp_real_t *lim = early ? lim_all : lim_later;
        const unsigned nl = early ? n_all : n_later;
        for (unsigned j = 0; j < nl; ++j) {
            const unsigned i = list[j];
            if (lcp_fabs(hs - (lcp_real_t)scene->s_m[i][k]) < lim[j] &&
                lcp_fabs(hd - (lcp_real_t)scene_d(scene, i, k)) < (lcp_real_t)scene->half_wid_m[i]) {
                if (hit != NULL) {
                    hit->t_s = t;
                    hit->index = (int)i;
                }
                return 1;
            }
        }
    }
    return 0;
}

lcp_real_t lcp_follower_brake_need(const lcp_config_t *cfg, lcp_real_t gap_m, lcp_real_t v_follower_mps, lcp_real_t v_host_mps)
{
    lcp_real_t kin = lcp_follower_brake(gap_m, v_follower_mps, v_host_mps, cfg->d_min_m);
    if (kin >= LCP_BRAKE_INFEASIBLE_MPS2) {
        return kin;
    }
    /* The follower is judged by the following law with the time gap drivers accept
     * behind a car that merges in (follower_time_gap_s), not the host's own cruise gap. */
    lcp_real_t law = -lcp_ctrl_follow_accel_tg(cfg, cfg->follower_time_gap_s, v_follower_mps, gap_m, v_host_mps,
                                               LCP_R(0.0), cfg->v_max_mps);
    return lcp_fmax(kin, lcp_fmax(LCP_R(0.0), law));
}
