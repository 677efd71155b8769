/* SPDX-License-Identifier: Apache-2.0 */
/* The outputs' view of the planner state: trajectory preview and status fields. */
#include <stddef.h>
#include <string.h>

#include "planner_state.h"

void lcp_outputs_preview(const lcp_state_t *p, lcp_outputs_t *out)
{
    lcp_host_traj_t h;
    lcp_segment_t seg = p->fsm.segment;
    if (seg == LCP_SEG_MOTION || seg == LCP_SEG_ABORTING) {
        lcp_change_from(p, lcp_change_t(p), &h);
    } else {
        memset(&h, 0, sizeof h);
        if (seg == LCP_SEG_BEHAVIOUR && p->seg1.have_lon_plan) {
            h.lon = p->seg1.lon_plan;
            h.lon_T_s = p->seg1.lon_T_s;
        } else {
            h.lon.n = 2;
            h.lon.c[1] = p->world.v_mps;
        }
        h.lat.n = 1;
        h.lat.c[0] = LCP_R(0.0);
    }
    out->preview_count = LCP_PREVIEW_POINTS;
    for (unsigned i = 0; i < LCP_PREVIEW_POINTS; ++i) {
        lcp_real_t t = p->cfg.preview_dt_s * (lcp_real_t)i;
        lcp_real_t s;
        lcp_real_t d;
        lcp_real_t v;
        lcp_real_t vd;
        lcp_host_traj_at(&h, t, &s, &d, &v, &vd);
        out->preview[i].t_s = t;
        out->preview[i].s_m = s;
        out->preview[i].d_m = d;
        out->preview[i].v_mps = v;
    }
}

void lcp_outputs_state(const lcp_state_t *p, lcp_outputs_t *out)
{
    lcp_segment_t seg = p->fsm.segment;
    int idle = seg == LCP_SEG_IDLE;
    int lateral = seg == LCP_SEG_MOTION || seg == LCP_SEG_ABORTING;
    out->segment = (uint8_t)seg;
    out->side = (uint8_t)(idle ? LCP_SIDE_NONE : p->fsm.side);
    out->behaviour = (uint8_t)(idle ? LCP_BEH_NONE : p->seg1.behaviour);
    out->active = (uint8_t)(seg == LCP_SEG_BEHAVIOUR || lateral);
    out->gap = (uint8_t)(idle ? LCP_GAP_NONE : p->seg1.gap);
    out->gap_leader_id = idle ? LCP_NO_ID : p->seg1.gap_leader_id;
    out->gap_follower_id = idle ? LCP_NO_ID : p->seg1.gap_follower_id;
    out->t_behaviour_s = seg == LCP_SEG_BEHAVIOUR ? p->seg1.t_behaviour_s : LCP_R(0.0);
    out->t_lateral_s = lateral ? p->seg2.plan.T_s : LCP_R(0.0);
    out->follower_brake_mps2 = idle ? LCP_R(0.0) : p->seg1.follower_brake_mps2;
}
