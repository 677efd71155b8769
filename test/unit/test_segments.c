/* SPDX-License-Identifier: Apache-2.0 */
/* Segment 1 (quartic, eq. 4-5) and segment 2 (quintic, eq. 7-8). */
#include "test_util.h"

#include <string.h>

#include "lcp/lcp.h"
#include "private_api.h"
#include "pred_helper.h"

static lcp_config_t cfg;

static int setup(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    return 0;
}

/* Eq. (5) by composite Simpson with the reference evaluated pointwise. */
static double cost_by_quadrature(const lcp_poly_t *s, double T, const lcp_lon_ref_t *ref, unsigned n)
{
    lcp_poly_t v, a;
    lcp_poly_deriv(s, &v);
    lcp_poly_deriv(&v, &a);
    double r = cfg.d_min_m + cfg.alpha_s * (ref->v0_mps + ref->a_mps2 * T);
    double h = T / n, acc = 0.0;
    for (unsigned k = 0; k <= n; ++k) {
        double t = h * k;
        double x_ref = ref->s0_m + ref->v0_mps * t + 0.5 * ref->a_mps2 * t * t;
        double target = ref->kind > 0 ? x_ref - r - ref->half_lengths_m : x_ref + r + ref->half_lengths_m;
        double dd = target - lcp_poly_eval(s, t);
        double at = lcp_poly_eval(&a, t);
        double f = cfg.w_dist * dd * dd + cfg.w_acc * at * at;
        acc += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
    }
    return acc * h / 3.0;
}

static void test_lon_cost_closed_form(void **state)
{
    (void)state;
    ASSERT_NEAR(lcp_lon_reserve(&cfg, 25.0), 6.0 + 0.8 * 25.0, 1e-12); /* eq. (4) */
    lcp_lon_ref_t refs[3] = {
        {1, 40.0, 22.0, 0.0, 4.6},
        {-1, -20.0, 28.0, 0.5, 4.6},
        {1, 15.0, 30.0, -1.0, 4.6},
    };
    for (unsigned i = 0; i < 3; ++i) {
        for (double T = 1.0; T <= 8.0; T += 1.5) {
            lcp_poly_t s;
            lcp_quartic_lon(25.0, 0.3, 25.0 + (double)i - 1.0, 0.0, T, &s);
            double exact = lcp_lon_cost(&cfg, &s, T, &refs[i]);
            double num = cost_by_quadrature(&s, T, &refs[i], 2000);
            ASSERT_NEAR(exact, num, 1e-6 * fmax(1.0, num));
        }
    }
    /* Without a reference the cost is w_acc * integral a^2: for a linear speed change
     * at constant jerk... take a0 = 0, aT = 0, v 20 -> 22 over 2 s: a = 1.5 (1 - (2t/T - 1)^2)... */
    lcp_lon_ref_t none = {0, 0, 0, 0, 0};
    lcp_poly_t s, v, a;
    lcp_quartic_lon(20.0, 0.0, 22.0, 0.0, 2.0, &s);
    lcp_poly_deriv(&s, &v);
    lcp_poly_deriv(&v, &a);
    /* a(t) = 6 dv t (T - t) / T^3 = 1.5 t (2 - t); integral of a^2 on [0,2] = 2.25 * 16/15 = 2.4. */
    ASSERT_NEAR(lcp_poly_eval(&a, 1.0), 1.5, 1e-12);
    ASSERT_NEAR(lcp_lon_cost(&cfg, &s, 2.0, &none), cfg.w_acc * 2.4, 1e-9);
}

