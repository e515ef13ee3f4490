/* traverse_impl.h - the traversal for one isovalue (ISOCAST__MULTI 0) or for
 * several (1), so a frame with one surface pays for no per-isovalue loops.
 * Included twice by traverse.c with FN(name), RANGE_HITS, NIBS, NIBS_INIT and
 * NIB_HITS defined; not a public header. */

/* One cell: the first class change of any requested isovalue along [ta, tb]. */
static int FN(trace_cell)(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t cell[3],
                          double ta, double tb, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    double c[8], g[8], a[3], e[3], lo, hi;
    isocast__cell_hit ch;
    int i;
#if ISOCAST__MULTI
    double best_s = 2.0, best_g[8], best_bracket = 1.0;
    int j, best = -1, axes_done = 0;
#endif
    ctx->count->cells++;
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    if (isocast__type_is_float(x->samples->type) && !cell_all_finite(c)) return 0;
#if ISOCAST__MULTI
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
                a[i] = local_coord(ray, i, cell[i], ta);
                e[i] = local_coord(ray, i, cell[i], tb);
            }
            axes_done = 1;
        }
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
    lo = hi = g[0] = c[0] - ctx->isos.v[0];
    for (i = 1; i < 8; i++) {
        g[i] = c[i] - ctx->isos.v[0];
        if (g[i] < lo) lo = g[i];
        if (g[i] > hi) hi = g[i];
    }
    /* The interpolant stays within the corner range: no class change possible. */
    if (ray->ref_inside ? lo >= 0.0 : hi < 0.0) return 0;
    for (i = 0; i < 3; i++) {
        a[i] = local_coord(ray, i, cell[i], ta);
        e[i] = local_coord(ray, i, cell[i], tb);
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
    for (i = 0; i < 3; i++) { hit->a[i] = a[i]; hit->e[i] = e[i]; }
    for (i = 0; i < 3; i++) {
        hit->cell[i] = cell[i];
        hit->local[i] = a[i] + ch.s * (e[i] - a[i]);
    }
    memcpy(hit->g, g, sizeof hit->g);
    return 1;
}

/* A 2x2x2-cell leaf at cell c. */
static int FN(trace_leaf)(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t c[3],
                      double t0, double t1, isocast__hit *hit)
{
    static const int has[3] = {1, 1, 1};
    const isocast_index *x = ctx->index;
    double plane[3];
    seg s[4];
    int n, i, a;
    ctx->count->steps++;
    for (a = 0; a < 3; a++) plane[a] = (double)c[a] + 1.0;
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        uint32_t cell[3];
        int inside = 1;
        for (a = 0; a < 3; a++) {
            cell[a] = c[a] + (uint32_t)((s[i].oct >> a) & 1);
            if (cell[a] >= x->cells[a]) inside = 0;
        }
        if (inside && FN(trace_cell)(ctx, ray, cell, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

/* The 4^3-cell node at cell c whose 8 leaves have nibbles nib[0..7]. */
static int FN(trace_quad)(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t c[3],
                      const uint8_t *nib, const NIBS *in, double t0, double t1,
                      isocast__hit *hit)
{
    static const int has[3] = {1, 1, 1};
    double plane[3];
    seg s[4];
    int n, i, a;
    ctx->count->steps++;
    for (a = 0; a < 3; a++) plane[a] = (double)c[a] + 2.0;
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        uint32_t lc[3];
        if (!NIB_HITS(nib[s[i].oct], in)) continue;
        for (a = 0; a < 3; a++) lc[a] = c[a] + 2u * (uint32_t)((s[i].oct >> a) & 1);
        if (FN(trace_leaf)(ctx, ray, lc, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

static int FN(isocast__trace_block)(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id,
                         const uint32_t c[3], double t0, double t1, isocast__hit *hit)
{
    static const int has[3] = {1, 1, 1};
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    NIBS in;
    NIBS_INIT(in, x->block_range[id]);
    double plane[3];
    seg s[4];
    int n, i, a;
    if (x->block == 4) return FN(trace_quad)(ctx, ray, c, nib, &in, t0, t1, hit);   /* a block is one 4^3 node */
    ctx->count->steps++;
    for (a = 0; a < 3; a++) plane[a] = (double)c[a] + 4.0;
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        uint32_t qc[3];
        int oct = s[i].oct;
        if (!NIB_HITS(nib[oct], &in)) continue;
        for (a = 0; a < 3; a++) qc[a] = c[a] + 4u * (uint32_t)((oct >> a) & 1);
        if (FN(trace_quad)(ctx, ray, qc, nib + 8 + 8 * oct, &in, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

static int FN(trace_node)(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint32_t ni, double t0,
                      double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    const isocast__bono_node *nd = &x->nodes[ni];
    int has[3], n, i;
    double plane[3];
    seg s[4];
    ctx->count->steps++;
    isocast__bono_split(nd, x->block, has, plane);
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        uint32_t b[3], child;
        uint64_t id;
        int oct = s[i].oct;
        if (!(nd->mask & (1u << oct))) continue;
        if (isocast__bono_child(x, nd, oct, b, &id, &child)) {
            uint32_t c[3];
            int a;
            for (a = 0; a < 3; a++) c[a] = b[a] * x->block;
            if (RANGE_HITS(x->block_range[id]) &&
                FN(isocast__trace_block)(ctx, ray, id, c, s[i].ta, s[i].tb, hit))
                return 1;
        } else if (RANGE_HITS(x->nodes[child].range) &&
                   FN(trace_node)(ctx, ray, child, s[i].ta, s[i].tb, hit)) {
            return 1;
        }
    }
    return 0;
}

static int FN(isocast__trace_standard)(const isocast__trace_ctx *ctx, const isocast__ray *ray, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    if (!x->num_blocks || !RANGE_HITS(x->nodes[0].range)) return 0;
    return FN(trace_node)(ctx, ray, 0, ray->t0, ray->t1, hit);
}


static int FN(isocast__trace_sub)(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, int oct,
                       const uint32_t c[3], double t0, double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    NIBS in;
    if (x->block == 4) return FN(trace_leaf)(ctx, ray, c, t0, t1, hit);
    NIBS_INIT(in, x->block_range[id]);
    return FN(trace_quad)(ctx, ray, c, nib + 8 + 8 * oct, &in, t0, t1, hit);
}

static int FN(isocast__trace_from)(const isocast__trace_ctx *ctx, const isocast__ray *ray, double t_start, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    if (!x->num_blocks || !RANGE_HITS(x->nodes[0].range)) return 0;
    if (!(ray->t1 > t_start)) return 0;
    return FN(trace_node)(ctx, ray, 0, t_start, ray->t1, hit);
}
