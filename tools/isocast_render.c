/* isocast_render.c - isocast-render, the command-line front end of libisocast:
 * load or generate a volume, build its index, render one or more frames and
 * write the image, the other channels and the statistics.
 * `isocast-render --help` lists the options.
 *
 * Shape: the options shared with isocast-viewer are in tool_options.c and
 * applied by tool_scene.c; this file adds the outputs and reports: run(),
 * write_outputs() (all or nothing, tool_outputs.c) and report_text() /
 * report_json().  Only the public API (isocast/isocast.h) is used.
 *
 * Exit status: 0 success (and --help), 1 a library call or an output failed,
 * 2 bad usage. */
#include "tool_options.h"
#include "tool_outputs.h"
#include "tool_png.h"
#include "tool_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "isocast-render"
#define failed tool_failed

/* ==== The program's own options ============================================ */
typedef struct render_options {
    const char *output, *depth_png, *depth_raw, *normal_raw, *position_raw, *surface_raw, *cell_raw, *mask_png;
    int repeat, json;
} render_options;

static render_options *ro(options *o) { return (render_options *)o->program; }

static int opt_output(options *o, const char *a)       { ro(o)->output = a; return 0; }
static int opt_depth_png(options *o, const char *a)    { ro(o)->depth_png = a; return 0; }
static int opt_depth_raw(options *o, const char *a)    { ro(o)->depth_raw = a; return 0; }
static int opt_normal_raw(options *o, const char *a)   { ro(o)->normal_raw = a; return 0; }
static int opt_position_raw(options *o, const char *a) { ro(o)->position_raw = a; return 0; }
static int opt_surface_raw(options *o, const char *a)  { ro(o)->surface_raw = a; return 0; }
static int opt_cell_raw(options *o, const char *a)     { ro(o)->cell_raw = a; return 0; }
static int opt_mask_png(options *o, const char *a)     { ro(o)->mask_png = a; return 0; }
static int opt_repeat(options *o, const char *a)  { return tool_parse_int("--repeat", a, 1, 100000, &ro(o)->repeat); }
static int opt_json(options *o, const char *a)    { (void)a; ro(o)->json = 1; return 0; }

static const option_def render_table[] = {
    {NULL, 0, NULL, NULL, NULL,
     "Output (each file is written beside its target and renamed only when all were written)"},
    {"output", 'o', "PNG", opt_output, NULL, "colour image (default isocast.png)"},
    {"depth-png", 0, "PNG", opt_depth_png, NULL, "depth as 16-bit grey: near bright, no hit 0"},
    {"depth-raw", 0, "PATH", opt_depth_raw, NULL, "depth: float32 per pixel, +inf where no hit"},
    {"normal-raw", 0, "PATH", opt_normal_raw, NULL, "unit world normal facing the eye: 3 float32, 0,0,0 no hit"},
    {"position-raw", 0, "PATH", opt_position_raw, NULL, "world position of the hit: 3 float32, 0,0,0 no hit"},
    {"surface-raw", 0, "PATH", opt_surface_raw, NULL, "int32: the --iso hit first (0 = the first given), -1 no hit"},
    {"cell-raw", 0, "PATH", opt_cell_raw, NULL, "uint32: hit cell x+cx*(y+cy*z), cx = dims x - 1; 4294967295 no hit"},
    {"mask-png", 0, "PNG", opt_mask_png, NULL, "8-bit grey: 255 where a surface was hit, 0 elsewhere"},
    {NULL, 0, NULL, NULL, NULL, "Report"},
    {"repeat", 0, "N", opt_repeat, NULL, "render N frames: median time, stats of the last"},
    {"json", 0, NULL, opt_json, NULL, "print timings, statistics and the frame plan as one JSON object"},
};