static void test_lon_bounds(void **state)
{
    (void)state;
    lcp_poly_t s;
    /* 20 -> 22 m/s over 2 s peaks at 1.5 m/s^2: inside [-3.5, 2]. 20 -> 26 over 2 s: 4.5 > 2. */
    lcp_quartic_lon(20.0, 0.0, 22.0, 0.0, 2.0, &s);
    assert_true(lcp_lon_within_bounds(&cfg, &s, 2.0));
    lcp_quartic_lon(20.0, 0.0, 26.0, 0.0, 2.0, &s);
    assert_false(lcp_lon_within_bounds(&cfg, &s, 2.0));
    /* Speed bound: ending above v_max is rejected even with gentle acceleration. */
    lcp_quartic_lon(35.0, 0.0, 37.0, 0.0, 8.0, &s);
    assert_false(lcp_lon_within_bounds(&cfg, &s, 8.0));
    /* Negative speed on the way: 2 -> 0 m/s with a strong initial deceleration. */
    lcp_quartic_lon(2.0, -3.4, 0.0, 0.0, 4.0, &s);
    assert_false(lcp_lon_within_bounds(&cfg, &s, 4.0));
}

/* A car in the lane to the right (d = -3.5 m) at constant speed, s0 ahead of the host. */
static lcp_prediction_t right_lane_car(double s0_m, double v_mps)
{
    lcp_prediction_t c;
    memset(&c, 0, sizeof c);
    c.s0_m = s0_m;
    c.v0_mps = v_mps;
    c.v_pace_mps = v_mps;
    c.length_m = 4.5;
    c.width_m = 1.8;
    c.d_of_s.n = 1;
    c.d_of_s.c[0] = -3.5;
    c.d_end_m = -3.5;
    c.s_span_m = 1e9;
    return c;
}

/* Segment 1 of a host at 25 m/s that decelerates into the gap behind `leader` (the only
 * object: sc is built from it; the own lane holds nobody). */
static lcp_lon_problem_t drop_behind(const lcp_prediction_t *leader, lcp_scene_t *sc)
{
    lcp_scene_build(&cfg, leader, 1, sc);
    lcp_lon_problem_t pb;
    memset(&pb, 0, sizeof pb);
    pb.v0_mps = 25.0;
    pb.dv_sign = -1;
    pb.ref = (lcp_lon_ref_t){1, leader->s0_m, leader->v0_mps, 0.0, 4.6};
    pb.gap_leader = leader;
    pb.scene = sc;
    pb.own_lane_mask = 0;
    return pb;
}

static void test_lon_plan_picks_cheapest_feasible(void **state)
{
    (void)state;
    /* Empty scene, decelerate behind a leader 30 m ahead at 20 m/s (host 25 m/s). The
     * pruned search (cost order, first feasible) must equal the exhaustive one. */
    lcp_prediction_t leader = right_lane_car(30.0, 20.0);
    lcp_scene_t sc;
    lcp_lon_problem_t pb = drop_behind(&leader, &sc);
    lcp_lon_result_t fast, full;
    lcp_lon_plan(&cfg, &pb, 0, &fast);
    lcp_lon_plan(&cfg, &pb, 1, &full);
    assert_true(fast.found && full.found);
    ASSERT_NEAR(fast.cost, full.cost, 0.0);
    ASSERT_NEAR(fast.T_s, full.T_s, 0.0);
    assert_true(fast.vT_mps < 25.0);
    assert_true(full.feasible >= fast.feasible);
    assert_true(full.evaluated == fast.evaluated); /* same grid sampled */
    /* The chosen profile ends at least d_min behind the leader. */
    double sT = lcp_poly_eval(&fast.s, fast.T_s);
    assert_true(30.0 + 20.0 * fast.T_s - sT - 4.6 >= cfg.d_min_m);
}

/* Strongest deceleration of profile s on [0, T], sampled densely (not lcp_poly_range). */
static double min_accel_sampled(const lcp_poly_t *s, double T)
{
    double mn = 1e9;
    for (int k = 0; k <= 2000; ++k) {
        double t = T * k / 2000.0, h = 1e-3;
        double a = (lcp_poly_eval(s, t + h) - 2.0 * lcp_poly_eval(s, t) + lcp_poly_eval(s, t - h)) / (h * h);
        mn = a < mn ? a : mn;
    }
    return mn;
}

/* a_floor_mps2: a discretionary decelerate takes no profile that brakes harder than the
 * floor. Dropping back behind a car beside the host at its 25 m/s, in plans of 3 s or
 * more: the cheapest profile brakes harder than 2 m/s^2 (2.6 at T = 4 s); with the floor
 * at -2 the chosen one does not (a longer, dearer one). */
