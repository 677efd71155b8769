/* SPDX-License-Identifier: Apache-2.0 */
/* The candidate searches stop at the first feasible candidate in cost order and judge the
 * later ones cheapest-to-fail first (the end of a duration once, the follower's response
 * first after it rejected the cheapest, the gap before the bounds and the cost). Their
 * answers must be those of the full evaluation, which checks every candidate with every
 * check in the documented order (full_enumeration): on random dense scenes, the same
 * choice bit for bit and, when nothing is found, the same veto and follower rejection;
 * for lcp_lon_plan also a brute-force search written here from its description. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "planner_state.h"
#include "plan/longitudinal.h"
#include "sim_helper.h"

static lcp_planner_t P;

static double urand(double lo, double hi)
{
    return lo + (hi - lo) * (double)rand() / RAND_MAX;
}

/* A random dense three-lane scene, the planner ticked once on it (the world built);
 * with lane_end, the host's lane ends 60 to 400 m ahead (a mandatory change, which holds
 * the host to the braking of its stop until it crosses: host_brake_mps2 > 0). */
static lcp_state_t *random_scene(unsigned k, int lane_end)
{
    sim_t w;
    sim_init(&w, urand(18.0, 30.0), 1, 3);
    int n = 6 + rand() % 18;
    for (int i = 0; i < n; ++i) {
        sim_add(&w, (uint16_t)(i + 1), rand() % 3, urand(-70.0, 70.0), urand(14.0, 32.0));
    }
    if (lane_end) {
        w.request.direction = LCP_SIDE_LEFT;
        w.request.has_end = 1;
        w.request.mandatory = 1;
        w.request.lane_ends = 1;
        w.request.dist_to_end_m = urand(60.0, 400.0);
    }
    lcp_inputs_t in;
    lcp_outputs_t out;
    sim_inputs(&w, &in);
    lcp_planner_tick(&P, 1000000u + (uint64_t)k * 20000u, &in, &out);
    return (lcp_state_t *)(void *)&P;
}

static void lat_both(lcp_state_t *s, int tgt, lcp_check_id_t check, int full, lcp_lat_result_t *r)
{
    s->cfg.full_enumeration = (unsigned)full;
    lcp_change_plan(s, s->world.d_m, s->world.vd_mps, 0.0, (double)tgt * s->world.in->host.lane_width_m, tgt,
                    s->cfg.lat_t_min_s, s->cfg.lat_t_max_s, check, r);
    s->cfg.full_enumeration = 0u;
}

static void lat_plan_as_full_evaluation(int lane_end)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = 25.0;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    srand(4242);
    unsigned found = 0;
    unsigned vetoes[LCP_VETO_COUNT_];
    memset(vetoes, 0, sizeof vetoes);
    const lcp_check_id_t checks[] = {LCP_CHECK_START, LCP_CHECK_CONTINUE, LCP_CHECK_FINISH, LCP_CHECK_RETURN};
    for (unsigned k = 0; k < 150u; ++k) {
        lcp_state_t *s = random_scene(k, lane_end);
        for (unsigned c = 0; c < sizeof checks / sizeof checks[0]; ++c) {
            for (int tgt = -1; tgt <= 1; tgt += 2) {
                lcp_lat_result_t a;
                lcp_lat_result_t b;
                lat_both(s, tgt, checks[c], 0, &a);
                lat_both(s, tgt, checks[c], 1, &b);
                assert_int_equal(a.found, b.found);
                assert_int_equal(a.evaluated, b.evaluated);
                if (a.found) {
                    ++found;
                    assert_memory_equal(&a.traj, &b.traj, sizeof a.traj);
                    assert_memory_equal(&a.T_s, &b.T_s, sizeof a.T_s);
                    assert_memory_equal(&a.cost, &b.cost, sizeof a.cost);
                    assert_memory_equal(&a.follower_brake_mps2, &b.follower_brake_mps2, sizeof a.follower_brake_mps2);
                    assert_int_equal(a.follower_index, b.follower_index);
                    assert_int_equal(a.leader_index, b.leader_index);
                } else {
                    assert_int_equal(a.veto, b.veto);
                    assert_int_equal(a.rejected_follower, b.rejected_follower);
                    vetoes[a.veto]++;
                }
            }
        }
    }
    /* the shortcuts were exercised: plans found, and rejected by the end's and by the
     * response's judgement as well as by the scene */
    assert_true(found >= 20u);
    assert_true(vetoes[LCP_VETO_CONFLICT] >= 5u);
    assert_true(vetoes[LCP_VETO_FOLLOWER_BRAKE] + vetoes[LCP_VETO_LEADER_BRAKE] + vetoes[LCP_VETO_SAME_GAP] >= 5u);
}

static void test_lat_plan_as_full_evaluation(void **state)
{
    (void)state;
    lat_plan_as_full_evaluation(0);
}

/* The same before a lane end: the end's judgement with the host braking until it crosses
 * (lcp_fb_cand_rejects) rejects later candidates before their cost is exact. */
static void test_lat_plan_as_full_evaluation_at_a_lane_end(void **state)
{
    (void)state;
    lat_plan_as_full_evaluation(1);
}

