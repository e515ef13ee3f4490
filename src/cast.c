/* cast.c - Phase II, per tile and pixel: the primary ray (the standard
 * traversal, or the packet's list with the resume), the cut face of a clip,
 * the translucent-layer loop (trace -> shade -> composite) and the channel
 * writes.  The per-pixel functions stay together and static here, so that
 * the compiler sees the whole base-frame path at once.
 *
 * The hybrid list: the entries are in front-to-back order, so a ray meets
 * the ones it crosses in list order.  Each entry's interval is its slab
 * interval (bit-identical to what the standard traversal derives), and the
 * entry is traced with the same block-octree and cell code, so the first hit
 * is the standard method's hit.  A full list that yields nothing resumes the
 * BONO traversal at the exit of the last entry crossed; a short one means a
 * miss.                                                                      */
#include "render_internal.h"

#include <string.h>

/* Decodes a packet's n list entries once for its rays: box, origin, block. */
static void decode_list(const isocast_index *x, const isocast__entry *entries, uint32_t n, isocast__listed *out)
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        uint32_t b[3], lo[3], hi[3];
        int a;
        out[i].sub = isocast__entry_sub(entries[i]);
        if (out[i].sub == ISOCAST__SUB_NODE) {
            out[i].id = isocast__entry_node(entries[i]);
            isocast__node_box(x, (uint32_t)out[i].id, lo, hi);
        } else {
            isocast__entry_block(entries[i], b);
            isocast__entry_box(x, b, out[i].sub - 1, lo, hi);
            out[i].id = isocast__block_id(x, b[0], b[1], b[2]);
        }
        for (a = 0; a < 3; a++) {
            out[i].org[a] = lo[a];
            out[i].lo[a] = (double)lo[a];
            out[i].hi[a] = (double)hi[a];
        }
    }
}

static int cast_list(const isocast__trace_ctx *ctx, const isocast__ray *ray, const isocast__listed *entries,
                     uint32_t n, int full, isocast__hit *hit, isocast__hybrid_counters *hc)
{
    double t_last = ray->t0;
    uint32_t i;
    for (i = 0; i < n; i++) {
        const isocast__listed *e = &entries[i];
        double ta, tb;
        if (!isocast__ray_box_d(ray, e->lo, e->hi, &ta, &tb)) continue;
        if (e->sub == 0 ? isocast__trace_block(ctx, ray, e->id, e->org, ta, tb, hit)
            : e->sub == ISOCAST__SUB_NODE ? isocast__trace_node(ctx, ray, (uint32_t)e->id, ta, tb, hit)
                                          : isocast__trace_sub(ctx, ray, e->id, e->sub - 1, e->org, ta, tb, hit))
            return 1;
        t_last = tb;
    }
    if (!full) { hc->miss_after_partial++; return 0; }
    hc->resumed++;
    if (isocast__trace_from(ctx, ray, t_last, hit)) return 1;
    hc->miss_after_full++;
    return 0;
}

/* The channels that describe the hit itself (not its colour or normal). */
static void write_hit_channels(const isocast__frame *f, size_t i, const isocast__hit *hit, const double org[3],
                               const double dir[3])
{
    const isocast__framebuffer *fb = &f->fb;
    if (fb->depth) fb->depth[i] = (float)hit->t;
    if (fb->cell) {
        const uint32_t *c = f->index->cells;
        fb->cell[i] = (uint32_t)(hit->cell[0] + (uint64_t)c[0] * (hit->cell[1] + (uint64_t)c[1] * hit->cell[2]));
    }
    if (fb->surface) fb->surface[i] = hit->surface;
    if (fb->mask) fb->mask[i] = 1;
    if (fb->position) {
        int a;
        for (a = 0; a < 3; a++) fb->position[3 * i + a] = (float)(org[a] + hit->t * dir[a]);
    }
    if (fb->position64) {
        int a;
        for (a = 0; a < 3; a++) fb->position64[3 * i + a] = org[a] + hit->t * dir[a];
    }
}

static void write_normal(const isocast__framebuffer *fb, size_t i, const float n[3])
{
    if (fb->normal) { fb->normal[3 * i] = n[0]; fb->normal[3 * i + 1] = n[1]; fb->normal[3 * i + 2] = n[2]; }
}

