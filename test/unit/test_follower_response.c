/* SPDX-License-Identifier: Apache-2.0 */
/* The new follower's response model of the start check (plan/follower.c) against the
 * car-following laws of SUMO's traffic, each written here independently of lib/:
 *  - Krauss (SUMO's default): the safe speed v_safe = -b tau + sqrt((b tau)^2 + v_l^2 +
 *    2 b g) for equal decelerations b = 4.5 m/s^2, tau = 1 s, minGap 2.5 m; per 0.1 s step
 *    the follower brakes (v - v_safe) / dt, at most b;
 *  - IDM (Treiber 2000) with SUMO's car: a = 2.6, b = 4.5, T = 1 s, s0 = 2.5 m, delta 4,
 *    desired speed 36 m/s;
 *  - EIDM's law (Salles 2020, the ACC model of Treiber and Kesting: IIDM blended with the
 *    constant-acceleration heuristic, coolness 0.99) with the same car, the leader's
 *    acceleration taken as 0.
 * For a table of (gap, follower speed, host speed, host acceleration), each law responds
 * at once and after lcp's reaction time (the follower at constant speed, the host at its
 * acceleration meanwhile). Where lcp accepts the gap (and the start's other gates pass:
 * d_min, follower_min_gap_s), Krauss and EIDM brake at most 2 m/s^2 and IDM at most
 * 3 m/s^2 (IDM over-reacts to a faster car cutting in close); where all of them brake
 * little, lcp accepts nearly always. */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "lcp/lcp.h"
#include "plan/lateral.h"
#include "pred_helper.h"
#include "util.h"

static double sstar(double vf, double vh, double a, double b, double T, double s0)
{
    double s = vf * T + vf * (vf - vh) / (2.0 * sqrt(a * b));
    return s0 + (s > 0.0 ? s : 0.0);
}

static double krauss_decel(double g, double vf, double vh)
{
    const double b = 4.5, tau = 1.0, min_gap = 2.5, dt = 0.1;
    double gn = g - min_gap;
    if (gn <= 0.0) {
        return b;
    }
    double v_safe = -b * tau + sqrt(b * tau * b * tau + vh * vh + 2.0 * b * gn);
    double d = (vf - v_safe) / dt;
    return d < 0.0 ? 0.0 : (d > b ? b : d);
}

static double idm_decel(double g, double vf, double vh)
{
    const double a = 2.6, b = 4.5, v0 = 36.0;
    if (g <= 0.0) {
        return 9.0;
    }
    double z = sstar(vf, vh, a, b, 1.0, 2.5) / g;
    double acc = a * (1.0 - pow(vf / v0, 4.0) - z * z);
    return acc < 0.0 ? -acc : 0.0;
}

static double eidm_decel(double g, double vf, double vh)
{
    const double a = 2.6, b = 4.5, v0 = 36.0, c = 0.99;
    if (g <= 0.0) {
        return 9.0;
    }
    double z = sstar(vf, vh, a, b, 1.0, 2.5) / g;
    double a_free = a * (1.0 - pow(vf / v0, 4.0));
    double a_iidm = z >= 1.0 ? a * (1.0 - z * z) : (a_free > 0.0 ? a_free * (1.0 - pow(z, 2.0 * a / a_free)) : 0.0);
    /* CAH with a leader that keeps its speed (a_l = 0) */
    double dv = vf - vh;
    double a_cah = dv > 0.0 ? -dv * dv / (2.0 * g) : 0.0;
    double acc = a_iidm >= a_cah ? a_iidm : (1.0 - c) * a_iidm + c * (a_cah + b * tanh((a_iidm - a_cah) / b));
    return acc < 0.0 ? -acc : 0.0;
}

/* The two states the model and the references respond in: now, and after tau_s with the
 * follower at its speed and the host at its acceleration. */
typedef struct {
    double g, vf, vh;
} st_t;

static void states(double g, double vf, double vh, double ah, double tau_s, st_t s[2])
{
    s[0] = (st_t){g, vf, vh};
    double vh1 = vh + ah * tau_s;
    s[1] = (st_t){g + (vh - vf) * tau_s + 0.5 * ah * tau_s * tau_s, vf, vh1 > 0.0 ? vh1 : 0.0};
}

