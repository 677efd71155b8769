/* SPDX-License-Identifier: Apache-2.0 */
/* Input faults during a lane change, over the public API: for every input group x fault
 * kind x phase of the change, a car arrives in the target lane while the fault lasts.
 * Each case asserts: no collision, every output finite and inside the envelope, the fault
 * counted (lcp_counters_t.input_errors / objects_dropped) and reported
 * (outputs.input_error or the reason). The first case is the regression of a NaN lane
 * field marked valid in the middle of the lateral motion.
 *
 * Built twice: lcp_real_t = double (test_faults_motion) and float
 * (test_faults_motion_float). With the argument --table the binary prints the matrix
 * as a Markdown table (docs/faults.md is generated from it, test/py/test_fault_table.py
 * checks it is current). */
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario_run.h"

typedef enum { G_MOTION, G_LANE, G_REQUEST, G_OBJECTS, G_COUNT } group_t;
typedef enum { K_VALID_CLEARED, K_NAN, K_INF, K_COUNT } kind_t;
typedef enum { P_BEHAVIOUR, P_BEFORE_CROSSING, P_AT_CROSSING, P_AFTER_CROSSING, P_ABORTING, P_COUNT } phase_t;

static const char *const k_group[G_COUNT] = {"host motion", "host lane", "request", "object list"};
static const char *const k_kind[K_COUNT] = {"valid bit cleared", "NaN in one field, valid bit set",
                                            "infinity in one field, valid bit set"};
static const char *const k_phase[P_COUNT] = {"behaviour segment", "motion before the crossing",
                                             "motion across the lane line", "motion after the crossing",
                                             "aborting"};

#define FAULT_TICKS 10u   /* 200 ms */
#define RUN_TICKS 1000u   /* 20 s */
#define ARRIVE_ID 77u

typedef struct {
    int collided;
    int finite;
    int in_envelope;
    int fault_started;
    unsigned fault_ticks_reported; /* ticks of the fault whose input_error or reason says so */
    uint32_t input_errors;         /* counters.input_errors + objects_dropped during the run */
    int ended_in_lane;             /* the change ended (complete / cancelled / back) in a lane centre */
    lcp_segment_t seg_at_fault;
    unsigned aborts, completes;
    unsigned no_safe_option;       /* ticks with reason NO_SAFE_OPTION */
    double max_excursion_m;        /* farthest the host's centre went toward the target lane, from the
                                      fault's start until the change ended */
    double v_min_mps;              /* lowest host speed over the same span */
    int change_over;
} outcome_t;

static lcp_planner_t P;
static unsigned g_fault_ticks = FAULT_TICKS; /* length of the injected fault */
static unsigned g_lost_reason_tick; /* first tick of the fault with ABORT_INPUT / FINISH_SAFER, 0: none */

static void init_planner(lcp_config_t *cfg)
{
    lcp_config_default(cfg);
    cfg->v_set_mps = LCP_R(25.0);
    assert_int_equal(lcp_planner_init(&P, cfg), LCP_OK);
}

/* The bad value of a kind (NaN or infinity; unused for a cleared valid bit). */
static lcp_real_t bad_value(kind_t k)
{
    return k == K_NAN ? (lcp_real_t)NAN : (lcp_real_t)INFINITY;
}

static void inject(lcp_inputs_t *in, group_t g, kind_t k)
{
    static const uint8_t bits[G_COUNT] = {LCP_VALID_HOST, LCP_VALID_LANE, LCP_VALID_REQUEST, LCP_VALID_OBJECTS};
    if (k == K_VALID_CLEARED) {
        in->valid = (uint8_t)(in->valid & ~bits[g]);
        return;
    }
    lcp_real_t x = bad_value(k);
    switch (g) {
    case G_MOTION:
        in->host.speed_mps = x;
        break;
    case G_LANE:
        in->host.heading_err_rad = x;
        break;
    case G_REQUEST:
        in->request.has_end = 1u;
        in->request.dist_to_end_m = x;
        break;
    default:
        for (unsigned i = 0; i < in->object_count; ++i) {
            if (in->objects[i].id == ARRIVE_ID) {
                in->objects[i].rel_vs_mps = x; /* the arriving car's own record */
            }
        }
        if (in->object_count > 0u) {
            in->objects[0].rel_s_m = x;
        }
        break;
    }
}

