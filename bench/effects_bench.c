/* effects_bench.c - isocast-bench-effects: what each effect of the scene API
 * costs on top of the base frame (one isovalue, diffuse headlight), alone and
 * in typical combinations, on two datasets: a CT-like head phantom
 * (ISOCAST_GEN_HEAD_PHANTOM, uint16; skin 500, bone 1500) and the turbulent mixing
 * layer (ISOCAST_GEN_TURBULENCE, default isovalue).
 *
 * Every scene has its own renderer on the dataset's one index, so no setting
 * leaks from one scene into the next.  The scenes are timed in interleaved
 * rounds (one frame of every scene per round, the first round a warm-up),
 * so a change in the machine's load hits every scene alike; each time is the
 * median of --repeat rounds of time_total_ms (render() to the DONE event).
 * The ratio is scene / base on the same dataset.  Each scene's frame plan
 * (isocast_renderer_get_plan) is printed with it.
 *
 * The report goes to stdout as markdown (and to --markdown FILE), every
 * number to --json FILE; progress goes to stderr.  Only the public API
 * (isocast/isocast.h) is used.
 *
 * Exit status: 0 success (and --help), 1 a library call or an output failed,
 * 2 bad usage. */
#include <isocast/isocast.h>

#include "benchutil.h"


#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define PROG "isocast-bench-effects"
#define EXIT_USAGE 2
#define MAX_REPEAT 100

const char bench_prog[] = PROG;

/* Targets of the issue ("effects on demand"). */
#define TARGET_SHADOW 1.6   /* one shadow-casting light, x base */
#define TARGET_DEPTH  0.8   /* depth-only frame, x base         */

/* ==== Scenes ================================================================== */
enum {
    SC_BASE, SC_DEPTH, SC_MASK, SC_SPECULAR, SC_LIGHTS2, SC_SHADOW, SC_SHADOW_SPEC, SC_TRANSLUCENT,
    SC_TRANSLUCENT_SHADOW, SC_CLIP, SC_FOG, SC_AO8, SC_AO32, SC_ALL, NUM_SCENES
};

typedef struct scene_def {
    const char *name;     /* short name (--scenes, JSON) */
    const char *title;    /* table row */
} scene_def;

static const scene_def scene_defs[NUM_SCENES] = {
    {"base", "base (1 isovalue, diffuse headlight)"},
    {"depth", "depth only"},
    {"mask", "hit mask only"},
    {"specular", "specular"},
    {"lights2", "2 lights"},
    {"shadow", "1 shadow light"},
    {"shadow-specular", "shadows + specular"},
    {"translucent", "2 translucent isovalues"},
    {"translucent-shadow", "2 translucent isovalues + shadows"},
    {"clip", "clip plane (capped)"},
    {"fog", "fog"},
    {"ao8", "AO 8"},
    {"ao32", "AO 32"},
    {"all", "everything"},
};

/* ==== Options ================================================================= */
enum { DS_CT = 1, DS_TURB = 2 };

typedef struct options {
    int datasets;              /* DS_ bits */
    int size, image, threads, repeat, mode;
    unsigned long long seed;
    int scenes[NUM_SCENES];    /* 1 = run */
    const char *markdown, *json;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [options]\n"
        "Cost of each effect of the scene API against the base frame, on a CT-like phantom\n"
        "and the turbulent mixing layer.\n\n"
        "  --datasets LIST     ct,turbulence or one of them (default both)\n"
        "  --size N            samples per axis of both volumes (default 256)\n"
        "  --seed S            turbulence and phantom noise seed (default 0)\n"
        "  --image N           square image edge in pixels (default 1024)\n"
        "  --threads N         render threads, 0 = all CPUs (default 2)\n"
        "  --mode MODE         hybrid|standard (default hybrid)\n"
        "  --repeat N          timed rounds, median after one warm-up round (default 5)\n"
        "  --scenes LIST       comma-separated subset (base is always run); names:\n"
        "                      base depth mask specular lights2 shadow shadow-specular translucent\n"
        "                      translucent-shadow clip fog ao8 ao32 all\n"
        "  --markdown FILE     write the report (markdown tables) to FILE too\n"
        "  --json FILE         write every number as JSON\n"
        "  -h, --help          this text\n");
}

/* Calls fn for each comma-separated word of list; stops at the first failure. */
static int each_word(const char *opt, const char *list, int (*fn)(const char *word, void *ctx), void *ctx)
{
    char buf[512], *w, *save = NULL;
    if (strlen(list) >= sizeof buf) return bench_usage_error("%s: list too long", opt);
    strcpy(buf, list);
    for (w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save))
        if (fn(w, ctx)) return -1;
    return 0;
}

