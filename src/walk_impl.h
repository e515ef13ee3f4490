/* walk_impl.h - one block's cells along a ray, for one sample type and
 * layout (or the generic loads), and one isovalue or several.  Included by
 * walk.c with these defined:
 *   FN(name)          the variant's suffix
 *   ISOCAST__MULTI    0: one isovalue; 1: several (generic loads only)
 *   SAMPLE_T          the sample type, or nothing for the generic loads
 *   BRICKED           1 for the library's 4^3 bricks, 0 for linear samples
 *   CHECK_FINITE      1 when the volume holds non-finite samples
 *   SAMPLE_IS_INT     1 for integer samples (the cull uses ceil(iso))
 *   BLOCK_MASK, SUB_MASK  the candidate cells of a block or a half block
 * Not a public header. */

#ifdef SAMPLE_T
/* The 8 corners of cell c in native type, corner (i,j,k) at v[i + 2j + 4k]. */
static inline void FN(load)(const isocast__samples *s, const uint32_t c[3], SAMPLE_T v[8])
{
    const SAMPLE_T *p = (const SAMPLE_T *)(const void *)s->base;
    size_t b, dx, dy, dz;
#if BRICKED
    b = (size_t)(c[0] >> 2) * ISOCAST__BRICK_SAMPLES + s->sy * (c[1] >> 2) + s->sz * (c[2] >> 2)
      + (c[0] & 3u) + (c[1] & 3u) * 4u + (c[2] & 3u) * 16u;
    dx = (c[0] & 3u) != 3u ? 1u : ISOCAST__BRICK_SAMPLES - 3u;
    dy = (c[1] & 3u) != 3u ? 4u : s->sy - 12u;
    dz = (c[2] & 3u) != 3u ? 16u : s->sz - 48u;
#else
    b = (size_t)c[0] + s->sy * c[1] + s->sz * c[2];
    dx = 1; dy = s->sy; dz = s->sz;
#endif
    v[0] = p[b];           v[1] = p[b + dx];
    v[2] = p[b + dy];      v[3] = p[b + dx + dy];
    v[4] = p[b + dz];      v[5] = p[b + dx + dz];
    v[6] = p[b + dy + dz]; v[7] = p[b + dx + dy + dz];
}
#endif

/* One cell over [ta, tb]: the first class change of the isovalue(s).  The
 * cull compares the native corner range with the isovalue: min >= iso holds
 * exactly when min - iso >= 0 (a difference of two doubles is zero only for
 * equal operands), so it agrees with the solver's g = c - iso; for integer
 * samples iso is replaced by ceil(iso), exact for every integer range. */
