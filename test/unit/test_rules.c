/* SPDX-License-Identifier: Apache-2.0 */
/* The rule set of the decision layer (lcp_rules.h): for each rule a scene built to
 * trigger it reports it as lcp_outputs_t.limiting_rule, and with the rule disabled in the
 * configuration (rules_disabled) it never does - and the run differs, so the rule bound
 * the command. The bus side (LCP_STATUS.LimitingRule decoded with cantools) is
 * test/py/test_rules.py. */
#include "test_util.h"

#include <string.h>

#include "scenario_run.h"
#include "util.h"

static lcp_planner_t P;

typedef void (*scene_fn_t)(lcp_config_t *cfg, sim_t *w, double *duration_s);

/* Waiting beside a gap that moves with the host (all at 25 m/s), the follower 5.4 m
 * behind the host's rear: the wait moves the host to its place in the gap. */
static void scene_gap_position(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 25.0;
    sim_init(w, 25.0, 1, 3);
    (void)sim_add(w, 1, 0, -10.0, 25.0);
    (void)sim_add(w, 2, 0, 52.0, 25.0);
    w->request.direction = LCP_SIDE_RIGHT;
    *duration_s = 10.0;
}

/* Classifier weights that rank lane change > wait > decelerate > accelerate whatever the
 * scene (bias only), so the wait's rules are seen apart from the hand-set weights. */
static void rank_by_bias(lcp_config_t *cfg)
{
    static const double bias[LCP_BEHAVIOURS] = {2.0, 1.0, 0.0, 0.5}; /* LC, WAIT, ACC, DEC */
    memset(cfg->weights, 0, sizeof cfg->weights);
    for (unsigned b = 0; b < LCP_BEHAVIOURS; ++b) {
        for (unsigned col = 0; col < LCP_PATTERN_COLS; ++col) {
            cfg->weights[b][LCP_PR_BIAS][col] = (lcp_real_t)bias[b];
        }
    }
}

/* A discretionary wait for a faster target lane whose follower is far enough back but
 * closing (test_decisions: test_wait_matches_a_faster_target_lane). */
static void scene_flow_up(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 30.0;
    cfg->follower_brake_max_mps2 = 2.0;
    cfg->wait_patience_s = 0.0;
    rank_by_bias(cfg);
    sim_init(w, 24.0, 1, 3);
    w->request.direction = LCP_SIDE_LEFT;
    (void)sim_add(w, 1, 1, 50.0 + 0.5 * (4.7 + 4.5), 26.0);
    (void)sim_add(w, 2, 2, -(60.0 + 0.5 * (4.7 + 4.5)), 31.0);
    *duration_s = 10.0;
}

/* A mandatory accelerate toward a gap whose leader is slower than the host
 * (test_decisions: test_mandatory_accelerate_follows_its_gaps_leader). */
static void scene_gap_leader(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 33.33;
    sim_init(w, 31.8, 1, 3);
    (void)sim_add(w, 1, 0, -6.0, 28.6);
    (void)sim_add(w, 2, 0, 47.0, 25.0);
    (void)sim_add(w, 3, 0, 107.0, 25.0);
    w->request = (lcp_request_t){LCP_SIDE_RIGHT, 1, 645.0, 0.0, 1, 0};
    *duration_s = 4.0;
}

/* The same scene as a discretionary change: the paper's accelerate toward its gap, the
 * plan of eq. (5) binding. */
static void scene_accelerate(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    scene_gap_leader(cfg, w, duration_s);
    w->request = (lcp_request_t){LCP_SIDE_RIGHT, 0, 0.0, 0.0, 0, 0};
}

/* A mandatory wait beside a dense target lane 7 m/s slower (test_decisions:
 * test_mandatory_wait_slows_to_the_target_flow). */
static void scene_flow_match(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 30.0;
    sim_init(w, 30.0, 1, 2);
    int n = LCP_MAX_OBJECTS < 8 ? LCP_MAX_OBJECTS : 8;
    for (int i = 0; i < n; ++i) {
        (void)sim_add(w, (uint16_t)(i + 1), 0, -12.0 + 9.0 * i, 23.0);
    }
    w->request = (lcp_request_t){LCP_SIDE_RIGHT, 1, 2000.0, 0.0, 1, 0};
    *duration_s = 6.0;
}

/* No request; a car beside in the left lane whose turn signal says it moves into the
 * host's lane (test_decisions: test_signalling_car_beside_is_no_leader). */
static void scene_yield(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 25.0;
    sim_init(w, 25.0, 1, 3);
    sim_add(w, 1, 2, 2.0, 24.0)->signal = LCP_OBJ_CHANGE_RIGHT;
    *duration_s = 3.0;
}

/* Lane keeping behind a slower car: the own lane's law. */
static void scene_lane_law(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 30.0;
    sim_init(w, 30.0, 1, 3);
    (void)sim_add(w, 1, 1, 40.0, 22.0);
    *duration_s = 4.0;
}

/* Lane keeping at 30 m/s beside a car in the right lane at 18 m/s, 150 m ahead: passed at
 * most adjacent_dv_max_mps faster. */
static void scene_adjacent(lcp_config_t *cfg, sim_t *w, double *duration_s)
{
    cfg->v_set_mps = 30.0;
    sim_init(w, 30.0, 1, 3);
    (void)sim_add(w, 1, 0, 150.0, 18.0);
    *duration_s = 3.0;
}

