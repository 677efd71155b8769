/* SPDX-License-Identifier: Apache-2.0 */
/* Input validation at every documented range end (the comments of lcp_types.h are the
 * reference): each host, lane and object field is accepted at both ends and refused just
 * outside them, NaN and infinity are LCP_ERR_NOT_FINITE, the lane offset is bounded by the
 * lane width, the lane count / index and the request's flags and end distances are
 * checked, and a refused group loses its valid bit and nothing else. */
#include "test_util.h"

#include <string.h>

#include "planner_state.h"
#include "sim_helper.h"

typedef struct {
    size_t off;
    const char *name;
    double lo, hi;
    uint8_t group; /* LCP_VALID_HOST, LCP_VALID_LANE or LCP_VALID_OBJECTS */
} doc_t;

#define H(f, lo, hi, g) {offsetof(lcp_host_t, f), #f, (lo), (hi), (g)}
#define O(f, lo, hi) {offsetof(lcp_object_t, f), #f, (lo), (hi), LCP_VALID_OBJECTS}
static const doc_t k_doc[] = {
    H(speed_mps, 0, 70, LCP_VALID_HOST), H(accel_mps2, -15, 15, LCP_VALID_HOST), H(yaw_rate_radps, -2, 2, LCP_VALID_HOST),
    H(steer_angle_rad, -1, 1, LCP_VALID_HOST), H(heading_err_rad, -0.5, 0.5, LCP_VALID_LANE),
    H(lane_width_m, 2.5, 5.5, LCP_VALID_LANE), H(curvature_1pm, -0.02, 0.02, LCP_VALID_LANE),
    O(rel_s_m, -250, 250), O(rel_d_m, -20, 20), O(rel_vs_mps, -70, 70), O(rel_vd_mps, -10, 10),
    O(accel_mps2, -15, 15), O(length_m, 0.5, 30), O(width_m, 0.3, 4), O(heading_rad, -2, 2),
};
#undef H
#undef O

static void base(lcp_inputs_t *in)
{
    sim_t w;
    sim_init(&w, 25.0, 1, 3);
    sim_add(&w, 1, 0, 30.0, 25.0);
    sim_add(&w, 2, 2, -30.0, 25.0);
    sim_inputs(&w, in);
    in->request.direction = LCP_SIDE_LEFT;
    in->valid = LCP_VALID_ALL;
}

static lcp_real_t *field(lcp_inputs_t *in, const doc_t *d)
{
    char *rec = d->group == LCP_VALID_OBJECTS ? (char *)&in->objects[1] : (char *)&in->host;
    return (lcp_real_t *)(void *)(rec + d->off);
}

static lcp_err_t run(const lcp_inputs_t *in, uint8_t *bad, uint32_t *dropped, lcp_inputs_t *out)
{
    *dropped = 0;
    return lcp_inputs_sanitize(in, out, dropped, bad);
}

static void test_every_field_at_its_ends(void **state)
{
    (void)state;
    lcp_inputs_t in, out;
    uint8_t bad;
    uint32_t dropped;
    for (unsigned i = 0; i < sizeof k_doc / sizeof k_doc[0]; ++i) {
        const doc_t *d = &k_doc[i];
        const double ends[2] = {d->lo, d->hi};
        for (int e = 0; e < 2; ++e) {
            base(&in);
            *field(&in, d) = (lcp_real_t)ends[e];
            if (run(&in, &bad, &dropped, &out) != LCP_OK || bad != 0 || dropped != 0 || out.object_count != 2) {
                fail_msg("%s = %g (an end) refused", d->name, ends[e]);
            }
            double step = 1e-4 * fmax(1.0, fabs(ends[e]));
            *field(&in, d) = (lcp_real_t)(e ? ends[e] + step : ends[e] - step);
            lcp_err_t err = run(&in, &bad, &dropped, &out);
            if (err != LCP_ERR_RANGE) {
                fail_msg("%s just outside %g: error %d, expected LCP_ERR_RANGE", d->name, ends[e], (int)err);
            }
            if (d->group == LCP_VALID_OBJECTS) {
                assert_int_equal(dropped, 1);
                assert_int_equal(out.object_count, 1);
                assert_int_equal(out.objects[0].id, 1);
                assert_int_equal(bad, 0);
                assert_int_equal(out.valid, LCP_VALID_ALL);
            } else {
                assert_int_equal(bad, d->group);
                assert_int_equal(out.valid, LCP_VALID_ALL & ~d->group);
                assert_int_equal(out.object_count, 2);
            }
            *field(&in, d) = (lcp_real_t)NAN;
            assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_NOT_FINITE);
            *field(&in, d) = (lcp_real_t)(e ? INFINITY : -INFINITY);
            assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_NOT_FINITE);
        }
    }
}

