/* plan.c - settings -> the frame plan: which stages run, the camera, the
 * shading and effects parameters, the template of the threads' trace
 * contexts, the tiles and the adaptive block size.  Chosen once per frame,
 * so the per-pixel path tests no disabled effect.                           */
#include "render_internal.h"

#include <string.h>

static int any_shadows(const isocast__settings *s)
{
    int l;
    for (l = 0; l < s->nlights; l++)
        if (s->lights[l].shadows) return 1;
    return 0;
}

void isocast__plan_stages(const isocast__settings *s, isocast__stages *p)
{
    int color = (s->channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR)) != 0, j;
    memset(p, 0, sizeof *p);
    p->multi = s->nsurf > 1;
    for (j = 0; j < s->nsurf; j++)
        if (s->surf[j].opacity < 1.0 && s->max_layers > 1) p->layers = 1;
    p->cap = (s->nclip > 0 || s->clip_box) && s->clip_cap;
    p->shade = color;
    p->normals = color || (s->channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL));
    p->fog = color && s->fog_end > s->fog_start;
    p->gradient = color && s->gradient;
    if (color) p->secondary = (s->ao_samples > 0 ? s->ao_samples : 0);
    if (color)
        for (j = 0; j < s->nlights; j++) p->secondary += s->lights[j].shadows != 0;
    p->base = !p->multi && !p->layers && !p->cap && !p->fog && !(color && (s->nlights > 0 ||
              s->specular > 0.0 || s->ao_samples > 0 || s->nsurf > 0));
    p->mask = ISOCAST_STAGE_TRACE;
    if (p->multi) p->mask |= ISOCAST_STAGE_MULTI_ISO;
    if (p->layers && color) p->mask |= ISOCAST_STAGE_LAYERS;
    if (s->nclip > 0 || s->clip_box) p->mask |= ISOCAST_STAGE_CLIP;
    if (p->cap) p->mask |= ISOCAST_STAGE_CAP;
    if (p->normals) p->mask |= ISOCAST_STAGE_NORMALS;
    if (color) p->mask |= ISOCAST_STAGE_SHADE;
    if (color && s->nlights > 0) p->mask |= ISOCAST_STAGE_LIGHTS;
    if (color && s->specular > 0.0) p->mask |= ISOCAST_STAGE_SPECULAR;
    if (color && any_shadows(s)) p->mask |= ISOCAST_STAGE_SHADOWS;
    if (color && s->ao_samples > 0) p->mask |= ISOCAST_STAGE_AO;
    if (p->fog) p->mask |= ISOCAST_STAGE_FOG;
    if (p->gradient) p->mask |= ISOCAST_STAGE_GRADIENT;
}

void isocast__plan_describe(const isocast__settings *s, isocast_frame_plan *fp)
{
    isocast__stages p;
    int j;
    isocast__plan_stages(s, &p);
    memset(fp, 0, sizeof *fp);
    fp->size = sizeof *fp;
    fp->stages = p.mask;
    fp->num_isosurfaces = s->nsurf > 0 ? (uint32_t)s->nsurf : 1u;
    fp->num_lights = s->nlights > 0 ? (uint32_t)s->nlights : 1u;
    for (j = 0; j < s->nlights; j++) fp->num_shadow_lights += s->lights[j].shadows != 0;
    fp->ao_samples = (uint32_t)s->ao_samples;
    fp->num_clip_planes = (uint32_t)s->nclip;
    fp->max_layers = p.layers ? (uint32_t)s->max_layers : 1u;
    fp->secondary_rays_per_hit = (uint32_t)p.secondary;
}

/* The effects' view of the scene: the default scene is one surface
 * (ISOVALUE, SURFACE_COLOR) under one headlight. */
static void make_effects(const isocast__settings *s, isocast__effects *fx)
{
    int j;
    memset(fx, 0, sizeof *fx);
    fx->normal_method = s->normal_method;
    fx->ambient = s->ambient;
    fx->specular = s->specular;
    fx->shininess = s->shininess;
    fx->ao_samples = s->ao_samples;
    fx->ao_radius = s->ao_radius;
    fx->ao_seed = (uint32_t)s->ao_seed;
    if (s->nlights > 0) {
        fx->nlights = s->nlights;
        memcpy(fx->lights, s->lights, sizeof fx->lights);
    } else {
        fx->nlights = 1;
        fx->lights[0].type = ISOCAST_LIGHT_HEADLIGHT;
        fx->lights[0].color[0] = fx->lights[0].color[1] = fx->lights[0].color[2] = 1.0;
    }
    if (s->nsurf > 0) {
        fx->nsurf = s->nsurf;
        memcpy(fx->surf, s->surf, sizeof fx->surf);
    } else {
        fx->nsurf = 1;
        fx->surf[0].value = s->iso;
        for (j = 0; j < 3; j++) fx->surf[0].color[j] = s->surface[j];
        fx->surf[0].opacity = 1.0;
    }
    memcpy(fx->clip, s->clip, sizeof fx->clip);
}