static int add_dataset(const char *w, void *ctx)
{
    int *ds = (int *)ctx;
    if (!strcmp(w, "ct")) *ds |= DS_CT;
    else if (!strcmp(w, "turbulence")) *ds |= DS_TURB;
    else return bench_usage_error("--datasets: unknown dataset '%s' (ct|turbulence)", w);
    return 0;
}

static int add_scene(const char *w, void *ctx)
{
    int *sc = (int *)ctx, i;
    for (i = 0; i < NUM_SCENES; i++)
        if (!strcmp(w, scene_defs[i].name)) { sc[i] = 1; return 0; }
    return bench_usage_error("--scenes: unknown scene '%s'", w);
}

/* Returns 0, 1 for --help, or -1 for a usage error. */
static int parse_options(int argc, char **argv, options *o)
{
    static const char *const known[] = {"--datasets", "--size", "--seed", "--image", "--threads", "--mode",
                                        "--repeat", "--scenes", "--markdown", "--json", NULL};
    int i, have_scenes = 0;
    memset(o, 0, sizeof *o);
    o->size = 256;
    o->image = 1024;
    o->threads = 2;
    o->repeat = 5;
    o->mode = ISOCAST_MODE_HYBRID;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i], *val, *eq;
        const char *const *kn;
        char name[32];
        size_t len;
        if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) return 1;
        if (strncmp(arg, "--", 2) != 0) return bench_usage_error("unexpected argument '%s'", arg);
        eq = strchr(arg, '=');
        len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof name) return bench_usage_error("unknown option '%s'", arg);
        memcpy(name, arg, len);
        name[len] = '\0';
        for (kn = known; *kn && strcmp(*kn, name) != 0; kn++) {}
        if (!*kn) return bench_usage_error("unknown option '%s'", name);
        if (eq) val = eq + 1;
        else if (i + 1 < argc) val = argv[++i];
        else return bench_usage_error("%s needs a value", name);
        if (!strcmp(name, "--datasets")) {
            o->datasets = 0;
            if (each_word(name, val, add_dataset, &o->datasets)) return -1;
        } else if (!strcmp(name, "--size")) {
            if (bench_parse_int(name, val, 8, 1024, &o->size)) return -1;
        } else if (!strcmp(name, "--seed")) {
            char *end;
            o->seed = strtoull(val, &end, 10);
            if (end == val || *end || *val == '-') return bench_usage_error("--seed: '%s' is not an unsigned integer", val);
        } else if (!strcmp(name, "--image")) {
            if (bench_parse_int(name, val, 8, 16384, &o->image)) return -1;
        } else if (!strcmp(name, "--threads")) {
            if (bench_parse_int(name, val, 0, 256, &o->threads)) return -1;
        } else if (!strcmp(name, "--mode")) {
            if (!strcmp(val, "hybrid")) o->mode = ISOCAST_MODE_HYBRID;
            else if (!strcmp(val, "standard")) o->mode = ISOCAST_MODE_STANDARD;
            else return bench_usage_error("--mode: hybrid or standard");
        } else if (!strcmp(name, "--repeat")) {
            if (bench_parse_int(name, val, 1, MAX_REPEAT, &o->repeat)) return -1;
        } else if (!strcmp(name, "--scenes")) {
            have_scenes = 1;
            if (each_word(name, val, add_scene, o->scenes)) return -1;
        } else if (!strcmp(name, "--markdown")) {
            o->markdown = val;
        } else if (!strcmp(name, "--json")) {
            o->json = val;
        }
    }
    if (!o->datasets) o->datasets = DS_CT | DS_TURB;
    for (i = 0; i < NUM_SCENES; i++)
        if (!have_scenes) o->scenes[i] = 1;
    o->scenes[SC_BASE] = 1;
    return 0;
}

/* ==== Library calls =========================================================== */

static isocast_vec3f v3(float x, float y, float z)
{
    isocast_vec3f v;
    v.x = x; v.y = y; v.z = z;
    return v;
}

static isocast_vec3f unit(float x, float y, float z)
{
    float n = sqrtf(x * x + y * y + z * z);
    return v3(x / n, y / n, z / n);
}

/* ==== Datasets ================================================================ */
typedef struct dataset {
    const char *name, *title;
    isocast_volume *vol;
    isocast_index *idx;
    isocast_volume_info vi;
    isocast_index_info xi;
    double gen_ms;
    double iso;                      /* the base isovalue */
    double iso_outer, iso_inner;     /* the two isovalues: outer translucent over inner opaque */
    float phi, theta, zoom;          /* the view (isocast_renderer_set_orbit) */
} dataset;