static void test_lon_plan_keeps_its_floor(void **state)
{
    (void)state;
    lcp_prediction_t leader = right_lane_car(0.0, 25.0);
    lcp_scene_t sc;
    lcp_lon_problem_t pb = drop_behind(&leader, &sc);
    pb.t_min_s = 3.0;
    lcp_lon_result_t free_, floored;
    lcp_lon_plan(&cfg, &pb, 1, &free_);
    pb.a_floor_mps2 = -2.0;
    lcp_lon_plan(&cfg, &pb, 1, &floored);
    assert_true(free_.found && floored.found);
    print_message("floor: cheapest brakes at %.2f m/s^2 (T %.0f s), with the floor %.2f m/s^2 (T %.0f s)\n",
                  min_accel_sampled(&free_.s, free_.T_s), free_.T_s, min_accel_sampled(&floored.s, floored.T_s),
                  floored.T_s);
    assert_true(min_accel_sampled(&free_.s, free_.T_s) < -2.0);
    assert_true(min_accel_sampled(&floored.s, floored.T_s) >= -2.0 - 1e-6);
    assert_true(floored.cost >= free_.cost);
}

static void test_lat_curvature_and_slip(void **state)
{
    (void)state;
    /* Constant speed along s, d = c t^2: kappa(0) = 2c / v^2 exactly (x'=v, y'=0). */
    lcp_poly_t s = {{0, 20.0}, 2};
    lcp_poly_t d = {{0, 0, 0.5}, 3};
    ASSERT_NEAR(lcp_lat_curvature(&s, &d, 0.0), 1.0 / 400.0, 1e-15);
    /* A circle-like check at t > 0 against the plane-curve formula by finite differences. */
    double t = 1.3, h = 1e-4;
    double x1 = (lcp_poly_eval(&s, t + h) - lcp_poly_eval(&s, t - h)) / (2 * h);
    double y1 = (lcp_poly_eval(&d, t + h) - lcp_poly_eval(&d, t - h)) / (2 * h);
    double y2 = (lcp_poly_eval(&d, t + h) - 2 * lcp_poly_eval(&d, t) + lcp_poly_eval(&d, t - h)) / (h * h);
    ASSERT_NEAR(lcp_lat_curvature(&s, &d, t), x1 * y2 / pow(x1 * x1 + y1 * y1, 1.5), 1e-8);
    /* Slip bound eq. (8): lateral acceleration a_lat = kappa v^2. A 3.5 m change in 2 s at
     * 20 m/s peaks at 5.77 * 3.5 / 4 = 5.05 m/s^2 lateral: rejected (bound 2). In 6 s: 0.56: ok. */
    lcp_poly_t q;
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 2.0, &q);
    assert_false(lcp_lat_within_bounds(&cfg, &s, &q, 2.0, 0.0));
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 6.0, &q);
    assert_true(lcp_lat_within_bounds(&cfg, &s, &q, 6.0, 0.0));
    /* The slip bound includes the road: on a curve of radius 250 m at 20 m/s the road
     * alone uses 1.6 of 2 m/s^2; a 6 s change adds up to ~0.56 and must be rejected,
     * while its lateral acceleration d'' alone (0.56 < 2) would pass. */
    assert_false(lcp_lat_within_bounds(&cfg, &s, &q, 6.0, 1.0 / 250.0));
    /* At 30 m/s, v^2 = 900: kappa bound 0.00222; the road at 0.002 leaves 0.00022. */
    lcp_poly_t s30 = {{0, 30.0}, 2};
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 7.0, &q);
    assert_true(lcp_lat_within_bounds(&cfg, &s30, &q, 7.0, 0.0));
    assert_false(lcp_lat_within_bounds(&cfg, &s30, &q, 7.0, 0.002));
}

