/*
 * render_internal.h - the renderer's stages, one file each, along a frame's path:
 *
 *   renderer.c  the handle: lock, coordinator thread, staged settings, frame ids,
 *               callbacks; the only file that locks
 *   settings.c  every parameter's default, validation and storage (no locks)
 *   plan.c      settings -> the frame plan: stages, camera, shading, tiles
 *   frame.c     one frame: pool, slots, framebuffer, lists, schedule, statistics
 *   cast.c      Phase II per tile and pixel: primary rays, caps, layers, channels
 *   shade.c     one hit -> colour (normals, diffuse, background, fog, 8 bits)
 *
 * Each stage takes plain structs, never the handle.  Never installed.
 */
#ifndef ISOCAST_RENDER_INTERNAL_H
#define ISOCAST_RENDER_INTERNAL_H

#include "isocast_internal.h"

#define ISOCAST__MAX_THREADS 256
#define ISOCAST__MAX_IMAGE 16384
#define ISOCAST__MAX_LIST_BYTES (1ull << 32)   /* the hybrid packet lists of one frame */

/* ---- framebuffer.c ------------------------------------------------------------------------ */
typedef struct isocast__framebuffer {
    uint32_t  width, height;
    int       channels;           /* bitmask of ISOCAST_CHANNEL_BIT(...) held */
    uint8_t  *rgba;
    float    *depth;
    float    *normal;
    uint32_t *cell;
    float    *position;
    double   *position64;
    int32_t  *surface;
    uint8_t  *mask;
} isocast__framebuffer;

#define ISOCAST__ALL_CHANNELS (ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | \
    ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL) | \
    ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION) | \
    ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_SURFACE_ID) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK) | \
    ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION64))

isocast_status isocast__fb_resize(isocast__framebuffer *fb, uint32_t w, uint32_t h, int channels);
void isocast__fb_free(isocast__framebuffer *fb);
/* Writes a miss into pixel i of every channel held. */
void isocast__fb_clear_pixel(const isocast__framebuffer *fb, size_t i, const uint8_t background[4]);
/* The pixels of a channel, NULL if it is not held. */
const void *isocast__fb_channel(const isocast__framebuffer *fb, isocast_channel channel);
/* Depth as a 16-bit grey PNG: near..far hits 65535..1, no hit 0. */
isocast_status isocast__fb_write_depth_png(const isocast__framebuffer *fb, const char *path);

/* ---- schedule.c: Z-ordered tiles and the paper's W/2, W/4, ... groups ---------------- */
typedef struct isocast__schedule {
    uint32_t  tiles_x, tiles_y, n, curve;
    uint32_t *order;              /* tile indices along the curve */
    uint32_t *weight;             /* per tile index */
    uint32_t *group_end;          /* group g covers order[group_end[g-1] .. group_end[g]) */
    uint32_t  ngroups;
} isocast__schedule;

isocast_status isocast__schedule_tiles(isocast__schedule *s, uint32_t tiles_x, uint32_t tiles_y, uint32_t curve);
/* Weighs every tile by its non-empty packet lists (tiles of `tile` pixels)
 * and counts the lists: counts[0] empty, [1] partial, [2] full. */
void isocast__schedule_weigh(isocast__schedule *s, const isocast__lists *l, uint32_t tile, uint64_t counts[3]);
isocast_status isocast__schedule_groups(isocast__schedule *s, uint32_t p);
void isocast__schedule_free(isocast__schedule *s);

/* ---- settings.c: what the caller staged ----------------------------------------- */
typedef struct isocast__settings {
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
} isocast__settings;

/* The defaults of a renderer on index x, with the paper's Far view (60, 30). */
void isocast__settings_init(isocast__settings *s, const isocast_index *x);
isocast_status isocast__settings_set_int(isocast__settings *s, isocast_param p, int32_t value);
isocast_status isocast__settings_set_double(isocast__settings *s, isocast_param p, double value);
isocast_status isocast__settings_set_vec3(isocast__settings *s, isocast_param p, const double v[3]);
isocast_status isocast__settings_get_int(const isocast__settings *s, isocast_param p, int32_t *out);
isocast_status isocast__settings_get_double(const isocast__settings *s, isocast_param p, double *out);
isocast_status isocast__settings_get_vec3(const isocast__settings *s, isocast_param p, double out[3]);
isocast_status isocast__settings_set_orbit(isocast__settings *s, const isocast_volume *v, double phi_deg,
                                           double theta_deg, double zoom);
/* The scene setters validate everything before they change anything. */
isocast_status isocast__settings_set_lights(isocast__settings *s, const isocast_light *lights, uint32_t count,
                                            size_t element_size);
isocast_status isocast__settings_set_isosurfaces(isocast__settings *s, const isocast_isosurface *surfaces,
                                                 uint32_t count, size_t element_size);
isocast_status isocast__settings_set_clip_planes(isocast__settings *s, const float *planes, uint32_t count);

/* ---- plan.c: the frame plan, chosen once per frame ------------------------------- */
typedef struct isocast__stages {
    uint32_t mask;         /* isocast_stage bits */
    int base;              /* one surface, one headlight, nothing else: the short path */
    int multi, layers, cap, shade, normals, fog, gradient;
    int secondary;         /* shadow and AO rays per shaded hit */
} isocast__stages;

/* What shading needs besides the effects: one struct for the whole frame. */
typedef struct isocast__shading {
    int      normal_method;
    double   surface[3], ambient;
    double   background[3], bg_bottom[3];    /* top and bottom of the gradient */
    uint8_t  background8[4];                 /* the plain background, alpha 0 */
    int      gradient, fog;
    double   fog_start, fog_end, fog_color[3];
    uint32_t height;                         /* rows of the gradient */
} isocast__shading;