static const tool_program render_program = {
    PROG, "(--input PATH | --gen NAME | --raw PATH --dims X,Y,Z --type T | --nrrd PATH) [options]\n"
          "Renders the isosurfaces of a 3D scalar volume into image files.",
    1024, 1024, render_table, sizeof render_table / sizeof render_table[0],
    "Raw outputs (--*-raw) are headerless little-endian arrays, row 0 at the top, x fastest:\n"
    "W*H elements of 4 bytes (depth, surface, cell) or W*H*3 (normal, position: x,y,z per pixel).\n"
    "\nExamples:\n"
    "  " PROG " --gen ml --gen-size 128 -o ml.png\n"
    "  " PROG " --raw head.raw --dims 256,256,113 --type u16 --endian big --iso 1200\n"
    "  " PROG " --nrrd foot.nrrd --view 45,120,close --json --repeat 10\n"
    "  " PROG " --input mni152.nii.gz --iso 40 --view 70,20 --zoom 1.6\n"
    "  " PROG " --gen phantom --gen-size 128 --view 72,-110 --zoom 1.45 \\\n"
    "      --iso 500:#fab394:0.35 --iso 1500 --light 0.4,0.6,-0.7:shadows --headlight 0.3,0.3,0.3 \\\n"
    "      --clip 0.25,0.4,-0.88,44:capped --background 0.2,0.23,0.3:0,0,0 -o head.png\n"};

/* The outputs as (option, target) pairs, for the duplicate check and the reports. */
typedef struct output_name { const char *option; const char *path; } output_name;

static int output_names(const render_options *p, output_name out[8])
{
    const output_name all[8] = {{"--output", p->output}, {"--depth-png", p->depth_png},
                                {"--depth-raw", p->depth_raw}, {"--normal-raw", p->normal_raw},
                                {"--position-raw", p->position_raw}, {"--surface-raw", p->surface_raw},
                                {"--cell-raw", p->cell_raw}, {"--mask-png", p->mask_png}};
    int i, n = 0;
    for (i = 0; i < 8; i++)
        if (all[i].path) out[n++] = all[i];
    return n;
}

static int check_render_options(const render_options *p)
{
    output_name names[8];
    int n = output_names(p, names), i, j;
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++)
            if (strcmp(names[i].path, names[j].path) == 0)
                return tool_usage_error("%s: '%s' is also the target of %s", names[i].option, names[i].path,
                                        names[j].option);
    return 0;
}

/* ==== Running ============================================================ */
/* Everything run() produces, for the reports. */
typedef struct result {
    isocast_volume *volume;
    isocast_index *index;
    isocast_renderer *renderer;
    isocast_volume_info vinfo;
    isocast_index_info iinfo;
    isocast_frame_plan plan;                 /* of the frames rendered */
    isocast_frame_stats stats;               /* of the last frame */
    double load_ms, build_ms, iso;
    double *frame_ms;                        /* time_total_ms of every frame */
    double median_ms, min_ms, max_ms;
} result;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int32_t channel_mask(const render_options *p)
{
    int32_t c = ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR);
    /* only the channels written: the renderer skips the others */
    if (p->depth_png || p->depth_raw) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH);
    if (p->normal_raw) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL);
    if (p->position_raw) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION);
    if (p->surface_raw) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_SURFACE_ID);
    if (p->cell_raw) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL);
    if (p->mask_png) c |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK);
    return c;
}

/* A channel of the last frame, copied out; NULL after printing why. */
static void *read_channel(isocast_renderer *r, isocast_channel c, size_t pixels, const char *what)
{
    size_t size = pixels * isocast_channel_pixel_size(c);
    void *buf = malloc(size ? size : 1);
    if (!buf) {
        fprintf(stderr, PROG ": out of memory for %s\n", what);
        return NULL;
    }
    if (failed(isocast_renderer_read_channel(r, c, buf, size), what)) {
        free(buf);
        return NULL;
    }
    return buf;
}

/* 4-byte words (float32, int32, uint32) in little-endian order. */
static int write_le32(const char *path, const char *target, const void *data, size_t words)
{
    const uint16_t probe = 1;
    const int swap = *(const uint8_t *)&probe == 0;
    const uint8_t *src = (const uint8_t *)data;
    uint8_t chunk[4096];
    FILE *f = fopen(path, "wb");
    size_t i = 0;
    int bad = !f;
    while (!bad && i < words) {
        size_t n = words - i < sizeof chunk / 4 ? words - i : sizeof chunk / 4, k;
        memcpy(chunk, src + 4 * i, 4 * n);
        if (swap)
            for (k = 0; k < n; k++) {
                uint8_t *w = chunk + 4 * k, t0 = w[0], t1 = w[1];
                w[0] = w[3]; w[1] = w[2]; w[2] = t1; w[3] = t0;
            }
        bad = fwrite(chunk, 4, n, f) != n;
        i += n;
    }
    if (f && fclose(f) != 0) bad = 1;
    if (bad) fprintf(stderr, PROG ": cannot write %s\n", target);
    return bad;
}

