/* The planner tick: inputs -> scene -> grid/state/pattern -> state machine -> tracking. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "internal.h"
#include "lcp/lcp_behaviour.h"
#include "lcp/lcp_grid.h"
#include "lcp/lcp_lateral.h"
#include "lcp/lcp_longitudinal.h"
#include "planner_internal.h"

/* Look-ahead of the acceleration command (actuator lag) and preview of pure pursuit. */
#define T_LOOK_S 0.1
#define PURSUIT_PREVIEW_S 1.0
/* Durations of a return to the origin lane. */
#define ABORT_T_MIN_S 2.0
#define ABORT_T_MAX_S 4.0
/* Lateral error at which a change (or return) counts as done. */
#define DONE_TOL_M 0.3
#define DONE_GRACE_S 2.0

/* Per-tick working data (on the stack of lcp_planner_tick). */
typedef struct {
    const lcp_inputs_t *in;  /* sanitised inputs (in the planner's workspace) */
    const lcp_config_t *cfg;
    uint64_t now_us;
    double dt_s;
    double v;
    double lane_d_road;    /* host lane centre, road frame */
    double d_tick;         /* host lateral position in the tick frame (= lat offset) */
    double vd_tick;        /* host lateral speed */
    int host_ok, lane_ok, objects_ok, request_ok;
    double a_cmd;          /* longitudinal command before the envelope */
    double d_ref_preview;  /* lateral reference at the pursuit preview, tick frame */
    lcp_outputs_t *out;
} tick_t;

lcp_err_t lcp_planner_init(lcp_planner_t *planner, const lcp_config_t *cfg)
{
    if (planner == NULL || cfg == NULL) {
        return LCP_ERR_NULL;
    }
    lcp_err_t err = lcp_config_validate(cfg, NULL);
    memset(planner, 0, sizeof *planner);
    if (err != LCP_OK) {
        return err;
    }
    planner->cfg = *cfg;
    planner->magic = LCP_PLANNER_MAGIC;
    planner->armed = 1;
    planner->segment = LCP_SEG_IDLE;
    planner->behaviour = LCP_BEH_NONE;
    planner->gap_leader_id = LCP_NO_ID;
    planner->gap_follower_id = LCP_NO_ID;
    return LCP_OK;
}

static void reset_state(lcp_planner_t *p)
{
    p->segment = LCP_SEG_IDLE;
    p->side = LCP_SIDE_NONE;
    p->behaviour = LCP_BEH_NONE;
    p->gap = LCP_GAP_NONE;
    p->confirm_count = 0;
    p->unsafe_count = 0;
    p->have_lon_plan = 0;
    memset(p->tracks, 0, sizeof p->tracks);
    lcp_pattern_reset(&p->pattern);
}

static int side_sign(lcp_side_t s)
{
    return s == LCP_SIDE_LEFT ? 1 : (s == LCP_SIDE_RIGHT ? -1 : 0);
}

static int target_lane_exists(const lcp_host_t *h, lcp_side_t s)
{
    if (s == LCP_SIDE_LEFT) {
        return h->lane_index + 1u < h->lane_count;
    }
    if (s == LCP_SIDE_RIGHT) {
        return h->lane_index > 0u;
    }
    return 0;
}

/* Scene objects whose lane now or at the end of their prediction is one of lanes a, b. */
static uint64_t lanes_mask(const lcp_planner_t *p, int a, int b)
{
    uint64_t m = 0;
    for (unsigned i = 0; i < p->n_preds; ++i) {
        int l0 = p->preds[i].lane_rel;
        int l1 = p->preds[i].lane_rel_end;
        if (l0 == a || l0 == b || l1 == a || l1 == b) {
            m |= (uint64_t)1u << i;
        }
    }
    return m;
}

/* Nearest object ahead in lane `lane` (relative): gap bumper to bumper and its speed. */
static int leader_in_lane(const lcp_planner_t *p, int lane, double *gap_m, double *v_mps)
{
    int best = -1;
    double best_s = 1e9;
    for (unsigned i = 0; i < p->n_preds; ++i) {
        const lcp_prediction_t *pr = &p->preds[i];
        if ((pr->lane_rel == lane || pr->lane_rel_end == lane) && pr->s0_m > 0.0 && pr->s0_m < best_s) {
            best_s = pr->s0_m;
            best = (int)i;
        }
    }
    if (best >= 0) {
        *gap_m = fmax(0.0, best_s - 0.5 * (p->cfg.host_length_m + p->preds[best].length_m));
        *v_mps = p->preds[best].v0_mps;
    }
    return best;
}

/* IDM acceleration behind the leaders of the given lanes (min over them), free-road
 * speed v_desired. */
