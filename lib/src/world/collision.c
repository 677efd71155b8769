/* Sampled collision checking, ICS test, follower braking (sec. II-F). */
#include "world/collision.h"

#include <math.h>
#include <stddef.h>

#include "util.h"
#include "control/control.h"

void lcp_host_traj_at(const lcp_host_traj_t *h, double t, double *s_m, double *d_m,
                      double *v_mps, double *vd_mps)
{
    if (t <= h->lon_T_s) {
        *s_m = lcp_poly_eval_d(&h->lon, t, v_mps);
    } else {
        double vT;
        double sT = lcp_poly_eval_d(&h->lon, h->lon_T_s, &vT);
        *s_m = sT + vT * (t - h->lon_T_s);
        *v_mps = vT;
    }
    if (t <= h->lat_T_s) {
        *d_m = lcp_poly_eval_d(&h->lat, t, vd_mps);
    } else {
        *d_m = lcp_poly_eval(&h->lat, h->lat_T_s);
        *vd_mps = 0.0;
    }
}

int lcp_collision_overlap(const lcp_config_t *cfg, double hs, double hd, const lcp_prediction_t *p,
                          double t)
{
    double os;
    double od;
    double ov;
    lcp_predict_at(p, t, &os, &od, &ov);
    double ls = 0.5 * (cfg->host_length_m + p->length_m) + cfg->margin_long_m;
    double ld = 0.5 * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m;
    return fabs(hs - os) < ls && fabs(hd - od) < ld;
}

static unsigned sample_count(const lcp_config_t *cfg, double t0, double t1)
{
    double span = t1 - t0;
    if (!(span > 0.0)) {
        return 1u;
    }
    double k = ceil(span / cfg->collision_dt_s);
    if (k > (double)(LCP_MAX_COLLISION_SAMPLES - 1)) {
        k = (double)(LCP_MAX_COLLISION_SAMPLES - 1);
    }
    return (unsigned)k + 1u;
}

int lcp_collision_ics(const lcp_config_t *cfg, const lcp_host_traj_t *h, double t_end,
                      const lcp_prediction_t *preds, unsigned n, uint64_t mask)
{
    double s0;
    double d0;
    double v0;
    double vd0;
    lcp_host_traj_at(h, t_end, &s0, &d0, &v0, &vd0);
    double b = -cfg->ics_brake_mps2; /* > 0 */
    /* Look until the host has stopped, and at least ics_horizon_s. */
    double horizon = fmax(cfg->ics_horizon_s, v0 / b);
    unsigned ns = sample_count(cfg, 0.0, horizon);
    double dt = ns > 1u ? horizon / (double)(ns - 1u) : 0.0;
    double t_stop = v0 / b;
    for (unsigned i = 0; i < n; ++i) {
        const lcp_prediction_t *p = &preds[i];
        double os;
        double od;
        double ov;
        if (!((mask >> i) & 1u)) {
            continue; /* judged otherwise (a committed change's followers: their braking) */
        }
        lcp_predict_at(p, t_end, &os, &od, &ov);
        if (os < s0) {
            continue; /* behind at t_end: the follower's braking bound covers it */
        }
        /* Laterally clear at both ends of the look-ahead (predicted lateral motion is
         * monotone toward its lane centre): cannot be hit by a straight braking host. */
        double ld = 0.5 * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m;
        double os2;
        double od2;
        double ov2;
        lcp_predict_at(p, t_end + horizon, &os2, &od2, &ov2);
        if ((od - d0 >= ld && od2 - d0 >= ld) || (d0 - od >= ld && d0 - od2 >= ld)) {
            continue;
        }
        for (unsigned k = 0; k < ns; ++k) {
            double tau = dt * (double)k;
            double ds = tau < t_stop ? v0 * tau - 0.5 * b * tau * tau : 0.5 * v0 * t_stop;
            if (lcp_collision_overlap(cfg, s0 + ds, d0, p, t_end + tau)) {
                return 1;
            }
        }
    }
    return 0;
}

double lcp_follower_brake(double gap_m, double v_follower_mps, double v_host_mps, double d_min_m)
{
    double dv = v_follower_mps - v_host_mps;
    if (gap_m < 0.5 * d_min_m) {
        return LCP_BRAKE_INFEASIBLE_MPS2; /* too close whatever the speeds */
    }
    if (dv <= 0.0) {
        return 0.0;
    }
    double room = gap_m - d_min_m;
    if (room <= 0.0) {
        return LCP_BRAKE_INFEASIBLE_MPS2;
    }
    return dv * dv / (2.0 * room);
}

