/* blocks.c - per-block min/max octrees down to 2x2x2 cells, stored as
 * quantised ranges (see isocast_internal.h for the code map).
 *
 * Block (bx,by,bz) owns the cells [bx*B, bx*B+B) per axis, i.e. the samples
 * [bx*B, bx*B+B]: its range covers the sample layer it shares with the next
 * block, so a crossing at a block boundary is never culled.  Cells with a
 * non-finite corner are empty and contribute nothing.                       */
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

typedef struct { double lo, hi; } vrange;

static const vrange empty_vrange = { INFINITY, -INFINITY };

static void vrange_add(vrange *r, vrange o)
{
    if (o.lo < r->lo) r->lo = o.lo;
    if (o.hi > r->hi) r->hi = o.hi;
}

/* Range of one cell's corners, or empty if a corner is not finite. */
static vrange cell_range(const isocast__samples *s, uint32_t x, uint32_t y, uint32_t z)
{
    double c[8];
    vrange r = empty_vrange;
    int i;
    isocast__load_cell(s, x, y, z, c);
    for (i = 0; i < 8; i++) {
        if (!isfinite(c[i])) return empty_vrange;
        if (c[i] < r.lo) r.lo = c[i];
        if (c[i] > r.hi) r.hi = c[i];
    }
    return r;
}

/* Range of the cells [c0, c1) per axis (clipped to the domain by the caller). */
static vrange cells_range(const isocast_index *x, const uint32_t c0[3], const uint32_t c1[3])
{
    const isocast__samples *s = x->samples;
    vrange r = empty_vrange;
    uint32_t i, j, k;
    int has_bad = 0;
    if (c0[0] >= c1[0] || c0[1] >= c1[1] || c0[2] >= c1[2]) return r;
    /* Fast path: the samples [c0, c1] once each; non-finite ones send us to the per-cell path. */
    for (k = c0[2]; k <= c1[2] && !has_bad; k++)
        for (j = c0[1]; j <= c1[1] && !has_bad; j++)
            for (i = c0[0]; i <= c1[0]; i++) {
                double f = isocast__load(s, isocast__sample_offset(s, i, j, k));
                if (!isfinite(f)) { has_bad = 1; break; }
                if (f < r.lo) r.lo = f;
                if (f > r.hi) r.hi = f;
            }
    if (!has_bad) return r;
    r = empty_vrange;
    for (k = c0[2]; k < c1[2]; k++)
        for (j = c0[1]; j < c1[1]; j++)
            for (i = c0[0]; i < c1[0]; i++) vrange_add(&r, cell_range(s, i, j, k));
    return r;
}

/* Outward-rounded 16-bit codes; 65535 is reserved for the empty lo. */
static isocast__range quantise(const isocast_index *x, vrange r)
{
    isocast__range q;
    double lo, hi;
    int exact = x->code_scale == 1.0 && !isocast__type_is_float(x->samples->type);
    if (!(r.lo <= r.hi)) { q.lo = 0xffffu; q.hi = 0; return q; }
    lo = floor((r.lo - x->code_min) / x->code_scale);
    hi = ceil((r.hi - x->code_min) / x->code_scale);
    if (!exact) { lo -= 1.0; hi += 1.0; }   /* absorb the rounding of the division */
    if (lo < 0.0) lo = 0.0;
    if (hi > 65534.0) hi = 65534.0;
    if (lo > 65534.0) lo = 65534.0;
    if (hi < 0.0) hi = 0.0;
    q.lo = (uint16_t)lo;
    q.hi = (uint16_t)hi;
    return q;
}

static uint8_t nibbles(isocast__range block, isocast__range child)
{
    int32_t span = (int32_t)block.hi - (int32_t)block.lo, lo, hi;
    if (child.lo > child.hi) return ISOCAST__EMPTY_NIBBLES;
    if (span <= 0) return 0;
    lo = (int32_t)((((int64_t)child.lo - block.lo) * 15) / span);
    hi = (int32_t)(((((int64_t)child.hi - block.lo) * 15) + span - 1) / span);
    if (lo < 0) lo = 0;
    if (hi > 15) hi = 15;
    return (uint8_t)(lo | (hi << 4));
}

typedef struct { isocast_index *x; } build_ctx;

/* Cells [o + off*size, ... + size) of block origin o, clipped to the domain. */
static vrange sub_range(const isocast_index *x, const uint32_t o[3], uint32_t size, int oct,
                        uint32_t base_off[3])
{
    uint32_t c0[3], c1[3];
    int a;
    for (a = 0; a < 3; a++) {
        c0[a] = o[a] + base_off[a] + (uint32_t)((oct >> a) & 1) * size;
        c1[a] = c0[a] + size;
        if (c1[a] > x->cells[a]) c1[a] = x->cells[a];
        if (c0[a] > c1[a]) c0[a] = c1[a];
    }
    return cells_range(x, c0, c1);
}