static double follow_accel_to(const lcp_planner_t *p, double v, int lane_a, int lane_b, double v_desired)
{
    double gap;
    double vl;
    double a = lcp_track_follow_accel(&p->cfg, v, -1.0, 0.0, v_desired);
    if (leader_in_lane(p, lane_a, &gap, &vl) >= 0) {
        a = fmin(a, lcp_track_follow_accel(&p->cfg, v, gap, vl, v_desired));
    }
    if (lane_b != lane_a && leader_in_lane(p, lane_b, &gap, &vl) >= 0) {
        a = fmin(a, lcp_track_follow_accel(&p->cfg, v, gap, vl, v_desired));
    }
    return a;
}

static double follow_accel(const lcp_planner_t *p, double v, int lane_a, int lane_b)
{
    return follow_accel_to(p, v, lane_a, lane_b, p->cfg.v_set_mps);
}

/* Gap in the target lane for a behaviour: leader and follower predictions (or NULL).
 * Gaps are the spaces between consecutive target-lane vehicles (sorted by s), plus the
 * open ends. Lane change and wait aim for the gap beside the host; accelerate for the
 * nearest gap ahead of the vehicles beside/ahead of us that is long enough
 * (host length + 2 d_min); decelerate for the nearest long-enough gap behind. */
static lcp_gap_t choose_gap(const lcp_planner_t *p, int tgt, lcp_behaviour_t b, const lcp_prediction_t **leader,
                            const lcp_prediction_t **follower)
{
    unsigned idx[LCP_MAX_OBJECTS];
    unsigned m = 0;
    for (unsigned i = 0; i < p->n_preds; ++i) {
        if (p->preds[i].lane_rel == tgt || p->preds[i].lane_rel_end == tgt) {
            unsigned j = m++;
            while (j > 0 && p->preds[idx[j - 1]].s0_m > p->preds[i].s0_m) {
                idx[j] = idx[j - 1];
                --j;
            }
            idx[j] = i;
        }
    }
    const double hl = 0.5 * p->cfg.host_length_m;
    const double need = p->cfg.host_length_m + 2.0 * p->cfg.d_min_m;
    /* gap j: follower = veh[j-1], leader = veh[j]; j = 0 .. m */
#define GAP_F(j) ((j) > 0u ? &p->preds[idx[(j) - 1u]] : NULL)
#define GAP_L(j) ((j) < m ? &p->preds[idx[(j)]] : NULL)
    unsigned beside = m;
    for (unsigned j = 0; j < m; ++j) {
        if (p->preds[idx[j]].s0_m >= 0.0) {
            beside = j;
            break;
        }
    }
    unsigned pick = beside;
    lcp_gap_t kind = LCP_GAP_BESIDE;
    if (b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) {
        int up = b == LCP_BEH_ACCELERATE;
        for (unsigned n = 0; n <= m; ++n) {
            unsigned j = up ? n : m - n;
            const lcp_prediction_t *F = GAP_F(j);
            const lcp_prediction_t *L = GAP_L(j);
            int placed = up ? (F != NULL && F->s0_m + 0.5 * F->length_m + hl > 0.0)
                            : (L != NULL && L->s0_m - 0.5 * L->length_m - hl < 0.0);
            double size = (F != NULL && L != NULL) ? L->s0_m - F->s0_m - 0.5 * (L->length_m + F->length_m) : 1e9;
            if (placed && size >= need) {
                pick = j;
                kind = up ? LCP_GAP_AHEAD : LCP_GAP_BEHIND;
                break;
            }
        }
    }
    *follower = GAP_F(pick);
    *leader = GAP_L(pick);
#undef GAP_F
#undef GAP_L
    return kind;
}

/* Plan a lateral move from the host's current lateral state to d_target (tick frame). */
static void plan_lateral(const lcp_planner_t *p, const tick_t *k, double d0, double vd0, double ad0, double d_target,
                         int target_rel, double t_min, double t_max, int checked, double extra_margin_m,
                         lcp_lat_result_t *res)
{
    lcp_lat_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.d0_m = d0;
    pb.vd0_mps = vd0;
    pb.ad0_mps2 = ad0;
    pb.d_target_m = d_target;
    pb.v0_mps = k->v;
    pb.a0_mps2 = lcp_clamp(p->prev_accel_mps2, p->cfg.a_min_mps2, p->cfg.a_max_mps2);
    pb.vT_mps = fmin(k->v, p->cfg.v_max_mps);
    pb.kappa_road_1pm = k->in->host.curvature_1pm;
    pb.t_min_s = t_min;
    pb.t_max_s = t_max;
    pb.sample_offsets = 1;
    pb.scene = checked ? &p->scene : NULL;
    pb.preds = p->preds;
    pb.mask = ~(uint64_t)0;
    pb.target_lane_rel = (int8_t)target_rel;
    pb.extra_margin_m = extra_margin_m;
    /* Schmitt trigger on the follower bound: a change that was not feasible on the last
     * tick becomes feasible only with 20 % to spare, so feasibility does not flicker at
     * the threshold. */
    pb.follower_brake_max_mps2 = p->cfg.follower_brake_max_mps2 * (p->lc_feasible_prev ? 1.0 : 0.8);
    lcp_lat_plan(&p->cfg, &pb, (int)p->cfg.full_enumeration, res);
}

