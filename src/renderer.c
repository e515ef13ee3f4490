/* renderer.c - the renderer handle: staged parameters, the frame lifecycle
 * (render / wait / cancel / callbacks) and the standard method's tile loop.
 *
 * Each renderer owns a coordinator thread and a persistent worker pool.
 * render() snapshots the staged parameters and wakes the coordinator, which
 * runs the frame on the pool (it is worker 0 itself), delivers the callbacks
 * (so they are never concurrent and never under a lock) and finally drops the
 * reference the frame holds on the renderer.                                 */
#include "isocast_internal.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define ISOCAST__MAX_THREADS 256
#define ISOCAST__MAX_IMAGE 16384

typedef struct settings {
    double  iso;
    int32_t width, height, num_threads, mode, channels, tile;
    double  eye[3], target[3], up[3], fovy, ortho_height;
    int32_t projection, normal_method;
    double  surface[3], background[3], ambient;
    int32_t k, packet, adaptive, curve, schedule;
    int32_t method, steps, precision;
    /* the scene */
    int32_t nlights, nsurf, nclip, clip_box, clip_cap, ao_samples, ao_seed, max_layers, gradient;
    isocast__light lights[ISOCAST__MAX_LIGHTS];
    isocast__surface surf[ISOCAST__MAX_ISOS];
    double  clip[ISOCAST__MAX_CLIP][4], box_lo[3], box_hi[3];
    double  specular, shininess, ao_radius, fog_start, fog_end, fog_color[3], bg_bottom[3];
} settings;

/* The frame plan: the stages this frame runs, chosen once from the scene. */
typedef struct plan {
    uint32_t stages;
    int base;              /* one surface, one headlight, nothing else: the short path */
    int multi, layers, cap, shade, normals, fog, gradient;
    int secondary;         /* shadow and AO rays per shaded hit */
} plan;

enum { STATE_IDLE = 0, STATE_RUNNING = 1, STATE_DELIVERING = 2 };

typedef struct thread_slot {
    isocast__counters count;
    isocast__hybrid_counters hybrid;
    uint64_t tasks, nodes_visited, blocks_projected;
    double   phase1_ms, phase2_ms;
    char     pad[64];               /* keep the slots of two threads off one cache line */
} thread_slot;

struct isocast_renderer {
    isocast__refcount rc;
    isocast_index    *index;
    pthread_mutex_t   lock;
    pthread_cond_t    wake;         /* coordinator: a frame was requested or shutdown */
    pthread_cond_t    done;         /* waiters: a frame finished */
    pthread_t         coordinator;
    int               shutdown, self_destroy, request;
    settings          staged, frame;
    int               state;
    uint64_t          next_id, current_id, last_done_id;
    isocast_status    last_status;
    /* statuses of the last frames, so wait() on an older frame tells the truth */
#define ISOCAST__STATUS_RING 64
    uint64_t          ring_id[ISOCAST__STATUS_RING];
    isocast_status    ring_status[ISOCAST__STATUS_RING];
    int               fb_valid;
    int               cancel;       /* atomic */
    isocast_frame_fn  fn;
    void             *user_data;
    double            t_render;
    isocast__pool    *pool;
    isocast__framebuffer fb;
    isocast__camera   cam;
    isocast_frame_stats stats;
    thread_slot      *slots;
    uint32_t          num_slots;
    /* the frame's tile loop */
    uint32_t          tiles_x, tiles_y, tiles_total;
    uint32_t          next_tile, tiles_done;   /* atomic */
    uint32_t          last_progress_tiles;
    uint32_t          tile;         /* this frame's tile edge */
    uint8_t           background8[4];
    isocast__shade_params shade;
    /* the hybrid method */
    isocast__lists    lists;
    isocast__schedule sched;
    int               half_blocks;
    uint32_t          next_group;   /* atomic */
    plan              plan;
    isocast__effects  fx;
    double            layer_gap;    /* world distance that separates two layers */
};

/* ---------------------------------------------------------------- defaults --- */

static void default_settings(settings *s, const isocast_index *x)
{
    const isocast_volume *v = x->volume;
    memset(s, 0, sizeof *s);
    if (v->suggested_iso == v->suggested_iso) s->iso = v->suggested_iso;
    else if (v->vmin == v->vmin) s->iso = 0.5 * (v->vmin + v->vmax);
    s->width = s->height = 512;
    s->mode = ISOCAST_MODE_HYBRID;       /* measured faster everywhere: docs/performance.md */
    s->channels = ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH);
    s->tile = 0;
    s->k = 16;
    s->packet = 2;
    s->adaptive = 1;
    s->curve = ISOCAST_CURVE_MORTON;
    s->fovy = 30.0;
    s->ortho_height = 1.0;
    s->projection = ISOCAST_PROJECTION_PERSPECTIVE;
    s->normal_method = ISOCAST_NORMAL_CENTRAL;
    s->method = ISOCAST_INTERSECT_MARMITT;
    s->steps = 2;
    s->precision = ISOCAST_PRECISION_FLOAT;
    s->clip_cap = 1;
    s->shininess = 32.0;
    s->ao_radius = 8.0 * v->spacing[0];
    s->max_layers = 4;
    s->surface[0] = 0.9; s->surface[1] = 0.85; s->surface[2] = 0.75;
    s->ambient = 0.1;
}

/* Eye on a sphere around the volume centre: the paper's test views. */
static void orbit(settings *s, const isocast_volume *v, double phi_deg, double theta_deg, double zoom)
{
    const double deg = 3.14159265358979323846 / 180.0;
    double c[3], r2 = 0.0, dist, ph = phi_deg * deg, th = theta_deg * deg;
    int a;
    for (a = 0; a < 3; a++) {
        double ext = (double)(v->dims[a] > 1 ? v->dims[a] - 1 : 1) * v->spacing[a];
        c[a] = v->origin[a] + 0.5 * (double)(v->dims[a] - 1) * v->spacing[a];
        r2 += 0.25 * ext * ext;
    }
    /* Far: the bounding sphere fits the 30 degree field of view. */
    dist = sqrt(r2) / sin(0.5 * 30.0 * deg);
    s->eye[0] = c[0] + dist * sin(ph) * cos(th);
    s->eye[1] = c[1] + dist * sin(ph) * sin(th);
    s->eye[2] = c[2] + dist * cos(ph);
    for (a = 0; a < 3; a++) s->target[a] = c[a];
    s->up[0] = 0.0; s->up[1] = 0.0; s->up[2] = 1.0;
    if (fabs(sin(ph)) < 1e-6) { s->up[1] = 1.0; s->up[2] = 0.0; }
    s->fovy = zoom == 1.0 ? 30.0 : 2.0 * atan(tan(0.5 * 30.0 * deg) / zoom) / deg;
    s->projection = ISOCAST_PROJECTION_PERSPECTIVE;
}

/* -------------------------------------------------------------------- plan --- */

static int any_shadows(const settings *s)
{
    int l;
    for (l = 0; l < s->nlights; l++)
        if (s->lights[l].shadows) return 1;
    return 0;
}

static void make_plan(const settings *s, plan *p)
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
    p->stages = ISOCAST_STAGE_TRACE;
    if (p->multi) p->stages |= ISOCAST_STAGE_MULTI_ISO;
    if (p->layers && color) p->stages |= ISOCAST_STAGE_LAYERS;
    if (s->nclip > 0 || s->clip_box) p->stages |= ISOCAST_STAGE_CLIP;
    if (p->cap) p->stages |= ISOCAST_STAGE_CAP;
    if (p->normals) p->stages |= ISOCAST_STAGE_NORMALS;
    if (color) p->stages |= ISOCAST_STAGE_SHADE;
    if (color && s->nlights > 0) p->stages |= ISOCAST_STAGE_LIGHTS;
    if (color && s->specular > 0.0) p->stages |= ISOCAST_STAGE_SPECULAR;
    if (color && any_shadows(s)) p->stages |= ISOCAST_STAGE_SHADOWS;
    if (color && s->ao_samples > 0) p->stages |= ISOCAST_STAGE_AO;
    if (p->fog) p->stages |= ISOCAST_STAGE_FOG;
    if (p->gradient) p->stages |= ISOCAST_STAGE_GRADIENT;
}

