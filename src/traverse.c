/* traverse.c - front-to-back ray traversal of the BONO tree, the block
 * octrees and the cells (the paper's standard method), and the pieces the
 * hybrid mode shares with it.
 *
 * Every node is split parametrically: the crossing times of its split planes
 * order its children along the ray, and every interval is bounded by plane
 * crossings t = (plane - o) * inv computed by one formula.  A child's interval
 * therefore equals the slab interval of its box bit for bit, which is what
 * lets a traversal that starts at a listed block (hybrid mode) reproduce the
 * standard traversal exactly.  Zero-length intervals are never entered.
 * Axes with d == 0 (either sign) are never crossed; the ray lies in cell
 * cc[a] along them.                                                        */
#include "isocast_internal.h"

#include <string.h>
#ifdef ISOCAST_DEBUG_TRACE
#include <stdio.h>
#endif

typedef struct seg { int oct; double ta, tb; } seg;

/* Children of a node split at plane[a] (where has[a]) along [t0, t1], in ray order.
 * Crossings outside (t0, t1) become +inf and sort last; a three-element
 * sorting network keeps the hot path short. */
static int split_segments(const isocast__ray *ray, const int has[3], const double plane[3], double t0,
                          double t1, seg out[4])
{
    double tc[3];
    int bit[3], n = 0, oct = 0, a, i;
    double ts;
    for (a = 0; a < 3; a++) {
        double t = INFINITY;
        bit[a] = 1 << a;
        if (has[a]) {
            if (ray->zero[a]) {
                if ((double)ray->cc[a] >= plane[a]) oct |= 1 << a;
            } else {
                t = (plane[a] - ray->o[a]) * ray->inv[a];
                if (ray->d[a] > 0.0 ? t <= t0 : t > t0) oct |= 1 << a;
                if (!(t > t0 && t < t1)) t = INFINITY;
            }
        }
        tc[a] = t;
    }
#define ISOCAST__CSWAP(i, j) if (tc[j] < tc[i]) { double tt = tc[i]; int bb = bit[i]; \
        tc[i] = tc[j]; bit[i] = bit[j]; tc[j] = tt; bit[j] = bb; }
    ISOCAST__CSWAP(0, 1)
    ISOCAST__CSWAP(1, 2)
    ISOCAST__CSWAP(0, 1)
#undef ISOCAST__CSWAP
    ts = t0;
    for (i = 0; i < 3 && tc[i] < INFINITY; i++) {
        if (tc[i] > ts) { out[n].oct = oct; out[n].ta = ts; out[n].tb = tc[i]; n++; }
        oct ^= bit[i];
        ts = tc[i];
    }
    if (t1 > ts) { out[n].oct = oct; out[n].ta = ts; out[n].tb = t1; n++; }
    return n;
}

static const uint8_t popcount8[256] = {
#define ISOCAST__P2(n) n, n + 1, n + 1, n + 2
#define ISOCAST__P4(n) ISOCAST__P2(n), ISOCAST__P2(n + 1), ISOCAST__P2(n + 1), ISOCAST__P2(n + 2)
#define ISOCAST__P6(n) ISOCAST__P4(n), ISOCAST__P4(n + 1), ISOCAST__P4(n + 1), ISOCAST__P4(n + 2)
    ISOCAST__P6(0), ISOCAST__P6(1), ISOCAST__P6(1), ISOCAST__P6(2)
#undef ISOCAST__P2
#undef ISOCAST__P4
#undef ISOCAST__P6
};

/* Local coordinate of the ray at t in the cell starting at c along axis a,
 * snapped to the face when t is that face's crossing time. */
static double local_coord(const isocast__ray *ray, int a, uint32_t c, double t)
{
    double u;
    if (!ray->zero[a]) {
        if (((double)c - ray->o[a]) * ray->inv[a] == t) return 0.0;
        if (((double)c + 1.0 - ray->o[a]) * ray->inv[a] == t) return 1.0;
    }
    u = ray->o[a] + t * ray->d[a] - (double)c;
    return u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
}

static int cell_all_finite(const double c[8])
{
    double z = 0.0;
    int i;
    for (i = 0; i < 8; i++) z += c[i] * 0.0;   /* NaN for NaN or Inf corners, 0 otherwise */
    return z == 0.0;
}