static void test_lat_cost_terms(void **state)
{
    (void)state;
    lcp_config_t c = cfg;
    lcp_poly_t s = {{0, 25.0}, 2}, d;
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 5.0, &d);
    /* Jerk alone: d''' = 60 h/T^3 (1 - 6u + 6u^2) -> integral = 720 h^2 / T^5. */
    c.w_jerk = 1;
    c.w_time = c.w_error = c.w_heading = c.w_smooth = 0;
    ASSERT_NEAR(lcp_lat_cost(&c, &s, &d, 5.0, 3.5, 0.0), 720.0 * 3.5 * 3.5 / 3125.0, 1e-9);
    /* Time and terminal error. */
    c.w_jerk = 0;
    c.w_time = 2.0;
    c.w_error = 10.0;
    ASSERT_NEAR(lcp_lat_cost(&c, &s, &d, 5.0, 3.3, 0.0), 10.0 + 10.0 * 0.04, 1e-9);
    /* Heading/curvature error is zero for a quintic that ends straight. */
    c.w_time = c.w_error = 0;
    c.w_heading = 1.0;
    ASSERT_NEAR(lcp_lat_cost(&c, &s, &d, 5.0, 3.5, 0.0), 0.0, 1e-15);
    /* Smoothness grows when the same change is done faster. */
    c.w_heading = 0;
    c.w_smooth = 1.0;
    lcp_poly_t d3;
    lcp_quintic(0, 0, 0, 3.5, 0, 0, 3.0, &d3);
    assert_true(lcp_lat_cost(&c, &s, &d3, 3.0, 3.5, 0.0) > lcp_lat_cost(&c, &s, &d, 5.0, 3.5, 0.0));
}

/* The gap an accelerate / decelerate aims for (lcp_world_gap): the next one ahead /
 * behind that holds the host and d_min on each side (4.7 + 12 = 16.7 m bumper to bumper),
 * even when it is shorter than a start needs (4.7 + (0.6 + 0.7) * 25 = 37.2 m here): the
 * host steps along a platoon gap by gap. Aiming for the first gap long enough to start
 * sent it for gaps out of the plan's reach, and it waited: 14 of 164 SUMO highway
 * episodes failed where 7 of 180 had (seeds 1-30, 2026-12-21). */
static void test_gap_aimed_for_is_the_next_long_enough(void **state)
{
    (void)state;
    static lcp_world_t w;
    static lcp_inputs_t in;
    memset(&w, 0, sizeof w);
    memset(&in, 0, sizeof in);
    /* ids 1..6 in the right lane (4.5 m cars at 25 m/s), centres s0; bumper gaps
     * 1-2: 40 m, 2-3: 25 m, 3-4: 12 m (beside), 4-5: 12 m, 5-6: 25 m */
    const double s0[6] = {-88.5, -44.0, -14.5, 2.0, 18.5, 48.0};
    for (unsigned i = 0; i < 6; ++i) {
        w.preds[i] = test_straight_prediction(s0[i], -3.5, 25.0, 0.0);
        w.preds[i].id = (uint16_t)(i + 1u);
        w.preds[i].lane_rel = -1;
        w.preds[i].lane_rel_end = -1;
    }
    w.n = 6;
    w.cfg = &cfg;
    w.in = &in;
    w.v_mps = 25.0;
    for (int mandatory = 0; mandatory <= 1; ++mandatory) {
        in.request.mandatory = (uint8_t)mandatory;
        const lcp_prediction_t *L = NULL;
        const lcp_prediction_t *F = NULL;
        assert_int_equal(lcp_world_gap(&w, -1, LCP_BEH_ACCELERATE, &L, &F), LCP_GAP_AHEAD);
        assert_non_null(L);
        assert_non_null(F);
        assert_int_equal(F->id, 5); /* past the 12 m gap between 4 and 5 */
        assert_int_equal(L->id, 6);
        assert_int_equal(lcp_world_gap(&w, -1, LCP_BEH_DECELERATE, &L, &F), LCP_GAP_BEHIND);
        assert_int_equal(L->id, 3); /* past the 12 m gap beside */
        assert_int_equal(F->id, 2);
        assert_int_equal(lcp_world_gap(&w, -1, LCP_BEH_WAIT, &L, &F), LCP_GAP_BESIDE);
        assert_int_equal(L->id, 4);
        assert_int_equal(F->id, 3);
    }
}