/* The effects' view of the scene, and the isovalues the traversal looks for. */
static void make_effects(const settings *s, isocast__effects *fx)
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

/* ------------------------------------------------------------------ frames --- */

static void emit(isocast_renderer *r, isocast_frame_event ev, isocast_status st)
{
    isocast_frame_info info;
    if (!r->fn) return;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    info.frame_id = r->current_id;
    info.event = ev;
    info.status = st;
    info.tiles_done = __atomic_load_n(&r->tiles_done, __ATOMIC_RELAXED);
    info.tiles_total = r->tiles_total;
    info.progress = r->tiles_total ? (float)info.tiles_done / (float)r->tiles_total : 1.0f;
    info.width = (uint32_t)r->frame.width;
    info.height = (uint32_t)r->frame.height;
    if (ev == ISOCAST_FRAME_DONE && st == ISOCAST_OK) {
        info.rgba8 = r->fb.rgba;
        info.depth = r->fb.depth;
        info.stats = &r->stats;
    }
    if (r->fn(&info, r->user_data) != 0) __atomic_store_n(&r->cancel, 1, __ATOMIC_RELAXED);
}

/* The channels that describe the hit itself (not its colour or normal). */
static void write_hit_channels(isocast_renderer *r, size_t i, const isocast__hit *hit, const double org[3],
                               const double dir[3])
{
    isocast__framebuffer *fb = &r->fb;
    if (fb->depth) fb->depth[i] = (float)hit->t;
    if (fb->cell) {
        const uint32_t *c = r->index->cells;
        fb->cell[i] = (uint32_t)(hit->cell[0] + (uint64_t)c[0] * (hit->cell[1] + (uint64_t)c[1] * hit->cell[2]));
    }
    if (fb->surface) fb->surface[i] = hit->surface;
    if (fb->mask) fb->mask[i] = 1;
    if (fb->position) {
        int a;
        for (a = 0; a < 3; a++) fb->position[3 * i + a] = (float)(org[a] + hit->t * dir[a]);
    }
}

static void shade_pixel(isocast_renderer *r, size_t i, const isocast__hit *hit, const double org[3],
                        const double dir[3], int need_normal)
{
    isocast__framebuffer *fb = &r->fb;
    float n[3] = {0.0f, 0.0f, 0.0f};
    if (need_normal) isocast__hit_normal(r->index, r->frame.normal_method, hit, dir, n);
    if (fb->rgba) isocast__shade_diffuse(&r->shade, n, dir, fb->rgba + 4 * i);
    if (fb->normal) { fb->normal[3 * i] = n[0]; fb->normal[3 * i + 1] = n[1]; fb->normal[3 * i + 2] = n[2]; }
    write_hit_channels(r, i, hit, org, dir);
}

/* The pixel rectangle of tile `tile` (row-major tile index). */
static void tile_rect(const isocast_renderer *r, uint32_t tile, uint32_t *x0, uint32_t *y0, uint32_t *x1,
                      uint32_t *y1)
{
    uint32_t T = r->tile, W = (uint32_t)r->frame.width, H = (uint32_t)r->frame.height;
    *x0 = (tile % r->tiles_x) * T;
    *y0 = (tile / r->tiles_x) * T;
    *x1 = *x0 + T < W ? *x0 + T : W;
    *y1 = *y0 + T < H ? *y0 + T : H;
}

/* The first crossing from the ray's start: the packet's list in hybrid mode,
 * else the standard traversal. */
static int trace_primary(const isocast_renderer *r, const isocast__trace_ctx *ctx, thread_slot *slot,
                         const isocast__ray *ray, const isocast__entry *entries, uint32_t n, isocast__hit *hit)
{
    if (r->frame.mode != ISOCAST_MODE_HYBRID) return isocast__trace_standard(ctx, ray, hit);
    if (n == 0) return 0;
    return isocast__cast_list(ctx, ray, entries, n, n == r->lists.k, hit, &slot->hybrid);
}

/* A ray entering the kept region through a clip inside the solid sees the cut
 * face: a hit at t0 on the innermost surface whose solid holds the start. */
static int cap_hit(const isocast_renderer *r, const isocast__trace_ctx *ctx, const isocast__ray *ray,
                   isocast__hit *hit)
{
    int j, best = -1, a;
    if (ctx->niso > 1) {
        for (j = 0; j < ctx->niso; j++)
            if (((ray->ref_mask >> j) & 1u) && (best < 0 || r->fx.surf[j].value > r->fx.surf[best].value)) best = j;
    } else if (ray->ref_inside) {
        best = 0;
    }
    if (best < 0) return 0;
    memset(hit, 0, sizeof *hit);
    hit->t = ray->t0;
    hit->surface = best;
    hit->cap = ray->clip_entry;
    for (a = 0; a < 3; a++) {
        double q = floor(ray->o[a] + ray->t0 * ray->d[a]);
        if (q < 0.0) q = 0.0;
        if (q > (double)r->index->cells[a] - 1.0) q = (double)r->index->cells[a] - 1.0;
        hit->cell[a] = (uint32_t)q;
    }
    return 1;
}

/* Facing normal of a hit: the clip's own for a cut face. */
static void full_normal(const isocast_renderer *r, const isocast__hit *hit, const double dir[3], float n[3])
{
    double c[3];
    int a;
    if (hit->cap < 0) {
        isocast__hit_normal(r->index, r->frame.normal_method, hit, dir, n);
        return;
    }
    if (hit->cap < ISOCAST__MAX_CLIP) for (a = 0; a < 3; a++) c[a] = r->fx.clip[hit->cap][a];
    else for (a = 0; a < 3; a++) c[a] = a == hit->cap - ISOCAST__MAX_CLIP ? 1.0 : 0.0;
    {
        double len = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        double dd = c[0] * dir[0] + c[1] * dir[1] + c[2] * dir[2];
        for (a = 0; a < 3; a++) n[a] = (float)((dd > 0.0 ? -c[a] : c[a]) / (len > 0.0 ? len : 1.0));
    }
}

/* The background of row py (a vertical gradient when asked). */
static void background_rgb(const isocast_renderer *r, uint32_t py, double bg[3])
{
    double w = r->frame.height > 1 ? (double)py / (double)(r->frame.height - 1) : 0.0;
    int a;
    for (a = 0; a < 3; a++)
        bg[a] = r->plan.gradient ? (1.0 - w) * r->frame.background[a] + w * r->frame.bg_bottom[a] : r->frame.background[a];
}

static uint8_t to8(double c) { return (uint8_t)((c <= 0.0 ? 0.0 : (c >= 1.0 ? 1.0 : c)) * 255.0 + 0.5); }

/* Every stage the plan asks for: several lights, shadows, AO, translucent
 * layers composited front to back, fog. */
static void shade_full(isocast_renderer *r, const isocast__trace_ctx *ctx, thread_slot *slot, size_t i, uint32_t px,
                       uint32_t py, isocast__ray *ray, isocast__hit *hit, const double org[3], const double dir[3],
                       const isocast__entry *entries, uint32_t n)
{
    isocast__framebuffer *fb = &r->fb;
    isocast__hit first = *hit;
    float n0[3] = {0.0f, 0.0f, 0.0f};
    double acc[3] = {0.0, 0.0, 0.0}, acc_a = 0.0;
    int layer, a;
    for (layer = 0;; layer++) {
        float nv[3] = {0.0f, 0.0f, 0.0f};
        double c[3] = {0.0, 0.0, 0.0}, alpha = 1.0;
        if (r->plan.normals) full_normal(r, hit, dir, nv);
        if (layer == 0) memcpy(n0, nv, sizeof n0);
        if (!fb->rgba) break;
        isocast__shade_effects(&r->fx, ctx, hit, org, dir, px, py, nv, c);
        if (r->plan.layers) alpha = r->fx.surf[hit->surface].opacity;
        for (a = 0; a < 3; a++) acc[a] += (1.0 - acc_a) * alpha * c[a];
        acc_a += (1.0 - acc_a) * alpha;
        if (!r->plan.layers || layer + 1 >= r->frame.max_layers || acc_a >= 0.999) break;
        /* Continue past this layer: 2 err clears the crossing found, and layers
         * closer than 1e-4 voxel are one (rounding alone can put the restart
         * point back on the near side of a crossing that sits on a cell face). */
        if (!isocast__ray_restart(ctx, ray, hit->t + 2.0 * hit->err + r->layer_gap)) break;
        if (!trace_primary(r, ctx, slot, ray, entries, n, hit)) break;
    }
    if (fb->rgba) {
        double bg[3], fog = 0.0;
        if (r->plan.fog) {
            fog = (first.t - r->frame.fog_start) / (r->frame.fog_end - r->frame.fog_start);
            fog = fog < 0.0 ? 0.0 : (fog > 1.0 ? 1.0 : fog);
        }
        background_rgb(r, py, bg);
        for (a = 0; a < 3; a++) {
            double c = (1.0 - fog) * acc[a] + fog * acc_a * r->frame.fog_color[a];
            fb->rgba[4 * i + a] = to8(c + (1.0 - acc_a) * bg[a]);
        }
        fb->rgba[4 * i + 3] = r->plan.gradient ? 255 : to8(acc_a);
    }
    if (fb->normal) { fb->normal[3 * i] = n0[0]; fb->normal[3 * i + 1] = n0[1]; fb->normal[3 * i + 2] = n0[2]; }
    write_hit_channels(r, i, &first, org, dir);
}