/* Whether phase ph has begun at this tick (the host's d from the origin lane centre). */
static int phase_begins(phase_t ph, const lcp_outputs_t *o, unsigned motion_ticks, double d_from_origin, double lane_w)
{
    switch (ph) {
    case P_BEHAVIOUR:
        return o->segment == LCP_SEG_BEHAVIOUR;
    case P_BEFORE_CROSSING:
        return o->segment == LCP_SEG_MOTION && motion_ticks >= 25u;
    case P_AT_CROSSING: /* the fault spans the tick the host's centre crosses the line */
        return o->segment == LCP_SEG_MOTION && fabs(d_from_origin) > 0.45 * lane_w;
    case P_AFTER_CROSSING:
        return o->segment == LCP_SEG_MOTION && fabs(d_from_origin) > 0.6 * lane_w;
    default:
        return o->segment == LCP_SEG_ABORTING;
    }
}

/* A car that arrives in the target lane: fast and close behind while the host has not
 * crossed (it must return or wait), a following driver (IDM) once it has. */
static void arrive(sim_t *w, phase_t ph)
{
    if (ph == P_AFTER_CROSSING || ph == P_AT_CROSSING) {
        sim_obj_t *o = sim_add(w, ARRIVE_ID, 2, w->s - 30.0, 30.0);
        o->idm = 1;
        o->v_desired = 30.0;
    } else {
        sim_add(w, ARRIVE_ID, 2, w->s - 14.0, 33.0);
    }
}

/* A reason that names an input loss (or, for the request, its withdrawal; after the
 * crossing, the finish that input loss leads to). */
static int reason_reports_loss(group_t g, lcp_reason_t r)
{
    return r == LCP_REASON_INPUT_INVALID || r == LCP_REASON_ABORT_INPUT || r == LCP_REASON_CANCEL_INPUT ||
           r == LCP_REASON_FINISH_SAFER || (g == G_REQUEST && r == LCP_REASON_CANCEL_WITHDRAWN);
}