static void test_response_law_against_krauss_idm_eidm(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    static const double vfs[] = {10, 15, 20, 25, 30, 33};
    static const double dvs[] = {-5, -3, -1, 0, 1, 3, 5};
    static const double ahs[] = {-1, 0, 1};
    static const double gaps[] = {3, 5, 8, 12, 16, 20, 25, 30, 35, 40, 50, 60, 70, 80};
    unsigned accepted = 0, idm_over_2 = 0, easy = 0, easy_accepted = 0;
    double worst_krauss = 0.0, worst_idm = 0.0, worst_eidm = 0.0;
    for (unsigned i = 0; i < sizeof vfs / sizeof vfs[0]; ++i) {
        for (unsigned j = 0; j < sizeof dvs / sizeof dvs[0]; ++j) {
            double vf = vfs[i];
            double vh = vf + dvs[j];
            for (unsigned k = 0; k < sizeof ahs / sizeof ahs[0]; ++k) {
                for (unsigned m = 0; m < sizeof gaps / sizeof gaps[0]; ++m) {
                    st_t s[2];
                    states(gaps[m], vf, vh, ahs[k], (double)cfg.follower_reaction_s, s);
                    double need = 0.0, kr = 0.0, idm = 0.0, eidm = 0.0;
                    for (unsigned q = 0; q < 2; ++q) {
                        need = fmax(need, (double)lcp_follower_response_need(&cfg, (lcp_real_t)s[q].g,
                                                                             (lcp_real_t)s[q].vf, (lcp_real_t)s[q].vh));
                        kr = fmax(kr, krauss_decel(s[q].g, s[q].vf, s[q].vh));
                        idm = fmax(idm, idm_decel(s[q].g, s[q].vf, s[q].vh));
                        eidm = fmax(eidm, eidm_decel(s[q].g, s[q].vf, s[q].vh));
                    }
                    int gates = gaps[m] >= fmax((double)cfg.d_min_m, (double)cfg.follower_min_gap_s * vf);
                    int ok = gates && need + (double)cfg.follower_response_margin_mps2 <=
                                          (double)cfg.follower_response_brake_mps2;
                    if (ok) {
                        ++accepted;
                        worst_krauss = fmax(worst_krauss, kr);
                        worst_idm = fmax(worst_idm, idm);
                        worst_eidm = fmax(worst_eidm, eidm);
                        idm_over_2 += idm > 2.0;
                    }
                    if (gates && kr <= 0.0 && idm <= 1.0) {
                        ++easy;
                        easy_accepted += (unsigned)ok;
                    }
                }
            }
        }
    }
    print_message("accepted %u rows: Krauss <= %.2f, IDM <= %.2f (%u above 2), EIDM <= %.2f m/s^2; "
                  "%u of %u easy rows accepted\n",
                  accepted, worst_krauss, worst_idm, idm_over_2, worst_eidm, easy_accepted, easy);
    assert_true(accepted > 500u);
    assert_true(worst_krauss <= 2.0);
    assert_true(worst_eidm <= 2.0);
    assert_true(worst_idm <= 3.0);
    assert_true(idm_over_2 * 100u <= accepted); /* at most 1 % */
    assert_true(easy_accepted * 100u >= easy * 95u);
}