/* lcp_lon_plan by brute force from the public pieces (the header's description): every
 * sampled (T, vT) within the bounds, ending in the gap with d_min to both and a follower
 * within follower_brake_max, clear of the own lane's objects; the cheapest, the first of
 * equal costs. Returns 1 with *best, or 0. */
static int lon_reference(const lcp_config_t *cfg, const lcp_lon_problem_t *pb, lcp_lon_result_t *best)
{
    int found = 0;
    unsigned nt = lcp_config_lon_t_count(cfg);
    int kmax = (int)cfg->lon_dv_count;
    for (unsigned it = 0; it < nt; ++it) {
        for (int k = pb->dv_sign > 0 ? 1 : -kmax; k <= (pb->dv_sign > 0 ? kmax : -1); ++k) {
            double T = cfg->lon_t_min_s + cfg->lon_t_step_s * (double)it;
            double vT = pb->v0_mps + cfg->lon_dv_step_mps * (double)k;
            lcp_host_traj_t h;
            memset(&h, 0, sizeof h);
            if (vT < 0.0 || vT > cfg->v_max_mps || lcp_quartic_lon(pb->v0_mps, pb->a0_mps2, vT, 0.0, T, &h.lon) != LCP_OK ||
                !lcp_lon_within_bounds(cfg, &h.lon, T)) {
                continue;
            }
            double sT = lcp_poly_eval(&h.lon, T);
            double os;
            double ov;
            if (pb->gap_leader != NULL) {
                lcp_predict_lon_at(pb->gap_leader, T, &os, &ov);
                if (os - sT - 0.5 * (cfg->host_length_m + pb->gap_leader->length_m) < cfg->d_min_m) {
                    continue;
                }
            }
            if (pb->gap_follower != NULL) {
                lcp_predict_lon_at(pb->gap_follower, T, &os, &ov);
                double gap = sT - os - 0.5 * (cfg->host_length_m + pb->gap_follower->length_m);
                if (gap < cfg->d_min_m ||
                    lcp_follower_brake_need(cfg, gap, ov, vT < cfg->v_set_mps ? vT : cfg->v_set_mps) > cfg->follower_brake_max_mps2) {
                    continue;
                }
            }
            h.lon_T_s = T;
            h.lat.n = 1;
            h.lat.c[0] = pb->lat_d_m;
            const lcp_check_t chk = {pb->own_lane_mask, cfg->start_margin_m, 0.0};
            if (lcp_scene_collides(pb->scene, &h, 0.0, T, &chk, NULL)) {
                continue;
            }
            double cost = lcp_lon_cost(cfg, &h.lon, T, &pb->ref);
            if (!found || cost < best->cost) {
                found = 1;
                best->s = h.lon;
                best->T_s = T;
                best->vT_mps = vT;
                best->cost = cost;
            }
        }
    }
    return found;
}

static void test_lon_plan_as_full_evaluation(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    cfg.v_set_mps = 25.0;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    srand(99);
    unsigned found = 0;
    unsigned none = 0;
    for (unsigned k = 0; k < 300u; ++k) {
        lcp_state_t *s = random_scene(k, 0);
        const lcp_world_t *w = &s->world;
        lcp_lon_problem_t pb;
        memset(&pb, 0, sizeof pb);
        pb.v0_mps = w->v_mps;
        pb.dv_sign = (k % 2u) ? 1 : -1;
        pb.gap_leader = w->n > 0u && rand() % 4 ? &w->preds[(unsigned)rand() % w->n] : NULL;
        pb.gap_follower = w->n > 1u && rand() % 4 ? &w->preds[(unsigned)rand() % w->n] : NULL;
        const lcp_prediction_t *ref = pb.dv_sign > 0 ? pb.gap_follower : pb.gap_leader;
        if (ref != NULL) {
            pb.ref.kind = pb.dv_sign > 0 ? -1 : 1;
            pb.ref.s0_m = ref->s0_m;
            pb.ref.v0_mps = ref->v0_mps;
            pb.ref.a_mps2 = ref->a_mps2;
            pb.ref.half_lengths_m = 0.5 * (cfg.host_length_m + ref->length_m);
        }
        pb.scene = &s->world.scene;
        pb.own_lane_mask = lcp_world_lane_mask(w, 0, 0);
        pb.lat_d_m = w->d_m;
        lcp_lon_result_t a;
        lcp_lon_result_t b;
        assert_int_equal(lcp_lon_plan(&s->cfg, &pb, 0, &a), LCP_OK);
        memset(&b, 0, sizeof b);
        b.found = lon_reference(&s->cfg, &pb, &b);
        assert_int_equal(a.found, b.found);
        if (a.found) {
            ++found;
            assert_memory_equal(&a.s, &b.s, sizeof a.s);
            assert_memory_equal(&a.T_s, &b.T_s, sizeof a.T_s);
            assert_memory_equal(&a.vT_mps, &b.vT_mps, sizeof a.vT_mps);
            assert_memory_equal(&a.cost, &b.cost, sizeof a.cost);
        } else {
            ++none;
        }
    }
    assert_true(found >= 20u);
    assert_true(none >= 20u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lat_plan_as_full_evaluation),
        cmocka_unit_test(test_lat_plan_as_full_evaluation_at_a_lane_end),
        cmocka_unit_test(test_lon_plan_as_full_evaluation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
