/* SPDX-License-Identifier: Apache-2.0 */
/* The embedded build's enum names (LCP_EMBEDDED=1: none carried, "?" for every value)
 * next to the host build's: lib/src/names.c compiled here a second time, its functions
 * renamed emb_*. The host names every value distinctly and "?" out of range only. */
#include "test_util.h"

#include <string.h>

#define LCP_EMBEDDED 1
#define lcp_behaviour_name emb_behaviour_name
#define lcp_segment_name emb_segment_name
#define lcp_reason_name emb_reason_name
#define lcp_rule_name emb_rule_name
#define lcp_veto_name emb_veto_name
#define lcp_category_name emb_category_name
#define lcp_side_name emb_side_name
#define lcp_gap_name emb_gap_name
#define lcp_obj_behaviour_name emb_obj_behaviour_name
#define lcp_pattern_row_name emb_pattern_row_name
#include "../../lib/src/names.c"
#undef lcp_behaviour_name
#undef lcp_reason_name
#undef lcp_rule_name
#undef lcp_pattern_row_name

/* The library's (host) functions; the headers were read above under the emb_ names. */
const char *lcp_behaviour_name(lcp_behaviour_t b);
const char *lcp_reason_name(lcp_reason_t r);
const char *lcp_rule_name(lcp_rule_t r);
const char *lcp_pattern_row_name(unsigned r);

static void test_host_names_embedded_none(void **state)
{
    (void)state;
    for (unsigned r = 0; r < (unsigned)LCP_RULE_COUNT_; ++r) {
        assert_string_equal(emb_rule_name((lcp_rule_t)r), "?");
        assert_string_not_equal(lcp_rule_name((lcp_rule_t)r), "?");
        for (unsigned q = 0; q < r; ++q) {
            assert_string_not_equal(lcp_rule_name((lcp_rule_t)r), lcp_rule_name((lcp_rule_t)q));
        }
    }
    for (unsigned r = 0; r < (unsigned)LCP_REASON_COUNT_; ++r) {
        assert_string_equal(emb_reason_name((lcp_reason_t)r), "?");
        assert_string_not_equal(lcp_reason_name((lcp_reason_t)r), "?");
    }
    for (unsigned r = 0; r < LCP_PATTERN_ROWS; ++r) {
        assert_string_equal(emb_pattern_row_name(r), "?");
        assert_string_not_equal(lcp_pattern_row_name(r), "?");
    }
    assert_string_equal(lcp_behaviour_name(LCP_BEH_DECELERATE), "decelerate");
    assert_string_equal(emb_behaviour_name(LCP_BEH_DECELERATE), "?");
    assert_string_equal(emb_segment_name((lcp_segment_t)0), "?");
    assert_string_equal(emb_veto_name((lcp_veto_t)0), "?");
    assert_string_equal(emb_category_name((lcp_category_t)0), "?");
    assert_string_equal(emb_side_name((lcp_side_t)0), "?");
    assert_string_equal(emb_gap_name((lcp_gap_t)0), "?");
    assert_string_equal(emb_obj_behaviour_name((lcp_obj_behaviour_t)0), "?");
    assert_string_equal(lcp_rule_name(LCP_RULE_COUNT_), "?");
    assert_string_equal(lcp_pattern_row_name(LCP_PATTERN_ROWS), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_host_names_embedded_none),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
