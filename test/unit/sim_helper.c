/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_helper.h"

#include "control/control.h"

#include <math.h>
#include <string.h>

#define HOST_L 4.7
#define HOST_W 1.85

/* Traffic drivers (the same parameters as tools/lcptools/world.py's IDM neighbours). */
static const lcp_idm_t k_traffic_idm = {LCP_R(1.5), LCP_R(2.0), LCP_R(1.2), LCP_R(2.0), LCP_R(4.0)};

void sim_init(sim_t *w, double v0, uint8_t lane, uint8_t lane_count)
{
    memset(w, 0, sizeof *w);
    w->v = v0;
    w->lane_width = 3.5;
    w->lane_count = lane_count;
    w->d = lane * w->lane_width;
    w->tick_s = 0.02;
    w->min_gap = 1e9;
}

sim_obj_t *sim_add(sim_t *w, uint16_t id, int lane, double s, double v)
{
    sim_obj_t *o = &w->obj[w->n++];
    memset(o, 0, sizeof *o);
    o->id = id;
    o->s = s;
    o->d = lane * w->lane_width;
    o->v = v;
    o->length = 4.5;
    o->width = 1.8;
    o->change_at_s = -1.0;
    o->v_desired = v;
    return o;
}

/* Half extent of a box (half length hl, half width hw, turned by a) on the unit axis
 * (ux, uy) - the separating-axis test of two rectangles, in the (s, d) plane. */
static double half_on_axis(double hl, double hw, double a, double ux, double uy)
{
    return hl * fabs(cos(a) * ux + sin(a) * uy) + hw * fabs(-sin(a) * ux + cos(a) * uy);
}

/* The host's box and o's, each turned by its heading: do they overlap? */
static int boxes_overlap(const sim_t *w, const sim_obj_t *o)
{
    const double ang[2] = {w->psi, o->heading};
    const double cs = o->s - w->s;
    const double cd = o->d - w->d;
    for (int k = 0; k < 4; ++k) {
        double a = ang[k / 2] + (k % 2) * 1.57079632679489661923; /* its two edge normals */
        double ux = cos(a);
        double uy = sin(a);
        double r = half_on_axis(0.5 * HOST_L, 0.5 * HOST_W, w->psi, ux, uy) +
                   half_on_axis(0.5 * o->length, 0.5 * o->width, o->heading, ux, uy);
        if (fabs(cs * ux + cd * uy) > r) {
            return 0; /* a separating axis */
        }
    }
    return 1;
}

int sim_lane(const sim_t *w)
{
    return (int)lround(w->d / w->lane_width);
}

void sim_inputs(const sim_t *w, lcp_inputs_t *in)
{
    memset(in, 0, sizeof *in);
    int lane = sim_lane(w);
    if (lane < 0) {
        lane = 0;
    }
    if (lane >= w->lane_count) {
        lane = w->lane_count - 1;
    }
    in->host.speed_mps = (lcp_real_t)w->v;
    in->host.accel_mps2 = (lcp_real_t)w->a;
    in->host.yaw_rate_radps = (lcp_real_t)(w->kappa * w->v);
    in->host.steer_angle_rad = (lcp_real_t)w->steer;
    in->host.lat_offset_m = (lcp_real_t)(w->d - lane * w->lane_width);
    in->host.heading_err_rad = (lcp_real_t)w->psi;
    in->host.lane_width_m = (lcp_real_t)w->lane_width;
    in->host.curvature_1pm = (lcp_real_t)w->curvature;
    in->host.lane_index = (uint8_t)lane;
    in->host.lane_count = w->lane_count;
    in->request = w->request;
    in->valid = LCP_VALID_ALL;
    for (int i = 0; i < w->n && i < LCP_MAX_OBJECTS; ++i) {
        const sim_obj_t *o = &w->obj[i];
        if (fabs(o->s - w->s) > 200.0) {
            continue; /* beyond sensor range */
        }
        lcp_object_t *x = &in->objects[in->object_count++];
        x->id = o->id;
        x->rel_s_m = (lcp_real_t)(o->s - w->s);
        x->rel_d_m = (lcp_real_t)(o->d - w->d);
        x->rel_vs_mps = (lcp_real_t)(o->v - w->v);
        x->accel_mps2 = (lcp_real_t)o->a;
        x->length_m = (lcp_real_t)o->length;
        x->width_m = (lcp_real_t)o->width;
        x->heading_rad = w->hide_heading ? (lcp_real_t)0 : (lcp_real_t)o->heading;
        double t = w->t;
        if (o->change_at_s >= 0.0 && t >= o->change_at_s && t < o->change_at_s + o->change_T) {
            x->behaviour = o->change_to_d > o->d_start ? LCP_OBJ_CHANGE_LEFT : LCP_OBJ_CHANGE_RIGHT;
        }
        if (o->signal != 0) {
            x->behaviour = (uint8_t)(lcp_obj_behaviour_t)o->signal;
        }
    }
}