static void run_case(group_t g, kind_t k, phase_t ph, int fault_on, outcome_t *res)
{
    memset(res, 0, sizeof *res);
    g_lost_reason_tick = 0;
    res->finite = 1;
    res->in_envelope = 1;
    res->v_min_mps = 1e9;
    lcp_config_t cfg;
    init_planner(&cfg);
    static sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 1, 80.0, 25.0);
    w.request.direction = LCP_SIDE_LEFT;
    lcp_inputs_t in;
    lcp_outputs_t out;
    memset(&out, 0, sizeof out);
    unsigned motion_ticks = 0;
    unsigned fault_left = 0;
    int arrived = 0;
    double prev_a = 0.0;
    const double origin_d = w.d;
    for (unsigned i = 0; i < RUN_TICKS; ++i) {
        sim_inputs(&w, &in);
        if (fault_left > 0u && fault_on) {
            inject(&in, g, k);
        }
        lcp_err_t e = lcp_planner_tick(&P, 1000000u + (uint64_t)i * 20000u, &in, &out);
        if (fault_left > 0u && fault_on) {
            if ((e != LCP_OK && out.input_error == e) || reason_reports_loss(g, out.reason)) {
                res->fault_ticks_reported++;
            }
            if (g_lost_reason_tick == 0u &&
                (out.reason == LCP_REASON_ABORT_INPUT || out.reason == LCP_REASON_FINISH_SAFER)) {
                g_lost_reason_tick = g_fault_ticks - fault_left + 1u;
            }
            --fault_left;
        }
        if (!isfinite(out.accel_mps2) || !isfinite(out.curvature_1pm) || !isfinite(out.steer_angle_rad)) {
            res->finite = 0;
        }
        if (out.accel_mps2 < -cfg.decel_max_mps2 - 1e-4 || out.accel_mps2 > cfg.a_max_mps2 + 1e-4 ||
            fabs(out.curvature_1pm) * fmax(w.v, 5.0) * fmax(w.v, 5.0) > cfg.a_lat_max_mps2 + 1e-3 ||
            (i > 0u && fabs(out.accel_mps2 - prev_a) > cfg.jerk_max_mps3 * w.tick_s + 1e-4)) {
            res->in_envelope = 0;
        }
        prev_a = out.accel_mps2;
        if (getenv("FAULT_TRACE") != NULL && arrived && fault_on) { /* a debugging aid */
            printf("t=%.2f seg=%d reason=%d d=%.3f v=%.2f a=%.2f err=%d lane=%u off=%.3f\n", w.t, (int)out.segment,
                   (int)out.reason, w.d, w.v, (double)out.accel_mps2, (int)out.input_error, (unsigned)in.host.lane_index,
                   (double)in.host.lat_offset_m);
        }
        if (res->fault_started && !res->change_over) {
            if (out.segment == LCP_SEG_MOTION || out.segment == LCP_SEG_ABORTING) {
                res->max_excursion_m = fmax(res->max_excursion_m, w.d - origin_d);
                res->v_min_mps = fmin(res->v_min_mps, w.v);
            } else {
                res->change_over = 1;
            }
        }
        if (out.reason == LCP_REASON_NO_SAFE_OPTION) {
            res->no_safe_option++;
        }
        if (out.segment == LCP_SEG_MOTION) {
            ++motion_ticks;
        }
        if (out.segment == LCP_SEG_ABORTING && res->aborts == 0u) {
            res->aborts = 1u;
        }
        if (out.segment == LCP_SEG_COMPLETE) {
            res->completes++;
            w.request.direction = LCP_SIDE_NONE;
        }
        if (out.segment == LCP_SEG_CANCELLED || out.segment == LCP_SEG_COMPLETE) {
            res->ended_in_lane = fabs(w.d - (double)sim_lane(&w) * w.lane_width) < 0.6;
        }
        /* The arriving car: at the start of the phase, except aborting, whose abort it
         * causes (it arrives in the motion and the fault starts with the return). */
        if (!arrived && phase_begins(ph == P_ABORTING ? P_BEFORE_CROSSING : ph, &out, motion_ticks, w.d - origin_d,
                                     w.lane_width)) {
            arrive(&w, ph);
            arrived = 1;
        }
        if (!res->fault_started && arrived && phase_begins(ph, &out, motion_ticks, w.d - origin_d, w.lane_width)) {
            res->fault_started = 1;
            res->seg_at_fault = out.segment;
            fault_left = g_fault_ticks;
        }
        sim_step(&w, &out);
    }
    const lcp_counters_t *c = lcp_planner_counters(&P);
    res->input_errors = k == K_VALID_CLEARED ? c->inputs_invalid : c->input_errors + c->objects_dropped;
    res->collided = w.collided;
    res->in_envelope = res->in_envelope && c->envelope.not_finite == 0u;
}

/* The regression: NaN heading marked valid, 25 ticks into the lateral motion, a car at
 * 33 m/s 14 m behind in the target lane. The same run with a clean lane signal aborts
 * and returns; with the fault it must too. */
static void test_nan_lane_field_in_motion_does_not_collide(void **state)
{
    (void)state;
    outcome_t clean;
    run_case(G_LANE, K_NAN, P_BEFORE_CROSSING, 0, &clean);
    assert_true(clean.fault_started);
    assert_false(clean.collided);
    assert_int_equal(clean.aborts, 1u);
    assert_int_equal(clean.no_safe_option, 0u);
    outcome_t bad;
    run_case(G_LANE, K_NAN, P_BEFORE_CROSSING, 1, &bad);
    assert_true(bad.fault_started);
    assert_int_equal(bad.seg_at_fault, LCP_SEG_MOTION);
    assert_false(bad.collided);
    assert_true(bad.finite);
    assert_int_equal(bad.aborts, 1u);
    assert_true(bad.ended_in_lane);
    assert_int_equal(bad.fault_ticks_reported, FAULT_TICKS);
    assert_true(bad.input_errors >= FAULT_TICKS);
    /* The return is the clean one: no hold in the lane line, no braking for it. */
    assert_int_equal(bad.no_safe_option, 0u);
    assert_true(bad.change_over);
    ASSERT_NEAR(bad.max_excursion_m, clean.max_excursion_m, 0.05);
    assert_true(bad.v_min_mps > clean.v_min_mps - 0.5);
}

