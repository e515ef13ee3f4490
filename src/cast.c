/* cast.c - Phase II of the hybrid method: one ray through its packet's list.
 *
 * The listed entries are in front-to-back order, so the ray meets the ones
 * it crosses in list order.  Each entry's interval is its slab interval
 * (bit-identical to what the standard traversal derives), and the entry is
 * traced with the same block-octree and cell code, so the first hit is the
 * standard method's hit.  A full list that yields nothing resumes the BONO
 * traversal at the exit of the last entry crossed; a short one means a miss. */
#include "isocast_internal.h"

int isocast__cast_list(const isocast__trace_ctx *ctx, const isocast__ray *ray, const isocast__entry *entries,
                       uint32_t n, int full, isocast__hit *hit, isocast__hybrid_counters *hc)
{
    const isocast_index *x = ctx->index;
    double t_last = ray->t0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        uint32_t b[3], lo[3], hi[3];
        int sub = isocast__entry_sub(entries[i]);
        uint64_t id;
        double ta, tb;
        isocast__entry_block(entries[i], b);
        isocast__entry_box(x, b, sub - 1, lo, hi);
        if (!isocast__ray_box(ray, lo, hi, &ta, &tb)) continue;
        id = isocast__block_id(x, b[0], b[1], b[2]);
        if (sub == 0 ? isocast__trace_block(ctx, ray, id, lo, ta, tb, hit)
                     : isocast__trace_sub(ctx, ray, id, sub - 1, lo, ta, tb, hit))
            return 1;
        t_last = tb;
    }
    if (!full) { hc->miss_after_partial++; return 0; }
    hc->resumed++;
    if (isocast__trace_from(ctx, ray, t_last, hit)) return 1;
    hc->miss_after_full++;
    return 0;
}