static int trace_cell(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t cell[3],
                      double ta, double tb, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    double c[8], g[8], a[3], e[3], lo, hi;
    isocast__cell_hit ch;
    int i;
    ctx->count->cells++;
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    if (isocast__type_is_float(x->samples->type) && !cell_all_finite(c)) return 0;
    lo = hi = g[0] = c[0] - ctx->iso;
    for (i = 1; i < 8; i++) {
        g[i] = c[i] - ctx->iso;
        if (g[i] < lo) lo = g[i];
        if (g[i] > hi) hi = g[i];
    }
    /* The interpolant stays within the corner range: no class change possible. */
    if (ray->ref_inside ? lo >= 0.0 : hi < 0.0) return 0;
    for (i = 0; i < 3; i++) {
        a[i] = local_coord(ray, i, cell[i], ta);
        e[i] = local_coord(ray, i, cell[i], tb);
    }
#ifdef ISOCAST_DEBUG_TRACE
    fprintf(stderr, "cell %u %u %u  t [%.9g %.9g]  a (%.6g %.6g %.6g) e (%.6g %.6g %.6g) g0 %.6g g1 %.6g\n", cell[0], cell[1], cell[2], ta, tb,
            a[0], a[1], a[2], e[0], e[1], e[2], isocast__trilerp(g, a[0], a[1], a[2]), isocast__trilerp(g, e[0], e[1], e[2]));
#endif
    if (!isocast__intersect_cell(g, a, e, ray->ref_inside, &ctx->solver, &ch)) {
        ctx->count->evals += ch.evals;
        return 0;
    }
    ctx->count->evals += ch.evals;
    hit->t = ta + ch.s * (tb - ta);
    for (i = 0; i < 3; i++) {
        hit->cell[i] = cell[i];
        hit->local[i] = a[i] + ch.s * (e[i] - a[i]);
    }
    memcpy(hit->g, g, sizeof hit->g);
    return 1;
}