static void load_dataset(dataset *d, int which, const options *o)
{
    double t0 = bench_now_ms();
    memset(d, 0, sizeof *d);
    d->vi.size = sizeof d->vi;
    d->xi.size = sizeof d->xi;
    if (which == DS_CT) {
        d->name = "ct";
        d->title = "CT-like head phantom (uint16)";
        fprintf(stderr, PROG ": building the head phantom %d^3 ...\n", o->size);
        {
            isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
            gd.generator = ISOCAST_GEN_HEAD_PHANTOM;
            gd.dims[0] = gd.dims[1] = gd.dims[2] = (uint32_t)o->size;
            gd.seed = o->seed;
            bench_check(isocast_volume_generate(&d->vol, &gd), "isocast_volume_generate");
        }
        d->iso = d->iso_outer = 500.0;       /* skin */
        d->iso_inner = 1500.0;               /* bone */
        d->phi = 72.0f; d->theta = -110.0f; d->zoom = 1.3f;
    } else {
        isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
        d->name = "turbulence";
        d->title = "turbulent mixing layer (uint8)";
        fprintf(stderr, PROG ": generating turbulence %d^3 ...\n", o->size);
        gd.generator = ISOCAST_GEN_TURBULENCE;
        gd.dims[0] = gd.dims[1] = gd.dims[2] = (uint32_t)o->size;
        gd.seed = o->seed;
        bench_check(isocast_volume_generate(&d->vol, &gd), "isocast_volume_generate");
        d->phi = 60.0f; d->theta = 30.0f; d->zoom = 1.0f;
    }
    d->gen_ms = bench_now_ms() - t0;
    bench_check(isocast_volume_get_info(d->vol, &d->vi), "isocast_volume_get_info");
    if (which == DS_TURB) {
        /* default isovalue; two isovalues a quarter of the range either side of it */
        d->iso = d->vi.suggested_isovalue;
        d->iso_outer = d->iso - 0.2 * (d->vi.value_max - d->vi.value_min);
        d->iso_inner = d->iso + 0.2 * (d->vi.value_max - d->vi.value_min);
    }
    bench_check(isocast_index_build(&d->idx, d->vol, NULL), "isocast_index_build");
    bench_check(isocast_index_get_info(d->idx, &d->xi), "isocast_index_get_info");
}

/* ==== Scene setup ============================================================== */
/* The light the shadow scenes use: from above, in front of and beside the view. */
static isocast_light key_light(int shadows)
{
    isocast_light l;
    memset(&l, 0, sizeof l);
    l.type = ISOCAST_LIGHT_DIRECTIONAL;
    l.vector = unit(0.45f, 0.55f, -0.70f);
    l.color = v3(1.0f, 1.0f, 1.0f);
    l.cast_shadows = (uint32_t)shadows;
    return l;
}

static isocast_light headlight(float intensity)
{
    isocast_light l;
    memset(&l, 0, sizeof l);
    l.type = ISOCAST_LIGHT_HEADLIGHT;
    l.color = v3(intensity, intensity, intensity);
    return l;
}

static void set_translucent(isocast_renderer *r, const dataset *d)
{
    isocast_isosurface s[2];
    memset(s, 0, sizeof s);
    s[0].value = d->iso_outer;
    s[0].color = v3(0.95f, 0.72f, 0.60f);
    s[0].opacity = 0.35f;
    s[1].value = d->iso_inner;
    s[1].color = v3(0.95f, 0.93f, 0.86f);
    s[1].opacity = 1.0f;
    bench_check(isocast_renderer_set_isosurfaces(r, s, 2, sizeof s[0]), "isocast_renderer_set_isosurfaces");
}

/* A plane through the volume's centre, tilted toward the camera, keeping the
 * far side: rays entering through it inside the solid see the capped cut. */
static void set_clip(isocast_renderer *r, const dataset *d)
{
    isocast_vec3f n = unit(0.6f, 0.3f, -0.74f);
    float c[3], plane[4];
    c[0] = d->vi.origin.x + 0.5f * (float)(d->vi.dims[0] - 1) * d->vi.spacing.x;
    c[1] = d->vi.origin.y + 0.5f * (float)(d->vi.dims[1] - 1) * d->vi.spacing.y;
    c[2] = d->vi.origin.z + 0.5f * (float)(d->vi.dims[2] - 1) * d->vi.spacing.z;
    plane[0] = n.x; plane[1] = n.y; plane[2] = n.z;
    plane[3] = -(n.x * c[0] + n.y * c[1] + n.z * c[2]);
    /* the phantom: 15% of the volume higher, through the top of the skull */
    if (!strcmp(d->name, "ct")) plane[3] += 0.15f * (float)d->vi.dims[2] * d->vi.spacing.z;
    bench_check(isocast_renderer_set_clip_planes(r, plane, 1), "isocast_renderer_set_clip_planes");
}