static inline int FN(cell)(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t cell[3],
                           double ta, double tb, const double flo[3], const double fhi[3], isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    double g[8], a[3], e[3];
    isocast__cell_hit ch;
    int i;
#if ISOCAST__MULTI
    double c[8], best_s = 2.0, best_g[8], best_bracket = 1.0, lo, hi;
    int j, best = -1, axes_done = 0;
    ctx->count->cells++;
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    if (CHECK_FINITE && !isocast__cell_all_finite(c)) return 0;
    for (j = 0; j < ctx->isos.n; j++) {
        int ref = (int)((ray->ref_mask >> j) & 1u);
        lo = hi = g[0] = c[0] - ctx->isos.v[j];
        for (i = 1; i < 8; i++) {
            g[i] = c[i] - ctx->isos.v[j];
            if (g[i] < lo) lo = g[i];
            if (g[i] > hi) hi = g[i];
        }
        if (ref ? lo >= 0.0 : hi < 0.0) continue;
        if (!axes_done) {
            for (i = 0; i < 3; i++) {
                a[i] = walk_local(ray, i, cell[i], flo[i], fhi[i], ta);
                e[i] = walk_local(ray, i, cell[i], flo[i], fhi[i], tb);
            }
            axes_done = 1;
        }
        ch.evals = 0;
        if (isocast__intersect_cell(g, a, e, ref, &ctx->solver, &ch) && ch.s < best_s) {
            best_s = ch.s;
            best_bracket = ch.bracket;
            best = j;
            memcpy(best_g, g, sizeof best_g);
        }
        ctx->count->evals += ch.evals;
    }
    if (best < 0) return 0;
    ch.s = best_s;
    ch.bracket = best_bracket;
    memcpy(g, best_g, sizeof g);
    hit->surface = best;
    hit->ref = (int)((ray->ref_mask >> best) & 1u);
#else
    SAMPLE_T v[8], lo, hi;
    double iso = ctx->isos.v[0];
    ctx->count->cells++;
    FN(load)(x->samples, cell, v);
#if CHECK_FINITE
    {
        double z = 0.0;
        for (i = 0; i < 8; i++) z += (double)v[i] * 0.0;   /* NaN for NaN or Inf corners */
        if (z != 0.0) return 0;
    }
#endif
    lo = hi = v[0];
    for (i = 1; i < 8; i++) {
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
#if SAMPLE_IS_INT
    if (ray->ref_inside ? (int32_t)lo >= ctx->isos.ceil[0] : (int32_t)hi < ctx->isos.ceil[0]) return 0;
#else
    if (ray->ref_inside ? (double)lo >= iso : (double)hi < iso) return 0;
#endif
    for (i = 0; i < 8; i++) g[i] = (double)v[i] - iso;
    for (i = 0; i < 3; i++) {
        a[i] = walk_local(ray, i, cell[i], flo[i], fhi[i], ta);
        e[i] = walk_local(ray, i, cell[i], flo[i], fhi[i], tb);
    }
    ch.evals = 0;
    i = isocast__intersect_cell(g, a, e, ray->ref_inside, &ctx->solver, &ch);
    ctx->count->evals += ch.evals;
    if (!i) return 0;
    hit->surface = 0;
    hit->ref = ray->ref_inside;
#endif
    hit->t = ta + ch.s * (tb - ta);
    hit->err = ch.bracket * (tb - ta) + 1e-12 * (fabs(hit->t) + 1.0);
    hit->cap = -1;
    hit->ta = ta;
    hit->tb = tb;
    for (i = 0; i < 3; i++) {
        hit->a[i] = a[i];
        hit->e[i] = e[i];
        hit->cell[i] = cell[i];
        hit->local[i] = a[i] + ch.s * (e[i] - a[i]);
    }
    memcpy(hit->g, g, sizeof hit->g);
    return 1;
}

/* The cells of the box lo + [0, 2^e_log2)^3 (clipped to the cells) that the
 * ray crosses over [t0, t1], in order; only those whose bit is set in m
 * (index x + E y + E^2 z relative to lo, E = 2^e_log2) are tested.  The cell
 * intervals are bounded by the plane crossings t = (p - o) / d, the same
 * formula and the same tie rule as the BONO split (walk_start), so
 * every mode and entry point sees the same cells with the same intervals. */
static int FN(walk)(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t lo[3], int e_log2,
                    const uint64_t m[8], double t0, double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    uint32_t c[3], hi[3];
    double tn[3], flo[3], fhi[3];
    double ts = t0;
    int a;
    ctx->count->steps++;
    for (a = 0; a < 3; a++) {
        hi[a] = lo[a] + (1u << e_log2) < x->cells[a] ? lo[a] + (1u << e_log2) : x->cells[a];
        c[a] = walk_start(ray, a, lo[a], hi[a], t0);
        tn[a] = INFINITY;
        if (ray->zero[a]) continue;
        flo[a] = ((double)c[a] - ray->o[a]) * ray->inv[a];
        fhi[a] = ((double)c[a] + 1.0 - ray->o[a]) * ray->inv[a];
        if (ray->d[a] > 0.0) { if (c[a] + 1 < hi[a]) tn[a] = fhi[a]; }
        else if (c[a] > lo[a]) tn[a] = flo[a];
    }
    for (;;) {
        double te = tn[0] < tn[1] ? tn[0] : tn[1];
        uint32_t bit;
        te = tn[2] < te ? tn[2] : te;
        if (!(te < t1)) te = t1;
        bit = (c[0] - lo[0]) + ((c[1] - lo[1]) << e_log2) + ((c[2] - lo[2]) << (2 * e_log2));
        if (te > ts && ((m[bit >> 6] >> (bit & 63u)) & 1u) && FN(cell)(ctx, ray, c, ts, te, flo, fhi, hit))
            return 1;
        if (te >= t1) return 0;
        ctx->count->steps++;
        for (a = 0; a < 3; a++) {
            if (tn[a] != te) continue;
            if (ray->d[a] > 0.0) {                   /* up through face c + 1 */
                c[a]++;
                flo[a] = fhi[a];
                fhi[a] = ((double)c[a] + 1.0 - ray->o[a]) * ray->inv[a];
                tn[a] = c[a] + 1 < hi[a] ? fhi[a] : INFINITY;
            } else {                                 /* down through face c */
                c[a]--;
                fhi[a] = flo[a];
                flo[a] = ((double)c[a] - ray->o[a]) * ray->inv[a];
                tn[a] = c[a] > lo[a] ? flo[a] : INFINITY;
            }
        }
        ts = te;
    }
}

/* A whole block: its leaves (and for B = 8 its 4^3 children) culled by their
 * nibbles into the candidate mask, then one walk. */
static int FN(block)(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, const uint32_t lo[3],
                     double t0, double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    uint64_t m[8];
    if (!BLOCK_MASK(ctx, id, m)) return 0;
    if (x->block == 4) return FN(walk)(ctx, ray, lo, 2, m, t0, t1, hit);
    return FN(walk)(ctx, ray, lo, 3, m, t0, t1, hit);
}

/* A half-size child (octant oct, origin lo in cells) of a block: a 4^3 node
 * culled by its leaves (B = 8) or a 2^3 leaf (B = 4), listed in Phase I. */
static int FN(sub)(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, int oct,
                   const uint32_t lo[3], double t0, double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    uint64_t m[8];
    if (x->block == 4) {
        m[0] = 0xffu;
        return FN(walk)(ctx, ray, lo, 1, m, t0, t1, hit);
    }
    if (!SUB_MASK(ctx, id, oct, m)) return 0;
    return FN(walk)(ctx, ray, lo, 2, m, t0, t1, hit);
}
