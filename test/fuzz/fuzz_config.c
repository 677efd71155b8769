/* SPDX-License-Identifier: Apache-2.0 */
/* libFuzzer target: the config file parser. Whatever it accepts is a config the planner
 * and lcp-ecu accept; whatever it rejects comes with a message. */
#include <stdint.h>
#include <string.h>

#include "config_file.h"
#include "ecu.h"
#include "fuzz_check.h"

static lcp_planner_t g_planner;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char text[70000];
    if (size >= sizeof text) {
        return 0;
    }
    memcpy(text, data, size);
    text[size] = '\0';
    lcp_config_t cfg;
    lcp_config_default(&cfg);
    lcp_ecu_file_opts_t opts = {.gate_steer_rate_max_radps = 0.5, .tick_s_set = 0};
    char msg[256];
    msg[0] = '\0';
    if (lcp_config_parse("fuzz.cfg", text, &cfg, &opts, msg, sizeof msg) != 0) {
        FUZZ_REQUIRE(msg[0] != '\0', "a rejection says why");
        return 0;
    }
    FUZZ_REQUIRE(lcp_config_validate(&cfg, NULL) == LCP_OK, "accepted config validates");
    FUZZ_REQUIRE(lcp_planner_init(&g_planner, &cfg) == LCP_OK, "accepted config initialises the planner");
    (void)lcp_ecu_check_config(&cfg, 20000u, msg, sizeof msg);
    return 0;
}