/* Depth cueing over the volume's depth as seen from the eye. */
static void set_fog(isocast_renderer *r, const dataset *d)
{
    isocast_vec3f eye, target;
    double dist, rad = 0.0;
    int a;
    bench_check(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_EYE, &eye), "get CAMERA_EYE");
    bench_check(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, &target), "get CAMERA_TARGET");
    dist = sqrt((double)(eye.x - target.x) * (eye.x - target.x) + (double)(eye.y - target.y) * (eye.y - target.y) +
                (double)(eye.z - target.z) * (eye.z - target.z));
    for (a = 0; a < 3; a++) {
        double sp = a == 0 ? d->vi.spacing.x : a == 1 ? d->vi.spacing.y : d->vi.spacing.z;
        double e = 0.5 * (double)(d->vi.dims[a] - 1) * sp;
        rad += e * e;
    }
    rad = sqrt(rad);
    bench_check(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_START, (float)(dist - rad)), "set FOG_START");
    bench_check(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_END, (float)(dist + rad)), "set FOG_END");
    bench_check(isocast_renderer_set_vec3(r, ISOCAST_PARAM_FOG_COLOR, v3(0.55f, 0.6f, 0.7f)), "set FOG_COLOR");
}

static void set_lights(isocast_renderer *r, const isocast_light *l, uint32_t n)
{
    bench_check(isocast_renderer_set_lights(r, l, n, sizeof *l), "isocast_renderer_set_lights");
}

/* One renderer with the settings of scene sc (everything else at its default). */
static isocast_renderer *make_scene(const dataset *d, int sc, const options *o)
{
    isocast_renderer *r = NULL;
    isocast_light l[2];
    bench_check(isocast_renderer_create(&r, d->idx), "isocast_renderer_create");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o->image), "set IMAGE_WIDTH");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o->image), "set IMAGE_HEIGHT");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o->threads), "set NUM_THREADS");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, o->mode), "set RENDER_MODE");
    bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, d->iso), "set ISOVALUE");
    bench_check(isocast_renderer_set_orbit(r, d->phi, d->theta, d->zoom), "isocast_renderer_set_orbit");
    switch (sc) {
    case SC_BASE:
        break;
    case SC_DEPTH:
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH)),
              "set CHANNELS");
        break;
    case SC_MASK:
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK)),
              "set CHANNELS");
        break;
    case SC_SPECULAR:
        bench_check(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.5f), "set SPECULAR");
        break;
    case SC_LIGHTS2:
        l[0] = headlight(0.6f);
        l[1] = key_light(0);
        set_lights(r, l, 2);
        break;
    case SC_SHADOW:
        l[0] = key_light(1);
        set_lights(r, l, 1);
        break;
    case SC_SHADOW_SPEC:
        l[0] = key_light(1);
        set_lights(r, l, 1);
        bench_check(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.5f), "set SPECULAR");
        break;
    case SC_TRANSLUCENT:
        set_translucent(r, d);
        break;
    case SC_TRANSLUCENT_SHADOW:
        set_translucent(r, d);
        l[0] = key_light(1);
        set_lights(r, l, 1);
        break;
    case SC_CLIP:
        set_clip(r, d);
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, 1), "set CLIP_CAP");
        break;
    case SC_FOG:
        set_fog(r, d);
        break;
    case SC_AO8:
    case SC_AO32:
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, sc == SC_AO8 ? 8 : 32), "set AO_SAMPLES");
        break;
    case SC_ALL:
        set_translucent(r, d);
        l[0] = headlight(0.3f);
        l[1] = key_light(1);
        set_lights(r, l, 2);
        bench_check(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.5f), "set SPECULAR");
        set_clip(r, d);
        set_fog(r, d);
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 8), "set AO_SAMPLES");
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1), "set BACKGROUND_GRADIENT");
        bench_check(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_COLOR, v3(0.2f, 0.22f, 0.3f)), "set BACKGROUND_COLOR");
        bench_check(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_BOTTOM, v3(0.02f, 0.02f, 0.04f)),
              "set BACKGROUND_BOTTOM");
        break;
    }
    return r;
}

/* ==== Plans ===================================================================== */
static const struct { uint32_t bit; const char *name; } stage_names[] = {
    {ISOCAST_STAGE_TRACE, "trace"},       {ISOCAST_STAGE_MULTI_ISO, "multi-iso"}, {ISOCAST_STAGE_LAYERS, "layers"},
    {ISOCAST_STAGE_CLIP, "clip"},         {ISOCAST_STAGE_CAP, "cap"},             {ISOCAST_STAGE_NORMALS, "normals"},
    {ISOCAST_STAGE_SHADE, "shade"},       {ISOCAST_STAGE_LIGHTS, "lights"},       {ISOCAST_STAGE_SPECULAR, "specular"},
    {ISOCAST_STAGE_SHADOWS, "shadows"},   {ISOCAST_STAGE_AO, "ao"},               {ISOCAST_STAGE_FOG, "fog"},
    {ISOCAST_STAGE_GRADIENT, "gradient"}};