static int write_raw(isocast_renderer *r, tool_outputs *set, const char *target, isocast_channel c,
                     size_t pixels, const char *what)
{
    const char *path;
    void *buf;
    int bad;
    if (!target) return 0;
    if (!(path = tool_outputs_add(set, target)) || !(buf = read_channel(r, c, pixels, what))) return 1;
    bad = write_le32(path, target, buf, pixels * isocast_channel_pixel_size(c) / 4);
    free(buf);
    return bad;
}

static int write_mask_png(isocast_renderer *r, tool_outputs *set, const char *target, uint32_t w, uint32_t h)
{
    const char *path;
    uint8_t *mask;
    size_t i;
    int bad;
    if (!(path = tool_outputs_add(set, target)) ||
        !(mask = (uint8_t *)read_channel(r, ISOCAST_CHANNEL_HIT_MASK, (size_t)w * h, "--mask-png")))
        return 1;
    for (i = 0; i < (size_t)w * h; i++) mask[i] = mask[i] ? 255 : 0;
    bad = tool_write_png(path, w, h, 1, mask);
    free(mask);
    return bad;
}

static int write_library_png(isocast_status (*write)(isocast_renderer *, const char *), isocast_renderer *r,
                             tool_outputs *set, const char *target)
{
    const char *path;
    if (!target) return 0;
    if (!(path = tool_outputs_add(set, target))) return 1;
    return failed(write(r, path), target);
}

/* Every output, all or nothing: on a failure the temporaries go, and no
 * target is touched. */
static int write_outputs(const render_options *p, isocast_renderer *r, uint32_t w, uint32_t h)
{
    tool_outputs set;
    size_t n = (size_t)w * h;
    int bad;
    memset(&set, 0, sizeof set);
    bad = write_library_png(isocast_renderer_write_png, r, &set, p->output) ||
          write_library_png(isocast_renderer_write_depth_png, r, &set, p->depth_png) ||
          write_raw(r, &set, p->depth_raw, ISOCAST_CHANNEL_DEPTH, n, "--depth-raw") ||
          write_raw(r, &set, p->normal_raw, ISOCAST_CHANNEL_NORMAL, n, "--normal-raw") ||
          write_raw(r, &set, p->position_raw, ISOCAST_CHANNEL_POSITION, n, "--position-raw") ||
          write_raw(r, &set, p->surface_raw, ISOCAST_CHANNEL_SURFACE_ID, n, "--surface-raw") ||
          write_raw(r, &set, p->cell_raw, ISOCAST_CHANNEL_CELL, n, "--cell-raw") ||
          (p->mask_png && write_mask_png(r, &set, p->mask_png, w, h));
    if (bad) {
        tool_outputs_abort(&set);
        return 1;
    }
    return tool_outputs_commit(&set);
}