static void clear_pixel(isocast_renderer *r, size_t i, uint32_t py)
{
    if (r->plan.gradient) {
        double bg[3];
        uint8_t b8[4];
        int a;
        background_rgb(r, py, bg);
        for (a = 0; a < 3; a++) b8[a] = to8(bg[a]);
        b8[3] = 255;                              /* a gradient is an opaque backdrop */
        isocast__fb_clear_pixel(&r->fb, i, b8);
        return;
    }
    isocast__fb_clear_pixel(&r->fb, i, r->background8);
}

/* One primary ray: the standard traversal, or the packet's list in hybrid mode. */
static void render_pixel(isocast_renderer *r, isocast__trace_ctx *ctx, thread_slot *slot,
                         uint32_t px, uint32_t py)
{
    size_t i = (size_t)py * (uint32_t)r->frame.width + px;
    const isocast__entry *entries = NULL;
    uint32_t n = 0;
    double org[3], dir[3];
    isocast__ray ray;
    isocast__hit hit;
    int found;
    if (r->frame.mode == ISOCAST_MODE_HYBRID) {
        const isocast__lists *l = &r->lists;
        size_t pk = (size_t)(py / l->packet) * l->pw + px / l->packet;
        n = l->count[pk];
        /* no ray at all, unless a cut face may show where no surface was listed */
        if (n == 0 && !r->plan.cap) { clear_pixel(r, i, py); return; }
        entries = l->entries + pk * l->k;
    }
    isocast__camera_ray(&r->cam, px, py, org, dir);
    if (!isocast__ray_setup(ctx, org, dir, 0.0, INFINITY, &ray)) {
        clear_pixel(r, i, py);
        return;
    }
    ctx->count->rays++;
    found = (r->plan.cap && ray.clip_entry >= 0 && cap_hit(r, ctx, &ray, &hit)) ||
            trace_primary(r, ctx, slot, &ray, entries, n, &hit);
    if (!found) {
        ctx->count->misses++;
        clear_pixel(r, i, py);
        return;
    }
    ctx->count->hits++;
    if (r->plan.base) shade_pixel(r, i, &hit, org, dir, r->plan.normals);
    else shade_full(r, ctx, slot, i, px, py, &ray, &hit, org, dir, entries, n);
}

static void render_tile(isocast_renderer *r, isocast__trace_ctx *ctx, thread_slot *slot, uint32_t tile)
{
    uint32_t x0, y0, x1, y1, px, py;
    tile_rect(r, tile, &x0, &y0, &x1, &y1);
    for (py = y0; py < y1; py++)
        for (px = x0; px < x1; px++) render_pixel(r, ctx, slot, px, py);
}

/* Progress from worker 0 (the coordinator), throttled to about 1/32 steps. */
static void maybe_progress(isocast_renderer *r)
{
    uint32_t done = __atomic_load_n(&r->tiles_done, __ATOMIC_RELAXED);
    if (!r->fn || done - r->last_progress_tiles < (r->tiles_total + 31u) / 32u) return;
    r->last_progress_tiles = done;
    emit(r, ISOCAST_FRAME_PROGRESS, ISOCAST_OK);
}

static void trace_ctx_init(const isocast_renderer *r, isocast__trace_ctx *ctx, thread_slot *slot)
{
    const settings *s = &r->frame;
    isocast__trace_ctx_init(ctx, r->index, r->frame.iso, &slot->count);
    if (s->nsurf > 0) {
        double isos[ISOCAST__MAX_ISOS];
        int j;
        for (j = 0; j < s->nsurf; j++) isos[j] = s->surf[j].value;
        isocast__trace_set_isos(ctx, r->index, isos, s->nsurf);
    }
    ctx->nclip = s->nclip;
    memcpy(ctx->clip, s->clip, sizeof s->clip);
    ctx->clip_box = s->clip_box;
    memcpy(ctx->box_lo, s->box_lo, sizeof ctx->box_lo);
    memcpy(ctx->box_hi, s->box_hi, sizeof ctx->box_hi);
    ctx->solver.method = r->frame.method;
    ctx->solver.steps = r->frame.steps;
    ctx->solver.precision = r->frame.precision;
}

static int cancelled(const isocast_renderer *r) { return __atomic_load_n(&r->cancel, __ATOMIC_RELAXED); }