/* Tick-frame view of the committed plan from t onwards. */
static void plan_from_now(const lcp_planner_t *p, const tick_t *k, double t, lcp_host_traj_t *h)
{
    const lcp_host_traj_t *pl = &p->plan;
    memset(h, 0, sizeof *h);
    if (t < pl->lon_T_s) {
        lcp_poly_shift(&pl->lon, t, &h->lon);
        h->lon.c[0] = 0.0;
        h->lon_T_s = pl->lon_T_s - t;
    } else {
        lcp_poly_t dv;
        lcp_poly_deriv(&pl->lon, &dv);
        h->lon.n = 2;
        h->lon.c[1] = lcp_poly_eval(&dv, pl->lon_T_s);
        h->lon_T_s = 0.0;
    }
    if (t < pl->lat_T_s) {
        lcp_poly_shift(&pl->lat, t, &h->lat);
        h->lat_T_s = pl->lat_T_s - t;
    } else {
        h->lat.n = 1;
        h->lat.c[0] = lcp_poly_eval(&pl->lat, pl->lat_T_s);
        h->lat_T_s = 0.0;
    }
    h->lat.c[0] -= k->lane_d_road;
}

/* Commit a tick-frame lateral plan as the plan (stored in the road frame). */
static void commit_plan(lcp_planner_t *p, const tick_t *k, const lcp_host_traj_t *traj, double T)
{
    p->plan = *traj;
    p->plan.lat.c[0] += k->lane_d_road;
    p->plan_t0_us = k->now_us;
    p->t_lateral_s = T;
}

static double plan_t(const lcp_planner_t *p, const tick_t *k)
{
    return (double)(k->now_us - p->plan_t0_us) * 1e-6;
}

/* Lateral state of the committed plan at t (road frame). */
static void plan_lat_state(const lcp_planner_t *p, double t, double *d, double *vd, double *ad)
{
    lcp_poly_t d1;
    lcp_poly_t d2;
    double tc = fmin(t, p->plan.lat_T_s);
    lcp_poly_deriv(&p->plan.lat, &d1);
    lcp_poly_deriv(&d1, &d2);
    *d = lcp_poly_eval(&p->plan.lat, tc);
    *vd = t < p->plan.lat_T_s ? lcp_poly_eval(&d1, tc) : 0.0;
    *ad = t < p->plan.lat_T_s ? lcp_poly_eval(&d2, tc) : 0.0;
}

static void finish_segment(lcp_planner_t *p, lcp_segment_t seg, lcp_reason_t why, lcp_outputs_t *out)
{
    p->segment = seg;
    out->reason = why;
    p->have_lon_plan = 0;
    p->confirm_count = 0;
    p->unsafe_count = 0;
}

/* ---- segment 1 ---------------------------------------------------------------- */

/* Segment 2 from the current state into the target lane, fully checked. */
static void plan_change_now(lcp_planner_t *p, const tick_t *k, int tgt, lcp_lat_result_t *lat)
{
    plan_lateral(p, k, k->d_tick, k->vd_tick, 0.0, (double)tgt * k->in->host.lane_width_m, tgt, k->cfg->lat_t_min_s,
                 k->cfg->lat_t_max_s, 1, k->cfg->start_margin_m, lat);
    p->lc_feasible_prev = (uint8_t)(lat->found != 0);
}

/* Segment-1 plan for accelerate or decelerate toward its gap. */
static void plan_adjust(const lcp_planner_t *p, const tick_t *k, int tgt, lcp_behaviour_t b, lcp_lon_result_t *res,
                        const lcp_prediction_t **gl, const lcp_prediction_t **gf, lcp_gap_t *gap)
{
    const lcp_config_t *cfg = k->cfg;
    *gap = choose_gap(p, tgt, b, gl, gf);
    lcp_lon_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.v0_mps = k->v;
    pb.a0_mps2 = lcp_clamp(p->prev_accel_mps2, cfg->a_min_mps2, cfg->a_max_mps2);
    pb.dv_sign = b == LCP_BEH_ACCELERATE ? 1 : -1;
    const lcp_prediction_t *ref = b == LCP_BEH_ACCELERATE ? *gf : *gl;
    if (ref != NULL) {
        pb.ref.kind = b == LCP_BEH_ACCELERATE ? -1 : 1;
        pb.ref.s0_m = ref->s0_m;
        pb.ref.v0_mps = ref->v0_mps;
        pb.ref.a_mps2 = ref->a_mps2;
        pb.ref.half_lengths_m = 0.5 * (cfg->host_length_m + ref->length_m);
    }
    pb.gap_leader = *gl;
    pb.gap_follower = *gf;
    pb.scene = &p->scene;
    pb.own_lane_mask = lanes_mask(p, 0, 0);
    pb.lat_d_m = k->d_tick;
    lcp_lon_plan(cfg, &pb, (int)cfg->full_enumeration, res);
}