static void test_response_law_is_idm_at_the_desired_speed(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    /* a (s* / s)^2 with lcp's follower parameters, computed here: 30 m/s behind 28 m/s at 40 m */
    double s_star = 2.5 + 30.0 * 1.0 + 30.0 * 2.0 / (2.0 * sqrt(1.75 * 3.0));
    ASSERT_NEAR(lcp_follower_response_need(&cfg, 40.0, 30.0, 28.0), 1.75 * (s_star / 40.0) * (s_star / 40.0), 1e-4);
    /* a faster host: the closing term never takes s* below s0 */
    ASSERT_NEAR(lcp_follower_response_need(&cfg, 5.0, 10.0, 40.0), 1.75 * 0.25, 1e-5);
    assert_true(lcp_follower_response_need(&cfg, 0.0, 20.0, 20.0) >= LCP_BRAKE_INFEASIBLE_MPS2);
    assert_true(lcp_follower_response_need(&cfg, -3.0, 20.0, 20.0) >= LCP_BRAKE_INFEASIBLE_MPS2);
    /* the start room is where the law reaches the bound less the margin (equal speeds),
     * or the start room of follower_min_gap_s and d_min where that is larger (slow) */
    const double b = (double)(cfg.follower_response_brake_mps2 - cfg.follower_response_margin_mps2);
    for (double v = 5.0; v <= 40.0; v += 5.0) {
        double room = (double)lcp_follower_room_m(&cfg, (lcp_real_t)v);
        double need = (double)lcp_follower_response_need(&cfg, (lcp_real_t)room, (lcp_real_t)v, (lcp_real_t)v);
        if (room > 0.6 * v + 6.0 + 1e-6) {
            ASSERT_NEAR(need, b, 1e-4);
        } else {
            ASSERT_NEAR(room, 0.6 * v + 6.0, 1e-6);
            assert_true(need < b);
        }
    }
    /* a bound the margin eats: no gap is room enough */
    cfg.follower_response_brake_mps2 = LCP_R(0.25);
    assert_true(lcp_follower_room_m(&cfg, 20.0) >= LCP_FAR_M);
}

/* Minimum-jerk lateral move by D over T (the planner's quintic with zero end rates). */
static void min_jerk(lcp_poly_t *p, double D, double T)
{
    memset(p, 0, sizeof *p);
    p->n = 6;
    p->c[3] = (lcp_real_t)(10.0 * D / pow(T, 3.0));
    p->c[4] = (lcp_real_t)(-15.0 * D / pow(T, 4.0));
    p->c[5] = (lcp_real_t)(6.0 * D / pow(T, 5.0));
}

static void test_response_of_a_planned_change(void **state)
{
    (void)state;
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    const double T = 5.0, D = -3.5, vh = 27.0, ah = 0.4, vf = 29.0;
    lcp_host_traj_t h;
    memset(&h, 0, sizeof h);
    h.lon.n = 3;
    h.lon.c[1] = (lcp_real_t)vh;
    h.lon.c[2] = (lcp_real_t)(0.5 * ah);
    h.lon_T_s = (lcp_real_t)T;
    min_jerk(&h.lat, D, T);
    h.lat_T_s = (lcp_real_t)T;
    /* the host's side reaches the line (d = -1.75) when its centre is at -1.75 + w / 2:
     * solved here by bisection on the quintic */
    double target = D * 0.5 + 0.5 * (double)cfg.host_width_m, lo = 0.0, hi = T;
    for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi), u = mid / T;
        double d = D * (10.0 * pow(u, 3) - 15.0 * pow(u, 4) + 6.0 * pow(u, 5));
        if (d > target) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const double t_p = 0.5 * (lo + hi);
    for (double g0 = 20.0; g0 <= 80.0; g0 += 10.0) {
        lcp_prediction_t f = test_straight_prediction(-(g0 + 0.5 * (4.7 + 4.5)), D, vf, 0.0);
        double want = 0.0;
        for (int k = 0; k < 2; ++k) {
            double t = t_p + (k ? (double)cfg.follower_reaction_s : 0.0);
            double g = g0 + (vh - vf) * t + 0.5 * ah * t * t;
            double v_host = vh + ah * t;
            double z = sstar(vf, v_host, 1.75, 3.0, 1.0, 2.5) / g;
            want = fmax(want, g > 0.0 ? 1.75 * z * z : 1e3);
        }
        double got = (double)lcp_lat_follower_response(&cfg, &h, (lcp_real_t)T, &f, -1, (lcp_real_t)(0.5 * D), 0.0);
        /* the perception time is interpolated between the planner's samples */
        ASSERT_NEAR(got, want, 0.03 * want + 1e-3);
        /* a host that brakes at 2 m/s^2 until then leaves the follower less room */
        assert_true(lcp_lat_follower_response(&cfg, &h, (lcp_real_t)T, &f, -1, (lcp_real_t)(0.5 * D), 2.0) > got);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_response_law_against_krauss_idm_eidm),
        cmocka_unit_test(test_response_law_is_idm_at_the_desired_speed),
        cmocka_unit_test(test_response_of_a_planned_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