void lcp_scene_build(const lcp_config_t *cfg, const lcp_prediction_t *preds, unsigned n, lcp_scene_t *scene)
{
    unsigned ns = sample_count(cfg, 0.0, cfg->horizon_s);
    scene->n = n > LCP_MAX_OBJECTS ? LCP_MAX_OBJECTS : n;
    scene->samples = ns;
    scene->dt_s = ns > 1u ? cfg->horizon_s / (double)(ns - 1u) : 0.0;
    for (unsigned i = 0; i < scene->n; ++i) {
        const lcp_prediction_t *p = &preds[i];
        scene->half_len_m[i] = (float)(0.5 * (cfg->host_length_m + p->length_m) + cfg->margin_long_m);
        scene->half_wid_m[i] = (float)(0.5 * (cfg->host_width_m + p->width_m) + cfg->margin_lat_m);
        for (unsigned k = 0; k < ns; ++k) {
            double s;
            double d;
            double v;
            lcp_predict_at(p, scene->dt_s * (double)k, &s, &d, &v);
            scene->s_m[i][k] = (float)s;
            scene->d_m[i][k] = (float)d;
        }
    }
}

int lcp_scene_collides(const lcp_scene_t *scene, const lcp_host_traj_t *h, double t0, double t1,
                       const lcp_check_t *chk, lcp_hit_t *hit)
{
    if (hit != NULL) {
        hit->t_s = 0.0;
        hit->index = -1;
    }
    if (scene->samples == 0u || !(scene->dt_s > 0.0)) {
        return 0;
    }
    double k0d = ceil(t0 / scene->dt_s);
    double k1d = floor(t1 / scene->dt_s);
    unsigned k0 = k0d < 0.0 ? 0u : (unsigned)k0d;
    unsigned k1 = k1d >= (double)scene->samples ? scene->samples - 1u : (k1d < 0.0 ? 0u : (unsigned)k1d);
    /* Followers: objects behind the host when the check of objects behind ends. From
     * then on they are not checked (their job, bounded by lcp_follower_brake). */
    uint64_t followers = 0;
    double kbd = floor(chk->behind_until_s / scene->dt_s);
    if (kbd < (double)scene->samples) {
        unsigned kb = kbd < 0.0 ? 0u : (unsigned)kbd;
        double hs;
        double hd;
        double hv;
        double hvd;
        lcp_host_traj_at(h, scene->dt_s * (double)kb, &hs, &hd, &hv, &hvd);
        for (unsigned i = 0; i < scene->n; ++i) {
            if ((double)scene->s_m[i][kb] < hs) {
                followers |= (uint64_t)1u << i;
            }
        }
    }
    for (unsigned k = k0; k <= k1; ++k) {
        double t = scene->dt_s * (double)k;
        double hs;
        double hd;
        double hv;
        double hvd;
        lcp_host_traj_at(h, t, &hs, &hd, &hv, &hvd);
        uint64_t mask = t <= chk->behind_until_s ? chk->mask : (chk->mask & ~followers);
        for (unsigned i = 0; i < scene->n; ++i) {
            if (!((mask >> i) & 1u)) {
                continue;
            }
            if (fabs(hs - (double)scene->s_m[i][k]) < (double)scene->half_len_m[i] + chk->extra_long_m &&
                fabs(hd - (double)scene->d_m[i][k]) < (double)scene->half_wid_m[i]) {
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

double lcp_follower_brake_need(const lcp_config_t *cfg, double gap_m, double v_follower_mps, double v_host_mps)
{
    double kin = lcp_follower_brake(gap_m, v_follower_mps, v_host_mps, cfg->d_min_m);
    if (kin >= LCP_BRAKE_INFEASIBLE_MPS2) {
        return kin;
    }
    /* The follower is judged by the following law with the time gap drivers accept
     * behind a car that merges in (follower_time_gap_s), not the host's own cruise gap. */
    lcp_config_t follower = *cfg;
    follower.time_gap_s = cfg->follower_time_gap_s;
    double law = -lcp_ctrl_follow_accel(&follower, v_follower_mps, gap_m, v_host_mps, cfg->v_max_mps);
    return fmax(kin, fmax(0.0, law));
}