static void build_block(isocast_index *x, uint64_t id)
{
    uint32_t o[3], zero[3] = {0, 0, 0};
    uint64_t rest = id;
    uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    vrange leaf[64], child[8], block = empty_vrange;
    isocast__range qleaf[64], qchild[8], qblock;
    int c, l;
    o[0] = (uint32_t)(rest % x->nb[0]) * x->block; rest /= x->nb[0];
    o[1] = (uint32_t)(rest % x->nb[1]) * x->block; rest /= x->nb[1];
    o[2] = (uint32_t)rest * x->block;
    if (x->block == 4) {
        for (l = 0; l < 8; l++) { leaf[l] = sub_range(x, o, 2, l, zero); vrange_add(&block, leaf[l]); }
        qblock = quantise(x, block);
        for (l = 0; l < 8; l++) { qleaf[l] = quantise(x, leaf[l]); nib[l] = nibbles(qblock, qleaf[l]); }
    } else {
        for (c = 0; c < 8; c++) {
            uint32_t off[3];
            int a;
            child[c] = empty_vrange;
            for (a = 0; a < 3; a++) off[a] = (uint32_t)((c >> a) & 1) * 4u;
            for (l = 0; l < 8; l++) {
                leaf[8 * c + l] = sub_range(x, o, 2, l, off);
                vrange_add(&child[c], leaf[8 * c + l]);
            }
            vrange_add(&block, child[c]);
        }
        qblock = quantise(x, block);
        for (c = 0; c < 8; c++) {
            qchild[c] = quantise(x, child[c]);
            nib[c] = nibbles(qblock, qchild[c]);
            for (l = 0; l < 8; l++) {
                qleaf[8 * c + l] = quantise(x, leaf[8 * c + l]);
                nib[8 + 8 * c + l] = nibbles(qblock, qleaf[8 * c + l]);
            }
        }
    }
    x->block_range[id] = qblock;
}

static void build_range(void *p, uint64_t begin, uint64_t end)
{
    build_ctx *c = (build_ctx *)p;
    uint64_t id;
    for (id = begin; id < end; id++) build_block(c->x, id);
}

/* The affine code map: exact for integer data spanning <= 65535 codes. */
static void choose_code_map(isocast_index *x)
{
    const isocast_volume *v = x->volume;
    double span;
    if (!(v->vmin <= v->vmax)) { x->code_min = 0.0; x->code_scale = 1.0; return; }
    x->code_min = v->vmin;
    span = v->vmax - v->vmin;
    if (!isocast__type_is_float(v->type) && span <= 65534.0) x->code_scale = 1.0;
    else x->code_scale = span > 0.0 ? span / 65530.0 : 1.0;  /* leave room for the widening */
    if (!isfinite(x->code_scale) || x->code_scale <= 0.0) x->code_scale = 1.0;
}

isocast_status isocast__blocks_build(isocast_index *x, uint32_t num_threads)
{
    build_ctx c;
    choose_code_map(x);
    x->nodes_per_block = x->block == 4 ? 8u : 72u;
    if (x->num_blocks == 0) return ISOCAST_OK;
    x->block_range = (isocast__range *)malloc((size_t)x->num_blocks * sizeof *x->block_range);
    x->block_nibbles = (uint8_t *)malloc((size_t)x->num_blocks * x->nodes_per_block);
    if (!x->block_range || !x->block_nibbles)
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "block ranges for %llu blocks",
                             (unsigned long long)x->num_blocks);
    c.x = x;
    return isocast__parallel_for(x->num_blocks, num_threads, build_range, &c);
}

isocast__iso_codes isocast__iso_to_codes(const isocast_index *x, double iso)
{
    /* A range [lo, hi] of integer codes holds iso iff lo <= floor(q) and
     * hi >= ceil(q).  Where the map is inexact, widen by one code for the
     * rounding of q itself. */
    isocast__iso_codes c;
    double q = (iso - x->code_min) / x->code_scale;
    double lo = ceil(q), hi = floor(q);
    if (!(q == q)) { c.lo = 65537; c.hi = -2; return c; }  /* NaN isovalue: nothing */
    if (!(x->code_scale == 1.0 && !isocast__type_is_float(x->samples->type))) { lo -= 1.0; hi += 1.0; }
    if (lo < -1.0) lo = -1.0;
    if (lo > 65536.0) lo = 65536.0;
    if (hi < -1.0) hi = -1.0;
    if (hi > 65536.0) hi = 65536.0;
    c.lo = (int32_t)lo;
    c.hi = (int32_t)hi;
    return c;
}

void isocast__isoset_init(isocast__isoset *set, const isocast_index *x, const double *isos, int n)
{
    int j;
    set->n = n < 1 ? 1 : (n > ISOCAST__MAX_ISOS ? ISOCAST__MAX_ISOS : n);
    for (j = 0; j < set->n; j++) {
        double c = ceil(isos[j]);
        set->v[j] = isos[j];
        set->ceil[j] = (int32_t)(c < -1e6 ? -1e6 : (c > 1e6 ? 1e6 : c));
        set->codes[j] = isocast__iso_to_codes(x, isos[j]);
    }
}