static void behaviour_segment(lcp_planner_t *p, tick_t *k, uint8_t allowed)
{
    const lcp_config_t *cfg = k->cfg;
    lcp_outputs_t *out = k->out;
    const lcp_request_t *rq = &k->in->request;
    int tgt = side_sign(p->side);

    if (!k->request_ok || rq->direction != p->side) {
        p->counters.cancels++;
        finish_segment(p, LCP_SEG_CANCELLED, LCP_REASON_CANCEL_WITHDRAWN, out);
        return;
    }
    if (!k->host_ok || !k->lane_ok || !k->objects_ok) {
        p->counters.cancels++;
        finish_segment(p, LCP_SEG_CANCELLED, LCP_REASON_CANCEL_INPUT, out);
        p->armed = 1; /* retry when the inputs are back */
        return;
    }
    double t_in = (double)(k->now_us - p->seg_start_us) * 1e-6;
    double need_m = k->v * cfg->lat_t_min_s + cfg->d_min_m;
    int too_late = rq->has_end && (rq->dist_to_end_m < need_m ||
                                   (rq->time_to_end_s > 0.0 && rq->time_to_end_s < cfg->lat_t_min_s));
    if (t_in > cfg->max_behaviour_s || too_late || !target_lane_exists(&k->in->host, p->side)) {
        p->counters.cancels++;
        finish_segment(p, LCP_SEG_CANCELLED, LCP_REASON_CANCEL_NO_GAP, out);
        return;
    }

    /* Behaviours in the classifier's order (restricted to the category), each checked
     * for feasibility only when reached: the first feasible one is chosen. Wait is
     * always feasible. Change-now needs a feasible segment-2 plan; accelerate and
     * decelerate need a feasible segment-1 plan. With full_enumeration every plan is
     * computed every tick (the benchmark baseline); the choice is the same. */
    lcp_lat_result_t lat;
    memset(&lat, 0, sizeof lat);
    int lat_done = 0;
    lcp_lon_result_t lon[LCP_BEHAVIOURS];
    memset(lon, 0, sizeof lon);
    uint8_t lon_done = 0;
    const lcp_prediction_t *gl[LCP_BEHAVIOURS] = {NULL, NULL, NULL, NULL};
    const lcp_prediction_t *gf[LCP_BEHAVIOURS] = {NULL, NULL, NULL, NULL};
    lcp_gap_t gaps[LCP_BEHAVIOURS] = {LCP_GAP_NONE, LCP_GAP_NONE, LCP_GAP_NONE, LCP_GAP_NONE};
    const int full = cfg->full_enumeration != 0u;
    if (full) {
        plan_change_now(p, k, tgt, &lat);
        lat_done = 1;
        for (unsigned b = LCP_BEH_ACCELERATE; b <= LCP_BEH_DECELERATE; ++b) {
            plan_adjust(p, k, tgt, (lcp_behaviour_t)b, &lon[b], &gl[b], &gf[b], &gaps[b]);
            lon_done |= LCP_BEH_BIT(b);
        }
    }
    lcp_behaviour_t first = lcp_behaviour_select(out->scores, allowed, 0);
    uint8_t excluded = 0;
    lcp_behaviour_t b = LCP_BEH_NONE;
    for (unsigned round = 0; round < LCP_BEHAVIOURS; ++round) {
        lcp_behaviour_t cand = lcp_behaviour_select(out->scores, allowed, excluded);
        if (cand == LCP_BEH_NONE || cand == LCP_BEH_WAIT) {
            b = LCP_BEH_WAIT;
            break;
        }
        if (cand == LCP_BEH_LANE_CHANGE) {
            if (!lat_done) {
                plan_change_now(p, k, tgt, &lat);
                lat_done = 1;
            }
            if (lat.found) {
                b = cand;
                break;
            }
        } else {
            if (!(lon_done & LCP_BEH_BIT(cand))) {
                plan_adjust(p, k, tgt, cand, &lon[cand], &gl[cand], &gf[cand], &gaps[cand]);
                lon_done |= LCP_BEH_BIT(cand);
            }
            if (lon[cand].found) {
                b = cand;
                break;
            }
        }
        excluded |= LCP_BEH_BIT(cand);
    }
    /* Accelerate and decelerate end in a change: check it each tick so it starts as soon
     * as it is feasible. */
    if ((b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) && (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) &&
        !lat_done) {
        plan_change_now(p, k, tgt, &lat);
        lat_done = 1;
    }
    for (unsigned i = 0; i < LCP_BEHAVIOURS; ++i) {
        out->candidates = (uint16_t)(out->candidates + lon[i].evaluated);
        out->feasible = (uint16_t)(out->feasible + lon[i].feasible);
    }
    out->candidates = (uint16_t)(out->candidates + lat.evaluated);
    out->feasible = (uint16_t)(out->feasible + lat.feasible);
    p->behaviour = b;
    out->reason = b == first ? LCP_REASON_SELECTED : LCP_REASON_FALLBACK;
    if (first == LCP_BEH_LANE_CHANGE && lat_done && !lat.found && lat.rejected_follower) {
        out->reason = LCP_REASON_FOLLOWER_BRAKE;
    }
    if (b == LCP_BEH_WAIT && first != LCP_BEH_WAIT && out->reason != LCP_REASON_FOLLOWER_BRAKE) {
        out->reason = LCP_REASON_NO_FEASIBLE;
    }

    /* Gap report and the longitudinal command of segment 1. */
    const lcp_prediction_t *L = NULL;
    const lcp_prediction_t *F = NULL;
    if (b == LCP_BEH_ACCELERATE || b == LCP_BEH_DECELERATE) {
        p->gap = gaps[b];
        L = gl[b];
        F = gf[b];
        p->lon_plan = lon[b].s;
        p->lon_T_s = lon[b].T_s;
        p->t_behaviour_s = lon[b].T_s;
        p->have_lon_plan = 1;
        lcp_poly_t a;
        lcp_poly_deriv(&p->lon_plan, &a);
        lcp_poly_deriv(&a, &a);
        /* The plan may leave v_set on purpose; only the own-lane leader limits it. */
        k->a_cmd = fmin(lcp_poly_eval(&a, fmin(T_LOOK_S, p->lon_T_s)), follow_accel_to(p, k->v, 0, 0, cfg->v_max_mps));
    } else {
        p->gap = choose_gap(p, tgt, b, &L, &F);
        p->have_lon_plan = 0;
        p->t_behaviour_s = 0.0;
        k->a_cmd = follow_accel(p, k->v, 0, 0);
    }
    p->gap_leader_id = L != NULL ? L->id : LCP_NO_ID;
    p->gap_follower_id = F != NULL ? F->id : LCP_NO_ID;
    p->follower_brake_mps2 = lat.found ? lat.follower_brake_mps2 : 0.0;
    k->d_ref_preview = 0.0;

    /* Start segment 2 when allowed, feasible, not preferring to wait: confirmed N ticks. */
    int start = (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) && lat.found && b != LCP_BEH_WAIT;
    if (!start) {
        p->confirm_count = 0;
        return;
    }
    p->confirm_count++;
    if (p->confirm_count < cfg->start_confirm_ticks) {
        out->reason = LCP_REASON_GAP_CONFIRMING;
        return;
    }
    p->gap = LCP_GAP_BESIDE;
    if (lat.leader_index >= 0) {
        p->gap_leader_id = p->preds[lat.leader_index].id;
    }
    if (lat.follower_index >= 0) {
        p->gap_follower_id = p->preds[lat.follower_index].id;
    }
    commit_plan(p, k, &lat.traj, lat.T_s);
    p->origin_d_road_m = k->lane_d_road;
    p->target_d_road_m = k->lane_d_road + (double)tgt * k->in->host.lane_width_m;
    p->segment = LCP_SEG_MOTION;
    p->unsafe_count = 0;
    p->counters.lane_changes++;
    out->reason = LCP_REASON_MOTION_STARTED;
}

