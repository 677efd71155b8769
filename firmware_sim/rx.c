/* SPDX-License-Identifier: Apache-2.0 */
/* Receive side: validity table, E2E, object list assembly, decode to planner inputs. */
#include "rx.h"

#include <string.h>

#include "lcp_dbc.h"
#include "lcp_dbc_meta.h"

/* The validity table: frame id, E2E data id, cycle time (from the DBC) and how many
 * cycles may pass before the input is stale. */
typedef struct {
    uint32_t frame_id;
    uint16_t data_id;
    uint16_t cycle_ms;
    uint8_t timeout_cycles;
} rx_rule_t;

static const rx_rule_t k_rules[LCP_RX_COUNT] = {
    [LCP_RX_SYNC] = {LCP_DBC_SIM_SYNC_FRAME_ID, LCP_DBC_SIM_SYNC_E2E_DATA_ID, LCP_DBC_SIM_SYNC_CYCLE_TIME_MS, 5},
    [LCP_RX_HOST_MOTION] = {LCP_DBC_HOST_MOTION_FRAME_ID, LCP_DBC_HOST_MOTION_E2E_DATA_ID,
                            LCP_DBC_HOST_MOTION_CYCLE_TIME_MS, 5},
    [LCP_RX_HOST_LANE] = {LCP_DBC_HOST_LANE_FRAME_ID, LCP_DBC_HOST_LANE_E2E_DATA_ID, LCP_DBC_HOST_LANE_CYCLE_TIME_MS,
                          5},
    [LCP_RX_REQUEST] = {LCP_DBC_LC_REQUEST_FRAME_ID, LCP_DBC_LC_REQUEST_E2E_DATA_ID, LCP_DBC_LC_REQUEST_CYCLE_TIME_MS,
                        3},
    [LCP_RX_OBJ_HEADER] = {LCP_DBC_OBJ_HEADER_FRAME_ID, LCP_DBC_OBJ_HEADER_E2E_DATA_ID,
                           LCP_DBC_OBJ_HEADER_CYCLE_TIME_MS, 3},
};

#define OBJ_A_BASE LCP_DBC_OBJ_A_FIRST_ID
#define OBJ_B_BASE LCP_DBC_OBJ_B_FIRST_ID

static int is_object_id(uint32_t id)
{
    return (id >= OBJ_A_BASE && id < OBJ_A_BASE + LCP_DBC_OBJ_SLOTS) ||
           (id >= OBJ_B_BASE && id < OBJ_B_BASE + LCP_DBC_OBJ_SLOTS);
}

unsigned lcp_rx_input_ids(uint32_t *ids, unsigned max)
{
    unsigned n = 0;
    for (unsigned i = 0; i < LCP_RX_COUNT && n < max; ++i) {
        ids[n++] = k_rules[i].frame_id;
    }
    for (unsigned k = 0; k < LCP_DBC_OBJ_SLOTS && n + 1u < max; ++k) {
        ids[n++] = OBJ_A_BASE + k;
        ids[n++] = OBJ_B_BASE + k;
    }
    return n;
}

void lcp_rx_init(lcp_rx_t *rx)
{
    memset(rx, 0, sizeof *rx);
    rx->host.lane_width_m = 3.5;
    rx->host.lane_count = 1;
}

static void good(lcp_rx_state_t *s, uint64_t now_us)
{
    s->last_ok_us = now_us;
    s->seen = 1;
    s->auth_bad = 0;
    if (s->bucket > 0u) {
        s->bucket--;
    }
}

static void bucket_up(uint8_t *bucket)
{
    *bucket = (uint8_t)(*bucket + 2u > LCP_RX_BUCKET_MAX ? LCP_RX_BUCKET_MAX : *bucket + 2u);
}

