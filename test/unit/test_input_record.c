/* SPDX-License-Identifier: Apache-2.0 */
/* firmware_sim/input_record.c: the header of this build, each way a header from another
 * build is refused, and the bytes begin() and write() put in a file (docs/recorded-inputs.md). */
#include "test_util.h"

#include <string.h>

#include "input_record.h"

static void test_header_of_this_build(void **state)
{
    (void)state;
    lcp_inrec_header_t h;
    lcp_inrec_header(&h);
    assert_memory_equal(h.magic, "LCPINREC", 8);
    assert_int_equal(h.version, 1u);
    assert_int_equal(h.header_bytes, 32u);
    assert_int_equal(h.real_bytes, sizeof(lcp_real_t));
    assert_int_equal(h.max_objects, LCP_MAX_OBJECTS);
    assert_int_equal(h.config_bytes, sizeof(lcp_config_t));
    assert_int_equal(h.inputs_bytes, sizeof(lcp_inputs_t));
    char msg[160] = "untouched";
    assert_int_equal(lcp_inrec_check(&h, msg, sizeof msg), 0);
    assert_string_equal(msg, "untouched");
}

/* One header field changed: refused, with the reason naming what differs. */
static void expect_refused(size_t offset, uint32_t value, const char *reason)
{
    lcp_inrec_header_t h;
    lcp_inrec_header(&h);
    memcpy((unsigned char *)&h + offset, &value, sizeof value);
    char msg[160] = "";
    assert_int_equal(lcp_inrec_check(&h, msg, sizeof msg), -1);
    if (strstr(msg, reason) == NULL) {
        fail_msg("offset %zu: \"%s\" does not say \"%s\"", offset, msg, reason);
    }
}

static void test_other_builds_are_refused(void **state)
{
    (void)state;
    lcp_inrec_header_t h;
    lcp_inrec_header(&h);
    h.magic[0] = 'X';
    char msg[160] = "";
    assert_int_equal(lcp_inrec_check(&h, msg, sizeof msg), -1);
    assert_string_equal(msg, "not a recording of planner inputs (no LCPINREC magic)");
    expect_refused(offsetof(lcp_inrec_header_t, version), 2u, "recording version 2, this build reads version 1");
    expect_refused(offsetof(lcp_inrec_header_t, header_bytes), 40u, "version 1");
    expect_refused(offsetof(lcp_inrec_header_t, real_bytes), sizeof(lcp_real_t) == 8u ? 4u : 8u, "-byte reals");
    expect_refused(offsetof(lcp_inrec_header_t, max_objects), LCP_MAX_OBJECTS + 1u, "objects");
    expect_refused(offsetof(lcp_inrec_header_t, config_bytes), (uint32_t)sizeof(lcp_config_t) + 8u,
                   "(config/inputs)");
    expect_refused(offsetof(lcp_inrec_header_t, inputs_bytes), (uint32_t)sizeof(lcp_inputs_t) + 8u,
                   "(config/inputs)");
}

static lcp_config_t cfg;
static lcp_inputs_t in;

static void test_file_bytes(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    memset(&in, 0, sizeof in);
    in.host.speed_mps = LCP_R(27.5);
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(lcp_inrec_begin(f, &cfg), 0);
    assert_int_equal(lcp_inrec_write(f, 20000u, &in), 0);
    assert_int_equal(lcp_inrec_write(f, 40000u, &in), 0);
    long size = ftell(f);
    assert_int_equal(size, (long)(32u + sizeof cfg + 2u * (8u + sizeof in)));
    rewind(f);
    lcp_inrec_header_t h;
    assert_int_equal(fread(&h, sizeof h, 1u, f), 1u);
    char msg[160];
    assert_int_equal(lcp_inrec_check(&h, msg, sizeof msg), 0);
    static lcp_config_t cfg_back;
    assert_int_equal(fread(&cfg_back, sizeof cfg_back, 1u, f), 1u);
    assert_memory_equal(&cfg_back, &cfg, sizeof cfg);
    uint64_t t = 0;
    static lcp_inputs_t in_back;
    assert_int_equal(fread(&t, sizeof t, 1u, f), 1u);
    assert_int_equal(fread(&in_back, sizeof in_back, 1u, f), 1u);
    assert_int_equal(t, 20000u);
    assert_true(in_back.host.speed_mps == LCP_R(27.5));
    fclose(f);
}

static void test_write_errors(void **state)
{
    (void)state;
    lcp_config_default(&cfg);
    memset(&in, 0, sizeof in);
    FILE *f = fopen("/dev/null", "r"); /* a stream that takes no bytes */
    assert_non_null(f);
    assert_int_equal(lcp_inrec_begin(f, &cfg), -1);
    assert_int_equal(lcp_inrec_write(f, 0u, &in), -1);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_of_this_build),
        cmocka_unit_test(test_other_builds_are_refused),
        cmocka_unit_test(test_file_bytes),
        cmocka_unit_test(test_write_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