/* ---- segment 2 and abort ------------------------------------------------------- */

/* Decide between finishing and returning; commit the choice. */
static void finish_or_abort(lcp_planner_t *p, tick_t *k, lcp_reason_t abort_reason)
{
    double t = plan_t(p, k);
    double d;
    double vd;
    double ad;
    plan_lat_state(p, t, &d, &vd, &ad);
    double d_tick = d - k->lane_d_road;
    double to_target = p->target_d_road_m - k->lane_d_road;
    double to_origin = p->origin_d_road_m - k->lane_d_road;
    int tgt_rel = (int)lround(to_target / k->in->host.lane_width_m);
    int org_rel = (int)lround(to_origin / k->in->host.lane_width_m);
    double progress = fabs(d - p->origin_d_road_m) / fmax(fabs(p->target_d_road_m - p->origin_d_road_m), 0.1);

    lcp_lat_result_t fin;
    lcp_lat_result_t ab;
    double rest = fmax(1.0, p->t_lateral_s - t);
    plan_lateral(p, k, d_tick, vd, ad, to_target, tgt_rel, fmax(1.0, rest - 1.0), rest + 1.0, 1, 0.0, &fin);
    plan_lateral(p, k, d_tick, vd, ad, to_origin, org_rel, ABORT_T_MIN_S, ABORT_T_MAX_S, 1, 0.0, &ab);
    k->out->candidates = (uint16_t)(k->out->candidates + fin.evaluated + ab.evaluated);
    k->out->feasible = (uint16_t)(k->out->feasible + fin.feasible + ab.feasible);
    if (fin.found && (progress >= 0.5 || !ab.found)) {
        commit_plan(p, k, &fin.traj, fin.T_s);
        p->segment = LCP_SEG_MOTION;
        k->out->reason = LCP_REASON_FINISH_SAFER;
    } else if (ab.found) {
        commit_plan(p, k, &ab.traj, ab.T_s);
        p->segment = LCP_SEG_ABORTING;
        p->counters.aborts++;
        k->out->reason = abort_reason;
    } else {
        /* Neither is clear: return unchecked (the origin lane is where we came from)
         * and brake comfortably. */
        plan_lateral(p, k, d_tick, vd, ad, to_origin, org_rel, ABORT_T_MIN_S, ABORT_T_MAX_S, 0, 0.0, &ab);
        if (ab.found) {
            commit_plan(p, k, &ab.traj, ab.T_s);
        }
        p->segment = LCP_SEG_ABORTING;
        p->counters.aborts++;
        k->out->reason = LCP_REASON_NO_SAFE_OPTION;
    }
    p->unsafe_count = 0;
}

