/* SPDX-License-Identifier: Apache-2.0 */
/* The segment state machine: one table of allowed transitions, one writer. */
#include <stddef.h>

#include "planner_state.h"

#define TO(s) (1u << (unsigned)(s))

/* k_next[from]: segments `from` may change to. Every segment may fall back to IDLE
 * (a time jump resets the planner); COMPLETE and CANCELLED last one tick. MOTION may
 * re-enter MOTION (a new plan that finishes the change, reason FINISH_SAFER), and ends
 * CANCELLED when its time runs out with the host outside the target lane. A return
 * (ABORTING) whose path turns unsafe is decided again: finish (MOTION), another return or
 * a hold (ABORTING); a hold that ends in the target lane is COMPLETE. */
static const unsigned k_next[LCP_SEG_COUNT_] = {
    [LCP_SEG_IDLE] = TO(LCP_SEG_IDLE) | TO(LCP_SEG_BEHAVIOUR),
    [LCP_SEG_BEHAVIOUR] = TO(LCP_SEG_IDLE) | TO(LCP_SEG_CANCELLED) | TO(LCP_SEG_MOTION),
    [LCP_SEG_MOTION] = TO(LCP_SEG_IDLE) | TO(LCP_SEG_MOTION) | TO(LCP_SEG_COMPLETE) | TO(LCP_SEG_ABORTING) |
                       TO(LCP_SEG_CANCELLED),
    [LCP_SEG_COMPLETE] = TO(LCP_SEG_IDLE),
    [LCP_SEG_CANCELLED] = TO(LCP_SEG_IDLE),
    [LCP_SEG_ABORTING] = TO(LCP_SEG_IDLE) | TO(LCP_SEG_CANCELLED) | TO(LCP_SEG_COMPLETE) | TO(LCP_SEG_MOTION) |
                         TO(LCP_SEG_ABORTING),
};

int lcp_fsm_set(lcp_state_t *p, lcp_segment_t to, uint64_t now_us)
{
    lcp_segment_t from = p->fsm.segment;
    if ((unsigned)from >= (unsigned)LCP_SEG_COUNT_ || (unsigned)to >= (unsigned)LCP_SEG_COUNT_ ||
        !(k_next[from] & TO(to))) {
        p->counters.illegal_transitions++;
#ifdef LCP_FSM_TRAP
        __builtin_trap(); /* test builds: an illegal transition is a bug, stop here */
#endif
        return 0;
    }
    if (to == LCP_SEG_BEHAVIOUR) {
        p->fsm.seg_start_us = now_us;
    }
    if (to == LCP_SEG_IDLE) {
        p->fsm.side = LCP_SIDE_NONE;
    }
    p->fsm.segment = to;
    return 1;
}

void lcp_fsm_safe(lcp_state_t *p, uint64_t now_us)
{
    /* IDLE is reachable from every segment; an out-of-range one is overwritten. */
    if (!lcp_fsm_set(p, LCP_SEG_IDLE, now_us)) {
        p->fsm.segment = LCP_SEG_IDLE;
        p->fsm.side = LCP_SIDE_NONE;
    }
    p->seg1.behaviour = LCP_BEH_NONE;
    p->seg1.gap = LCP_GAP_NONE;
    lcp_fsm_end_segment(p);
}

void lcp_fsm_go(lcp_state_t *p, lcp_segment_t to, uint64_t now_us)
{
    if (!lcp_fsm_set(p, to, now_us)) {
        lcp_fsm_safe(p, now_us); /* refused (counted in illegal_transitions) */
    }
}

int lcp_fsm_begin(lcp_state_t *p, lcp_side_t side, uint64_t now_us)
{
    if (!lcp_fsm_set(p, LCP_SEG_BEHAVIOUR, now_us)) {
        return 0;
    }
    p->fsm.side = side;
    return 1;
}

void lcp_fsm_end_segment(lcp_state_t *p)
{
    lcp_seg1_reset(&p->seg1);
    lcp_seg2_reset(&p->seg2);
    lcp_pacing_reset(&p->pace);
}
