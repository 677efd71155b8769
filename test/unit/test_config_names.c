/* SPDX-License-Identifier: Apache-2.0 */
/* The embedded build's config validation (LCP_EMBEDDED=1: no field names) against
 * the host build's: lib/src/config.c is compiled here a second time without names (its
 * functions renamed emb_*), next to the library's own. For every real-valued field made
 * bad, each cross-field check and each other field, both report the same index; the
 * host build names it (the lcp_config_t field), the embedded one gives NULL. */
#include "test_util.h"

#include <math.h>
#include <string.h>

#define LCP_EMBEDDED 1
#define lcp_config_lon_t_count emb_lon_t_count
#define lcp_config_lat_t_count emb_lat_t_count
#define lcp_config_field_name emb_field_name
#define lcp_config_default emb_default
#define lcp_config_check emb_check
#define lcp_config_validate emb_validate
#define lcp_config_weight_factors_default emb_weight_factors_default
#define lcp_config_set_weight_factors emb_set_weight_factors
#include "../../lib/src/config.c"
#undef lcp_config_lon_t_count
#undef lcp_config_lat_t_count
#undef lcp_config_field_name
#undef lcp_config_default
#undef lcp_config_check
#undef lcp_config_validate
#undef lcp_config_weight_factors_default
#undef lcp_config_set_weight_factors

/* The library's (host) functions; lcp_config.h was read above under the emb_ names. */
void lcp_config_default(lcp_config_t *cfg);
lcp_err_t lcp_config_check(const lcp_config_t *cfg, unsigned *bad_index);
const char *lcp_config_field_name(unsigned index);
lcp_err_t lcp_config_validate(const lcp_config_t *cfg, const char **bad_field);

/* Both builds refuse c naming the same index; the host names it `want` (NULL: any name). */
static unsigned both_refuse(const lcp_config_t *c, const char *want)
{
    unsigned ih = 1234u, ie = 5678u;
    assert_int_equal(lcp_config_check(c, &ih), LCP_ERR_CONFIG);
    assert_int_equal(emb_check(c, &ie), LCP_ERR_CONFIG);
    assert_int_equal(ih, ie);
    const char *nh = NULL, *ne = "x";
    assert_int_equal(lcp_config_validate(c, &nh), LCP_ERR_CONFIG);
    assert_int_equal(emb_validate(c, &ne), LCP_ERR_CONFIG);
    assert_non_null(nh);
    assert_ptr_equal(nh, lcp_config_field_name(ih));
    assert_null(ne);
    assert_null(emb_field_name(ie));
    if (want != NULL) {
        assert_string_equal(nh, want);
    }
    return ih;
}

static void test_defaults_equal_and_valid(void **state)
{
    (void)state;
    lcp_config_t h, e;
    lcp_config_default(&h);
    emb_default(&e);
    assert_memory_equal(&h, &e, sizeof h);
    unsigned ih = 0u, ie = 0u;
    assert_int_equal(lcp_config_check(&h, &ih), LCP_OK);
    assert_int_equal(emb_check(&e, &ie), LCP_OK);
    assert_int_equal(ih, LCP_CONFIG_FIELD_NONE);
    assert_int_equal(ie, LCP_CONFIG_FIELD_NONE);
    assert_int_equal(lcp_config_check(NULL, &ih), LCP_ERR_NULL);
    assert_int_equal(emb_check(NULL, &ie), LCP_ERR_NULL);
    assert_int_equal(ih, LCP_CONFIG_FIELD_NONE);
    assert_null(lcp_config_field_name(LCP_CONFIG_FIELD_NONE));
    assert_null(lcp_config_field_name((unsigned)CFG_COUNT));
}

static void test_every_real_field(void **state)
{
    (void)state;
    for (unsigned i = 0; i < REALS; ++i) {
        lcp_config_t c;
        lcp_config_default(&c);
        *field_of(&c, i) = (lcp_real_t)NAN;
        assert_int_equal(both_refuse(&c, NULL), i);
        lcp_config_default(&c);
        *field_of(&c, i) = k_hi[i] + lcp_fabs(k_hi[i]) + LCP_R(1.0); /* above the range */
        assert_int_equal(both_refuse(&c, NULL), i);
    }
    lcp_config_t c;
    lcp_config_default(&c);
    c.tick_s = (lcp_real_t)INFINITY;
    (void)both_refuse(&c, "tick_s");
    lcp_config_default(&c);
    c.pursuit_min_lookahead_m = LCP_R(0.0);
    (void)both_refuse(&c, "pursuit_min_lookahead_m");
}

static void test_cross_and_other_fields(void **state)
{
    (void)state;
    lcp_config_t c;
    lcp_config_default(&c);
    c.v_set_mps = c.v_max_mps + LCP_R(1.0);
    (void)both_refuse(&c, "v_set_mps");
    lcp_config_default(&c);
    c.abort_t_max_s = c.abort_t_min_s - LCP_R(0.5);
    (void)both_refuse(&c, "abort_t_max_s");
    lcp_config_default(&c);
    c.lon_dv_count = 0u;
    (void)both_refuse(&c, "lon_dv_count");
    lcp_config_default(&c);
    c.pace_min_samples = 1u;
    (void)both_refuse(&c, "pace_min_samples");
    lcp_config_default(&c);
    c.full_enumeration = 2u;
    (void)both_refuse(&c, "full_enumeration");
    lcp_config_default(&c);
    c.pattern_future = 2u;
    (void)both_refuse(&c, "pattern_future");
    lcp_config_default(&c);
    c.rules_disabled = ~(unsigned)LCP_RULES_DISABLEABLE;
    (void)both_refuse(&c, "rules_disabled");
    lcp_config_default(&c);
    c.weights[0][0][0] = (lcp_real_t)NAN;
    assert_int_equal(both_refuse(&c, "weights"), (unsigned)CFG_COUNT - 1u);
}

static void test_names_distinct(void **state)
{
    (void)state;
    for (unsigned i = 0; i < (unsigned)CFG_COUNT; ++i) {
        const char *a = lcp_config_field_name(i);
        assert_non_null(a);
        assert_null(emb_field_name(i));
        for (unsigned j = 0; j < i; ++j) {
            assert_string_not_equal(a, lcp_config_field_name(j));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_equal_and_valid),
        cmocka_unit_test(test_every_real_field),
        cmocka_unit_test(test_cross_and_other_fields),
        cmocka_unit_test(test_names_distinct),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