static lcp_rx_result_t e2e_fail(lcp_rx_t *rx, uint8_t *bucket, lcp_e2e_status_t e)
{
    if (e == LCP_E2E_BAD_CRC) {
        rx->crc_errors++;
        rx->tick_crc_err = 1;
        return LCP_RX_BAD_CRC;
    }
    rx->counter_errors++;
    rx->tick_counter_err = 1;
    bucket_up(bucket);
    return LCP_RX_BAD_COUNTER;
}

/* Decode helpers: one per input message, generated codec + DBC scaling. */
static void decode_motion(lcp_rx_t *rx, const uint8_t *d)
{
    struct lcp_dbc_host_motion_t m;
    lcp_dbc_host_motion_unpack(&m, d, 8);
    rx->host.speed_mps = (lcp_real_t)lcp_dbc_host_motion_speed_decode(m.speed);
    rx->host.accel_mps2 = (lcp_real_t)lcp_dbc_host_motion_accel_decode(m.accel);
    rx->host.yaw_rate_radps = (lcp_real_t)lcp_dbc_host_motion_yaw_rate_decode(m.yaw_rate);
    rx->host.steer_angle_rad = (lcp_real_t)lcp_dbc_host_motion_steer_angle_decode(m.steer_angle);
}

static void decode_lane(lcp_rx_t *rx, const uint8_t *d)
{
    struct lcp_dbc_host_lane_t m;
    lcp_dbc_host_lane_unpack(&m, d, 8);
    rx->host.lat_offset_m = (lcp_real_t)lcp_dbc_host_lane_lat_offset_decode(m.lat_offset);
    rx->host.heading_err_rad = (lcp_real_t)lcp_dbc_host_lane_heading_err_decode(m.heading_err);
    rx->host.curvature_1pm = (lcp_real_t)lcp_dbc_host_lane_curvature_decode(m.curvature);
    rx->host.lane_width_m = (lcp_real_t)lcp_dbc_host_lane_lane_width_decode(m.lane_width);
    rx->host.lane_index = m.lane_index;
    rx->host.lane_count = m.lane_count;
}

static void decode_request(lcp_rx_t *rx, const uint8_t *d)
{
    struct lcp_dbc_lc_request_t m;
    lcp_dbc_lc_request_unpack(&m, d, 8);
    rx->request.direction = (uint8_t)(m.direction < (unsigned)LCP_SIDE_COUNT_ ? (lcp_side_t)m.direction : LCP_SIDE_NONE);
    rx->request.has_end = m.has_end;
    rx->request.dist_to_end_m = (lcp_real_t)lcp_dbc_lc_request_dist_to_end_decode(m.dist_to_end);
    rx->request.time_to_end_s = (lcp_real_t)lcp_dbc_lc_request_time_to_end_decode(m.time_to_end);
    rx->request.mandatory = m.mandatory;
    rx->request.lane_ends = m.lane_ends;
}

static void object_list_fault(lcp_rx_t *rx)
{
    rx->objlist_errors++;
    rx->objlist_fault = 1;
}

static void start_cycle(lcp_rx_t *rx, uint8_t count)
{
    memset(rx->pending, 0, sizeof rx->pending);
    rx->pending_active = 1;
    rx->pending_count = count;
}

/* Commit the pending cycle as the current list. A slot that is incomplete, inconsistent
 * (A/B ids differ) or over its bucket keeps its last good object for LCP_RX_HOLD_CYCLES
 * cycles; longer, the list is inconsistent. `complete` = every slot good. */