/* The standard method's scheduler: one tile at a time through an atomic counter. */
static void tiles_job(void *p, uint32_t thread)
{
    isocast_renderer *r = (isocast_renderer *)p;
    thread_slot *slot = &r->slots[thread];
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    trace_ctx_init(r, &ctx, slot);
    while (!cancelled(r)) {
        uint32_t tile = __atomic_fetch_add(&r->next_tile, 1u, __ATOMIC_RELAXED);
        if (tile >= r->tiles_total) break;
        render_tile(r, &ctx, slot, tile);
        slot->tasks++;
        __atomic_fetch_add(&r->tiles_done, 1u, __ATOMIC_RELEASE);
        if (thread == 0) maybe_progress(r);
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

/* Hybrid Phase I: thread i builds the lists of its own band of packet rows. */
static void phase1_job(void *p, uint32_t thread)
{
    isocast_renderer *r = (isocast_renderer *)p;
    thread_slot *slot = &r->slots[thread];
    uint32_t threads = isocast__pool_size(r->pool), ph = r->lists.ph;
    uint32_t row0 = (uint32_t)((uint64_t)ph * thread / threads), row1 = (uint32_t)((uint64_t)ph * (thread + 1) / threads);
    isocast__phase1 p1;
    isocast__trace_ctx isos;
    double t0 = isocast__now_ms();
    trace_ctx_init(r, &isos, slot);
    isocast__phase1_setup(&p1, r->index, &r->cam, &isos, &r->lists, r->half_blocks);
    isocast__phase1_run(&p1, row0, row1);
    slot->nodes_visited = p1.nodes_visited;
    slot->blocks_projected = p1.blocks_projected;
    slot->phase1_ms = isocast__now_ms() - t0;
}

/* Hybrid Phase II: groups of Z-ordered tiles taken through one atomic counter. */
static void groups_job(void *p, uint32_t thread)
{
    isocast_renderer *r = (isocast_renderer *)p;
    thread_slot *slot = &r->slots[thread];
    const isocast__schedule *s = &r->sched;
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    trace_ctx_init(r, &ctx, slot);
    while (!cancelled(r)) {
        uint32_t g = __atomic_fetch_add(&r->next_group, 1u, __ATOMIC_RELAXED), i;
        if (g >= s->ngroups) break;
        for (i = g ? s->group_end[g - 1] : 0; i < s->group_end[g]; i++) render_tile(r, &ctx, slot, s->order[i]);
        slot->tasks++;
        __atomic_fetch_add(&r->tiles_done, s->group_end[g] - (g ? s->group_end[g - 1] : 0), __ATOMIC_RELEASE);
        if (thread == 0) maybe_progress(r);
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

/* Baseline: thread i renders its own contiguous band of tile rows, no sharing. */
static void static_job(void *p, uint32_t thread)
{
    isocast_renderer *r = (isocast_renderer *)p;
    thread_slot *slot = &r->slots[thread];
    uint32_t threads = isocast__pool_size(r->pool), ty;
    uint32_t y0 = (uint32_t)((uint64_t)r->tiles_y * thread / threads), y1 = (uint32_t)((uint64_t)r->tiles_y * (thread + 1) / threads);
    isocast__trace_ctx ctx;
    double t0 = isocast__now_ms();
    trace_ctx_init(r, &ctx, slot);
    for (ty = y0; ty < y1 && !cancelled(r); ty++) {
        uint32_t tx;
        for (tx = 0; tx < r->tiles_x; tx++) render_tile(r, &ctx, slot, ty * r->tiles_x + tx);
        slot->tasks++;
        __atomic_fetch_add(&r->tiles_done, r->tiles_x, __ATOMIC_RELEASE);
        if (thread == 0) maybe_progress(r);
    }
    slot->phase2_ms = isocast__now_ms() - t0;
}

static isocast_status prepare_frame(isocast_renderer *r)
{
    const settings *s = &r->frame;
    uint32_t threads = s->num_threads ? (uint32_t)s->num_threads : isocast__online_cpus();
    isocast_status st;
    int i;
    if (!r->pool || isocast__pool_size(r->pool) != threads) {
        isocast__pool_destroy(r->pool);
        r->pool = NULL;
        if ((st = isocast__pool_create(&r->pool, threads)) != ISOCAST_OK) return st;
    }
    if (r->num_slots < threads) {
        thread_slot *ns = (thread_slot *)realloc(r->slots, threads * sizeof *ns);
        if (!ns) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "thread statistics");
        r->slots = ns;
        r->num_slots = threads;
    }
    memset(r->slots, 0, r->num_slots * sizeof *r->slots);
    st = isocast__fb_resize(&r->fb, (uint32_t)s->width, (uint32_t)s->height, s->channels);
    if (st != ISOCAST_OK) return st;
    r->shade.normal_method = s->normal_method;
    r->shade.ambient = s->ambient;
    for (i = 0; i < 3; i++) {
        r->shade.surface[i] = s->surface[i];
        r->background8[i] = (uint8_t)(s->background[i] * 255.0 + 0.5);
    }
    r->background8[3] = 0;
    make_plan(s, &r->plan);
    make_effects(s, &r->fx);
    {
        const double *sp = r->index->volume->spacing;
        double m = sp[0] < sp[1] ? sp[0] : sp[1];
        r->layer_gap = 1e-4 * (m < sp[2] ? m : sp[2]);
    }
    r->tile = s->tile ? (uint32_t)s->tile : (s->mode == ISOCAST_MODE_HYBRID ? 8u : 16u);
    r->tiles_x = ((uint32_t)s->width + r->tile - 1u) / r->tile;
    r->tiles_y = ((uint32_t)s->height + r->tile - 1u) / r->tile;
    r->tiles_total = r->tiles_x * r->tiles_y;
    r->next_tile = r->tiles_done = r->last_progress_tiles = r->next_group = 0;
    if (s->mode == ISOCAST_MODE_HYBRID) {
        st = isocast__lists_reserve(&r->lists, (uint32_t)s->width, (uint32_t)s->height, (uint32_t)s->packet,
                                    (uint32_t)s->k);
        if (st == ISOCAST_OK) st = isocast__schedule_tiles(&r->sched, r->tiles_x, r->tiles_y, (uint32_t)s->curve);
        if (st != ISOCAST_OK) return st;
        /* Adaptive block size: list half-size blocks once a block edge spans more
         * than 4 pixels (half a block then still covers a 2x2 packet).  Measured
         * on ML and turbulence 256^3 at 1024^2: half-size entries cut traversal
         * steps by 30-40% and non-intersecting rays by 20-25% already in the Far
         * view, where a 4^3 block spans about 11 pixels. */
        r->half_blocks = s->adaptive && isocast__block_pixels(r->index, &r->cam) > 4.0;
    }
    return ISOCAST_OK;
}

/* Tile weights (non-empty lists per tile) and list statistics, then the groups. */
static void schedule_hybrid(isocast_renderer *r, uint32_t threads)
{
    const isocast__lists *l = &r->lists;
    isocast__schedule *s = &r->sched;
    uint32_t per = r->tile / l->packet ? r->tile / l->packet : 1, t;
    for (t = 0; t < s->n; t++) {
        uint32_t c0 = (t % r->tiles_x) * per, r0 = (t / r->tiles_x) * per, x, y, w = 0;
        for (y = r0; y < r0 + per && y < l->ph; y++)
            for (x = c0; x < c0 + per && x < l->pw; x++) {
                uint16_t n = l->count[(size_t)y * l->pw + x];
                w += n > 0;
                if (n == 0) r->stats.lists_empty++;
                else if (n == l->k) r->stats.lists_full++;
                else r->stats.lists_partial++;
            }
        s->weight[t] = w;
    }
    isocast__schedule_groups(s, threads);
}

static void collect_stats(isocast_renderer *r, uint32_t threads)
{
    isocast_frame_stats *fs = &r->stats;
    uint32_t i;
    fs->size = sizeof *fs;
    fs->frame_id = r->current_id;
    fs->width = (uint32_t)r->frame.width;
    fs->height = (uint32_t)r->frame.height;
    fs->num_threads = threads;
    fs->render_mode = (uint32_t)r->frame.mode;
    for (i = 0; i < threads; i++) {
        const thread_slot *t = &r->slots[i];
        fs->rays_cast += t->count.rays;
        fs->traversal_steps += t->count.steps;
        fs->cells_tested += t->count.cells;
        fs->hits += t->count.hits;
        fs->misses += t->count.misses;
        fs->bono_nodes_visited += t->nodes_visited;
        fs->blocks_projected += t->blocks_projected;
        fs->miss_after_partial += t->hybrid.miss_after_partial;
        fs->miss_after_full += t->hybrid.miss_after_full;
        fs->resumed += t->hybrid.resumed;
        fs->evaluations += t->count.evals;
    }
}

static isocast_status run_frame(isocast_renderer *r)
{
    isocast_status st = prepare_frame(r);
    uint32_t threads = r->pool ? isocast__pool_size(r->pool) : 0;
    memset(&r->stats, 0, sizeof r->stats);
    if (st == ISOCAST_OK) {
        if (r->frame.mode == ISOCAST_MODE_HYBRID) {
            double t0 = isocast__now_ms(), t1, t2;
            isocast__pool_run(r->pool, phase1_job, r);
            t1 = isocast__now_ms();
            schedule_hybrid(r, threads);
            t2 = isocast__now_ms();
            isocast__pool_run(r->pool, r->frame.schedule == ISOCAST_SCHEDULE_STATIC ? static_job
                                       : r->frame.schedule == ISOCAST_SCHEDULE_DYNAMIC ? tiles_job : groups_job, r);
            r->stats.time_phase1_ms = t1 - t0;
            r->stats.time_schedule_ms = t2 - t1;
            r->stats.time_phase2_ms = isocast__now_ms() - t2;
        } else {
            double t0 = isocast__now_ms();
            isocast__pool_run(r->pool, tiles_job, r);
            r->stats.time_phase2_ms = isocast__now_ms() - t0;
        }
        if (cancelled(r))
            st = isocast__fail(ISOCAST_ERR_CANCELLED, "frame %llu was cancelled", (unsigned long long)r->current_id);
        else if (r->last_progress_tiles < r->tiles_total) {
            /* the throttled events may have missed the end (thread 0 may even
             * have had no tile): a finished frame always reports 100% once */
            r->last_progress_tiles = r->tiles_total;
            emit(r, ISOCAST_FRAME_PROGRESS, ISOCAST_OK);
        }
        collect_stats(r, threads);
        r->stats.time_total_ms = isocast__now_ms() - r->t_render;
    }
    pthread_mutex_lock(&r->lock);
    r->state = STATE_DELIVERING;
    r->fb_valid = st == ISOCAST_OK;
    pthread_mutex_unlock(&r->lock);
    emit(r, ISOCAST_FRAME_DONE, st);
    pthread_mutex_lock(&r->lock);
    r->state = STATE_IDLE;
    pthread_mutex_unlock(&r->lock);
    return st;
}

/* Ends frame `id`: drops the frame's reference, then publishes the status and
 * wakes the waiters.  In this order a caller that releases its last reference
 * after wait() tears the renderer down on its own thread, not on ours. */
static void finish_frame(isocast_renderer *r, uint64_t id, isocast_status st)
{
    isocast_renderer_release(r);
    pthread_mutex_lock(&r->lock);
    r->last_done_id = id;
    r->last_status = st;
    r->ring_id[id % ISOCAST__STATUS_RING] = id;
    r->ring_status[id % ISOCAST__STATUS_RING] = st;
    pthread_cond_broadcast(&r->done);
    pthread_mutex_unlock(&r->lock);
}

static void renderer_free(isocast_renderer *r)
{
    isocast__pool_destroy(r->pool);
    isocast__lists_free(&r->lists);
    isocast__schedule_free(&r->sched);
    isocast__fb_free(&r->fb);
    free(r->slots);
    pthread_cond_destroy(&r->done);
    pthread_cond_destroy(&r->wake);
    pthread_mutex_destroy(&r->lock);
    isocast_index_release(r->index);
    free(r);
}

static void *coordinator_main(void *p)
{
    isocast_renderer *r = (isocast_renderer *)p;
    int self;
    pthread_mutex_lock(&r->lock);
    for (;;) {
        uint64_t id;
        isocast_status st;
        while (!r->shutdown && !r->request) pthread_cond_wait(&r->wake, &r->lock);
        if (r->shutdown) break;
        r->request = 0;
        id = r->current_id;
        pthread_mutex_unlock(&r->lock);
        st = run_frame(r);
        finish_frame(r, id, st);                /* may end the renderer (self_destroy) */
        pthread_mutex_lock(&r->lock);
    }
    self = r->self_destroy;
    pthread_mutex_unlock(&r->lock);
    if (self) {
        pthread_detach(pthread_self());
        renderer_free(r);
    }
    return NULL;
}

/* ------------------------------------------------------------------ handle --- */

isocast_status isocast_renderer_create(isocast_renderer **out, isocast_index *index)
{
    isocast_renderer *r;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!index) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "index is NULL");
    r = (isocast_renderer *)calloc(1, sizeof *r);
    if (!r) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "renderer");
    isocast__ref_init(&r->rc);
    r->index = isocast_index_retain(index);
    pthread_mutex_init(&r->lock, NULL);
    pthread_cond_init(&r->wake, NULL);
    pthread_cond_init(&r->done, NULL);
    default_settings(&r->staged, index);
    orbit(&r->staged, index->volume, 60.0, 30.0, 1.0);
    if (pthread_create(&r->coordinator, NULL, coordinator_main, r) != 0) {
        pthread_cond_destroy(&r->done);
        pthread_cond_destroy(&r->wake);
        pthread_mutex_destroy(&r->lock);
        isocast_index_release(r->index);
        free(r);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "cannot start the renderer's thread");
    }
    *out = r;
    return ISOCAST_OK;
}

