/* query.c - isocast_index_intersect: caller-given rays against one
 * isovalue through the standard traversal, no renderer involved.  Each ray
 * gets its own trace context on the stack, so queries need no lock and any
 * number of threads may query one index. */
#include "isocast_internal.h"

#include <string.h>

#define ISOCAST__QUERY_DESC_V1_SIZE offsetof(isocast_query_desc, reserved)  /* reserved words optional; frozen */

static isocast_status read_desc(const isocast_query_desc *in, isocast_query_desc *d)
{
    isocast_status st;
    int a;
    memset(d, 0, sizeof *d);
    if (!in) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc is NULL");
    st = isocast__read_versioned(d, sizeof *d, in, ISOCAST__QUERY_DESC_V1_SIZE, "query desc");
    if (st != ISOCAST_OK) return st;
    for (a = 0; a < 4; a++)
        if (d->reserved[a]) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved[%d] must be zero", a);
    if (!isfinite(d->isovalue)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isovalue must be finite");
    if (d->accuracy == 0) d->accuracy = ISOCAST_ACCURACY_BALANCED;
    if (d->precision == 0) d->precision = ISOCAST_PRECISION_FLOAT;
    if (d->normal_method == 0) d->normal_method = ISOCAST_NORMAL_CENTRAL;
    if (d->accuracy < ISOCAST_ACCURACY_FAST || d->accuracy > ISOCAST_ACCURACY_EXACT)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "accuracy level %d is unknown", d->accuracy);
    if (d->precision != ISOCAST_PRECISION_FLOAT && d->precision != ISOCAST_PRECISION_DOUBLE)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "precision %d is unknown", d->precision);
    if (d->normal_method < ISOCAST_NORMAL_CENTRAL || d->normal_method > ISOCAST_NORMAL_INTERP_CD)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "normal method %d is unknown", d->normal_method);
    if (d->flags & ~(uint32_t)(ISOCAST_QUERY_ANY_HIT | ISOCAST_QUERY_NO_NORMALS))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "flags 0x%x has unknown bits", d->flags);
    return ISOCAST_OK;
}

static void no_hit(isocast_ray_hit *h)
{
    memset(h, 0, sizeof *h);
    h->t = INFINITY;
    h->error = INFINITY;
    h->cell = UINT64_MAX;
}

/* One ray: the renderer's primary-ray path (ray setup, start class,
 * standard traversal), then the hit's cell, error and normal. */
static void query_one(const isocast_index *x, const isocast__trace_ctx *ctx, const isocast_query_desc *d,
                      const isocast_ray *in, isocast_ray_hit *out)
{
    isocast__ray ray;
    isocast__hit hit;
    const uint32_t *c = x->cells;
    no_hit(out);
    if (!isocast__ray_setup(ctx, in->org, in->dir, in->tnear, in->tfar, &ray)) return;
    if (!isocast__trace_standard(ctx, &ray, &hit)) return;
    out->t = hit.t;
    out->error = hit.err;
    out->cell = hit.cell[0] + (uint64_t)c[0] * (hit.cell[1] + (uint64_t)c[1] * hit.cell[2]);
    if (!(d->flags & (ISOCAST_QUERY_ANY_HIT | ISOCAST_QUERY_NO_NORMALS)))
        isocast__hit_normal(x, d->normal_method, &hit, in->dir, out->normal);
}

isocast_status isocast_index_intersect(const isocast_index *index, const isocast_query_desc *desc,
                                       const isocast_ray *rays, isocast_ray_hit *hits, size_t count)
{
    isocast_query_desc d;
    isocast__counters count_;
    isocast__trace_ctx ctx;
    isocast_status st;
    size_t i;
    if (!index) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "index is NULL");
    if ((st = read_desc(desc, &d)) != ISOCAST_OK) return st;
    if (count && (!rays || !hits)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "rays or hits is NULL");
    memset(&count_, 0, sizeof count_);
    isocast__trace_ctx_init(&ctx, index, d.isovalue, &count_);
    isocast__solver_for_level(&ctx.solver, d.accuracy);
    /* occlusion needs only the existence of a class change: isolate it, one step */
    if (d.flags & ISOCAST_QUERY_ANY_HIT) {
        isocast__solver_for_level(&ctx.solver, ISOCAST_ACCURACY_BALANCED);
        ctx.solver.steps = 1;
    }
    ctx.solver.precision = d.precision;
    for (i = 0; i < count; i++) query_one(index, &ctx, &d, &rays[i], &hits[i]);
    return ISOCAST_OK;
}