/* What every thread's trace context starts from: the isovalues, the clip
 * region and the solver. */
static void make_trace(const isocast__settings *s, const isocast_index *x, isocast__trace_ctx *ctx)
{
    isocast__trace_ctx_init(ctx, x, s->iso, NULL);
    if (s->nsurf > 0) {
        double isos[ISOCAST__MAX_ISOS];
        int j;
        for (j = 0; j < s->nsurf; j++) isos[j] = s->surf[j].value;
        isocast__isoset_init(&ctx->isos, x, isos, s->nsurf);
    }
    ctx->nclip = s->nclip;
    memcpy(ctx->clip, s->clip, sizeof s->clip);
    ctx->clip_box = s->clip_box;
    memcpy(ctx->box_lo, s->box_lo, sizeof ctx->box_lo);
    memcpy(ctx->box_hi, s->box_hi, sizeof ctx->box_hi);
    ctx->solver.method = s->method;
    ctx->solver.steps = s->steps;
    ctx->solver.precision = s->precision;
}

/* The packet lists take packets * (k entries of 8 bytes + a 2-byte count):
 * past ISOCAST__MAX_LIST_BYTES k is lowered (the image is exact for any k,
 * and the frame's statistics report the k used). */
static isocast_status bound_lists(isocast__plan *p)
{
    uint64_t packets = (uint64_t)((p->width + p->packet - 1) / p->packet) * ((p->height + p->packet - 1) / p->packet);
    uint64_t fit = (ISOCAST__MAX_LIST_BYTES - 2 * packets) / (packets * sizeof(isocast__entry));
    if (2 * packets >= ISOCAST__MAX_LIST_BYTES || fit < 1)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%llu packet lists do not fit in %llu MiB: raise HYBRID_PACKET",
                             (unsigned long long)packets, (unsigned long long)(ISOCAST__MAX_LIST_BYTES >> 20));
    if (p->k > fit) p->k = (uint32_t)fit;
    return ISOCAST_OK;
}

isocast_status isocast__plan_frame(isocast__plan *p, const isocast__settings *s, const isocast_index *x)
{
    const double *sp = x->volume->spacing;
    double m = sp[0] < sp[1] ? sp[0] : sp[1];
    isocast_status st;
    memset(p, 0, sizeof *p);
    st = isocast__camera_setup(&p->cam, s->projection, s->eye, s->target, s->up, s->fovy, s->ortho_height,
                               (uint32_t)s->width, (uint32_t)s->height);
    if (st != ISOCAST_OK) return st;
    isocast__plan_stages(s, &p->st);
    p->mode = s->mode;
    p->schedule = s->schedule;
    p->max_layers = s->max_layers;
    p->channels = s->channels;
    p->width = (uint32_t)s->width;
    p->height = (uint32_t)s->height;
    p->threads = s->num_threads ? (uint32_t)s->num_threads : isocast__online_cpus();
    make_trace(s, x, &p->trace);
    make_effects(s, &p->fx);
    isocast__shading_init(&p->shade, s, p->st.gradient, p->st.fog);
    p->layer_gap = 1e-4 * (m < sp[2] ? m : sp[2]);
    p->tile = s->tile ? (uint32_t)s->tile : (s->mode == ISOCAST_MODE_HYBRID ? 8u : 16u);
    p->tiles_x = (p->width + p->tile - 1u) / p->tile;
    p->tiles_y = (p->height + p->tile - 1u) / p->tile;
    p->tiles_total = p->tiles_x * p->tiles_y;
    p->packet = (uint32_t)s->packet;
    p->k = (uint32_t)s->k;
    if (s->mode == ISOCAST_MODE_HYBRID && (st = bound_lists(p)) != ISOCAST_OK) return st;
    p->curve = (uint32_t)s->curve;
    /* Adaptive block size: list half-size blocks once a block edge spans more
     * than 4 pixels (half a block then still covers a 2x2 packet).  Measured
     * on ML and turbulence 256^3 at 1024^2: half-size entries cut traversal
     * steps by 30-40% and non-intersecting rays by 20-25% already in the Far
     * view, where a 4^3 block spans about 11 pixels. */
    p->half_blocks = s->mode == ISOCAST_MODE_HYBRID && s->adaptive && isocast__block_pixels(x, &p->cam) > 4.0;
    /* ... and the other way: nodes smaller than 2x2 packets are listed whole (lists.c). */
    p->small_nodes = s->mode == ISOCAST_MODE_HYBRID && s->adaptive;
    return ISOCAST_OK;
}