/* A lane field bad for longer than lane_hold_s: the estimate stands in for lane_hold_s,
 * then the lane counts as lost and the motion returns or finishes (the degradation of a
 * lane the sender marks invalid), without a collision. */
static void test_lane_fault_longer_than_the_hold_degrades(void **state)
{
    (void)state;
    outcome_t o;
    g_fault_ticks = 100u; /* 2 s */
    run_case(G_LANE, K_NAN, P_AFTER_CROSSING, 1, &o);
    g_fault_ticks = FAULT_TICKS;
    assert_true(o.fault_started);
    assert_false(o.collided);
    assert_true(o.finite && o.in_envelope);
    /* lane_hold_s = 0.3 s = 15 ticks of estimate, then lost on the 16th */
    assert_int_equal(g_lost_reason_tick, 16u);
}

/* Why a case fails its criteria (0: it passes). A rejected field (NaN, infinity) is
 * counted (counters.input_errors / objects_dropped) and reported (outputs.input_error)
 * on every tick; a valid bit cleared by the sender is counted (counters.inputs_invalid)
 * and named by the reason when it changes the decision (a return already under way goes
 * on as ABORTING). */
static int case_fails(kind_t k, phase_t ph, const outcome_t *o, const char **why)
{
    if (!o->fault_started) {
        *why = "phase never reached";
    } else if (o->collided) {
        *why = "collision";
    } else if (!o->finite) {
        *why = "output not finite";
    } else if (!o->in_envelope) {
        *why = "output outside the envelope";
    } else if (o->input_errors < FAULT_TICKS) {
        *why = "fault not counted";
    } else if (k == K_VALID_CLEARED ? (ph != P_ABORTING && o->fault_ticks_reported == 0u)
                                     : o->fault_ticks_reported != FAULT_TICKS) {
        *why = "fault not reported";
    } else {
        return 0;
    }
    return 1;
}

static void test_fault_matrix(void **state)
{
    (void)state;
    unsigned failed = 0;
    for (int g = 0; g < G_COUNT; ++g) {
        for (int k = 0; k < K_COUNT; ++k) {
            for (int ph = 0; ph < P_COUNT; ++ph) {
                outcome_t o;
                run_case((group_t)g, (kind_t)k, (phase_t)ph, 1, &o);
                const char *why = "";
                if (case_fails((kind_t)k, (phase_t)ph, &o, &why)) {
                    print_message("FAIL %s / %s / %s: %s\n", k_group[g], k_kind[k], k_phase[ph], why);
                    ++failed;
                }
            }
        }
    }
    assert_int_equal(failed, 0u);
}

static int print_table(void)
{
    printf("| input group | fault kind | phase | collisions | envelope | reported ticks | counted |\n");
    printf("|---|---|---|---|---|---|---|\n");
    int bad = 0;
    for (int g = 0; g < G_COUNT; ++g) {
        for (int k = 0; k < K_COUNT; ++k) {
            for (int ph = 0; ph < P_COUNT; ++ph) {
                outcome_t o;
                run_case((group_t)g, (kind_t)k, (phase_t)ph, 1, &o);
                const char *why = "";
                bad |= case_fails((kind_t)k, (phase_t)ph, &o, &why);
                printf("| %s | %s | %s | %d | %s | %u/%u | %u |\n", k_group[g], k_kind[k], k_phase[ph], o.collided,
                       o.finite && o.in_envelope ? "kept" : "VIOLATED", o.fault_ticks_reported, FAULT_TICKS,
                       (unsigned)o.input_errors);
            }
        }
    }
    return bad;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--table") == 0) {
        return print_table();
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nan_lane_field_in_motion_does_not_collide),
        cmocka_unit_test(test_lane_fault_longer_than_the_hold_degrades),
        cmocka_unit_test(test_fault_matrix),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