isocast_renderer *isocast_renderer_retain(isocast_renderer *r)
{
    if (r) isocast__ref_inc(&r->rc);
    return r;
}

void isocast_renderer_release(isocast_renderer *r)
{
    int self;
    if (!r || !isocast__ref_dec(&r->rc)) return;
    pthread_mutex_lock(&r->lock);
    r->shutdown = 1;
    self = pthread_equal(pthread_self(), r->coordinator);
    r->self_destroy = self;
    pthread_cond_broadcast(&r->wake);
    pthread_mutex_unlock(&r->lock);
    if (self) return;                         /* the coordinator frees it on its way out */
    pthread_join(r->coordinator, NULL);
    renderer_free(r);
}

/* -------------------------------------------------------------- parameters --- */

static isocast_status wrong_type(isocast_param p, const char *type)
{
    return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "parameter %d is unknown or not of type %s", (int)p, type);
}

isocast_status isocast_renderer_set_int(isocast_renderer *r, isocast_param p, int32_t value)
{
    settings *s;
    isocast_status st = ISOCAST_OK;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    s = &r->staged;
    switch (p) {
    case ISOCAST_PARAM_IMAGE_WIDTH:
    case ISOCAST_PARAM_IMAGE_HEIGHT:
        if (value < 1 || value > ISOCAST__MAX_IMAGE)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "image size %d: use 1..%d", value, ISOCAST__MAX_IMAGE);
        else if (p == ISOCAST_PARAM_IMAGE_WIDTH) s->width = value;
        else s->height = value;
        break;
    case ISOCAST_PARAM_NUM_THREADS:
        if (value < 0 || value > ISOCAST__MAX_THREADS)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "num_threads %d: use 0..%d", value, ISOCAST__MAX_THREADS);
        else s->num_threads = value;
        break;
    case ISOCAST_PARAM_RENDER_MODE:
        if (value != ISOCAST_MODE_STANDARD && value != ISOCAST_MODE_HYBRID)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "render mode %d is unknown", value);
        else s->mode = value;
        break;
    case ISOCAST_PARAM_CHANNELS:
        if (value & ~ISOCAST__ALL_CHANNELS)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "channel mask 0x%x has unknown bits", (unsigned)value);
        else s->channels = value;
        break;
    case ISOCAST_PARAM_TILE_SIZE:
        if (value != 0 && value != 8 && value != 16)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "tile size %d: use 0, 8 or 16", value);
        else s->tile = value;
        break;
    case ISOCAST_PARAM_HYBRID_K:
        if (value < 1 || value > 1024)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "k %d: use 1..1024", value);
        else s->k = value;
        break;
    case ISOCAST_PARAM_HYBRID_PACKET:
        if (value != 1 && value != 2 && value != 4)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "packet %d: use 1, 2 or 4", value);
        else s->packet = value;
        break;
    case ISOCAST_PARAM_HYBRID_ADAPTIVE:
        if (value != 0 && value != 1)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "adaptive %d: use 0 or 1", value);
        else s->adaptive = value;
        break;
    case ISOCAST_PARAM_TILE_CURVE:
        if (value != ISOCAST_CURVE_MORTON && value != ISOCAST_CURVE_HILBERT)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "curve %d is unknown", value);
        else s->curve = value;
        break;
    case ISOCAST_PARAM_ACCURACY:
        if (value < ISOCAST_ACCURACY_FAST || value > ISOCAST_ACCURACY_EXACT)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "accuracy level %d is unknown", value);
        else {
            isocast__solver sv;
            isocast__solver_for_level(&sv, value);
            s->method = sv.method;
            s->steps = sv.steps;
        }
        break;
    case ISOCAST_PARAM_INTERSECT_METHOD:
        if (value < ISOCAST_INTERSECT_LINEAR || value > ISOCAST_INTERSECT_MARMITT)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "intersection method %d is unknown", value);
        else s->method = value;
        break;
    case ISOCAST_PARAM_INTERSECT_STEPS:
        if (value < 0 || value > 64)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "steps %d: use 0..64", value);
        else s->steps = value;
        break;
    case ISOCAST_PARAM_PRECISION:
        if (value != ISOCAST_PRECISION_FLOAT && value != ISOCAST_PRECISION_DOUBLE)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "precision %d is unknown", value);
        else s->precision = value;
        break;
    case ISOCAST_PARAM_AO_SAMPLES:
        if (value < 0 || value > 256) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "AO samples %d: use 0..256", value);
        else s->ao_samples = value;
        break;
    case ISOCAST_PARAM_AO_SEED: s->ao_seed = value; break;
    case ISOCAST_PARAM_MAX_LAYERS:
        if (value < 1 || value > 16) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "max layers %d: use 1..16", value);
        else s->max_layers = value;
        break;
    case ISOCAST_PARAM_CLIP_BOX:
    case ISOCAST_PARAM_CLIP_CAP:
    case ISOCAST_PARAM_BACKGROUND_GRADIENT:
        if (value != 0 && value != 1) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "parameter %d: use 0 or 1", (int)p);
        else if (p == ISOCAST_PARAM_CLIP_BOX) s->clip_box = value;
        else if (p == ISOCAST_PARAM_CLIP_CAP) s->clip_cap = value;
        else s->gradient = value;
        break;
    case ISOCAST_PARAM_SCHEDULE:
        if (value < ISOCAST_SCHEDULE_GROUPS || value > ISOCAST_SCHEDULE_DYNAMIC)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "schedule %d is unknown", value);
        else s->schedule = value;
        break;
    case ISOCAST_PARAM_CAMERA_PROJECTION:
        if (value != ISOCAST_PROJECTION_PERSPECTIVE && value != ISOCAST_PROJECTION_ORTHOGRAPHIC)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "projection %d is unknown", value);
        else s->projection = value;
        break;
    case ISOCAST_PARAM_NORMAL_METHOD:
        if (value < ISOCAST_NORMAL_CENTRAL || value > ISOCAST_NORMAL_INTERP_CD)
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "normal method %d is unknown", value);
        else s->normal_method = value;
        break;
    default:
        st = wrong_type(p, "int");
    }
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_set_double(isocast_renderer *r, isocast_param p, double value)
{
    settings *s;
    isocast_status st = ISOCAST_OK;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    s = &r->staged;
    switch (p) {
    case ISOCAST_PARAM_ISOVALUE:
        if (!isfinite(value)) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isovalue must be finite");
        else s->iso = value;
        break;
    case ISOCAST_PARAM_CAMERA_FOVY:
        if (!(value > 0.0 && value < 180.0))
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "field of view %g: use (0, 180) degrees", value);
        else s->fovy = value;
        break;
    case ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT:
        if (!(value > 0.0) || !isfinite(value))
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "ortho height %g must be positive", value);
        else s->ortho_height = value;
        break;
    case ISOCAST_PARAM_AMBIENT:
        if (!(value >= 0.0 && value <= 1.0))
            st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "ambient %g: use 0..1", value);
        else s->ambient = value;
        break;
    case ISOCAST_PARAM_SPECULAR:
        if (!(value >= 0.0 && value <= 16.0)) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "specular %g: use 0..16", value);
        else s->specular = value;
        break;
    case ISOCAST_PARAM_SHININESS:
        if (!(value >= 1.0 && value <= 4096.0)) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "shininess %g: use 1..4096", value);
        else s->shininess = value;
        break;
    case ISOCAST_PARAM_AO_RADIUS:
        if (!(value > 0.0) || !isfinite(value)) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "AO radius %g must be positive", value);
        else s->ao_radius = value;
        break;
    case ISOCAST_PARAM_FOG_START:
    case ISOCAST_PARAM_FOG_END:
        if (!isfinite(value) || value < 0.0) st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "fog distance %g must be >= 0", value);
        else if (p == ISOCAST_PARAM_FOG_START) s->fog_start = value;
        else s->fog_end = value;
        break;
    default:
        st = wrong_type(p, "float");
    }
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_set_float(isocast_renderer *r, isocast_param p, float value)
{
    return isocast_renderer_set_double(r, p, (double)value);
}