static int run(const options *o, result *res)
{
    const render_options *p = (const render_options *)o->program;
    isocast_index_desc idesc = ISOCAST_INDEX_DESC_INIT;
    double t0, *sorted;
    int i;

    t0 = tool_now_ms();
    if (failed(tool_load_volume(o, &res->volume), o->path ? o->path : "--gen")) return 1;
    res->load_ms = tool_now_ms() - t0;
    res->vinfo.size = sizeof res->vinfo;
    if (failed(isocast_volume_get_info(res->volume, &res->vinfo), "volume info")) return 1;
    if (res->vinfo.flags & ISOCAST_VOLUME_ORIENTATION_DROPPED)
        fprintf(stderr, PROG ": note: %s is not axis-aligned: its rotation was dropped (samples in file "
                "order)\n", o->path);

    idesc.block_size = (uint32_t)o->block;
    idesc.num_threads = (uint32_t)o->threads;
    t0 = tool_now_ms();
    if (failed(isocast_index_build(&res->index, res->volume, &idesc), "index")) return 1;
    res->build_ms = tool_now_ms() - t0;
    res->iinfo.size = sizeof res->iinfo;
    if (failed(isocast_index_get_info(res->index, &res->iinfo), "index info")) return 1;

    res->plan.size = sizeof res->plan;
    if (failed(isocast_renderer_create(&res->renderer, res->index), "renderer") ||
        tool_setup_renderer(o, res->renderer, channel_mask(p)) ||
        failed(isocast_renderer_get_double(res->renderer, ISOCAST_PARAM_ISOVALUE, &res->iso), "isovalue") ||
        failed(isocast_renderer_get_plan(res->renderer, &res->plan), "frame plan"))
        return 1;

    res->frame_ms = (double *)malloc(2 * (size_t)p->repeat * sizeof(double));
    if (!res->frame_ms) {
        fprintf(stderr, PROG ": out of memory\n");
        return 1;
    }
    for (i = 0; i < p->repeat; i++) {
        res->stats.size = sizeof res->stats;
        if (failed(isocast_renderer_render_sync(res->renderer, NULL, NULL), "render") ||
            failed(isocast_renderer_get_stats(res->renderer, &res->stats), "stats"))
            return 1;
        res->frame_ms[i] = res->stats.time_total_ms;
    }
    sorted = res->frame_ms + p->repeat;      /* the second half of the buffer */
    memcpy(sorted, res->frame_ms, (size_t)p->repeat * sizeof *sorted);
    qsort(sorted, (size_t)p->repeat, sizeof *sorted, cmp_double);
    res->min_ms = sorted[0];
    res->max_ms = sorted[p->repeat - 1];
    res->median_ms = 0.5 * (sorted[(p->repeat - 1) / 2] + sorted[p->repeat / 2]);

    return write_outputs(p, res->renderer, res->stats.width, res->stats.height);
}

/* ==== Reports ============================================================ */
/* Every statistics field once: both reports walk these tables, so a field
 * appended to the library's struct is one line here.                        */
typedef struct stat_field { const char *name; size_t offset; char kind; } stat_field;
#define FS_U32(f) {#f, offsetof(isocast_frame_stats, f), 'w'}
#define FS_U64(f) {#f, offsetof(isocast_frame_stats, f), 'u'}
#define FS_MS(f)  {#f, offsetof(isocast_frame_stats, f), 'd'}
static const stat_field frame_fields[] = {
    FS_U64(frame_id), FS_U32(width), FS_U32(height), FS_U32(num_threads), FS_U32(render_mode),
    FS_U64(rays_cast), FS_U64(traversal_steps), FS_U64(cells_tested), FS_U64(hits), FS_U64(misses),
    FS_U64(bono_nodes_visited), FS_U64(blocks_projected), FS_U64(lists_empty), FS_U64(lists_partial),
    FS_U64(lists_full), FS_U64(miss_after_partial), FS_U64(miss_after_full), FS_U64(resumed),
    FS_MS(time_phase1_ms), FS_MS(time_schedule_ms), FS_MS(time_phase2_ms), FS_MS(time_total_ms), FS_U64(evaluations),
    FS_U32(hybrid_k), FS_U64(nodes_listed)};
#define TS_U64(f) {#f, offsetof(isocast_thread_stats, f), 'u'}
#define TS_MS(f)  {#f, offsetof(isocast_thread_stats, f), 'd'}
static const stat_field thread_fields[] = {
    TS_U64(rays_cast), TS_U64(traversal_steps), TS_U64(cells_tested), TS_U64(hits),
    TS_U64(blocks_projected), TS_U64(tasks), TS_MS(time_phase1_ms), TS_MS(time_phase2_ms)};
#define NUM_FIELDS(t) (sizeof t / sizeof t[0])