static void lateral_segment(lcp_planner_t *p, tick_t *k)
{
    const lcp_config_t *cfg = k->cfg;
    lcp_outputs_t *out = k->out;
    int aborting = p->segment == LCP_SEG_ABORTING;
    double t = plan_t(p, k);
    double goal = aborting ? p->origin_d_road_m : p->target_d_road_m;
    double d_host_road = k->lane_d_road + k->d_tick;
    int inputs_lost = !k->host_ok || !k->lane_ok || !k->objects_ok;

    if (t >= p->t_lateral_s && (fabs(d_host_road - goal) < DONE_TOL_M || t >= p->t_lateral_s + DONE_GRACE_S)) {
        finish_segment(p, aborting ? LCP_SEG_CANCELLED : LCP_SEG_COMPLETE,
                       aborting ? LCP_REASON_ABORT_DONE : LCP_REASON_COMPLETE, out);
        if (aborting) {
            p->armed = 1; /* the request still stands: try again from the origin lane */
        }
        k->a_cmd = follow_accel(p, k->v, 0, 0);
        k->d_ref_preview = 0.0;
        return;
    }
    if (!aborting) {
        int withdrawn = !k->request_ok || k->in->request.direction != p->side;
        lcp_host_traj_t h;
        plan_from_now(p, k, t, &h);
        const lcp_check_t chk = {~(uint64_t)0, 0.0, h.lat_T_s};
        int unsafe = lcp_scene_collides(&p->scene, &h, 0.0, cfg->horizon_s, &chk, NULL) ||
                     lcp_collision_ics(cfg, &h, h.lat_T_s, p->preds, p->n_preds);
        p->unsafe_count = unsafe ? p->unsafe_count + 1u : 0u;
        if (inputs_lost) {
            finish_or_abort(p, k, LCP_REASON_ABORT_INPUT);
        } else if (withdrawn) {
            finish_or_abort(p, k, LCP_REASON_CANCEL_WITHDRAWN);
        } else if (p->unsafe_count >= cfg->abort_confirm_ticks) {
            finish_or_abort(p, k, LCP_REASON_ABORT_GAP_CLOSED);
        } else {
            out->reason = unsafe ? LCP_REASON_UNSAFE_CONFIRMING : LCP_REASON_MOTION;
        }
        t = plan_t(p, k);
    } else {
        out->reason = LCP_REASON_ABORTING;
    }
    /* Track the (possibly new) plan. */
    lcp_poly_t a;
    lcp_poly_deriv(&p->plan.lon, &a);
    lcp_poly_deriv(&a, &a);
    double a_plan = t + T_LOOK_S < p->plan.lon_T_s ? lcp_poly_eval(&a, t + T_LOOK_S) : 0.0;
    double to_target = (p->segment == LCP_SEG_ABORTING ? p->origin_d_road_m : p->target_d_road_m) - k->lane_d_road;
    int lane_goal = (int)lround(to_target / k->in->host.lane_width_m);
    k->a_cmd = fmin(a_plan, follow_accel_to(p, k->v, 0, lane_goal, cfg->v_max_mps));
    if (inputs_lost || out->reason == LCP_REASON_NO_SAFE_OPTION) {
        k->a_cmd = fmin(k->a_cmd, cfg->invalid_decel_mps2);
    }
    double tp = t + PURSUIT_PREVIEW_S;
    double d_ref = tp < p->plan.lat_T_s ? lcp_poly_eval(&p->plan.lat, tp) : lcp_poly_eval(&p->plan.lat, p->plan.lat_T_s);
    k->d_ref_preview = d_ref - k->lane_d_road;
}

/* ---- outputs ------------------------------------------------------------------- */