static void commit(lcp_rx_t *rx, uint64_t now_us)
{
    int fault = 0;
    lcp_object_t list[LCP_DBC_OBJ_SLOTS];
    memset(list, 0, sizeof list);
    for (unsigned k = 0; k < rx->pending_count; ++k) {
        const lcp_rx_slot_t *p = &rx->pending[k];
        lcp_rx_slot_state_t *s = &rx->slot[k];
        int slot_ok = p->have_a && p->have_b && p->id_a == p->id_b && s->bucket <= LCP_RX_BUCKET_LIMIT;
        if (p->have_a && p->have_b && p->id_a != p->id_b) {
            rx->objlist_errors++;
        }
        if (slot_ok) {
            list[k] = p->obj;
            s->held = 0;
        } else if (k < rx->list_count && s->held < LCP_RX_HOLD_CYCLES) {
            list[k] = rx->list[k]; /* degrade per object: the last good one */
            s->held++;
            rx->objects_held++;
        } else {
            fault = 1;
        }
    }
    rx->pending_active = 0;
    if (fault) {
        object_list_fault(rx);
        return;
    }
    memcpy(rx->list, list, sizeof(lcp_object_t) * rx->pending_count);
    rx->list_count = rx->pending_count;
    rx->list_ok_us = now_us;
    rx->have_list = 1;
    rx->objlist_fault = 0;
}

static int cycle_complete(const lcp_rx_t *rx)
{
    for (unsigned k = 0; k < rx->pending_count; ++k) {
        if (!rx->pending[k].have_a || !rx->pending[k].have_b) {
            return 0;
        }
    }
    return 1;
}

static void header(lcp_rx_t *rx, const uint8_t *d, uint64_t now_us)
{
    struct lcp_dbc_obj_header_t m;
    lcp_dbc_obj_header_unpack(&m, d, 8);
    if (rx->pending_active) {
        commit(rx, now_us); /* the previous cycle ended incomplete: commit what it has */
    }
    uint8_t count = m.count <= LCP_DBC_OBJ_SLOTS ? m.count : (uint8_t)LCP_DBC_OBJ_SLOTS;
    if (m.count > LCP_DBC_OBJ_SLOTS) {
        object_list_fault(rx);
    }
    rx->last_count = count;
    start_cycle(rx, count);
    /* cppcheck-suppress knownConditionTrueFalse ; m.count comes from the frame (unpack) */
    if (count == 0u) {
        commit(rx, now_us); /* an empty list is complete at once */
    }
}

static lcp_rx_result_t object_frame(lcp_rx_t *rx, uint32_t id, const uint8_t *d, uint64_t now_us)
{
    int is_a = id >= OBJ_A_BASE && id < OBJ_A_BASE + LCP_DBC_OBJ_SLOTS;
    unsigned slot = is_a ? id - OBJ_A_BASE : id - OBJ_B_BASE;
    lcp_rx_slot_state_t *ss = &rx->slot[slot];
    uint16_t data_id = (uint16_t)id; /* LcpE2EDataId = frame id for every object frame */
    if (!rx->pending_active) {
        /* Slot frames without a header this cycle: the header was lost; the cycle is
         * taken with the last count (a slot beyond it is a fault of the list). */
        rx->headers_lost++;
        start_cycle(rx, rx->last_count);
    }
    int last_frame = !is_a && slot + 1u == rx->pending_count; /* the sender's last frame of a cycle */
    lcp_e2e_status_t e = lcp_e2e_check(is_a ? &ss->a : &ss->b, data_id, d);
    lcp_rx_result_t res = LCP_RX_ACCEPTED;
    if (e != LCP_E2E_OK) {
        res = e2e_fail(rx, &ss->bucket, e);
    } else if (slot >= rx->pending_count) {
        object_list_fault(rx); /* a slot outside the announced list */
    } else {
        if (ss->bucket > 0u) {
            ss->bucket--;
        }
        lcp_rx_slot_t *s = &rx->pending[slot];
        /* All slot messages share one layout (test_dbc checks it); decode through slot 0's functions. */
        if (is_a) {
            struct lcp_dbc_obj_a_00_t m;
            lcp_dbc_obj_a_00_unpack(&m, d, 8);
            s->id_a = m.id;
            s->obj.id = m.id;
            s->obj.rel_s_m = (lcp_real_t)lcp_dbc_obj_a_00_rel_s_decode(m.rel_s);
            s->obj.rel_d_m = (lcp_real_t)lcp_dbc_obj_a_00_rel_d_decode(m.rel_d);
            s->obj.rel_vs_mps = (lcp_real_t)lcp_dbc_obj_a_00_rel_vs_decode(m.rel_vs);
            s->obj.behaviour = (uint8_t)(m.behaviour < (unsigned)LCP_OBJ_COUNT_ ? (lcp_obj_behaviour_t)m.behaviour : LCP_OBJ_KEEP);
            s->have_a = 1;
        } else {
            struct lcp_dbc_obj_b_00_t m;
            lcp_dbc_obj_b_00_unpack(&m, d, 8);
            s->id_b = m.id;
            s->obj.rel_vd_mps = (lcp_real_t)lcp_dbc_obj_b_00_rel_vd_decode(m.rel_vd);
            s->obj.accel_mps2 = (lcp_real_t)lcp_dbc_obj_b_00_accel_decode(m.accel);
            s->obj.length_m = (lcp_real_t)lcp_dbc_obj_b_00_length_decode(m.length);
            s->obj.width_m = (lcp_real_t)lcp_dbc_obj_b_00_width_decode(m.width);
            s->obj.heading_rad = (lcp_real_t)lcp_dbc_obj_b_00_heading_decode(m.heading);
            s->have_b = 1;
        }
    }
    /* A frame outside the announced list ends nothing: the fault it raised stands. */
    if (rx->pending_active && slot < rx->pending_count && (cycle_complete(rx) || last_frame)) {
        commit(rx, now_us);
    }
    return res;
}

