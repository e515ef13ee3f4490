/* walk.c - inside one block: the cells a ray crosses, front to back, culled
 * by the block's min/max octree, each tested by the cell solver.
 *
 * The octree's leaves (2^3 cells, and for 8^3 blocks their 4^3 parents)
 * become a bit mask of candidate cells, and a 3D DDA steps from cell to
 * cell.  Its plane crossings use the BONO split's formula and tie rule, so
 * the cells and their intervals are the ones the octree split produced,
 * bit for bit, in every mode.  The walk is compiled once per sample type,
 * layout and finiteness (the cell loads and the cull need no switch), plus
 * one generic variant for several isovalues; isocast__trace_block picks the
 * variant per call from the index.                                          */
#include "isocast_internal.h"

#include <string.h>

/* Cells of leaf l (octant of a 4^3 box) as bits x + 4y + 16z. */
static const uint64_t leaf_bits4[8] = {
    0x0000000000330033ull, 0x0000000000cc00ccull, 0x0000000033003300ull, 0x00000000cc00cc00ull,
    0x0033003300000000ull, 0x00cc00cc00000000ull, 0x3300330000000000ull, 0xcc00cc0000000000ull,
};

/* The candidate cells of block id (1 if any).  B = 4: bits x + 4y + 16z in
 * m[0]; B = 8: word z holds bits x + 8y.  An 8^3 block of a compact index
 * (nodes_per_block 8: its 4^3 children only) culls per child.              */
static int mask_block(const isocast__trace_ctx *ctx, uint64_t id, uint64_t m[8], int multi)
{
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    isocast__range br = x->block_range[id];
    isocast__iso_nibbles in = isocast__iso_to_nibbles(br, ctx->isos.codes[0]);
    uint64_t any = 0;
    int q, l;
#define HITS(n) (multi ? isocast__isoset_nibble_hits(&ctx->isos, br, (n)) : isocast__nibble_hits((n), in))
    if (x->block == 4) {
        m[0] = 0;
        for (l = 0; l < 8; l++)
            if (HITS(nib[l])) m[0] |= leaf_bits4[l];
        return m[0] != 0;
    }
    memset(m, 0, 8 * sizeof *m);
    for (q = 0; q < 8; q++) {
        if (!HITS(nib[q])) continue;
        if (x->nodes_per_block == 8) {
            /* the compact index keeps no 2^3 leaves: every cell of the 4^3 child is a candidate */
            uint32_t xb = 4u * (q & 1u), yb = 4u * ((q >> 1) & 1u), zb = 4u * ((uint32_t)q >> 2);
            uint64_t p = 0x0f0f0f0full << (xb + 8u * yb);
            m[zb] |= p; m[zb + 1] |= p; m[zb + 2] |= p; m[zb + 3] |= p;
            any |= p;
            continue;
        }
        for (l = 0; l < 8; l++) {
            uint32_t xb = 4u * (q & 1u) + 2u * (l & 1u), yb = 4u * ((q >> 1) & 1u) + 2u * ((l >> 1) & 1u);
            uint32_t zb = 4u * ((uint32_t)q >> 2) + 2u * ((uint32_t)l >> 2);
            uint64_t p = (3ull << (xb + 8u * yb)) | (3ull << (xb + 8u * (yb + 1u)));
            if (!HITS(nib[8 + 8 * q + l])) continue;
            m[zb] |= p;
            m[zb + 1] |= p;
            any |= p;
        }
    }
    return any != 0;
}

/* The candidate cells of the half-size child oct of an 8^3 block, as bits
 * x + 4y + 16z of its 4^3 box. */
static int mask_sub(const isocast__trace_ctx *ctx, uint64_t id, int oct, uint64_t m[8], int multi)
{
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block + 8 + 8 * oct;
    isocast__range br = x->block_range[id];
    isocast__iso_nibbles in = isocast__iso_to_nibbles(br, ctx->isos.codes[0]);
    int l;
    if (x->nodes_per_block == 8) {   /* compact: the child's own range, no leaves below it */
        nib = x->block_nibbles + id * 8 + oct;
        m[0] = HITS(nib[0]) ? ~0ull : 0;
        return m[0] != 0;
    }
    m[0] = 0;
    for (l = 0; l < 8; l++)
        if (HITS(nib[l])) m[0] |= leaf_bits4[l];
#undef HITS
    return m[0] != 0;
}

/* ---- the DDA's steps ------------------------------------------------------------- */

/* The cell along axis a in which the walk over [lo, hi) starts at t0: the
 * BONO split's rule (the ray is on the high side of plane p if it crossed p
 * at or before t0 moving up, or crosses it after t0 moving down) applied to
 * every plane inside the box. */
static inline uint32_t walk_start(const isocast__ray *ray, int a, uint32_t lo, uint32_t hi, double t0)
{
    uint32_t j = lo;
    if (ray->zero[a]) return (uint32_t)ray->cc[a];
    if (ray->d[a] > 0.0)
        while (j + 1 < hi && ((double)(j + 1) - ray->o[a]) * ray->inv[a] <= t0) j++;
    else
        while (j + 1 < hi && ((double)(j + 1) - ray->o[a]) * ray->inv[a] > t0) j++;
    return j;
}