isocast_status isocast_renderer_set_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f value)
{
    double v[3];
    double *dst = NULL;
    isocast_status st = ISOCAST_OK;
    int a, color = 0;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    v[0] = value.x; v[1] = value.y; v[2] = value.z;
    for (a = 0; a < 3; a++)
        if (!isfinite(v[a])) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "vector must be finite");
    pthread_mutex_lock(&r->lock);
    switch (p) {
    case ISOCAST_PARAM_CAMERA_EYE:       dst = r->staged.eye; break;
    case ISOCAST_PARAM_CAMERA_TARGET:    dst = r->staged.target; break;
    case ISOCAST_PARAM_CAMERA_UP:        dst = r->staged.up; break;
    case ISOCAST_PARAM_SURFACE_COLOR:    dst = r->staged.surface; color = 1; break;
    case ISOCAST_PARAM_BACKGROUND_COLOR: dst = r->staged.background; color = 1; break;
    case ISOCAST_PARAM_BACKGROUND_BOTTOM: dst = r->staged.bg_bottom; color = 1; break;
    case ISOCAST_PARAM_FOG_COLOR:        dst = r->staged.fog_color; color = 1; break;
    case ISOCAST_PARAM_CLIP_BOX_MIN:     dst = r->staged.box_lo; break;
    case ISOCAST_PARAM_CLIP_BOX_MAX:     dst = r->staged.box_hi; break;
    default: st = wrong_type(p, "vec3");
    }
    if (dst && color)
        for (a = 0; a < 3; a++)
            if (!(v[a] >= 0.0 && v[a] <= 1.0)) {
                st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "colour components must be in 0..1");
                dst = NULL;
                break;
            }
    if (dst) for (a = 0; a < 3; a++) dst[a] = v[a];
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_int(isocast_renderer *r, isocast_param p, int32_t *out)
{
    isocast_status st = ISOCAST_OK;
    const settings *s;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = 0;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    s = &r->staged;
    switch (p) {
    case ISOCAST_PARAM_IMAGE_WIDTH:       *out = s->width; break;
    case ISOCAST_PARAM_IMAGE_HEIGHT:      *out = s->height; break;
    case ISOCAST_PARAM_NUM_THREADS:       *out = s->num_threads; break;
    case ISOCAST_PARAM_RENDER_MODE:       *out = s->mode; break;
    case ISOCAST_PARAM_CHANNELS:          *out = s->channels; break;
    case ISOCAST_PARAM_TILE_SIZE:         *out = s->tile; break;
    case ISOCAST_PARAM_HYBRID_K:          *out = s->k; break;
    case ISOCAST_PARAM_HYBRID_PACKET:     *out = s->packet; break;
    case ISOCAST_PARAM_HYBRID_ADAPTIVE:   *out = s->adaptive; break;
    case ISOCAST_PARAM_TILE_CURVE:        *out = s->curve; break;
    case ISOCAST_PARAM_SCHEDULE:          *out = s->schedule; break;
    case ISOCAST_PARAM_AO_SAMPLES:        *out = s->ao_samples; break;
    case ISOCAST_PARAM_AO_SEED:           *out = s->ao_seed; break;
    case ISOCAST_PARAM_MAX_LAYERS:        *out = s->max_layers; break;
    case ISOCAST_PARAM_CLIP_BOX:          *out = s->clip_box; break;
    case ISOCAST_PARAM_CLIP_CAP:          *out = s->clip_cap; break;
    case ISOCAST_PARAM_BACKGROUND_GRADIENT: *out = s->gradient; break;
    case ISOCAST_PARAM_INTERSECT_METHOD:  *out = s->method; break;
    case ISOCAST_PARAM_INTERSECT_STEPS:   *out = s->steps; break;
    case ISOCAST_PARAM_PRECISION:         *out = s->precision; break;
    case ISOCAST_PARAM_ACCURACY:
        *out = s->method == ISOCAST_INTERSECT_NEUBAUER && s->steps == 1 ? ISOCAST_ACCURACY_FAST
             : s->method == ISOCAST_INTERSECT_MARMITT && s->steps == 0 ? ISOCAST_ACCURACY_EXACT
             : s->method == ISOCAST_INTERSECT_MARMITT && s->steps == 2 ? ISOCAST_ACCURACY_BALANCED : 0;
        break;
    case ISOCAST_PARAM_CAMERA_PROJECTION: *out = s->projection; break;
    case ISOCAST_PARAM_NORMAL_METHOD:     *out = s->normal_method; break;
    default: st = wrong_type(p, "int");
    }
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_double(isocast_renderer *r, isocast_param p, double *out)
{
    isocast_status st = ISOCAST_OK;
    const settings *s;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = 0.0;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    s = &r->staged;
    switch (p) {
    case ISOCAST_PARAM_ISOVALUE:            *out = s->iso; break;
    case ISOCAST_PARAM_CAMERA_FOVY:         *out = s->fovy; break;
    case ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT: *out = s->ortho_height; break;
    case ISOCAST_PARAM_AMBIENT:             *out = s->ambient; break;
    case ISOCAST_PARAM_SPECULAR:            *out = s->specular; break;
    case ISOCAST_PARAM_SHININESS:           *out = s->shininess; break;
    case ISOCAST_PARAM_AO_RADIUS:           *out = s->ao_radius; break;
    case ISOCAST_PARAM_FOG_START:           *out = s->fog_start; break;
    case ISOCAST_PARAM_FOG_END:             *out = s->fog_end; break;
    default: st = wrong_type(p, "float");
    }
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_float(isocast_renderer *r, isocast_param p, float *out)
{
    double d;
    isocast_status st;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    st = isocast_renderer_get_double(r, p, &d);
    *out = (float)d;
    return st;
}

isocast_status isocast_renderer_get_vec3(isocast_renderer *r, isocast_param p, isocast_vec3f *out)
{
    isocast_status st = ISOCAST_OK;
    const double *src = NULL;
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    out->x = out->y = out->z = 0.0f;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    switch (p) {
    case ISOCAST_PARAM_CAMERA_EYE:       src = r->staged.eye; break;
    case ISOCAST_PARAM_CAMERA_TARGET:    src = r->staged.target; break;
    case ISOCAST_PARAM_CAMERA_UP:        src = r->staged.up; break;
    case ISOCAST_PARAM_SURFACE_COLOR:    src = r->staged.surface; break;
    case ISOCAST_PARAM_BACKGROUND_COLOR: src = r->staged.background; break;
    case ISOCAST_PARAM_BACKGROUND_BOTTOM: src = r->staged.bg_bottom; break;
    case ISOCAST_PARAM_FOG_COLOR:        src = r->staged.fog_color; break;
    case ISOCAST_PARAM_CLIP_BOX_MIN:     src = r->staged.box_lo; break;
    case ISOCAST_PARAM_CLIP_BOX_MAX:     src = r->staged.box_hi; break;
    default: st = wrong_type(p, "vec3");
    }
    if (src) { out->x = (float)src[0]; out->y = (float)src[1]; out->z = (float)src[2]; }
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_set_orbit(isocast_renderer *r, float phi_deg, float theta_deg, float zoom)
{
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (!isfinite(phi_deg) || !isfinite(theta_deg) || !(zoom > 0.0f) || !isfinite(zoom))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "orbit angles must be finite and zoom positive");
    pthread_mutex_lock(&r->lock);
    orbit(&r->staged, r->index->volume, phi_deg, theta_deg, zoom);
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

/* ------------------------------------------------------------------- scene --- */

static int unit_color(isocast_vec3f c) { return c.x >= 0.0f && c.x <= 1.0f && c.y >= 0.0f && c.y <= 1.0f && c.z >= 0.0f && c.z <= 1.0f; }

isocast_status isocast_renderer_set_lights(isocast_renderer *r, const isocast_light *lights, uint32_t count,
                                           size_t element_size)
{
    isocast__light l[ISOCAST__MAX_LIGHTS];
    uint32_t i;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (count > ISOCAST__MAX_LIGHTS) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u lights: at most %d", count, ISOCAST__MAX_LIGHTS);
    if (count && (!lights || element_size < sizeof(isocast_light)))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "lights NULL or element_size %zu < %zu", element_size, sizeof(isocast_light));
    memset(l, 0, sizeof l);
    for (i = 0; i < count; i++) {
        const isocast_light *in = (const isocast_light *)(const void *)((const char *)lights + i * element_size);
        double v[3] = {in->vector.x, in->vector.y, in->vector.z}, len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        int a;
        if (in->type < ISOCAST_LIGHT_HEADLIGHT || in->type > ISOCAST_LIGHT_POINT)
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: unknown type %d", i, (int)in->type);
        if (!isfinite(len) || (in->type == ISOCAST_LIGHT_DIRECTIONAL && !(len > 0.0)))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: bad vector", i);
        if (!(in->color.x >= 0.0f && in->color.y >= 0.0f && in->color.z >= 0.0f) || !isfinite(in->color.x + in->color.y + in->color.z))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: colour must be finite and >= 0", i);
        l[i].type = in->type;
        for (a = 0; a < 3; a++) l[i].vec[a] = in->type == ISOCAST_LIGHT_DIRECTIONAL ? v[a] / len : v[a];
        l[i].color[0] = in->color.x; l[i].color[1] = in->color.y; l[i].color[2] = in->color.z;
        l[i].shadows = in->cast_shadows != 0;
    }
    pthread_mutex_lock(&r->lock);
    memcpy(r->staged.lights, l, sizeof l);
    r->staged.nlights = (int32_t)count;
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_set_isosurfaces(isocast_renderer *r, const isocast_isosurface *surfaces,
                                                uint32_t count, size_t element_size)
{
    isocast__surface sf[ISOCAST__MAX_ISOS];
    uint32_t i;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (count > ISOCAST__MAX_ISOS) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u isosurfaces: at most %d", count, ISOCAST__MAX_ISOS);
    if (count && (!surfaces || element_size < sizeof(isocast_isosurface)))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "surfaces NULL or element_size %zu < %zu", element_size, sizeof(isocast_isosurface));
    memset(sf, 0, sizeof sf);
    for (i = 0; i < count; i++) {
        const isocast_isosurface *in = (const isocast_isosurface *)(const void *)((const char *)surfaces + i * element_size);
        if (!isfinite(in->value)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: value must be finite", i);
        if (!unit_color(in->color)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: colour must be in 0..1", i);
        if (!(in->opacity > 0.0f && in->opacity <= 1.0f)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: opacity must be in (0, 1]", i);
        sf[i].value = in->value;
        sf[i].color[0] = in->color.x; sf[i].color[1] = in->color.y; sf[i].color[2] = in->color.z;
        sf[i].opacity = in->opacity;
    }
    pthread_mutex_lock(&r->lock);
    memcpy(r->staged.surf, sf, sizeof sf);
    r->staged.nsurf = (int32_t)count;
    if (count) r->staged.iso = sf[0].value;
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_set_clip_planes(isocast_renderer *r, const float *planes, uint32_t count)
{
    double c[ISOCAST__MAX_CLIP][4];
    uint32_t i;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (count > ISOCAST__MAX_CLIP) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u clip planes: at most %d", count, ISOCAST__MAX_CLIP);
    if (count && !planes) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "planes is NULL");
    memset(c, 0, sizeof c);
    for (i = 0; i < count; i++) {
        int a;
        double len = 0.0;
        for (a = 0; a < 4; a++) {
            c[i][a] = planes[4 * i + a];
            if (!isfinite(c[i][a])) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "clip plane %u is not finite", i);
        }
        len = sqrt(c[i][0] * c[i][0] + c[i][1] * c[i][1] + c[i][2] * c[i][2]);
        if (!(len > 0.0)) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "clip plane %u has no normal", i);
    }
    pthread_mutex_lock(&r->lock);
    memcpy(r->staged.clip, c, sizeof c);
    r->staged.nclip = (int32_t)count;
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_get_plan(isocast_renderer *r, isocast_frame_plan *out)
{
    isocast_frame_plan fp;
    plan p;
    settings s;
    int j;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    s = r->staged;
    pthread_mutex_unlock(&r->lock);
    make_plan(&s, &p);
    memset(&fp, 0, sizeof fp);
    fp.size = sizeof fp;
    fp.stages = p.stages;
    fp.num_isosurfaces = s.nsurf > 0 ? (uint32_t)s.nsurf : 1u;
    fp.num_lights = s.nlights > 0 ? (uint32_t)s.nlights : 1u;
    for (j = 0; j < s.nlights; j++) fp.num_shadow_lights += s.lights[j].shadows != 0;
    fp.ao_samples = (uint32_t)s.ao_samples;
    fp.num_clip_planes = (uint32_t)s.nclip;
    fp.max_layers = p.layers ? (uint32_t)s.max_layers : 1u;
    fp.secondary_rays_per_hit = (uint32_t)p.secondary;
    return isocast__write_versioned(out, &fp, sizeof fp, offsetof(isocast_frame_plan, stages) + sizeof(uint32_t), "frame plan");
}

/* ------------------------------------------------------------------ frames --- */

isocast_status isocast_renderer_render(isocast_renderer *r, isocast_frame_fn fn, void *user_data,
                                       uint64_t *frame_id_out)
{
    isocast_status st;
    settings s;
    if (frame_id_out) *frame_id_out = 0;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    if (r->state != STATE_IDLE) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, "frame %llu is still in flight",
                             (unsigned long long)r->current_id);
    }
    s = r->staged;
    st = isocast__camera_setup(&r->cam, s.projection, s.eye, s.target, s.up, s.fovy, s.ortho_height,
                               (uint32_t)s.width, (uint32_t)s.height);
    if (st != ISOCAST_OK) { pthread_mutex_unlock(&r->lock); return st; }
    r->frame = s;
    r->state = STATE_RUNNING;
    r->fb_valid = 0;
    r->current_id = ++r->next_id;
    r->fn = fn;
    r->user_data = user_data;
    r->t_render = isocast__now_ms();
    __atomic_store_n(&r->cancel, 0, __ATOMIC_RELAXED);
    isocast__ref_inc(&r->rc);                  /* the frame holds the renderer */
    r->request = 1;
    pthread_cond_signal(&r->wake);
    if (frame_id_out) *frame_id_out = r->current_id;
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_wait(isocast_renderer *r, uint64_t frame_id, int32_t timeout_ms)
{
    isocast_status st;
    struct timespec until;
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    if (pthread_equal(pthread_self(), r->coordinator))
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, "wait from a frame callback would deadlock");
    if (timeout_ms >= 0) {
        clock_gettime(CLOCK_REALTIME, &until);
        until.tv_sec += timeout_ms / 1000;
        until.tv_nsec += (long)(timeout_ms % 1000) * 1000000L;
        if (until.tv_nsec >= 1000000000L) { until.tv_sec++; until.tv_nsec -= 1000000000L; }
    }
    pthread_mutex_lock(&r->lock);
    if (frame_id == 0 || frame_id > r->next_id) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "frame %llu was never started",
                             (unsigned long long)frame_id);
    }
    while (r->last_done_id < frame_id) {
        int e = timeout_ms < 0 ? pthread_cond_wait(&r->done, &r->lock)
                               : pthread_cond_timedwait(&r->done, &r->lock, &until);
        if (e == ETIMEDOUT && r->last_done_id < frame_id) {
            pthread_mutex_unlock(&r->lock);
            return isocast__fail(ISOCAST_ERR_TIMEOUT, "frame %llu is still running",
                                 (unsigned long long)frame_id);
        }
    }
    if (r->ring_id[frame_id % ISOCAST__STATUS_RING] != frame_id) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "frame %llu is too old: the statuses of the last %d frames are kept",
                             (unsigned long long)frame_id, ISOCAST__STATUS_RING);
    }
    st = r->ring_status[frame_id % ISOCAST__STATUS_RING];
    pthread_mutex_unlock(&r->lock);
    if (st == ISOCAST_ERR_CANCELLED)
        return isocast__fail(st, "frame %llu was cancelled", (unsigned long long)frame_id);
    if (st != ISOCAST_OK) return isocast__fail(st, "frame %llu failed: %s", (unsigned long long)frame_id,
                                               isocast_status_name(st));
    return ISOCAST_OK;
}