static void fill_preview(const lcp_planner_t *p, const tick_t *k, lcp_outputs_t *out)
{
    lcp_host_traj_t h;
    if (p->segment == LCP_SEG_MOTION || p->segment == LCP_SEG_ABORTING) {
        plan_from_now(p, k, plan_t(p, k), &h);
    } else {
        memset(&h, 0, sizeof h);
        if (p->segment == LCP_SEG_BEHAVIOUR && p->have_lon_plan) {
            h.lon = p->lon_plan;
            h.lon_T_s = p->lon_T_s;
        } else {
            h.lon.n = 2;
            h.lon.c[1] = k->v;
        }
        h.lat.n = 1;
        h.lat.c[0] = 0.0;
    }
    out->preview_count = LCP_PREVIEW_POINTS;
    for (unsigned i = 0; i < LCP_PREVIEW_POINTS; ++i) {
        double t = k->cfg->preview_dt_s * (double)i;
        double s;
        double d;
        double v;
        double vd;
        lcp_host_traj_at(&h, t, &s, &d, &v, &vd);
        out->preview[i].t_s = t;
        out->preview[i].s_m = s;
        out->preview[i].d_m = d;
        out->preview[i].v_mps = v;
    }
}

static void pattern_step(lcp_planner_t *p, tick_t *k, lcp_side_t side)
{
    double now_col[LCP_PATTERN_ROWS];
    double fut[LCP_PATTERN_FUT_COLS][LCP_PATTERN_ROWS];
    const lcp_host_t *h = &k->in->host;
    lcp_pattern_column(k->cfg, h, &k->in->request, k->in->objects, k->in->object_count, side, now_col);
    lcp_object_t *objs = p->work_objects;
    for (unsigned f = 0; f < LCP_PATTERN_FUT_COLS; ++f) {
        double tau = (double)(f + 1u);
        for (unsigned i = 0; i < p->n_preds; ++i) {
            double s;
            double d;
            double v;
            lcp_predict_at(&p->preds[i], tau, &s, &d, &v);
            objs[i] = k->in->objects[i];
            objs[i].rel_s_m = s - k->v * tau;
            objs[i].rel_d_m = d - h->lat_offset_m;
            objs[i].rel_vs_mps = v - k->v;
        }
        lcp_request_t rq = k->in->request;
        rq.dist_to_end_m = fmax(0.0, rq.dist_to_end_m - k->v * tau);
        rq.time_to_end_s = rq.time_to_end_s > 0.0 ? fmax(1e-3, rq.time_to_end_s - tau) : 0.0;
        lcp_pattern_column(k->cfg, h, &rq, objs, p->n_preds, side, fut[f]);
    }
    lcp_pattern_update(&p->pattern, k->now_us, now_col, &fut[0][0]);
    lcp_behaviour_scores(&k->cfg->weights[0][0][0], &p->pattern.P[0][0], k->out->scores);
    memcpy(k->out->pattern_now, now_col, sizeof now_col);
}