static void test_lane_offset_count_and_index(void **state)
{
    (void)state;
    lcp_inputs_t in, out;
    uint8_t bad;
    uint32_t dropped;
    base(&in);
    in.host.lane_width_m = LCP_R(3.0);
    in.host.lat_offset_m = LCP_R(3.0); /* |offset| <= width: the end */
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_OK);
    in.host.lat_offset_m = LCP_R(-3.0);
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_OK);
    in.host.lat_offset_m = LCP_R(3.001);
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_RANGE);
    assert_int_equal(bad, LCP_VALID_LANE);
    in.host.lat_offset_m = LCP_R(-3.001);
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_RANGE);
    in.host.lat_offset_m = (lcp_real_t)NAN;
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(bad, LCP_VALID_LANE);
    /* lane count 1..8, index below the count */
    static const struct { uint8_t count, index; int ok; } lanes[] = {
        {1, 0, 1}, {8, 7, 1}, {0, 0, 0}, {9, 0, 0}, {3, 3, 0}, {3, 2, 1}, {8, 8, 0},
    };
    for (unsigned k = 0; k < sizeof lanes / sizeof lanes[0]; ++k) {
        base(&in);
        in.host.lane_count = lanes[k].count;
        in.host.lane_index = lanes[k].index;
        lcp_err_t e = run(&in, &bad, &dropped, &out);
        if (lanes[k].ok) {
            assert_int_equal(e, LCP_OK);
        } else {
            assert_int_equal(e, LCP_ERR_LANE);
            assert_int_equal(bad, LCP_VALID_LANE);
            assert_int_equal(out.valid & LCP_VALID_LANE, 0);
        }
    }
}

static void test_request_checks(void **state)
{
    (void)state;
    lcp_inputs_t in, out;
    uint8_t bad;
    uint32_t dropped;
    typedef struct { uint8_t dir, has_end, mandatory, lane_ends; double dist, time; int ok; } rq_t;
    static const rq_t cases[] = {
        {LCP_SIDE_LEFT, 0, 0, 0, 0, 0, 1},        {LCP_SIDE_RIGHT, 1, 1, 1, 5000, 600, 1},
        {LCP_SIDE_NONE, 1, 0, 0, 0, 0, 1},        {LCP_SIDE_COUNT_, 0, 0, 0, 0, 0, 0},
        {LCP_SIDE_LEFT, 2, 0, 0, 100, 10, 0},     {LCP_SIDE_LEFT, 1, 2, 0, 100, 10, 0},
        {LCP_SIDE_LEFT, 1, 0, 2, 100, 10, 0},     {LCP_SIDE_LEFT, 0, 0, 1, 100, 10, 0}, /* lane end without a distance */
        {LCP_SIDE_LEFT, 1, 0, 0, 5000.5, 10, 0},  {LCP_SIDE_LEFT, 1, 0, 0, -0.5, 10, 0},
        {LCP_SIDE_LEFT, 1, 0, 0, 100, 600.5, 0},  {LCP_SIDE_LEFT, 1, 0, 0, 100, -0.5, 0},
        {LCP_SIDE_LEFT, 1, 0, 0, NAN, 10, 0},     {LCP_SIDE_LEFT, 1, 0, 0, 100, INFINITY, 0},
        {LCP_SIDE_LEFT, 0, 0, 0, NAN, NAN, 1},    /* no end: the distances are not read */
    };
    for (unsigned k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        base(&in);
        in.request.direction = cases[k].dir;
        in.request.has_end = cases[k].has_end;
        in.request.mandatory = cases[k].mandatory;
        in.request.lane_ends = cases[k].lane_ends;
        in.request.dist_to_end_m = (lcp_real_t)cases[k].dist;
        in.request.time_to_end_s = (lcp_real_t)cases[k].time;
        lcp_err_t e = run(&in, &bad, &dropped, &out);
        if (cases[k].ok) {
            if (e != LCP_OK || !(out.valid & LCP_VALID_REQUEST)) {
                fail_msg("request case %u refused", k);
            }
            assert_int_equal(out.request.direction, cases[k].dir);
        } else {
            if (e != LCP_ERR_RANGE || (out.valid & LCP_VALID_REQUEST)) {
                fail_msg("request case %u accepted (error %d)", k, (int)e);
            }
            assert_int_equal(out.request.direction, 0); /* cleared, not half-used */
            assert_int_equal(out.request.has_end, 0);
            assert_int_equal(out.valid, LCP_VALID_ALL & ~LCP_VALID_REQUEST);
        }
    }
}

static void test_object_behaviour_duplicates_and_capacity(void **state)
{
    (void)state;
    lcp_inputs_t in, out;
    uint8_t bad;
    uint32_t dropped;
    base(&in);
    in.objects[0].behaviour = (uint8_t)(LCP_OBJ_COUNT_ - 1);
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_OK);
    in.objects[0].behaviour = (uint8_t)LCP_OBJ_COUNT_;
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_RANGE);
    assert_int_equal(dropped, 1);
    assert_int_equal(out.object_count, 1);
    assert_int_equal(out.objects[0].id, 2);
    base(&in);
    in.objects[1].id = in.objects[0].id;
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_DUPLICATE_ID);
    assert_int_equal(dropped, 1);
    assert_int_equal(out.object_count, 1);
    /* the first error is the one reported: a bad request after a bad object keeps the object's */
    base(&in);
    in.objects[0].behaviour = (uint8_t)LCP_OBJ_COUNT_;
    in.host.speed_mps = (lcp_real_t)NAN;
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_ERR_NOT_FINITE);
    assert_int_equal(bad, LCP_VALID_HOST);
    assert_int_equal(dropped, 1);
    /* an invalid object list plans against nothing */
    base(&in);
    in.valid = (uint8_t)(LCP_VALID_ALL & ~LCP_VALID_OBJECTS);
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_OK);
    assert_int_equal(out.object_count, 0);
    /* unknown valid bits are dropped */
    base(&in);
    in.valid = 0xFFu;
    assert_int_equal(run(&in, &bad, &dropped, &out), LCP_OK);
    assert_int_equal(out.valid, LCP_VALID_ALL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_field_at_its_ends),
        cmocka_unit_test(test_lane_offset_count_and_index),
        cmocka_unit_test(test_request_checks),
        cmocka_unit_test(test_object_behaviour_duplicates_and_capacity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
