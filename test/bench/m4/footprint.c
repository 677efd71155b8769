/* SPDX-License-Identifier: Apache-2.0 */
/* The planner's flash as an ECU links it: an image whose only code is a loop calling
 * the public API (configuration, validation, init, tick), linked with --gc-sections
 * against liblcp.a, libm, libc and libgcc. Its .text is what the planner costs in flash
 * on the Cortex-M4F, the C library parts it pulls in included (liblcp.a's own size
 * leaves those out, so moving a libm call into the library looks like growth there).
 * Never run: lcp bench reads its size and link map (tools/lcptools/m4.py footprint()). */
#include <stdint.h>
#include <string.h>

#include "lcp/lcp.h"

/* The inputs and outputs live where a real ECU's bus driver would put them; volatile
 * addresses keep the compiler from folding the tick away. */
#define FP_INPUTS_ADDR 0x20000000u
#define FP_OUTPUTS_ADDR 0x20010000u

static lcp_planner_t planner;
static lcp_config_t cfg;
static lcp_inputs_t inputs;
static lcp_outputs_t outputs;

void Reset_Handler(void);

__attribute__((noreturn)) void Reset_Handler(void)
{
    unsigned bad_index = 0u;
    uint64_t now_us = 0u;
    lcp_config_default(&cfg);
    if (lcp_config_check(&cfg, &bad_index) == LCP_OK && lcp_planner_init(&planner, &cfg) == LCP_OK) {
        for (;;) {
            memcpy(&inputs, (const void *)(uintptr_t)FP_INPUTS_ADDR, sizeof inputs);
            now_us += 20000u;
            (void)lcp_planner_tick(&planner, now_us, &inputs, &outputs);
            memcpy((void *)(uintptr_t)FP_OUTPUTS_ADDR, &outputs, sizeof outputs);
        }
    }
    for (;;) {
    }
}