/* A 2x2x2-cell leaf at cell c. */
static int trace_leaf(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t c[3],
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
        if (inside && trace_cell(ctx, ray, cell, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

/* The 4^3-cell node at cell c whose 8 leaves have nibbles nib[0..7]. */
static int trace_quad(const isocast__trace_ctx *ctx, const isocast__ray *ray, const uint32_t c[3],
                      const uint8_t *nib, isocast__iso_nibbles in, double t0, double t1,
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
        if (!isocast__nibble_hits(nib[s[i].oct], in)) continue;
        for (a = 0; a < 3; a++) lc[a] = c[a] + 2u * (uint32_t)((s[i].oct >> a) & 1);
        if (trace_leaf(ctx, ray, lc, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

int isocast__trace_block(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id,
                         const uint32_t c[3], double t0, double t1, isocast__hit *hit)
{
    static const int has[3] = {1, 1, 1};
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    isocast__iso_nibbles in = isocast__iso_to_nibbles(x->block_range[id], ctx->codes);
    double plane[3];
    seg s[4];
    int n, i, a;
    if (x->block == 4) {
        ctx->count->steps++;
        for (a = 0; a < 3; a++) plane[a] = (double)c[a] + 2.0;
        n = split_segments(ray, has, plane, t0, t1, s);
        for (i = 0; i < n; i++) {
            uint32_t lc[3];
            if (!isocast__nibble_hits(nib[s[i].oct], in)) continue;
            for (a = 0; a < 3; a++) lc[a] = c[a] + 2u * (uint32_t)((s[i].oct >> a) & 1);
            if (trace_leaf(ctx, ray, lc, s[i].ta, s[i].tb, hit)) return 1;
        }
        return 0;
    }
    ctx->count->steps++;
    for (a = 0; a < 3; a++) plane[a] = (double)c[a] + 4.0;
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        uint32_t qc[3];
        int oct = s[i].oct;
        if (!isocast__nibble_hits(nib[oct], in)) continue;
        for (a = 0; a < 3; a++) qc[a] = c[a] + 4u * (uint32_t)((oct >> a) & 1);
        if (trace_quad(ctx, ray, qc, nib + 8 + 8 * oct, in, s[i].ta, s[i].tb, hit)) return 1;
    }
    return 0;
}

static int trace_node(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint32_t ni, double t0,
                      double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    const isocast__bono_node *nd = &x->nodes[ni];
    int has[3], a, n, i;
    double plane[3];
    seg s[4];
    ctx->count->steps++;
    for (a = 0; a < 3; a++) {
        has[a] = nd->l2[a] > 0;
        plane[a] = has[a] ? (double)((nd->org[a] + (1u << (nd->l2[a] - 1))) * x->block) : 0.0;
    }
    n = split_segments(ray, has, plane, t0, t1, s);
    for (i = 0; i < n; i++) {
        int oct = s[i].oct;
        if (!(nd->mask & (1u << oct))) continue;
        if (nd->first == ISOCAST__BLOCK_CHILDREN) {
            uint32_t b[3], c[3];
            uint64_t id;
            for (a = 0; a < 3; a++) {
                b[a] = nd->org[a] + (uint32_t)((oct >> a) & 1);
                c[a] = b[a] * x->block;
            }
            id = isocast__block_id(x, b[0], b[1], b[2]);
            if (isocast__range_hits(x->block_range[id], ctx->codes) &&
                isocast__trace_block(ctx, ray, id, c, s[i].ta, s[i].tb, hit))
                return 1;
        } else {
            uint32_t ci = nd->first + popcount8[nd->mask & ((1u << oct) - 1u)];
            if (isocast__range_hits(x->nodes[ci].range, ctx->codes) &&
                trace_node(ctx, ray, ci, s[i].ta, s[i].tb, hit))
                return 1;
        }
    }
    return 0;
}

/* Class of the interpolant at the ray's start t0 (outside if its cell is empty). */
static int start_class(const isocast__trace_ctx *ctx, const isocast__ray *ray)
{
    const isocast_index *x = ctx->index;
    double c[8], p[3];
    uint32_t cell[3];
    int a;
    for (a = 0; a < 3; a++) {
        double f = floor(ray->o[a] + ray->t0 * ray->d[a]);
        if (ray->zero[a]) f = (double)ray->cc[a];
        if (f < 0.0) f = 0.0;
        if (f > (double)x->cells[a] - 1.0) f = (double)x->cells[a] - 1.0;
        cell[a] = (uint32_t)f;
        p[a] = local_coord(ray, a, cell[a], ray->t0);
    }
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    if (isocast__type_is_float(x->samples->type) && !cell_all_finite(c)) return 0;
    return isocast__trilerp(c, p[0], p[1], p[2]) - ctx->iso >= 0.0;
}

int isocast__ray_setup(const isocast__trace_ctx *ctx, const double org[3], const double dir[3],
                       double tmin, double tmax, isocast__ray *ray)
{
    const isocast_index *x = ctx->index;
    const isocast_volume *v = x->volume;
    double t0 = tmin, t1 = tmax;
    int a;
    for (a = 0; a < 3; a++) {
        double hi = (double)x->cells[a];
        if (x->cells[a] == 0) return 0;          /* no cells along this axis */
        ray->o[a] = (org[a] - v->origin[a]) / v->spacing[a];
        ray->d[a] = dir[a] / v->spacing[a];
        ray->zero[a] = ray->d[a] == 0.0;
        ray->cc[a] = 0;
        if (ray->zero[a]) {
            double f;
            ray->inv[a] = 0.0;
            if (!(ray->o[a] >= 0.0 && ray->o[a] <= hi)) return 0;
            f = floor(ray->o[a]);
            if (f > hi - 1.0) f = hi - 1.0;
            ray->cc[a] = (int32_t)f;
        } else {
            double tn, tf;
            ray->inv[a] = 1.0 / ray->d[a];
            tn = (0.0 - ray->o[a]) * ray->inv[a];
            tf = (hi - ray->o[a]) * ray->inv[a];
            if (ray->inv[a] < 0.0) { double t = tn; tn = tf; tf = t; }
            if (tn > t0) t0 = tn;
            if (tf < t1) t1 = tf;
        }
    }
    if (!(t1 > t0)) return 0;
    ray->t0 = t0;
    ray->t1 = t1;
    ray->ref_inside = start_class(ctx, ray);
    return 1;
}

int isocast__trace_standard(const isocast__trace_ctx *ctx, const isocast__ray *ray, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    if (!x->num_blocks || !isocast__range_hits(x->nodes[0].range, ctx->codes)) return 0;
    return trace_node(ctx, ray, 0, ray->t0, ray->t1, hit);
}

/* ---- pieces of the hybrid method ------------------------------------------------ */

void isocast__entry_box(const isocast_index *x, const uint32_t b[3], int oct, uint32_t lo[3], uint32_t hi[3])
{
    uint32_t size = x->block, c[3];
    int a;
    for (a = 0; a < 3; a++) c[a] = b[a] * x->block;
    if (oct >= 0) {
        size /= 2;
        for (a = 0; a < 3; a++) c[a] += size * (uint32_t)((oct >> a) & 1);
    }
    for (a = 0; a < 3; a++) {
        lo[a] = c[a] < x->cells[a] ? c[a] : x->cells[a];
        hi[a] = c[a] + size < x->cells[a] ? c[a] + size : x->cells[a];
    }
}

int isocast__ray_box(const isocast__ray *ray, const uint32_t lo[3], const uint32_t hi[3], double *ta, double *tb)
{
    double t0 = ray->t0, t1 = ray->t1;
    int a;
    for (a = 0; a < 3; a++) {
        double tn, tf;
        if (ray->zero[a]) {
            /* never crossed: the ray lies in cell cc[a] along this axis */
            if (ray->cc[a] < (int32_t)lo[a] || ray->cc[a] >= (int32_t)hi[a]) return 0;
            continue;
        }
        tn = ((double)lo[a] - ray->o[a]) * ray->inv[a];
        tf = ((double)hi[a] - ray->o[a]) * ray->inv[a];
        if (ray->d[a] < 0.0) { double t = tn; tn = tf; tf = t; }
        if (tn > t0) t0 = tn;
        if (tf < t1) t1 = tf;
    }
    *ta = t0;
    *tb = t1;
    return t1 > t0;
}

int isocast__trace_sub(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, int oct,
                       const uint32_t c[3], double t0, double t1, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
    if (x->block == 4) return trace_leaf(ctx, ray, c, t0, t1, hit);
    return trace_quad(ctx, ray, c, nib + 8 + 8 * oct, isocast__iso_to_nibbles(x->block_range[id], ctx->codes),
                      t0, t1, hit);
}

int isocast__trace_from(const isocast__trace_ctx *ctx, const isocast__ray *ray, double t_start, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    if (!x->num_blocks || !isocast__range_hits(x->nodes[0].range, ctx->codes)) return 0;
    if (!(ray->t1 > t_start)) return 0;
    return trace_node(ctx, ray, 0, t_start, ray->t1, hit);
}