/* The base frame: one surface under the headlight. */
static void shade_base(const isocast__frame *f, size_t i, const isocast__hit *hit, const double org[3],
                       const double dir[3])
{
    const isocast__framebuffer *fb = &f->fb;
    float n[3] = {0.0f, 0.0f, 0.0f};
    if (f->plan.st.normals) isocast__hit_normal(f->index, f->plan.shade.normal_method, hit, dir, n);
    if (fb->rgba) isocast__shade_diffuse(&f->plan.shade, n, dir, fb->rgba + 4 * i);
    write_normal(fb, i, n);
    write_hit_channels(f, i, hit, org, dir);
}

/* The first crossing from the ray's start: the packet's list in hybrid mode,
 * else the standard traversal. */
static int trace_primary(const isocast__frame *f, const isocast__trace_ctx *ctx, isocast__slot *slot,
                         const isocast__ray *ray, const isocast__listed *entries, uint32_t n, isocast__hit *hit)
{
    if (f->plan.mode != ISOCAST_MODE_HYBRID) return isocast__trace_standard(ctx, ray, hit);
    if (n == 0) return 0;
    return cast_list(ctx, ray, entries, n, n == f->lists.k, hit, &slot->hybrid);
}

/* A ray entering the kept region through a clip inside the solid sees the cut
 * face: a hit at t0 on the innermost surface whose solid holds the start. */
static int cap_hit(const isocast__frame *f, const isocast__trace_ctx *ctx, const isocast__ray *ray,
                   isocast__hit *hit)
{
    const isocast__effects *fx = &f->plan.fx;
    int j, best = -1, a;
    if (ctx->isos.n > 1) {
        for (j = 0; j < ctx->isos.n; j++)
            if (((ray->ref_mask >> j) & 1u) && (best < 0 || fx->surf[j].value > fx->surf[best].value)) best = j;
    } else if (ray->ref_inside) {
        best = 0;
    }
    if (best < 0) return 0;
    memset(hit, 0, sizeof *hit);
    hit->t = ray->t0;
    hit->surface = best;
    hit->cap = ray->clip_entry;
    for (a = 0; a < 3; a++) {
        hit->cell[a] = (uint32_t)isocast__floor_clamp(ray->o[a] + ray->t0 * ray->d[a], (double)f->index->cells[a] - 1.0);
    }
    return 1;
}

/* Every stage the plan asks for: lights, shadows, AO, translucent layers
 * composited front to back (trace -> shade -> composite), fog. */
static void shade_layers(const isocast__frame *f, const isocast__trace_ctx *ctx, isocast__slot *slot, size_t i,
                         uint32_t px, uint32_t py, isocast__ray *ray, isocast__hit *hit, const double org[3],
                         const double dir[3], const isocast__listed *entries, uint32_t n)
{
    const isocast__plan *p = &f->plan;
    const isocast__framebuffer *fb = &f->fb;
    isocast__hit first = *hit;
    float n0[3] = {0.0f, 0.0f, 0.0f};
    double acc[3] = {0.0, 0.0, 0.0}, acc_a = 0.0;
    int layer, a;
    for (layer = 0;; layer++) {
        float nv[3] = {0.0f, 0.0f, 0.0f};
        double c[3] = {0.0, 0.0, 0.0}, alpha = 1.0;
        if (p->st.normals) isocast__surface_normal(f->index, &p->shade, &p->fx, hit, dir, nv);
        if (layer == 0) memcpy(n0, nv, sizeof n0);
        if (!fb->rgba) break;
        isocast__shade_effects(&p->fx, ctx, hit, org, dir, px, py, nv, c);
        if (p->st.layers) alpha = p->fx.surf[hit->surface].opacity;
        for (a = 0; a < 3; a++) acc[a] += (1.0 - acc_a) * alpha * c[a];
        acc_a += (1.0 - acc_a) * alpha;
        if (!p->st.layers || layer + 1 >= p->max_layers || acc_a >= 0.999) break;
        /* Continue past this layer from its exact crossing: at the coarse
         * levels err is the solver's leftover bracket (tenths of a voxel), so
         * t + 2 err could jump over the next layer.  2 err of the refined hit
         * clears the crossing, and layers closer than 1e-4 voxel are one
         * (rounding alone can put the restart point back on the near side of
         * a crossing that sits on a cell face). */
        {
            isocast__hit exact = *hit;
            isocast__refine_hit(&exact);
            if (!isocast__ray_restart(ctx, ray, exact.t + 2.0 * exact.err + p->layer_gap)) break;
        }
        if (!trace_primary(f, ctx, slot, ray, entries, n, hit)) break;
    }
    if (fb->rgba) isocast__shade_finish(&p->shade, acc, acc_a, first.t, py, fb->rgba + 4 * i);
    write_normal(fb, i, n0);
    write_hit_channels(f, i, &first, org, dir);
}