isocast_status isocast_renderer_cancel(isocast_renderer *r, uint64_t frame_id)
{
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    if (r->state == STATE_RUNNING && r->current_id == frame_id)
        __atomic_store_n(&r->cancel, 1, __ATOMIC_RELAXED);
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_render_sync(isocast_renderer *r, isocast_frame_fn fn, void *user_data)
{
    uint64_t id;
    isocast_status st = isocast_renderer_render(r, fn, user_data, &id);
    if (st != ISOCAST_OK) return st;
    return isocast_renderer_wait(r, id, -1);
}

/* ------------------------------------------------------------------ output --- */

/* Locks r and checks that a finished frame holds the channel. */
static isocast_status lock_output(isocast_renderer *r, int channel_bit)
{
    if (!r) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "renderer is NULL");
    pthread_mutex_lock(&r->lock);
    if (r->state == STATE_RUNNING || !r->fb_valid) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION, r->state == STATE_RUNNING
                                 ? "a frame is in flight" : "no finished frame to read");
    }
    if (channel_bit && !(r->fb.channels & channel_bit)) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_OPERATION,
                             "the channel was not rendered: add it to ISOCAST_PARAM_CHANNELS");
    }
    return ISOCAST_OK;
}

isocast_status isocast_renderer_read_channel(isocast_renderer *r, isocast_channel channel, void *dst,
                                             size_t dst_size)
{
    size_t px = isocast_channel_pixel_size(channel), need;
    const void *src = NULL;
    isocast_status st;
    if (!px) return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "channel %d is unknown", (int)channel);
    if (!dst) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "dst is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(channel))) != ISOCAST_OK) return st;
    need = (size_t)r->fb.width * r->fb.height * px;
    if (dst_size < need) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "dst_size %zu < %zu bytes", dst_size, need);
    }
    switch (channel) {
    case ISOCAST_CHANNEL_COLOR:  src = r->fb.rgba; break;
    case ISOCAST_CHANNEL_DEPTH:  src = r->fb.depth; break;
    case ISOCAST_CHANNEL_NORMAL: src = r->fb.normal; break;
    case ISOCAST_CHANNEL_CELL:   src = r->fb.cell; break;
    case ISOCAST_CHANNEL_POSITION: src = r->fb.position; break;
    case ISOCAST_CHANNEL_SURFACE_ID: src = r->fb.surface; break;
    case ISOCAST_CHANNEL_HIT_MASK: src = r->fb.mask; break;
    }
    memcpy(dst, src, need);
    pthread_mutex_unlock(&r->lock);
    return ISOCAST_OK;
}

