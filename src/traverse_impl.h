/* traverse_impl.h - the BONO walk for one isovalue or for several, so a
 * frame with one surface pays for no per-isovalue loops.  Included twice by
 * traverse.c with FN(name) and RANGE_HITS defined; not a public header.
 * The blocks themselves are walked by walk.c (isocast__trace_block). */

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
                isocast__trace_block(ctx, ray, id, c, s[i].ta, s[i].tb, hit))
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


static int FN(isocast__trace_from)(const isocast__trace_ctx *ctx, const isocast__ray *ray, double t_start, isocast__hit *hit)
{
    const isocast_index *x = ctx->index;
    if (!x->num_blocks || !RANGE_HITS(x->nodes[0].range)) return 0;
    if (!(ray->t1 > t_start)) return 0;
    return FN(trace_node)(ctx, ray, 0, t_start, ray->t1, hit);
}
