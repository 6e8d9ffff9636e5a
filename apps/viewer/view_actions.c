#include "view_actions.h"

#include <stddef.h>

void sc_view_actions_push(sc_view_actions *q, sc_view_action a)
{
    if (a.kind == SC_VIEW_ACT_NONE)
        return;
    sc_view_action *last = q->count ? &q->items[q->count - 1] : NULL;
    if (last && last->kind == a.kind) {
        /* Yaw then pitch is not pitch then yaw, but within one burst the steps are small and the
         * orbit helper applies yaw and pitch of one action together, as a drag would. */
        if (a.kind == SC_VIEW_ACT_ORBIT || a.kind == SC_VIEW_ACT_PAN || a.kind == SC_VIEW_ACT_ISO_STEP ||
            a.kind == SC_VIEW_ACT_ALPHA_STEP) {
            last->a += a.a, last->b += a.b;
            return;
        }
        if (a.kind == SC_VIEW_ACT_DOLLY) {
            last->a *= a.a;
            return;
        }
        if (a.kind == SC_VIEW_ACT_LENS) { /* only where the cursor ended matters */
            last->a = a.a, last->b = a.b;
            return;
        }
    }
    if (q->count == SC_VIEW_ACTIONS_MAX) {
        ++q->dropped;
        return;
    }
    q->items[q->count++] = a;
}

int sc_view_actions_take(sc_view_actions *q, sc_view_action out[SC_VIEW_ACTIONS_MAX])
{
    int n = q->count;
    for (int i = 0; i < n; ++i)
        out[i] = q->items[i];
    q->count = 0;
    return n;
}