/* Prints one field's value; returns the characters written. */
static int print_field(const void *base, const stat_field *f)
{
    const char *p = (const char *)base + f->offset;
    uint32_t w;
    uint64_t u;
    double d;
    switch (f->kind) {
    case 'w': memcpy(&w, p, sizeof w); return printf("%u", (unsigned)w);
    case 'u': memcpy(&u, p, sizeof u); return printf("%llu", (unsigned long long)u);
    default:  memcpy(&d, p, sizeof d); return printf("%.3f", d);
    }
}

/* A JSON number, or null for NaN/Inf (JSON has neither). */
static void json_num(double v)
{
    if (isfinite(v)) printf("%.17g", v);
    else printf("null");
}

static void json_str(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') printf("\\%c", c);
        else if (c < 0x20) printf("\\u%04x", c);
        else putchar(c);
    }
    putchar('"');
}

static void json_members(const void *base, const stat_field *fields, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        printf("%s\"%s\": ", i ? ", " : "", fields[i].name);
        print_field(base, &fields[i]);
    }
}

static void json_fields(const void *base, const stat_field *fields, size_t n)
{
    printf("{");
    json_members(base, fields, n);
    printf("}");
}

static void input_name(const options *o, char *buf, size_t size)
{
    if (o->input == IN_GEN) snprintf(buf, size, "%s", name_of(gen_names, o->gen));
    else snprintf(buf, size, "%s", o->path);
}

#define FP_U32(f) {#f, offsetof(isocast_frame_plan, f), 'w'}
static const stat_field plan_fields[] = {
    FP_U32(num_isosurfaces), FP_U32(num_lights), FP_U32(num_shadow_lights), FP_U32(ao_samples),
    FP_U32(num_clip_planes), FP_U32(max_layers), FP_U32(secondary_rays_per_hit)};

/* The frame plan's stages, in bit order. */
static const name_value stage_names[] = {
    {"trace", ISOCAST_STAGE_TRACE}, {"multi_iso", ISOCAST_STAGE_MULTI_ISO}, {"layers", ISOCAST_STAGE_LAYERS},
    {"clip", ISOCAST_STAGE_CLIP}, {"cap", ISOCAST_STAGE_CAP}, {"normals", ISOCAST_STAGE_NORMALS},
    {"shade", ISOCAST_STAGE_SHADE}, {"lights", ISOCAST_STAGE_LIGHTS}, {"specular", ISOCAST_STAGE_SPECULAR},
    {"shadows", ISOCAST_STAGE_SHADOWS}, {"ao", ISOCAST_STAGE_AO}, {"fog", ISOCAST_STAGE_FOG},
    {"gradient", ISOCAST_STAGE_GRADIENT}, {NULL, 0}};

static const name_value light_names[] = {
    {"headlight", ISOCAST_LIGHT_HEADLIGHT}, {"directional", ISOCAST_LIGHT_DIRECTIONAL},
    {"point", ISOCAST_LIGHT_POINT}, {NULL, 0}};

static void json_vec(isocast_vec3f v)
{
    printf("[");
    json_num(v.x); printf(", "); json_num(v.y); printf(", "); json_num(v.z);
    printf("]");
}

static void json_plan(const isocast_frame_plan *plan)
{
    const name_value *s;
    int n = 0;
    printf(" \"plan\": {\"stages\": [");
    for (s = stage_names; s->name; s++)
        if (plan->stages & (uint32_t)s->value) printf("%s\"%s\"", n++ ? ", " : "", s->name);
    printf("], \"stage_bits\": %u, ", (unsigned)plan->stages);
    json_members(plan, plan_fields, NUM_FIELDS(plan_fields));
    printf("},\n");
}

/* The scene as the renderer holds it (getters), and the lists the options
 * gave it (the library has no getters for those). */