typedef struct isocast__plan {
    isocast__stages  st;
    int              mode, schedule, max_layers, channels;
    uint32_t         width, height, threads;
    isocast__camera  cam;
    isocast__trace_ctx trace;      /* the template of every thread's context (count unset) */
    isocast__effects fx;
    isocast__shading shade;
    uint32_t         tile, tiles_x, tiles_y, tiles_total;
    uint32_t         packet, k, curve;
    int              half_blocks;  /* adaptive: list half-size blocks */
    int              small_nodes;  /* adaptive: list nodes that fit in 2x2 packets */
    double           layer_gap;    /* world distance that separates two layers */
} isocast__plan;

/* The stages the settings ask for (no camera needed: get_plan uses it too). */
void isocast__plan_stages(const isocast__settings *s, isocast__stages *out);
/* The public description of the plan of s. */
void isocast__plan_describe(const isocast__settings *s, isocast_frame_plan *out);
/* The whole plan of a frame; fails (INVALID_ARGUMENT) on a degenerate camera. */
isocast_status isocast__plan_frame(isocast__plan *p, const isocast__settings *s, const isocast_index *x);

/* ---- frame.c: one frame on the pool ---------------------------------------------- */
/* A listed entry decoded once per packet, for the packet's rays (cast.c). */
typedef struct isocast__listed {
    double   lo[3], hi[3];      /* its box in cells (integers), for the slab test */
    uint32_t org[3];            /* its origin in cells */
    uint64_t id;                /* the block (or the node) */
    int      sub;               /* 0: the whole block, 1 + oct: its half-size child,
                                   ISOCAST__SUB_NODE: the BONO node id */
} isocast__listed;

typedef struct isocast__slot {
    isocast__counters count;
    isocast__hybrid_counters hybrid;
    uint64_t tasks, nodes_visited, blocks_projected, nodes_listed;
    double   phase1_ms, phase2_ms;
    char     pad[64];               /* keep the slots of two threads off one cache line */
} isocast__slot;

/* Called on worker 0 between its tasks: the renderer emits progress. */
typedef void (*isocast__progress_fn)(void *ctx);

typedef struct isocast__frame {
    const isocast_index *index;
    isocast__plan        plan;         /* set before isocast__frame_run */
    const int           *cancel;       /* atomic flag: non-zero stops the frame */
    isocast__progress_fn progress;
    void                *progress_ctx;
    /* kept from frame to frame */
    isocast__pool       *pool;
    isocast__slot       *slots;
    uint32_t             num_slots;
    isocast__framebuffer fb;
    isocast__lists       lists;
    isocast__schedule    sched;
    isocast__listed     *listed;       /* per thread: k decoded entries */
    size_t               listed_capacity;
    /* this frame */
    uint32_t             next_tile, tiles_done, next_group;   /* atomic */
    uint32_t             last_progress;
    isocast_frame_stats  stats;
} isocast__frame;

/* Runs the frame: Phase I, the schedule and Phase II (hybrid) or the tiles
 * (standard), then the statistics.  Returns OK, CANCELLED or the failure. */
isocast_status isocast__frame_run(isocast__frame *f);
/* Tiles finished so far (any thread). */
uint32_t isocast__frame_tiles_done(const isocast__frame *f);
/* Worker 0: reports progress about every 1/32 of the tiles; `force` once at the end. */
void isocast__frame_progress(isocast__frame *f, int force);
void isocast__frame_thread_stats(const isocast__frame *f, uint32_t thread, isocast_thread_stats *out);
void isocast__frame_free(isocast__frame *f);

/* ---- cast.c: Phase II per tile ---------------------------------------------------- */
/* Every pixel of `tile` (row-major tile index): its primary ray, cut face,
 * translucent layers, shading and channels.  `listed` holds k entries of
 * scratch for the thread (hybrid mode). */
void isocast__cast_tile(const isocast__frame *f, isocast__trace_ctx *ctx, isocast__slot *slot,
                        isocast__listed *listed, uint32_t tile);

/* ---- shade.c: one hit -> colour ----------------------------------------------------- */
/* The one 8-bit quantiser: clamp to [0, 1], round to nearest. */
static inline uint8_t isocast__to8(double c)
{
    return (uint8_t)((c <= 0.0 ? 0.0 : (c >= 1.0 ? 1.0 : c)) * 255.0 + 0.5);
}
void isocast__shading_init(isocast__shading *sh, const isocast__settings *s, int gradient, int fog);
/* Facing normal of a hit: the clip plane's own for a cut face. */
void isocast__surface_normal(const isocast_index *x, const isocast__shading *sh, const isocast__effects *fx,
                             const isocast__hit *hit, const double dir[3], float n[3]);
/* The base frame's colour: the surface colour under the diffuse headlight. */
void isocast__shade_diffuse(const isocast__shading *sh, const float n[3], const double dir[3], uint8_t rgba[4]);
/* The background of row py: the plain colour, or the opaque gradient. */
void isocast__shade_background(const isocast__shading *sh, uint32_t py, uint8_t rgba[4]);
/* Composited linear colour acc with coverage acc_a over the background of
 * row py, fogged by the first hit's distance t. */
void isocast__shade_finish(const isocast__shading *sh, const double acc[3], double acc_a, double t, uint32_t py,
                           uint8_t rgba[4]);

#endif /* ISOCAST_RENDER_INTERNAL_H */