#define NUM_STAGE_NAMES ((int)(sizeof stage_names / sizeof stage_names[0]))

static void stages_string(uint32_t stages, char *buf, size_t n)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < NUM_STAGE_NAMES; i++)
        if (stages & stage_names[i].bit) {
            int w = snprintf(buf + used, n - used, "%s%s", used ? "+" : "", stage_names[i].name);
            if (w < 0 || (size_t)w >= n - used) break;
            used += (size_t)w;
        }
}

/* The renderer's short base path: one surface, headlight diffuse, nothing else. */
static int is_base_plan(uint32_t stages)
{
    return (stages & ~(uint32_t)(ISOCAST_STAGE_TRACE | ISOCAST_STAGE_NORMALS | ISOCAST_STAGE_SHADE)) == 0;
}

/* ==== Measurements ============================================================== */
typedef struct result {
    int scene;
    isocast_frame_plan plan;
    double ms[MAX_REPEAT], cpu[MAX_REPEAT];
    double med, min, max, ratio;
    double cpu_med, cpu_ratio;   /* the process's CPU time over the frame, all threads */
    isocast_frame_stats st;      /* the last frame's */
} result;

/* CPU time of the whole process (every thread), ms: unlike the wall time it
 * leaves out the time a frame waits for a CPU on a shared machine. */