isocast_status isocast_renderer_write_png(isocast_renderer *r, const char *path)
{
    isocast_status st;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR))) != ISOCAST_OK) return st;
    st = isocast__png_write_rgba8(path, r->fb.width, r->fb.height, r->fb.rgba);
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_write_depth_png(isocast_renderer *r, const char *path)
{
    isocast_status st;
    uint16_t *gray;
    size_t i, n;
    float lo = INFINITY, hi = -INFINITY;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = lock_output(r, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH))) != ISOCAST_OK) return st;
    n = (size_t)r->fb.width * r->fb.height;
    gray = (uint16_t *)malloc(n * sizeof *gray + 1);
    if (!gray) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "depth image");
    }
    for (i = 0; i < n; i++) {
        float d = r->fb.depth[i];
        if (d == INFINITY) continue;
        if (d < lo) lo = d;
        if (d > hi) hi = d;
    }
    /* Near hits bright, far hits dark, no hit black. */
    for (i = 0; i < n; i++) {
        float d = r->fb.depth[i];
        if (d == INFINITY) { gray[i] = 0; continue; }
        gray[i] = hi > lo ? (uint16_t)(65535.0 - 65534.0 * (double)(d - lo) / (double)(hi - lo)) : 65535;
    }
    st = isocast__png_write_gray16(path, r->fb.width, r->fb.height, gray);
    pthread_mutex_unlock(&r->lock);
    free(gray);
    return st;
}

isocast_status isocast_renderer_get_stats(isocast_renderer *r, isocast_frame_stats *out)
{
    isocast_status st = lock_output(r, 0);
    if (st != ISOCAST_OK) return st;
    st = isocast__write_versioned(out, &r->stats, sizeof r->stats, offsetof(isocast_frame_stats, rays_cast),
                                  "frame stats");
    pthread_mutex_unlock(&r->lock);
    return st;
}

isocast_status isocast_renderer_get_thread_stats(isocast_renderer *r, uint32_t thread, isocast_thread_stats *out)
{
    isocast_thread_stats ts;
    isocast_status st = lock_output(r, 0);
    if (st != ISOCAST_OK) return st;
    if (thread >= r->stats.num_threads) {
        pthread_mutex_unlock(&r->lock);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "thread %u of %u", thread, r->stats.num_threads);
    }
    memset(&ts, 0, sizeof ts);
    ts.size = sizeof ts;
    ts.rays_cast = r->slots[thread].count.rays;
    ts.traversal_steps = r->slots[thread].count.steps;
    ts.cells_tested = r->slots[thread].count.cells;
    ts.hits = r->slots[thread].count.hits;
    ts.tasks = r->slots[thread].tasks;
    ts.blocks_projected = r->slots[thread].blocks_projected;
    ts.time_phase1_ms = r->slots[thread].phase1_ms;
    ts.time_phase2_ms = r->slots[thread].phase2_ms;
    st = isocast__write_versioned(out, &ts, sizeof ts, offsetof(isocast_thread_stats, rays_cast), "thread stats");
    pthread_mutex_unlock(&r->lock);
    return st;
}