lcp_rx_result_t lcp_rx_frame(lcp_rx_t *rx, uint32_t id, uint8_t dlc, const uint8_t *data, uint64_t now_us)
{
    int known = 0;
    lcp_rx_msg_t which = LCP_RX_COUNT;
    for (unsigned i = 0; i < LCP_RX_COUNT; ++i) {
        if (k_rules[i].frame_id == id) {
            which = (lcp_rx_msg_t)i;
            known = 1;
        }
    }
    int is_obj = is_object_id(id);
    if (!known && !is_obj) {
        rx->ignored++;
        return LCP_RX_IGNORED;
    }
    if (dlc != 8u) {
        rx->malformed++;
        return LCP_RX_MALFORMED;
    }
    if (is_obj) {
        return object_frame(rx, id, data, now_us);
    }
    lcp_rx_state_t *s = &rx->st[which];
    lcp_e2e_status_t e = lcp_e2e_check(&s->e2e, k_rules[which].data_id, data);
    if (which == LCP_RX_SYNC) {
        if (e == LCP_E2E_REPEATED && s->seen && memcmp(data, rx->last_sync, 8) == 0) {
            rx->sync_repeats++;
            return LCP_RX_SYNC_REPEAT;
        }
        if (e == LCP_E2E_SKIPPED) {
            /* SIM_SYNC is the clock, and its Tick says which tick this is: a lost sync
             * costs that one tick, not the next one too. Counted, not dropped. */
            rx->sync_lost++;
            e = LCP_E2E_OK;
        }
    }
    if (e != LCP_E2E_OK) {
        return e2e_fail(rx, &s->bucket, e);
    }
    good(s, now_us);
    switch (which) {
    case LCP_RX_SYNC: {
        struct lcp_dbc_sim_sync_t m;
        lcp_dbc_sim_sync_unpack(&m, data, 8);
        rx->sync_tick = m.tick;
        memcpy(rx->last_sync, data, 8);
        return LCP_RX_SYNC_TICK;
    }
    case LCP_RX_HOST_MOTION:
        decode_motion(rx, data);
        break;
    case LCP_RX_HOST_LANE:
        decode_lane(rx, data);
        break;
    case LCP_RX_REQUEST:
        decode_request(rx, data);
        break;
    case LCP_RX_OBJ_HEADER:
        header(rx, data, now_us);
        break;
    default:
        break;
    }
    return LCP_RX_ACCEPTED;
}

