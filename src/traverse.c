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
 * cc[a] along them.  Inside a block the cells are walked by walk.c.        */
#include "isocast_internal.h"

#include <string.h>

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

/* ---- the BONO walk, for one isovalue and for several ---------------------------- */
#define FN(name) name##_single
#define RANGE_HITS(r) isocast__range_hits((r), ctx->isos.codes[0])
#include "traverse_impl.h"
#undef FN
#undef RANGE_HITS

#define FN(name) name##_multi
#define RANGE_HITS(r) isocast__isoset_range_hits(&ctx->isos, (r))
#include "traverse_impl.h"
#undef FN
#undef RANGE_HITS

/* ---- entry points: the frame's isovalue count picks the variant ---------------- */

int isocast__trace_standard(const isocast__trace_ctx *ctx, const isocast__ray *ray, isocast__hit *hit)
{
    return ctx->isos.n > 1 ? isocast__trace_standard_multi(ctx, ray, hit)
                         : isocast__trace_standard_single(ctx, ray, hit);
}

int isocast__trace_from(const isocast__trace_ctx *ctx, const isocast__ray *ray, double t_start, isocast__hit *hit)
{
    return ctx->isos.n > 1 ? isocast__trace_from_multi(ctx, ray, t_start, hit)
                         : isocast__trace_from_single(ctx, ray, t_start, hit);
}

int isocast__trace_node(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint32_t ni, double t0, double t1,
                        isocast__hit *hit)
{
    return ctx->isos.n > 1 ? trace_node_multi(ctx, ray, ni, t0, t1, hit) : trace_node_single(ctx, ray, ni, t0, t1, hit);
}

/* Class at the ray's start t0 (outside if its cell is empty), as ref_inside
 * for the first isovalue and ref_mask for all: the cell solver's own
 * evaluation at the segment start (isovalue subtracted first, in the
 * solver's precision), so a ray that starts on the surface agrees with the
 * first cell it tests. */
static void start_class(const isocast__trace_ctx *ctx, isocast__ray *ray)
{
    const isocast_index *x = ctx->index;
    double c[8], g[8], p[3];
    uint32_t cell[3];
    int a, i, j;
    ray->ref_inside = 0;
    ray->ref_mask = 0;
    for (a = 0; a < 3; a++) {
        double q = ray->zero[a] ? (double)ray->cc[a]
                                : isocast__floor_clamp(ray->o[a] + ray->t0 * ray->d[a], (double)x->cells[a] - 1.0);
        cell[a] = (uint32_t)q;
        p[a] = isocast__local_coord(ray, a, cell[a], ray->t0);
    }
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    if (isocast__type_is_float(x->samples->type) && !isocast__cell_all_finite(c)) return;
    for (j = 0; j < ctx->isos.n; j++) {
        for (i = 0; i < 8; i++) g[i] = c[i] - ctx->isos.v[j];
        if (isocast__class_at(g, p, &ctx->solver)) ray->ref_mask |= 1u << j;
    }
    ray->ref_inside = (int)(ray->ref_mask & 1u);
}

void isocast__trace_ctx_init(isocast__trace_ctx *ctx, const isocast_index *x, double iso, isocast__counters *count)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->index = x;
    isocast__isoset_init(&ctx->isos, x, &iso, 1);
    isocast__solver_for_level(&ctx->solver, ISOCAST_ACCURACY_BALANCED);
    ctx->solver.precision = ISOCAST_PRECISION_DOUBLE;
    ctx->count = count;
}

int isocast__ray_restart(const isocast__trace_ctx *ctx, isocast__ray *ray, double t)
{
    if (!(ray->t1 > t)) return 0;
    ray->t0 = t;
    ray->clip_entry = -1;
    start_class(ctx, ray);
    return 1;
}

/* Clips [t0, t1] to the kept side of every clip plane and to the clip box
 * (world space; t is shared); records which one set t0. */
static int clip_interval(const isocast__trace_ctx *ctx, const double org[3], const double dir[3],
                         double *t0, double *t1, int *entry)
{
    int i, a;
    *entry = -1;
    for (i = 0; i < ctx->nclip; i++) {
        const double *pl = ctx->clip[i];
        double dn = pl[0] * dir[0] + pl[1] * dir[1] + pl[2] * dir[2];
        double on = pl[0] * org[0] + pl[1] * org[1] + pl[2] * org[2] + pl[3];
        if (dn == 0.0) {
            if (on < 0.0) return 0;
            continue;
        }
        if (dn > 0.0) {
            double t = -on / dn;
            if (t > *t0) { *t0 = t; *entry = i; }
        } else {
            double t = -on / dn;
            if (t < *t1) *t1 = t;
        }
    }
    if (ctx->clip_box)
        for (a = 0; a < 3; a++) {
            double tn, tf;
            if (dir[a] == 0.0) {
                if (org[a] < ctx->box_lo[a] || org[a] > ctx->box_hi[a]) return 0;
                continue;
            }
            tn = (ctx->box_lo[a] - org[a]) / dir[a];
            tf = (ctx->box_hi[a] - org[a]) / dir[a];
            if (tn > tf) { double t = tn; tn = tf; tf = t; }
            if (tn > *t0) { *t0 = tn; *entry = ISOCAST__MAX_CLIP + a; }
            if (tf < *t1) *t1 = tf;
        }
    return *t1 > *t0;
}

int isocast__ray_setup(const isocast__trace_ctx *ctx, const double org[3], const double dir[3],
                       double tmin, double tmax, isocast__ray *ray)
{
    const isocast_index *x = ctx->index;
    const isocast_volume *v = x->volume;
    double t0 = tmin, t1 = tmax;
    int a;
    for (a = 0; a < 3; a++)
        if (!isfinite(org[a]) || !isfinite(dir[a])) return 0;    /* no defined path at all */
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
    ray->clip_entry = -1;
    if ((ctx->nclip || ctx->clip_box) && !clip_interval(ctx, org, dir, &t0, &t1, &ray->clip_entry)) return 0;
    if (!(t1 > t0)) return 0;
    ray->t0 = t0;
    ray->t1 = t1;
    start_class(ctx, ray);
    return 1;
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

void isocast__node_box(const isocast_index *x, uint32_t ni, uint32_t lo[3], uint32_t hi[3])
{
    const isocast__bono_node *nd = &x->nodes[ni];
    int a;
    for (a = 0; a < 3; a++) {
        uint64_t l = (uint64_t)nd->org[a] * x->block, h = l + ((uint64_t)x->block << nd->l2[a]);
        lo[a] = (uint32_t)(l < x->cells[a] ? l : x->cells[a]);
        hi[a] = (uint32_t)(h < x->cells[a] ? h : x->cells[a]);
    }
}

int isocast__ray_box(const isocast__ray *ray, const uint32_t lo[3], const uint32_t hi[3], double *ta, double *tb)
{
    double l[3], h[3];
    int a;
    for (a = 0; a < 3; a++) { l[a] = (double)lo[a]; h[a] = (double)hi[a]; }
    return isocast__ray_box_d(ray, l, h, ta, tb);
}