static int json_scene(const options *o, isocast_renderer *r)
{
    isocast_isosurface iso[TOOL_MAX_ISOS];
    isocast_light lights[TOOL_MAX_LIGHTS];
    static const struct { const char *name; isocast_param p; char kind; } params[] = {
        {"isovalue", ISOCAST_PARAM_ISOVALUE, 'd'}, {"surface_color", ISOCAST_PARAM_SURFACE_COLOR, 'v'},
        {"ambient", ISOCAST_PARAM_AMBIENT, 'd'}, {"specular", ISOCAST_PARAM_SPECULAR, 'd'},
        {"shininess", ISOCAST_PARAM_SHININESS, 'd'}, {"ao_samples", ISOCAST_PARAM_AO_SAMPLES, 'i'},
        {"ao_radius", ISOCAST_PARAM_AO_RADIUS, 'd'}, {"ao_seed", ISOCAST_PARAM_AO_SEED, 'i'},
        {"max_layers", ISOCAST_PARAM_MAX_LAYERS, 'i'}, {"clip_box", ISOCAST_PARAM_CLIP_BOX, 'i'},
        {"clip_box_min", ISOCAST_PARAM_CLIP_BOX_MIN, 'v'}, {"clip_box_max", ISOCAST_PARAM_CLIP_BOX_MAX, 'v'},
        {"clip_cap", ISOCAST_PARAM_CLIP_CAP, 'i'}, {"fog_start", ISOCAST_PARAM_FOG_START, 'd'},
        {"fog_end", ISOCAST_PARAM_FOG_END, 'd'}, {"fog_color", ISOCAST_PARAM_FOG_COLOR, 'v'},
        {"background", ISOCAST_PARAM_BACKGROUND_COLOR, 'v'},
        {"background_bottom", ISOCAST_PARAM_BACKGROUND_BOTTOM, 'v'},
        {"background_gradient", ISOCAST_PARAM_BACKGROUND_GRADIENT, 'i'}};
    size_t i;
    int n, j;
    printf(" \"scene\": {");
    for (i = 0; i < sizeof params / sizeof params[0]; i++) {
        int32_t iv;
        double dv;
        isocast_vec3f vv;
        printf("%s\"%s\": ", i ? ", " : "", params[i].name);
        if (params[i].kind == 'i') {
            if (failed(isocast_renderer_get_int(r, params[i].p, &iv), params[i].name)) return 1;
            printf("%d", (int)iv);
        } else if (params[i].kind == 'd') {
            if (failed(isocast_renderer_get_double(r, params[i].p, &dv), params[i].name)) return 1;
            json_num(dv);
        } else {
            if (failed(isocast_renderer_get_vec3(r, params[i].p, &vv), params[i].name)) return 1;
            json_vec(vv);
        }
    }
    printf(",\n  \"isosurfaces\": [");
    n = o->n_isos > 1 || (o->n_isos == 1 && o->isos[0].opacity < 1.0f) ? tool_scene_isosurfaces(o, r, iso) : 0;
    for (j = 0; j < n; j++) {
        printf("%s{\"value\": ", j ? ", " : "");
        json_num(iso[j].value);
        printf(", \"color\": ");
        json_vec(iso[j].color);
        printf(", \"opacity\": ");
        json_num(iso[j].opacity);
        printf("}");
    }
    printf("],\n  \"lights\": [");
    n = tool_scene_lights(o, lights);
    for (j = 0; j < n; j++) {
        printf("%s{\"type\": \"%s\", \"vector\": ", j ? ", " : "", name_of(light_names, (int)lights[j].type));
        json_vec(lights[j].vector);
        printf(", \"color\": ");
        json_vec(lights[j].color);
        printf(", \"shadows\": %u}", (unsigned)lights[j].cast_shadows);
    }
    printf("],\n  \"clip_planes\": [");
    for (j = 0; j < o->n_clips; j++) {
        printf("%s[", j ? ", " : "");
        for (n = 0; n < 4; n++) {
            printf("%s", n ? ", " : "");
            json_num(o->clips[j][n]);
        }
        printf("]");
    }
    printf("]},\n");
    return 0;
}