lcp_err_t lcp_planner_tick(lcp_planner_t *p, uint64_t now_us, const lcp_inputs_t *inputs, lcp_outputs_t *out)
{
    if (p == NULL || inputs == NULL || out == NULL) {
        if (out != NULL) {
            memset(out, 0, sizeof *out);
        }
        return LCP_ERR_NULL;
    }
    memset(out, 0, sizeof *out);
    if (p->magic != LCP_PLANNER_MAGIC) {
        out->reason = LCP_REASON_BAD_INPUT;
        out->input_error = LCP_ERR_NOT_INIT;
        return LCP_ERR_NOT_INIT;
    }
    tick_t k;
    memset(&k, 0, sizeof k);
    k.cfg = &p->cfg;
    k.out = out;
    k.now_us = now_us;
    lcp_err_t ierr = lcp_inputs_sanitize(inputs, &p->work_inputs, &p->counters.objects_dropped);
    k.in = &p->work_inputs;
    k.dt_s = p->cfg.tick_s;
    if (p->have_last) {
        if (now_us <= p->last_us || now_us - p->last_us > LCP_MAX_TICK_GAP_US) {
            if (ierr == LCP_OK) {
                ierr = LCP_ERR_TIME;
            }
            p->counters.time_errors++;
            reset_state(p);
        } else {
            k.dt_s = (double)(now_us - p->last_us) * 1e-6;
        }
    }
    p->last_us = now_us;
    p->have_last = 1;
    p->counters.ticks++;
    if (ierr != LCP_OK) {
        p->counters.input_errors++;
    }
    out->input_error = ierr;
    out->tick = p->counters.ticks;

    const lcp_host_t *h = &k.in->host;
    k.host_ok = (k.in->valid & LCP_VALID_HOST) != 0u;
    k.lane_ok = (k.in->valid & LCP_VALID_LANE) != 0u;
    k.objects_ok = (k.in->valid & LCP_VALID_OBJECTS) != 0u;
    k.request_ok = (k.in->valid & LCP_VALID_REQUEST) != 0u;
    k.v = h->speed_mps;
    k.lane_d_road = lcp_lane_centre_road(h);
    k.d_tick = h->lat_offset_m;
    k.vd_tick = h->speed_mps * sin(h->heading_err_rad);
    p->host_s_road_m += k.v * k.dt_s;

    lcp_tracks_update(p, now_us, k.in);
    lcp_scene_build(&p->cfg, p->preds, p->n_preds, &p->scene);
    out->grid8 = lcp_grid_occupancy(&p->cfg, h, k.in->objects, k.in->object_count);

    /* One-tick segments fall back to idle. */
    if (p->segment == LCP_SEG_COMPLETE || p->segment == LCP_SEG_CANCELLED) {
        p->segment = LCP_SEG_IDLE;
        p->side = LCP_SIDE_NONE;
        p->behaviour = LCP_BEH_NONE;
        p->gap = LCP_GAP_NONE;
    }
    const lcp_request_t *rq = &k.in->request;
    if (!k.request_ok || rq->direction == LCP_SIDE_NONE) {
        p->armed = 1;
    }
    lcp_side_t side = p->segment != LCP_SEG_IDLE ? p->side : (k.request_ok ? rq->direction : LCP_SIDE_NONE);
    out->state5 = lcp_grid_state5(out->grid8, side);
    uint8_t allowed = 0;
    out->category = side != LCP_SIDE_NONE ? lcp_state_category(out->state5, &allowed) : LCP_CAT_NONE;
    out->allowed = allowed;
    pattern_step(p, &k, side);

    out->reason = ierr != LCP_OK ? LCP_REASON_BAD_INPUT : LCP_REASON_IDLE;
    if (p->segment == LCP_SEG_IDLE && k.request_ok && rq->direction != LCP_SIDE_NONE && p->armed) {
        if (!target_lane_exists(h, rq->direction)) {
            out->reason = LCP_REASON_NO_TARGET_LANE;
        } else if (!k.host_ok || !k.lane_ok || !k.objects_ok) {
            out->reason = LCP_REASON_INPUT_INVALID;
        } else {
            p->segment = LCP_SEG_BEHAVIOUR;
            p->side = rq->direction;
            p->seg_start_us = now_us;
            p->confirm_count = 0;
            p->armed = 0;
        }
    }
    switch (p->segment) {
    case LCP_SEG_BEHAVIOUR:
        behaviour_segment(p, &k, allowed);
        break;
    case LCP_SEG_MOTION:
    case LCP_SEG_ABORTING:
        lateral_segment(p, &k);
        break;
    default:
        k.a_cmd = follow_accel(p, k.v, 0, 0);
        k.d_ref_preview = 0.0;
        break;
    }
    if (p->segment == LCP_SEG_IDLE || p->segment == LCP_SEG_COMPLETE || p->segment == LCP_SEG_CANCELLED) {
        if (p->segment == LCP_SEG_IDLE && !k.objects_ok) {
            k.a_cmd = fmin(k.a_cmd, 0.0); /* blind: never speed up */
        }
    }
    if (!k.host_ok) {
        k.a_cmd = p->cfg.invalid_decel_mps2;
    }

    /* Tracking and the output envelope. */
    double kappa = lcp_track_pursuit(k.v, k.d_tick, k.lane_ok ? h->heading_err_rad : 0.0, k.d_ref_preview,
                                     PURSUIT_PREVIEW_S, h->curvature_1pm);
    if (!k.lane_ok) {
        kappa = p->prev_curv_1pm; /* no lane: hold the wheel */
    }
    double a = k.a_cmd;
    lcp_track_envelope(&p->cfg, k.v, k.dt_s, p->prev_accel_mps2, p->prev_curv_1pm, &a, &kappa, &p->counters.envelope);
    p->prev_accel_mps2 = a;
    p->prev_curv_1pm = kappa;
    out->accel_mps2 = a;
    out->curvature_1pm = kappa;
    out->steer_angle_rad = lcp_track_steer(&p->cfg, kappa);
    out->segment = p->segment;
    out->side = p->segment == LCP_SEG_IDLE ? LCP_SIDE_NONE : p->side;
    out->behaviour = p->segment == LCP_SEG_IDLE ? LCP_BEH_NONE : p->behaviour;
    out->active = (uint8_t)(p->segment == LCP_SEG_BEHAVIOUR || p->segment == LCP_SEG_MOTION ||
                            p->segment == LCP_SEG_ABORTING);
    out->gap = p->segment == LCP_SEG_IDLE ? LCP_GAP_NONE : p->gap;
    out->gap_leader_id = p->segment == LCP_SEG_IDLE ? LCP_NO_ID : p->gap_leader_id;
    out->gap_follower_id = p->segment == LCP_SEG_IDLE ? LCP_NO_ID : p->gap_follower_id;
    out->t_behaviour_s = p->segment == LCP_SEG_BEHAVIOUR ? p->t_behaviour_s : 0.0;
    out->t_lateral_s = (p->segment == LCP_SEG_MOTION || p->segment == LCP_SEG_ABORTING) ? p->t_lateral_s : 0.0;
    out->follower_brake_mps2 = p->segment == LCP_SEG_IDLE ? 0.0 : p->follower_brake_mps2;
    fill_preview(p, &k, out);
    return ierr;
}