/* A return toward a lane that ends while the host's centre is still in the lane beside:
 * the request describes the lane the centre is in (the SUMO bridge, a map), so it says
 * no end, and the return crept past the end of an on-ramp (SUMO, traffic that makes no
 * room, seed 2 at 2000 veh/h/lane). The end the change left (plan.origin_end_s_road_m,
 * on the host's odometry) holds it: the law brakes at least as hard as a constant
 * deceleration that stops the front at the end (v^2 / (2 (dist - L/2)), closed form),
 * exactly as when the request reports that end itself; nothing for a hold in the lane
 * beside, when the origin lane does not end, or in the lateral motion out of it once the
 * centre has left it. */
static void test_return_toward_an_ending_lane_keeps_its_end(void **state)
{
    (void)state;
    static lcp_state_t p;
    static lcp_inputs_t in;
    memset(&p, 0, sizeof p);
    memset(&in, 0, sizeof in);
    p.cfg = cfg;
    p.world.cfg = &p.cfg;
    p.world.in = &in;
    p.world.request_ok = 1;
    in.host.lane_width_m = 3.5;
    in.request.direction = LCP_SIDE_LEFT; /* centre in the lane beside: no end reported */
    p.fsm.segment = LCP_SEG_ABORTING;
    p.seg2.plan.origin_d_road_m = 0.0;
    p.seg2.plan.origin_end_d_road_m = 0.0;
    p.seg2.plan.target_d_road_m = 3.5;
    p.world.lane_d_road_m = 3.5;
    p.world.d_m = -1.5; /* centre 2.0 m from lane 0's centre, 0.25 m past the line */
    const double speeds[3] = {2.3, 5.0, 10.0};
    const double dists[3] = {9.7, 25.0, 60.0};
    for (unsigned i = 0; i < 3; ++i) {
        p.world.v_mps = speeds[i];
        p.world.host_s_road_m = 890.0;
        p.seg2.plan.origin_end_s_road_m = 890.0 + dists[i];
        double a = lcp_change_lane_end_accel(&p);
        double stop = speeds[i] * speeds[i] / (2.0 * (dists[i] - 0.5 * cfg.host_length_m));
        assert_true(a < 0.0);
        assert_true(-a >= stop);
        /* the same law as for the end reported by the request */
        in.request.has_end = 1;
        in.request.lane_ends = 1;
        in.request.mandatory = 1;
        in.request.dist_to_end_m = dists[i];
        double a_reported = lcp_change_lane_end_accel(&p);
        in.request.has_end = 0;
        in.request.lane_ends = 0;
        in.request.mandatory = 0;
        assert_true(a == a_reported);
    }
    p.seg2.plan.origin_d_road_m = 3.5; /* a hold in the lane beside (its centre over the line) */
    assert_true(lcp_change_lane_end_accel(&p) >= LCP_NO_LIMIT_MPS2);
    p.seg2.plan.origin_d_road_m = 0.0;
    p.seg2.plan.origin_end_s_road_m = LCP_FAR_M; /* the lane left does not end */
    assert_true(lcp_change_lane_end_accel(&p) >= LCP_NO_LIMIT_MPS2);
    p.seg2.plan.origin_end_s_road_m = 899.7;
    p.fsm.segment = LCP_SEG_MOTION; /* on its way out, centre over the line */
    assert_true(lcp_change_lane_end_accel(&p) >= LCP_NO_LIMIT_MPS2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_lon_cost_closed_form, setup),
        cmocka_unit_test_setup(test_lon_bounds, setup),
        cmocka_unit_test_setup(test_lon_plan_picks_cheapest_feasible, setup),
        cmocka_unit_test_setup(test_lon_plan_keeps_its_floor, setup),
        cmocka_unit_test_setup(test_lat_curvature_and_slip, setup),
        cmocka_unit_test_setup(test_lat_cost_terms, setup),
        cmocka_unit_test_setup(test_gap_aimed_for_is_the_next_long_enough, setup),
        cmocka_unit_test_setup(test_return_toward_an_ending_lane_keeps_its_end, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