static double cpu_now_ms(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return NAN;
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* One frame; returns the CPU time it took. */
static double frame(isocast_renderer *r, isocast_frame_stats *st)
{
    double c0 = cpu_now_ms();
    bench_check(isocast_renderer_render_sync(r, NULL, NULL), "isocast_renderer_render_sync");
    c0 = cpu_now_ms() - c0;
    st->size = sizeof *st;
    bench_check(isocast_renderer_get_stats(r, st), "isocast_renderer_get_stats");
    return c0;
}

/* All scenes of one dataset, in interleaved rounds; round 0 is the warm-up. */
static int measure_dataset(const dataset *d, const options *o, result *res)
{
    isocast_renderer *rs[NUM_SCENES];
    int n = 0, i, round;
    for (i = 0; i < NUM_SCENES; i++) {
        if (!o->scenes[i]) continue;
        memset(&res[n], 0, sizeof res[n]);
        res[n].scene = i;
        rs[n] = make_scene(d, i, o);
        res[n].plan.size = sizeof res[n].plan;
        bench_check(isocast_renderer_get_plan(rs[n], &res[n].plan), "isocast_renderer_get_plan");
        n++;
    }
    for (round = 0; round <= o->repeat; round++) {
        fprintf(stderr, PROG ": %s: round %d/%d%s\n", d->name, round, o->repeat, round ? "" : " (warm-up)");
        for (i = 0; i < n; i++) {
            isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
            double c = frame(rs[i], &st);
            if (round) {
                res[i].ms[round - 1] = st.time_total_ms;
                res[i].cpu[round - 1] = c;
            }
            res[i].st = st;
        }
    }
    for (i = 0; i < n; i++) {
        int k;
        res[i].med = bench_median(res[i].ms, o->repeat);
        res[i].cpu_med = bench_median(res[i].cpu, o->repeat);
        res[i].min = res[i].max = res[i].ms[0];
        for (k = 1; k < o->repeat; k++) {
            res[i].min = fmin(res[i].min, res[i].ms[k]);
            res[i].max = fmax(res[i].max, res[i].ms[k]);
        }
        res[i].ratio = res[0].med > 0.0 ? res[i].med / res[0].med : NAN;   /* res[0] is the base */
        res[i].cpu_ratio = res[0].cpu_med > 0.0 ? res[i].cpu_med / res[0].cpu_med : NAN;
        isocast_renderer_release(rs[i]);
    }
    return n;
}

static const result *find(const result *res, int n, int scene)
{
    int i;
    for (i = 0; i < n; i++)
        if (res[i].scene == scene) return &res[i];
    return NULL;
}

/* ==== Report: stdout + the markdown file ========================================= */

/* An aligned markdown table: header names starting with '<' are left-aligned
 * text columns, the others right-aligned numbers. */
#define CELL 112

/* ==== JSON ======================================================================== */

static void json_result(FILE *f, const result *u, int repeat)
{
    char st[256];
    int i;
    stages_string(u->plan.stages, st, sizeof st);
    fputs("      {\"scene\": ", f);
    bench_json_str(f, scene_defs[u->scene].name);
    fputs(", \"title\": ", f);
    bench_json_str(f, scene_defs[u->scene].title);
    fprintf(f, ",\n       \"plan\": {\"stages\": %u, \"stage_names\": ", u->plan.stages);
    bench_json_str(f, st);
    fprintf(f, ", \"base_path\": %s, \"num_isosurfaces\": %u, \"num_lights\": %u, \"num_shadow_lights\": %u, "
               "\"ao_samples\": %u, \"num_clip_planes\": %u, \"max_layers\": %u, \"secondary_rays_per_hit\": %u},\n",
            is_base_plan(u->plan.stages) ? "true" : "false", u->plan.num_isosurfaces, u->plan.num_lights,
            u->plan.num_shadow_lights, u->plan.ao_samples, u->plan.num_clip_planes, u->plan.max_layers,
            u->plan.secondary_rays_per_hit);
    fputs("       \"median_ms\": ", f); bench_json_ms(f, u->med);
    fputs(", \"min_ms\": ", f); bench_json_ms(f, u->min);
    fputs(", \"max_ms\": ", f); bench_json_ms(f, u->max);
    fputs(", \"ratio_to_base\": ", f); bench_json_num(f, u->ratio);
    fputs(", \"samples_ms\": [", f);
    for (i = 0; i < repeat; i++) {
        if (i) fputs(", ", f);
        bench_json_ms(f, u->ms[i]);
    }
    fputs("],\n       \"median_cpu_ms\": ", f); bench_json_ms(f, u->cpu_med);
    fputs(", \"cpu_ratio_to_base\": ", f); bench_json_num(f, u->cpu_ratio);
    fputs(", \"samples_cpu_ms\": [", f);
    for (i = 0; i < repeat; i++) {
        if (i) fputs(", ", f);
        bench_json_ms(f, u->cpu[i]);
    }
    fprintf(f, "],\n       \"stats\": {\"rays_cast\": %llu, \"hits\": %llu, \"misses\": %llu, \"traversal_steps\": %llu, "
               "\"cells_tested\": %llu, \"time_phase1_ms\": ",
            (unsigned long long)u->st.rays_cast, (unsigned long long)u->st.hits, (unsigned long long)u->st.misses,
            (unsigned long long)u->st.traversal_steps, (unsigned long long)u->st.cells_tested);
    bench_json_ms(f, u->st.time_phase1_ms);
    fputs(", \"time_phase2_ms\": ", f); bench_json_ms(f, u->st.time_phase2_ms);
    fputs(", \"time_total_ms\": ", f); bench_json_ms(f, u->st.time_total_ms);
    fputs("}}", f);
}

/* ==== Machine ======================================================================= */

/* ==== Main ============================================================================ */
typedef struct target {
    const char *what;
    int scene;
    double limit;
} target;

static const target targets[] = {
    {"one shadow-casting light <= 1.6x base", SC_SHADOW, TARGET_SHADOW},
    {"depth-only frame <= 0.8x base", SC_DEPTH, TARGET_DEPTH},
};
#define NUM_TARGETS ((int)(sizeof targets / sizeof targets[0]))

int main(int argc, char **argv)
{
    options o;
    bench_machine mach;
    dataset ds[2];
    result res[2][NUM_SCENES];
    int nres[2] = {0, 0}, nds = 0, i, j, rc, all_met = 1;
    char cmd[2048];
    FILE *jf = NULL;

    rc = parse_options(argc, argv, &o);
    if (rc == 1) { usage(stdout); return 0; }
    if (rc < 0) return EXIT_USAGE;
    bench_command_line(cmd, sizeof cmd, argc, argv);
    bench_machine_info(&mach);

    if (o.datasets & DS_CT) load_dataset(&ds[nds++], DS_CT, &o);
    if (o.datasets & DS_TURB) load_dataset(&ds[nds++], DS_TURB, &o);
    for (i = 0; i < nds; i++) nres[i] = measure_dataset(&ds[i], &o, res[i]);
    mach.have_load = mach.have_load && bench_read_loadavg(mach.load_after);

    /* ---- Report ---- */
    if (o.markdown) {
        bench_md = fopen(o.markdown, "w");
        if (!bench_md) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    }
    bench_out("# isocast effects benchmark: %dx%d, %s mode, %d thread%s\n\n", o.image, o.image,
        o.mode == ISOCAST_MODE_HYBRID ? "hybrid" : "standard", o.threads, o.threads == 1 ? "" : "s");
    bench_out("- command: `%s`\n", cmd);
    bench_out("- isocast %s; %s; %ld online CPUs", isocast_version_string(), mach.cpu_model, mach.online_cpus);
    if (mach.have_un) bench_out("; %s %s %s", mach.un.sysname, mach.un.release, mach.un.machine);
    bench_out("; %s\n", mach.timestamp);
    bench_out_loadavg(&mach);
    for (i = 0; i < nds; i++) {
        const dataset *d = &ds[i];
        bench_out("- %s: %s %ux%ux%u (made in %.0f ms), base isovalue %g, two isovalues %g (translucent) / %g; "
            "view phi %g theta %g zoom %g; index built in %.0f ms\n",
            d->name, d->title, d->vi.dims[0], d->vi.dims[1], d->vi.dims[2], d->gen_ms, d->iso, d->iso_outer,
            d->iso_inner, d->phi, d->theta, d->zoom, d->xi.build_ms);
    }
    bench_out("- frames: every scene has its own renderer; interleaved rounds (one frame of each scene per round), "
        "the first a warm-up; ms is the median of %d rounds of time_total_ms (render() to DONE); x base is the "
        "scene's median over the base scene's on the same dataset; CPU ms: the median of the process's CPU "
        "time over the frame (all threads; it leaves out waiting for a CPU on a shared machine)\n\n", o.repeat);

    bench_out("## Scenes\n\n"
        "- base: one isovalue, the default headlight (diffuse), colour + depth channels\n"
        "- depth only / hit mask only: CHANNELS = DEPTH / HIT_MASK (no colour, no normals)\n"
        "- specular: SPECULAR 0.5 (Blinn-Phong, SHININESS 32) on the headlight\n"
        "- 2 lights: headlight 0.6 + a directional light, no shadows\n"
        "- 1 shadow light: one directional light casting shadows (it replaces the headlight)\n"
        "- 2 translucent isovalues: the outer at opacity 0.35 over the inner, opaque (MAX_LAYERS 4)\n"
        "- clip plane (capped): one plane through the volume (CLIP_CAP 1)\n"
        "- fog: FOG_START..FOG_END over the volume's depth from the eye\n"
        "- AO 8 / AO 32: AO_SAMPLES rays per hit, AO_RADIUS default (8 voxels)\n"
        "- everything: 2 translucent isovalues, headlight 0.3 + shadow light, specular, the capped clip plane, "
        "fog, AO 8, background gradient\n\n");

    for (i = 0; i < nds; i++) {
        static const char *const head[11] = {"<scene", "<path", "<plan stages", "2nd rays/hit", "hits", "ms",
                                             "min ms", "max ms", "x base", "CPU ms", "CPU x base"};
        bench_table t;
        bench_out("## %s %ux%ux%u\n\n", ds[i].name, ds[i].vi.dims[0], ds[i].vi.dims[1], ds[i].vi.dims[2]);
        bench_tbl_init(&t, 11, head, CELL);
        for (j = 0; j < nres[i]; j++) {
            const result *u = &res[i][j];
            char st[256];
            stages_string(u->plan.stages, st, sizeof st);
            bench_tbl_row(&t);
            bench_tbl_set(&t, 0, "%s", scene_defs[u->scene].title);
            bench_tbl_set(&t, 1, "%s", is_base_plan(u->plan.stages) ? "base" : "full");
            bench_tbl_set(&t, 2, "%s", st);
            bench_tbl_set(&t, 3, "%u", u->plan.secondary_rays_per_hit);
            bench_tbl_set(&t, 4, "%llu", (unsigned long long)u->st.hits);
            bench_tbl_set(&t, 5, "%.1f", u->med);
            bench_tbl_set(&t, 6, "%.1f", u->min);
            bench_tbl_set(&t, 7, "%.1f", u->max);
            bench_tbl_set(&t, 8, "%.2f", u->ratio);
            bench_tbl_set(&t, 9, "%.1f", u->cpu_med);
            bench_tbl_set(&t, 10, "%.2f", u->cpu_ratio);
        }
        bench_tbl_print(&t);
    }

    if (nds > 1) {
        static const char *const head[5] = {"<scene", "ct ms", "ct x base", "turbulence ms", "turbulence x base"};
        bench_table t;
        bench_out("## Summary (x base)\n\n");
        bench_tbl_init(&t, 5, head, CELL);
        for (j = 0; j < NUM_SCENES; j++) {
            const result *a = find(res[0], nres[0], j), *b = find(res[1], nres[1], j);
            if (!a || !b) continue;
            bench_tbl_row(&t);
            bench_tbl_set(&t, 0, "%s", scene_defs[j].title);
            bench_tbl_set(&t, 1, "%.1f", a->med);
            bench_tbl_set(&t, 2, "%.2f", a->ratio);
            bench_tbl_set(&t, 3, "%.1f", b->med);
            bench_tbl_set(&t, 4, "%.2f", b->ratio);
        }
        bench_tbl_print(&t);
    }

    {
        static const char *const head[5] = {"<target", "<dataset", "x base", "CPU x base", "<met"};
        bench_table t;
        bench_out("## Targets\n\n");
        bench_tbl_init(&t, 5, head, CELL);
        for (j = 0; j < NUM_TARGETS; j++)
            for (i = 0; i < nds; i++) {
                const result *u = find(res[i], nres[i], targets[j].scene);
                if (!u) continue;
                bench_tbl_row(&t);
                bench_tbl_set(&t, 0, "%s", targets[j].what);
                bench_tbl_set(&t, 1, "%s", ds[i].name);
                bench_tbl_set(&t, 2, "%.2f", u->ratio);
                bench_tbl_set(&t, 3, "%.2f", u->cpu_ratio);
                bench_tbl_set(&t, 4, "%s", u->ratio <= targets[j].limit ? "yes" : "NO");
                if (!(u->ratio <= targets[j].limit)) all_met = 0;
            }
        bench_tbl_print(&t);
        bench_out("The base frame against the library before the effects: bench/compare_base.sh "
            "(docs/bench/effects_base.md).\n");
    }

    if (bench_md && fclose(bench_md) != 0) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    bench_md = NULL;

    if (o.json) {
        jf = fopen(o.json, "w");
        if (!jf) { fprintf(stderr, PROG ": cannot write %s\n", o.json); return 1; }
        fputs("{\n  \"benchmark\": \"effects\",\n  \"command\": ", jf);
        bench_json_str(jf, cmd);
        fputs(",\n  \"isocast_version\": ", jf);
        bench_json_str(jf, isocast_version_string());
        fputs(",\n  \"machine\": {\"cpu_model\": ", jf);
        bench_json_str(jf, mach.cpu_model);
        fprintf(jf, ", \"online_cpus\": %ld, \"system\": ", mach.online_cpus);
        bench_json_str(jf, mach.have_un ? mach.un.sysname : "");
        fputs(", \"release\": ", jf);
        bench_json_str(jf, mach.have_un ? mach.un.release : "");
        fputs(", \"arch\": ", jf);
        bench_json_str(jf, mach.have_un ? mach.un.machine : "");
        fputs(", \"timestamp\": ", jf);
        bench_json_str(jf, mach.timestamp);
        bench_json_loadavg(jf, &mach);
        fprintf(jf, "},\n  \"options\": {\"size\": %d, \"seed\": %llu, \"image\": %d, \"threads\": %d, \"mode\": \"%s\", "
                    "\"repeat\": %d, \"warmup_rounds\": 1, \"interleaved\": true},\n",
                o.size, o.seed, o.image, o.threads, o.mode == ISOCAST_MODE_HYBRID ? "hybrid" : "standard", o.repeat);
        fputs("  \"targets\": {\"shadow_light_max_ratio\": ", jf);
        bench_json_num(jf, TARGET_SHADOW);
        fputs(", \"depth_only_max_ratio\": ", jf);
        bench_json_num(jf, TARGET_DEPTH);
        fprintf(jf, ", \"all_met\": %s},\n  \"datasets\": [\n", all_met ? "true" : "false");
        for (i = 0; i < nds; i++) {
            const dataset *d = &ds[i];
            fputs("    {\"name\": ", jf);
            bench_json_str(jf, d->name);
            fputs(", \"title\": ", jf);
            bench_json_str(jf, d->title);
            fprintf(jf, ", \"dims\": [%u, %u, %u], \"make_ms\": ", d->vi.dims[0], d->vi.dims[1], d->vi.dims[2]);
            bench_json_ms(jf, d->gen_ms);
            fputs(", \"iso\": ", jf); bench_json_num(jf, d->iso);
            fputs(", \"iso_outer\": ", jf); bench_json_num(jf, d->iso_outer);
            fputs(", \"iso_inner\": ", jf); bench_json_num(jf, d->iso_inner);
            fprintf(jf, ", \"view\": {\"phi\": %g, \"theta\": %g, \"zoom\": %g}, \"index_build_ms\": ", d->phi, d->theta,
                    d->zoom);
            bench_json_ms(jf, d->xi.build_ms);
            fputs(",\n     \"scenes\": [\n", jf);
            for (j = 0; j < nres[i]; j++) {
                json_result(jf, &res[i][j], o.repeat);
                fputs(j + 1 < nres[i] ? ",\n" : "\n", jf);
            }
            fputs(i + 1 < nds ? "     ]},\n" : "     ]}\n", jf);
        }
        fputs("  ]\n}\n", jf);
        if (fclose(jf) != 0) { fprintf(stderr, PROG ": cannot write %s\n", o.json); return 1; }
    }

    for (i = 0; i < nds; i++) {
        isocast_index_release(ds[i].idx);
        isocast_volume_release(ds[i].vol);
    }
    return 0;
}