static int report_json(const options *o, const result *res)
{
    const render_options *p = (const render_options *)o->program;
    output_name outs[8];
    int n_outs = output_names(p, outs);
    const isocast_volume_info *v = &res->vinfo;
    const isocast_index_info *x = &res->iinfo;
    char name[1024];
    uint32_t t;
    int i;
    input_name(o, name, sizeof name);
    printf("{\"isocast_version\": ");
    json_str(isocast_version_string());
    printf(",\n \"input\": {\"kind\": \"%s\", \"name\": ",
           o->input == IN_GEN ? "generator" : o->input == IN_RAW ? "raw"
           : v->format == ISOCAST_FORMAT_NIFTI ? "nifti" : v->format == ISOCAST_FORMAT_METAIMAGE ? "metaimage"
           : "nrrd");
    json_str(name);
    printf(", \"flags\": %u", (unsigned)v->flags);
    printf("},\n \"volume\": {\"dims\": [%u, %u, %u], \"type\": \"%s\", \"spacing\": [",
           (unsigned)v->dims[0], (unsigned)v->dims[1], (unsigned)v->dims[2], name_of(type_names, (int)v->type));
    json_num(v->spacing.x); printf(", "); json_num(v->spacing.y); printf(", "); json_num(v->spacing.z);
    printf("], \"origin\": [");
    json_num(v->origin.x); printf(", "); json_num(v->origin.y); printf(", "); json_num(v->origin.z);
    printf("], \"value_min\": "); json_num(v->value_min);
    printf(", \"value_max\": "); json_num(v->value_max);
    printf(", \"suggested_isovalue\": "); json_num(v->suggested_isovalue);
    printf(", \"sample_bytes\": %llu, \"borrowed\": %u, \"nonfinite_count\": %u},\n",
           (unsigned long long)v->sample_bytes, (unsigned)v->borrowed, (unsigned)v->nonfinite_count);
    printf(" \"index\": {\"block_size\": %u, \"blocks\": [%u, %u, %u], \"num_blocks\": %llu, "
           "\"num_bono_nodes\": %llu, \"bono_depth\": %u, \"index_bytes\": %llu, \"sample_bytes\": %llu, "
           "\"build_ms\": %.3f},\n",
           (unsigned)x->block_size, (unsigned)x->blocks[0], (unsigned)x->blocks[1], (unsigned)x->blocks[2],
           (unsigned long long)x->num_blocks, (unsigned long long)x->num_bono_nodes, (unsigned)x->bono_depth,
           (unsigned long long)x->index_bytes, (unsigned long long)x->sample_bytes, x->build_ms);
    printf(" \"render\": {\"width\": %u, \"height\": %u, \"isovalue\": ", (unsigned)res->stats.width,
           (unsigned)res->stats.height);
    json_num(res->iso);
    printf(", \"mode\": \"%s\", \"threads\": %u, \"repeat\": %d},\n",
           name_of(mode_names, (int)res->stats.render_mode), (unsigned)res->stats.num_threads, p->repeat);
    printf(" \"times\": {\"load_ms\": %.3f, \"index_build_ms\": %.3f, \"frame_median_ms\": %.3f, "
           "\"frame_min_ms\": %.3f, \"frame_max_ms\": %.3f, \"frame_ms\": [",
           res->load_ms, res->build_ms, res->median_ms, res->min_ms, res->max_ms);
    for (i = 0; i < p->repeat; i++) printf("%s%.3f", i ? ", " : "", res->frame_ms[i]);
    printf("]},\n");
    json_plan(&res->plan);
    if (json_scene(o, res->renderer)) return 1;
    printf(" \"stats\": ");
    json_fields(&res->stats, frame_fields, NUM_FIELDS(frame_fields));
    printf(",\n \"threads\": [");
    for (t = 0; t < res->stats.num_threads; t++) {
        isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
        if (failed(isocast_renderer_get_thread_stats(res->renderer, t, &ts), "thread stats")) return 1;
        printf("%s\n  ", t ? "," : "");
        json_fields(&ts, thread_fields, NUM_FIELDS(thread_fields));
    }
    printf("],\n \"outputs\": {");
    for (i = 0; i < n_outs; i++) {
        /* "--depth-raw" -> "depth_raw"; -o is "color" */
        char key[32];
        size_t k;
        snprintf(key, sizeof key, "%s", strcmp(outs[i].option, "--output") == 0 ? "color" : outs[i].option + 2);
        for (k = 0; key[k]; k++)
            if (key[k] == '-') key[k] = '_';
        printf("%s\"%s\": ", i ? ", " : "", key);
        json_str(outs[i].path);
    }
    printf("}}\n");
    return 0;
}