void sim_host_step(sim_t *w, double accel_cmd_mps2, double steer_cmd_rad)
{
    double dt = w->tick_s;
    w->a += (accel_cmd_mps2 - w->a) * dt / SIM_ACCEL_LAG_S;
    w->steer += (steer_cmd_rad - w->steer) * dt / SIM_STEER_LAG_S;
    w->kappa = tan(w->steer) / SIM_WHEELBASE_M;
    w->v = fmax(0.0, w->v + w->a * dt);
    double s_dot = w->v * cos(w->psi) / (1.0 - w->curvature * w->d);
    w->s += s_dot * dt;
    w->d += w->v * sin(w->psi) * dt;
    w->psi += (w->v * w->kappa - w->curvature * s_dot) * dt;
}

void sim_step(sim_t *w, const lcp_outputs_t *out)
{
    double dt = w->tick_s;
    sim_host_step(w, out->accel_mps2, out->steer_angle_rad);
    w->t += dt;
    for (int i = 0; i < w->n; ++i) {
        sim_obj_t *o = &w->obj[i];
        if (o->idm) {
            /* The shared IDM (control/control.h) behind the nearest body ahead in its lane. */
            double gap = 1e9;
            int have_leader = 0;
            double vl = o->v;
            int lane = (int)lround(o->d / w->lane_width);
            if ((int)lround(w->d / w->lane_width) == lane && w->s > o->s) {
                gap = w->s - o->s - 0.5 * (HOST_L + o->length);
                vl = w->v;
                have_leader = 1;
            }
            for (int j = 0; j < w->n; ++j) {
                const sim_obj_t *q = &w->obj[j];
                if (j != i && (int)lround(q->d / w->lane_width) == lane && q->s > o->s &&
                    q->s - o->s - 0.5 * (q->length + o->length) < gap) {
                    gap = q->s - o->s - 0.5 * (q->length + o->length);
                    have_leader = 1;
                    vl = q->v;
                }
            }
            double acc = lcp_idm_accel(&k_traffic_idm, (lcp_real_t)o->v, (lcp_real_t)(have_leader ? fmax(gap, 0.0) : -1.0),
                                       (lcp_real_t)vl, (lcp_real_t)o->v_desired);
            o->a = fmax(-8.0, fmin(1.5, acc));
        }
        o->v = fmax(0.0, o->v + o->a * dt);
        o->s += o->v * dt;
        if (o->change_at_s >= 0.0 && w->t >= o->change_at_s) {
            double u = (w->t - o->change_at_s) / o->change_T;
            if (u > 1.0) {
                u = 1.0;
            }
            double sm = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
            o->d = o->d_start + (o->change_to_d - o->d_start) * sm;
        }
        double ds = fabs(o->s - w->s) - 0.5 * (o->length + HOST_L);
        double dd = fabs(o->d - w->d) - 0.5 * (o->width + HOST_W);
        if (o->heading != 0.0 || w->psi != 0.0 ? boxes_overlap(w, o) : (ds < 0.0 && dd < 0.0)) {
            w->collided = 1;
        }
        if (dd < 0.0 && ds < w->min_gap) {
            w->min_gap = ds;
        }
    }
}