/* The local coordinate of the ray at t along axis a in cell c, whose faces
 * it crosses at flo and fhi: snapped to the face at a crossing (as
 * isocast__local_coord, with the crossing times the walk has already). */
static inline double walk_local(const isocast__ray *ray, int a, uint32_t c, double flo, double fhi, double t)
{
    double u;
    if (!ray->zero[a]) {
        if (flo == t) return 0.0;
        if (fhi == t) return 1.0;
    }
    u = ray->o[a] + t * ray->d[a] - (double)c;
    return u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
}

/* ---- the variants -------------------------------------------------------------- */
#define BLOCK_MASK(ctx, id, m) mask_block((ctx), (id), (m), ISOCAST__MULTI)
#define SUB_MASK(ctx, id, oct, m) mask_sub((ctx), (id), (oct), (m), ISOCAST__MULTI)
#define ISOCAST__MULTI 0

#define SAMPLE_T uint8_t
#define SAMPLE_IS_INT 1
#define CHECK_FINITE 0
#define BRICKED 0
#define FN(name) name##_u8_lin
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_u8_brk
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef SAMPLE_T

#define SAMPLE_T uint16_t
#define BRICKED 0
#define FN(name) name##_u16_lin
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_u16_brk
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef SAMPLE_T

#define SAMPLE_T int16_t
#define BRICKED 0
#define FN(name) name##_i16_lin
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_i16_brk
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef SAMPLE_T
#undef SAMPLE_IS_INT
#undef CHECK_FINITE

#define SAMPLE_IS_INT 0
#define SAMPLE_T float
#define CHECK_FINITE 0
#define BRICKED 0
#define FN(name) name##_f32_lin
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_f32_brk
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef CHECK_FINITE
#define CHECK_FINITE 1
#define BRICKED 0
#define FN(name) name##_f32_lin_nf
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_f32_brk_nf
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef CHECK_FINITE
#undef SAMPLE_T

#define SAMPLE_T double
#define CHECK_FINITE 0
#define BRICKED 0
#define FN(name) name##_f64_lin
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_f64_brk
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef CHECK_FINITE
#define CHECK_FINITE 1
#define BRICKED 0
#define FN(name) name##_f64_lin_nf
#include "walk_impl.h"
#undef FN
#undef BRICKED
#define BRICKED 1
#define FN(name) name##_f64_brk_nf
#include "walk_impl.h"
#undef FN
#undef BRICKED
#undef CHECK_FINITE
#undef SAMPLE_T
#undef SAMPLE_IS_INT
#undef ISOCAST__MULTI

/* Several isovalues: the generic loads (isocast__load_cell), one variant. */
#define ISOCAST__MULTI 1
#define CHECK_FINITE (ctx->index->volume->nonfinite != 0)
#define FN(name) name##_multi
#include "walk_impl.h"
#undef FN
#undef CHECK_FINITE
#undef ISOCAST__MULTI
#undef BLOCK_MASK
#undef SUB_MASK

/* ---- dispatch ------------------------------------------------------------------- */
typedef int (*block_fn)(const isocast__trace_ctx *, const isocast__ray *, uint64_t, const uint32_t *, double,
                        double, isocast__hit *);
typedef int (*sub_fn)(const isocast__trace_ctx *, const isocast__ray *, uint64_t, int, const uint32_t *, double,
                      double, isocast__hit *);
typedef struct kernel { block_fn block; sub_fn sub; } kernel;

#define K(s) {block_##s, sub_##s}
/* By sample type (isocast_scalar_type - 1), layout, then with non-finite samples. */
static const kernel kernels[5][2][2] = {
    {{K(u8_lin), K(u8_lin)}, {K(u8_brk), K(u8_brk)}},
    {{K(u16_lin), K(u16_lin)}, {K(u16_brk), K(u16_brk)}},
    {{K(i16_lin), K(i16_lin)}, {K(i16_brk), K(i16_brk)}},
    {{K(f32_lin), K(f32_lin_nf)}, {K(f32_brk), K(f32_brk_nf)}},
    {{K(f64_lin), K(f64_lin_nf)}, {K(f64_brk), K(f64_brk_nf)}},
};
#undef K

static const kernel *kernel_of(const isocast_index *x)
{
    const isocast__samples *s = x->samples;
    return &kernels[s->type - 1][s->layout == ISOCAST__LAYOUT_BRICKED][x->volume->nonfinite != 0];
}

int isocast__trace_block(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, const uint32_t c[3],
                         double t0, double t1, isocast__hit *hit)
{
    if (ctx->isos.n > 1) return block_multi(ctx, ray, id, c, t0, t1, hit);
    return kernel_of(ctx->index)->block(ctx, ray, id, c, t0, t1, hit);
}

int isocast__trace_sub(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, int oct,
                       const uint32_t c[3], double t0, double t1, isocast__hit *hit)
{
    if (ctx->isos.n > 1) return sub_multi(ctx, ray, id, oct, c, t0, t1, hit);
    return kernel_of(ctx->index)->sub(ctx, ray, id, oct, c, t0, t1, hit);
}