static void clear_pixel(const isocast__frame *f, size_t i, uint32_t py)
{
    const isocast__shading *sh = &f->plan.shade;
    uint8_t bg[4];
    if (!sh->gradient) {
        isocast__fb_clear_pixel(&f->fb, i, sh->background8);
        return;
    }
    isocast__shade_background(sh, py, bg);
    isocast__fb_clear_pixel(&f->fb, i, bg);
}

/* One primary ray: the standard traversal, or its packet's decoded list of
 * n entries in hybrid mode. */
static void cast_pixel(const isocast__frame *f, isocast__trace_ctx *ctx, isocast__slot *slot, uint32_t px,
                       uint32_t py, const isocast__listed *entries, uint32_t n)
{
    const isocast__plan *p = &f->plan;
    size_t i = (size_t)py * p->width + px;
    double org[3], dir[3];
    isocast__ray ray;
    isocast__hit hit;
    int found;
    isocast__camera_ray(&p->cam, px, py, org, dir);
    if (!isocast__ray_setup(ctx, org, dir, 0.0, INFINITY, &ray)) {
        clear_pixel(f, i, py);
        return;
    }
    ctx->count->rays++;
    found = (p->st.cap && ray.clip_entry >= 0 && cap_hit(f, ctx, &ray, &hit)) ||
            trace_primary(f, ctx, slot, &ray, entries, n, &hit);
    if (!found) {
        ctx->count->misses++;
        clear_pixel(f, i, py);
        return;
    }
    ctx->count->hits++;
    if (p->st.base) shade_base(f, i, &hit, org, dir);
    else shade_layers(f, ctx, slot, i, px, py, &ray, &hit, org, dir, entries, n);
}

/* The pixels [x0, x1) x [y0, y1) of one packet (or of a standard-mode tile). */
static void cast_rect(const isocast__frame *f, isocast__trace_ctx *ctx, isocast__slot *slot, uint32_t x0,
                      uint32_t y0, uint32_t x1, uint32_t y1, const isocast__listed *entries, uint32_t n)
{
    uint32_t px, py;
    for (py = y0; py < y1; py++)
        for (px = x0; px < x1; px++) cast_pixel(f, ctx, slot, px, py, entries, n);
}

void isocast__cast_tile(const isocast__frame *f, isocast__trace_ctx *ctx, isocast__slot *slot,
                        isocast__listed *listed, uint32_t tile)
{
    const isocast__plan *p = &f->plan;
    const isocast__lists *l = &f->lists;
    uint32_t T = p->tile, x0 = (tile % p->tiles_x) * T, y0 = (tile / p->tiles_x) * T, x1, y1, qx, qy;
    x1 = x0 + T < p->width ? x0 + T : p->width;
    y1 = y0 + T < p->height ? y0 + T : p->height;
    if (p->mode != ISOCAST_MODE_HYBRID) {
        cast_rect(f, ctx, slot, x0, y0, x1, y1, NULL, 0);
        return;
    }
    /* packet by packet (tiles hold whole packets): each list decoded once */
    for (qy = y0; qy < y1; qy += l->packet)
        for (qx = x0; qx < x1; qx += l->packet) {
            size_t pk = (size_t)(qy / l->packet) * l->pw + qx / l->packet;
            uint32_t n = l->count[pk];
            uint32_t ex = qx + l->packet < x1 ? qx + l->packet : x1, ey = qy + l->packet < y1 ? qy + l->packet : y1;
            if (n == 0 && !p->st.cap) {
                /* no ray at all, unless a cut face may show where no surface was listed */
                uint32_t px, py;
                for (py = qy; py < ey; py++)
                    for (px = qx; px < ex; px++) clear_pixel(f, (size_t)py * p->width + px, py);
                continue;
            }
            decode_list(f->index, l->entries + pk * l->k, n, listed);
            cast_rect(f, ctx, slot, qx, qy, ex, ey, listed, n);
        }
}