void lcp_rx_auth_fail(lcp_rx_t *rx, unsigned msg_mask)
{
    for (unsigned i = 0; i < LCP_RX_COUNT; ++i) {
        if ((msg_mask >> i) & 1u) {
            rx->st[i].auth_bad = 1;
        }
    }
}

void lcp_rx_rebase(lcp_rx_t *rx, uint64_t now_us)
{
    for (unsigned i = 0; i < LCP_RX_COUNT; ++i) {
        if (rx->st[i].seen) {
            rx->st[i].last_ok_us = now_us;
        }
    }
    if (rx->have_list) {
        rx->list_ok_us = now_us;
    }
}

static int fresh(lcp_rx_t *rx, lcp_rx_msg_t m, uint64_t now_us)
{
    lcp_rx_state_t *s = &rx->st[m];
    uint64_t timeout_us = (uint64_t)k_rules[m].cycle_ms * k_rules[m].timeout_cycles * 1000u;
    int on_time = s->seen && now_us - s->last_ok_us <= timeout_us && s->bucket <= LCP_RX_BUCKET_LIMIT;
    if (!on_time && s->seen && !s->timed_out) {
        rx->timeouts++;
    }
    s->timed_out = (uint8_t)!on_time;
    return on_time && !s->auth_bad; /* a failed authentication counts in secoc.c, not here */
}

uint8_t lcp_rx_fill_inputs(lcp_rx_t *rx, uint64_t now_us, int sync_required, lcp_inputs_t *in)
{
    uint8_t faults = 0;
    memset(in, 0, sizeof *in);
    in->host = rx->host;
    in->request = rx->request;
    if (fresh(rx, LCP_RX_HOST_MOTION, now_us)) {
        in->valid |= LCP_VALID_HOST;
    } else {
        faults |= LCP_FAULT_HOST;
    }
    if (fresh(rx, LCP_RX_HOST_LANE, now_us)) {
        in->valid |= LCP_VALID_LANE;
    } else {
        faults |= LCP_FAULT_LANE;
    }
    if (fresh(rx, LCP_RX_REQUEST, now_us)) {
        in->valid |= LCP_VALID_REQUEST;
    } else {
        faults |= LCP_FAULT_REQUEST;
        in->request.direction = LCP_SIDE_NONE;
    }
    uint64_t list_timeout_us = (uint64_t)k_rules[LCP_RX_OBJ_HEADER].cycle_ms *
                               k_rules[LCP_RX_OBJ_HEADER].timeout_cycles * 1000u;
    int hdr_ok = fresh(rx, LCP_RX_OBJ_HEADER, now_us);
    if (hdr_ok && rx->have_list && now_us - rx->list_ok_us <= list_timeout_us && !rx->objlist_fault) {
        in->valid |= LCP_VALID_OBJECTS;
    } else {
        faults |= LCP_FAULT_OBJECTS;
    }
    /* The last good list is kept (and marked invalid) when the current one is bad. */
    unsigned n = rx->list_count <= LCP_MAX_OBJECTS ? rx->list_count : LCP_MAX_OBJECTS; /* #error above */
    in->object_count = (uint8_t)n;
    memcpy(in->objects, rx->list, sizeof(lcp_object_t) * n);
    if (sync_required && !fresh(rx, LCP_RX_SYNC, now_us)) {
        faults |= LCP_FAULT_SYNC;
    }
    if (rx->tick_crc_err) {
        faults |= LCP_FAULT_CRC;
    }
    if (rx->tick_counter_err) {
        faults |= LCP_FAULT_COUNTER;
    }
    if (rx->objlist_fault) {
        faults |= LCP_FAULT_OBJLIST;
    }
    rx->tick_crc_err = 0;
    rx->tick_counter_err = 0;
    return faults;
}
