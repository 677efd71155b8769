/* SPDX-License-Identifier: Apache-2.0 */
/* The 32-entry 5-cell state table (paper Fig. 8, derived; see decide/grid.h).
 *
 * The paper gives the categories in words and the table as a figure that is not in
 * the text, so the table is derived from the words with these rules:
 *   - lane change needs the target side cell free (a body beside us blocks it);
 *     target front/back occupancy is left to the collision check and the classifier,
 *     which see distances and speeds the binary state does not;
 *   - wait is always possible (it is the paper's fallback in every category);
 *   - accelerate-then-change needs room ahead in our lane (own front free) and a gap
 *     to move into ahead (target front free);
 *   - decelerate-then-change needs room behind in our lane (own back free, nobody to
 *     be braked into) and a gap to drop back into (target back free) - or, the paper's
 *     Fig. 7 case B ("decelerate to let the vehicle in the target lane pass, then change
 *     behind it"), a target back cell whose vehicles are all faster than the host
 *     (lcp_state_category_passing, which adds decelerate to these rows at run time);
 *   - the category follows from the set: A = {change, wait} only; B = change plus a
 *     space-making move; C = side occupied, a space-making move exists; D = wait only.
 * The same table serves both sides: lcp_grid_state5() maps the left or right cells
 * onto the target cells (the mirror).
 * Cells in the comments: F own front, B own back, f target front, s target side,
 * b target back; '.' = free. Index = F<<4 | B<<3 | f<<2 | s<<1 | b.
 */
#include <stddef.h>

#include "decide/grid.h"

typedef struct {
    lcp_category_t category;
    uint8_t allowed;
} state_entry_t;

static const state_entry_t k_state_table[32] = {
    /*  0 ..... */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side free; acc ok; dec ok */
    /*  1 ....b */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side free; acc ok; dec: target back occupied */
    /*  2 ...s. */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side occupied; acc ok; dec ok */
    /*  3 ...sb */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side occupied; acc ok; dec: target back occupied */
    /*  4 ..f.. */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side free; acc: target front occupied; dec ok */
    /*  5 ..f.b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: target front occupied; dec: target back occupied */
    /*  6 ..fs. */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side occupied; acc: target front occupied; dec ok */
    /*  7 ..fsb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: target front occupied; dec: target back occupied */
    /*  8 .B... */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side free; acc ok; dec: own back occupied */
    /*  9 .B..b */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side free; acc ok; dec: own back occupied */
    /* 10 .B.s. */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side occupied; acc ok; dec: own back occupied */
    /* 11 .B.sb */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_ACCELERATE))}, /* side occupied; acc ok; dec: own back occupied */
    /* 12 .Bf.. */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: target front occupied; dec: own back occupied */
    /* 13 .Bf.b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: target front occupied; dec: own back occupied */
    /* 14 .Bfs. */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: target front occupied; dec: own back occupied */
    /* 15 .Bfsb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: target front occupied; dec: own back occupied */
    /* 16 F.... */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side free; acc: own front occupied; dec ok */
    /* 17 F...b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: target back occupied */
    /* 18 F..s. */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side occupied; acc: own front occupied; dec ok */
    /* 19 F..sb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: target back occupied */
    /* 20 F.f.. */ {LCP_CAT_B, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side free; acc: own front occupied; dec ok */
    /* 21 F.f.b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: target back occupied */
    /* 22 F.fs. */ {LCP_CAT_C, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT) | LCP_BEH_BIT(LCP_BEH_DECELERATE))}, /* side occupied; acc: own front occupied; dec ok */
    /* 23 F.fsb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: target back occupied */
    /* 24 FB... */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: own back occupied */
    /* 25 FB..b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: own back occupied */
    /* 26 FB.s. */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: own back occupied */
    /* 27 FB.sb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: own back occupied */
    /* 28 FBf.. */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: own back occupied */
    /* 29 FBf.b */ {LCP_CAT_A, (uint8_t)(LCP_BEH_BIT(LCP_BEH_LANE_CHANGE) | LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side free; acc: own front occupied; dec: own back occupied */
    /* 30 FBfs. */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: own back occupied */
    /* 31 FBfsb */ {LCP_CAT_D, (uint8_t)(LCP_BEH_BIT(LCP_BEH_WAIT))}, /* side occupied; acc: own front occupied; dec: own back occupied */
};

lcp_category_t lcp_state_category(uint8_t state5, uint8_t *allowed)
{
    const state_entry_t *e = &k_state_table[state5 & 31u];
    if (allowed != NULL) {
        *allowed = e->allowed;
    }
    return e->category;
}

/* The category of a set of behaviours, by the table's rules (see the top of the file). */
static lcp_category_t category_of(uint8_t allowed)
{
    int lc = (allowed & LCP_BEH_BIT(LCP_BEH_LANE_CHANGE)) != 0;
    int move = (allowed & (LCP_BEH_BIT(LCP_BEH_ACCELERATE) | LCP_BEH_BIT(LCP_BEH_DECELERATE))) != 0;
    if (lc) {
        return move ? LCP_CAT_B : LCP_CAT_A;
    }
    return move ? LCP_CAT_C : LCP_CAT_D;
}

lcp_category_t lcp_state_category_passing(uint8_t state5, int back_passes, uint8_t *allowed)
{
    uint8_t a = 0;
    lcp_category_t c = lcp_state_category(state5, &a);
    /* Case B of Fig. 7: the target back vehicle passes; own back (bit 3) must be free. */
    if (back_passes && (state5 & 0x01u) && !(state5 & 0x08u)) {
        a = (uint8_t)(a | LCP_BEH_BIT(LCP_BEH_DECELERATE));
        c = category_of(a);
    }
    if (allowed != NULL) {
        *allowed = a;
    }
    return c;
}