typedef struct {
    lcp_rule_t rule;
    scene_fn_t scene;
} rule_case_t;

static const rule_case_t k_cases[] = {
    {LCP_RULE_GAP_POSITION, scene_gap_position}, {LCP_RULE_FLOW_UP, scene_flow_up},
    {LCP_RULE_GAP_LEADER, scene_gap_leader},     {LCP_RULE_FLOW_MATCH, scene_flow_match},
    {LCP_RULE_YIELD, scene_yield},               {LCP_RULE_LANE_LAW, scene_lane_law},
    {LCP_RULE_ADJACENT, scene_adjacent},         {LCP_RULE_BEHAVIOUR_PLAN, scene_accelerate},
    {LCP_RULE_OWN_LEADER, scene_flow_up},
};

static void run_case(const rule_case_t *c, uint32_t disabled, run_result_t *r)
{
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    sim_t w;
    double duration_s = 0.0;
    c->scene(&cfg, &w, &duration_s);
    cfg.rules_disabled = disabled;
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    run_scenario(&P, &w, duration_s, NULL, NULL, r);
}

static void test_each_rule_binds_in_its_scene_and_not_when_disabled(void **state)
{
    (void)state;
    for (unsigned i = 0; i < sizeof k_cases / sizeof k_cases[0]; ++i) {
        const rule_case_t *c = &k_cases[i];
        run_result_t on;
        run_result_t off;
        run_case(c, 0u, &on);
        run_case(c, LCP_RULE_BIT(c->rule), &off);
        print_message("%-16s bound %4u ticks; disabled: %u ticks, run %s\n", lcp_rule_name(c->rule),
                      on.rules_seen[c->rule], off.rules_seen[c->rule], on.hash != off.hash ? "differs" : "SAME");
        assert_true(on.rules_seen[c->rule] > 0u);
        assert_int_equal(off.rules_seen[c->rule], 0u);
        assert_true(on.hash != off.hash);
    }
}

/* Objects lost: the comfortable deceleration bounds the command (INPUT_LOSS); host
 * motion lost: it is the command, whatever the other rules say. */
static void test_input_loss_binds(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_int_equal(lcp_planner_init(&P, &cfg), LCP_OK);
    sim_t w;
    sim_init(&w, 30.0, 1, 3);
    lcp_inputs_t in;
    lcp_outputs_t out;
    sim_inputs(&w, &in);
    assert_int_equal(lcp_planner_tick(&P, 1000000u, &in, &out), LCP_OK);
    assert_int_equal(out.limiting_rule, LCP_RULE_LANE_LAW);
    for (unsigned k = 1; k < 100u; ++k) {
        in.valid = (uint8_t)(in.valid & ~LCP_VALID_OBJECTS);
        (void)lcp_planner_tick(&P, 1000000u + 20000u * k, &in, &out);
    }
    assert_int_equal(out.limiting_rule, LCP_RULE_INPUT_LOSS);
    assert_float_equal(out.accel_mps2, -cfg.input_loss_decel_mps2, 1e-9);
}

static void test_only_bound_rules_can_be_disabled(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    assert_int_equal(cfg.rules_disabled, 0u);
    cfg.rules_disabled = LCP_RULES_DISABLEABLE;
    const char *bad = NULL;
    assert_int_equal(lcp_config_validate(&cfg, &bad), LCP_OK);
    static const lcp_rule_t safety[] = {LCP_RULE_NONE, LCP_RULE_HOLD_BRAKE, LCP_RULE_LANE_END, LCP_RULE_INPUT_LOSS,
                                        LCP_RULE_ENVELOPE};
    for (unsigned i = 0; i < sizeof safety / sizeof safety[0]; ++i) {
        cfg.rules_disabled = LCP_RULE_BIT(safety[i]);
        assert_int_equal(lcp_config_validate(&cfg, &bad), LCP_ERR_CONFIG);
        assert_string_equal(bad, "rules_disabled");
    }
    cfg.rules_disabled = LCP_RULE_BIT(LCP_RULE_COUNT_);
    assert_int_equal(lcp_config_validate(&cfg, &bad), LCP_ERR_CONFIG);
}

static void test_rule_names(void **state)
{
    (void)state;
    for (unsigned i = 0; i < LCP_RULE_COUNT_; ++i) {
        const char *n = lcp_rule_name((lcp_rule_t)i);
        assert_string_not_equal(n, "?");
        for (unsigned j = 0; j < i; ++j) {
            assert_string_not_equal(n, lcp_rule_name((lcp_rule_t)j));
        }
    }
    assert_string_equal(lcp_rule_name(LCP_RULE_COUNT_), "?");
    assert_string_equal(lcp_rule_name(LCP_RULE_FLOW_UP), "flow_up");
    assert_true(LCP_RULE_COUNT_ <= 32); /* LCP_STATUS.LimitingRule has 5 bits; rules_disabled 32 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_rule_binds_in_its_scene_and_not_when_disabled),
        cmocka_unit_test(test_input_loss_binds),
        cmocka_unit_test(test_only_bound_rules_can_be_disabled),
        cmocka_unit_test(test_rule_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