/* name=value pairs after a label, wrapped at about 100 columns. */
static void text_fields(const char *label, const void *base, const stat_field *fields, size_t n)
{
    size_t i;
    int col = printf("%-8s", label);
    for (i = 0; i < n; i++) {
        if (col > 8 && col + (int)strlen(fields[i].name) + 12 > 100) {
            printf("\n");
            col = printf("%-8s", "");
        }
        col += printf(" %s=", fields[i].name);
        col += print_field(base, &fields[i]);
    }
    printf("\n");
}

static int report_text(const options *o, const result *res)
{
    const render_options *p = (const render_options *)o->program;
    const name_value *s;
    output_name outs[8];
    int n_outs = output_names(p, outs), i;
    const isocast_volume_info *v = &res->vinfo;
    const isocast_index_info *x = &res->iinfo;
    char name[1024];
    uint32_t t;
    input_name(o, name, sizeof name);
    printf("volume   %s: %ux%ux%u %s, spacing %g,%g,%g, values %g..%g, %s in %.1f ms\n", name,
           (unsigned)v->dims[0], (unsigned)v->dims[1], (unsigned)v->dims[2], name_of(type_names, (int)v->type),
           v->spacing.x, v->spacing.y, v->spacing.z, v->value_min, v->value_max,
           o->input == IN_GEN ? "generated" : "loaded", res->load_ms);
    printf("index    block %u, %ux%ux%u = %llu blocks, %llu BONO nodes (depth %u), "
           "%.2f MiB index + %.2f MiB samples, built in %.1f ms\n",
           (unsigned)x->block_size, (unsigned)x->blocks[0], (unsigned)x->blocks[1], (unsigned)x->blocks[2],
           (unsigned long long)x->num_blocks, (unsigned long long)x->num_bono_nodes, (unsigned)x->bono_depth,
           (double)x->index_bytes / 1048576.0, (double)x->sample_bytes / 1048576.0, res->build_ms);
    printf("frame    %ux%u, %s, %u threads, iso %g: %.2f ms", (unsigned)res->stats.width,
           (unsigned)res->stats.height, name_of(mode_names, (int)res->stats.render_mode),
           (unsigned)res->stats.num_threads, res->iso, res->median_ms);
    if (p->repeat > 1)
        printf(" (median of %d, min %.2f, max %.2f)", p->repeat, res->min_ms, res->max_ms);
    printf("\nplan    ");
    for (s = stage_names; s->name; s++)
        if (res->plan.stages & (uint32_t)s->value) printf(" %s", s->name);
    printf("\n");
    text_fields("", &res->plan, plan_fields, NUM_FIELDS(plan_fields));
    text_fields("stats", &res->stats, frame_fields, NUM_FIELDS(frame_fields));
    for (t = 0; t < res->stats.num_threads; t++) {
        isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
        char label[32];
        if (failed(isocast_renderer_get_thread_stats(res->renderer, t, &ts), "thread stats")) return 1;
        snprintf(label, sizeof label, "thread%u", (unsigned)t);
        text_fields(label, &ts, thread_fields, NUM_FIELDS(thread_fields));
    }
    printf("wrote   ");
    for (i = 0; i < n_outs; i++) printf(" %s%s", outs[i].path, i + 1 < n_outs ? "," : "");
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    render_options p;
    options o;
    result res;
    int rc;
    memset(&p, 0, sizeof p);
    p.output = "isocast.png";
    p.repeat = 1;
    o.program = &p;
    rc = tool_parse_args(&render_program, argc, argv, &o);
    if (rc != 0) return rc > 0 ? 0 : EXIT_USAGE;
    if (tool_check_options(&o) != 0 || check_render_options(&p) != 0) return EXIT_USAGE;

    memset(&res, 0, sizeof res);
    rc = run(&o, &res);
    if (rc == 0) rc = p.json ? report_json(&o, &res) : report_text(&o, &res);

    /* Children retain their parents: any release order is safe. */
    isocast_renderer_release(res.renderer);
    isocast_index_release(res.index);
    isocast_volume_release(res.volume);
    free(res.frame_ms);
    return rc ? 1 : 0;
}
