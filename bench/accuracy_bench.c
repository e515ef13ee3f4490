/* accuracy_bench.c - isocast-bench-accuracy: accuracy against time of every
 * intersection method, accuracy level and solve precision, on the renderer
 * itself (the study ../shared/ACCURACY.md, section 6 "Benchmarking").
 *
 * Per dataset (Marschner-Lobb 41^3 and 256^3, sphere 41^3 and 256^3, torus,
 * turbulence, and a real scan given with --scan) and per configuration
 * (linear; Neubauer N = 1 (= fast), 3; Marmitt N = 1, 2 (= balanced), 4;
 * Marmitt to a few ulps (= exact); each in float and in double):
 *
 *   time     ms per WxH frame through the public renderer (COLOR | DEPTH, the
 *            default channels): one warm-up pass over all configurations, then
 *            --repeat passes, interleaved, so that every configuration sees the
 *            same machine noise; the median, and the min..max spread.
 *            Mrays/s = rays_cast / time; evals/ray = stats.evaluations / rays_cast.
 *   primary  every pixel's ray against the reference, the exact level in double:
 *            the frame is rendered again with all channels, and each pixel's ray
 *            is traced again in double t through the library's internal tracer
 *            (the renderer's own code path: same camera, same setup, same
 *            traversal).  The renderer's CELL and DEPTH channels must agree with
 *            that trace (counted and reported), so the statistics describe the
 *            image.  |dt| in voxels (t in world units times |d / spacing|):
 *            DEPTH is a float (ulp(850) = 6e-5), far too coarse for the exact
 *            levels, so the |dt| quantiles come from the double trace.
 *            miss / false / >0.1 voxel in % of the rays that enter the volume;
 *            normal angle against the reference's NORMAL channel (same normal
 *            method: central); max colour difference (COLOR, 0..255).
 *   grazing  rays tangent to the trilinear surface at a reference hit point,
 *            shifted by +-eps along its normal (eps log-uniform in 1e-6..1e-1
 *            voxel), starting 2 voxels before the tangent point (white box).
 *   normals  for the spheres: central / forward / analytic / interp_cd normals
 *            at the reference hits against the closed form's true normal and
 *            against the trilinear gradient.
 *
 * Outputs: a markdown report (stdout and --markdown FILE) and --json FILE,
 * from which bench/plot.py draws the figure (p99 |dt| against ms per frame,
 * log-log, one point per level and dataset, the fast level labelled with its
 * miss rate).
 * Exit status: 0 success, 1 failure, 2 bad usage.                          */
#include "isocast_internal.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PROG "isocast-bench-accuracy"

/* ==== configurations ========================================================= */
typedef struct config {
    const char *method_name;   /* linear, neubauer1, ... */
    const char *level;         /* "fast", "balanced", "exact" or "" */
    int method, steps, precision;
} config;

#define NCONF 14
static const config configs[NCONF] = {
    {"linear", "", ISOCAST_INTERSECT_LINEAR, 1, ISOCAST_PRECISION_FLOAT},
    {"neubauer1", "fast", ISOCAST_INTERSECT_NEUBAUER, 1, ISOCAST_PRECISION_FLOAT},
    {"neubauer3", "", ISOCAST_INTERSECT_NEUBAUER, 3, ISOCAST_PRECISION_FLOAT},
    {"marmitt1", "", ISOCAST_INTERSECT_MARMITT, 1, ISOCAST_PRECISION_FLOAT},
    {"marmitt2", "balanced", ISOCAST_INTERSECT_MARMITT, 2, ISOCAST_PRECISION_FLOAT},
    {"marmitt4", "", ISOCAST_INTERSECT_MARMITT, 4, ISOCAST_PRECISION_FLOAT},
    {"marmitt_conv", "exact", ISOCAST_INTERSECT_MARMITT, 0, ISOCAST_PRECISION_FLOAT},
    {"linear", "", ISOCAST_INTERSECT_LINEAR, 1, ISOCAST_PRECISION_DOUBLE},
    {"neubauer1", "fast", ISOCAST_INTERSECT_NEUBAUER, 1, ISOCAST_PRECISION_DOUBLE},
    {"neubauer3", "", ISOCAST_INTERSECT_NEUBAUER, 3, ISOCAST_PRECISION_DOUBLE},
    {"marmitt1", "", ISOCAST_INTERSECT_MARMITT, 1, ISOCAST_PRECISION_DOUBLE},
    {"marmitt2", "balanced", ISOCAST_INTERSECT_MARMITT, 2, ISOCAST_PRECISION_DOUBLE},
    {"marmitt4", "", ISOCAST_INTERSECT_MARMITT, 4, ISOCAST_PRECISION_DOUBLE},
    {"marmitt_conv", "exact", ISOCAST_INTERSECT_MARMITT, 0, ISOCAST_PRECISION_DOUBLE},
};
#define REF_CONF 13   /* exact, double */

static const char *prec_name(int p) { return p == ISOCAST_PRECISION_FLOAT ? "float" : "double"; }

/* ==== options ================================================================ */
typedef struct options {
    int quick, threads, image, repeat, grazing, block;
    float phi, theta;
    const char *only;
    const char *scan, *scan_name;
    double scan_iso; int has_scan_iso;
    const char *markdown, *json;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [options]\n"
        "Accuracy against time of the intersection methods, levels and precisions.\n\n"
        "  --quick            small sizes: 41^3 / 64^3 volumes, 256^2 image, 3 repeats, 500 grazing rays\n"
        "  --threads N        render threads (default 2)\n"
        "  --image N          square image edge (default 1024; --quick 256)\n"
        "  --repeat N         timed frames per configuration after one warm-up (default 5)\n"
        "  --grazing N        grazing rays per dataset (default 2000)\n"
        "  --block 4|8        index block edge (default 4)\n"
        "  --view PHI,THETA   orbit angles in degrees (default 60,35)\n"
        "  --only A,B,...     datasets to run: ml41 ml256 sphere41 sphere256 torus turbulence scan\n"
        "  --scan FILE        a real scan (.nrrd or .nhdr) to add as dataset 'scan'\n"
        "  --scan-iso V       its isovalue (default: the middle of its range)\n"
        "  --scan-name NAME   its label in the report\n"
        "  --markdown FILE    the report (it also goes to stdout)\n"
        "  --json FILE        every number\n"
        "                     (python3 bench/plot.py FILE FIGURE.png draws p99 |dt| against ms per frame)\n"
        "  --help\n");
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || v < lo || v > hi) return 0;
    *out = (int)v;
    return 1;
}

static int parse_options(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->threads = 2;
    o->image = -1;
    o->repeat = -1;
    o->grazing = -1;
    o->block = 4;
    o->phi = 60.0f;
    o->theta = 35.0f;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEEDV() do { if (!v) { fprintf(stderr, PROG ": %s needs a value\n", a); return 2; } i++; } while (0)
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage(stdout); return 1; }
        else if (!strcmp(a, "--quick")) o->quick = 1;
        else if (!strcmp(a, "--threads")) { NEEDV(); if (!parse_int(v, 0, 256, &o->threads)) goto bad; }
        else if (!strcmp(a, "--image")) { NEEDV(); if (!parse_int(v, 8, 16384, &o->image)) goto bad; }
        else if (!strcmp(a, "--repeat")) { NEEDV(); if (!parse_int(v, 1, 100, &o->repeat)) goto bad; }
        else if (!strcmp(a, "--grazing")) { NEEDV(); if (!parse_int(v, 0, 10000000, &o->grazing)) goto bad; }
        else if (!strcmp(a, "--block")) { NEEDV(); if (!parse_int(v, 4, 8, &o->block) || (o->block != 4 && o->block != 8)) goto bad; }
        else if (!strcmp(a, "--view")) {
            NEEDV();
            if (sscanf(v, "%f,%f", &o->phi, &o->theta) != 2) goto bad;
        }
        else if (!strcmp(a, "--only")) { NEEDV(); o->only = v; }
        else if (!strcmp(a, "--scan")) { NEEDV(); o->scan = v; }
        else if (!strcmp(a, "--scan-iso")) { NEEDV(); o->scan_iso = atof(v); o->has_scan_iso = 1; }
        else if (!strcmp(a, "--scan-name")) { NEEDV(); o->scan_name = v; }
        else if (!strcmp(a, "--markdown")) { NEEDV(); o->markdown = v; }
        else if (!strcmp(a, "--json")) { NEEDV(); o->json = v; }
        else { fprintf(stderr, PROG ": unknown option %s\n", a); usage(stderr); return 2; }
        continue;
    bad:
        fprintf(stderr, PROG ": bad value for %s: %s\n", a, v);
        return 2;
#undef NEEDV
    }
    if (o->image < 0) o->image = o->quick ? 256 : 1024;
    if (o->repeat < 0) o->repeat = o->quick ? 3 : 5;
    if (o->grazing < 0) o->grazing = o->quick ? 500 : 2000;
    return 0;
}

/* ==== small utilities ======================================================== */
static FILE *md_file;

static void out(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void out(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stdout, fmt, ap);
    va_end(ap);
    if (md_file) {
        va_start(ap, fmt);
        vfprintf(md_file, fmt, ap);
        va_end(ap);
    }
}

static void die_st(isocast_status st, const char *what)
{
    fprintf(stderr, PROG ": %s: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    exit(1);
}
#define CHECK(expr) do { isocast_status st_ = (expr); if (st_ != ISOCAST_OK) die_st(st_, #expr); } while (0)

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) { fprintf(stderr, PROG ": out of memory (%zu bytes)\n", n); exit(1); }
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Quantile q of n sorted values (nearest rank); NaN if n == 0. */
static double quantile(const double *s, size_t n, double q)
{
    size_t k;
    if (!n) return NAN;
    k = (size_t)ceil(q * (double)n);
    if (k < 1) k = 1;
    if (k > n) k = n;
    return s[k - 1];
}

static uint64_t rng_next(uint64_t *s)
{
    uint64_t x = *s ? *s : 0x9e3779b97f4a7c15ull;
    x ^= x << 13; x ^= x >> 7; x ^= x << 17;
    return *s = x;
}
static double rng_uniform(uint64_t *s) { return (double)(rng_next(s) >> 11) * (1.0 / 9007199254740992.0); }

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
        else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
        else fputc(*s, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.6g", v);
    else fputs("null", f);
}

/* ==== datasets =============================================================== */
typedef struct dataset {
    char name[32], desc[160];
    isocast_volume *v;
    double iso;
    int is_sphere;               /* the generator's sphere: closed-form normals */
    double sphere_c[3];
} dataset;

static isocast_volume *generate(isocast_generator g, uint32_t n)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = g;
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    CHECK(isocast_volume_generate(&v, &d));
    return v;
}

static int wanted(const options *o, const char *name)
{
    const char *p = o->only;
    size_t n = strlen(name);
    if (!p) return 1;
    while (*p) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, name, n)) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

static void volume_iso(dataset *ds)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    CHECK(isocast_volume_get_info(ds->v, &info));
    ds->iso = info.suggested_isovalue == info.suggested_isovalue ? info.suggested_isovalue
                                                                : 0.5 * (info.value_min + info.value_max);
}

static int make_datasets(const options *o, dataset *ds, int max)
{
    int n = 0;
    uint32_t big = o->quick ? 64 : 256;
    struct { const char *name; isocast_generator g; uint32_t size; const char *what; } gens[6];
    int i;
    gens[0].name = "ml41";       gens[0].g = ISOCAST_GEN_MARSCHNER_LOBB; gens[0].size = 41;  gens[0].what = "Marschner-Lobb";
    gens[1].name = "ml256";      gens[1].g = ISOCAST_GEN_MARSCHNER_LOBB; gens[1].size = big; gens[1].what = "Marschner-Lobb";
    gens[2].name = "sphere41";   gens[2].g = ISOCAST_GEN_SPHERE;         gens[2].size = 41;  gens[2].what = "sphere SDF";
    gens[3].name = "sphere256";  gens[3].g = ISOCAST_GEN_SPHERE;         gens[3].size = big; gens[3].what = "sphere SDF";
    gens[4].name = "torus";      gens[4].g = ISOCAST_GEN_TORUS;          gens[4].size = big; gens[4].what = "torus SDF";
    gens[5].name = "turbulence"; gens[5].g = ISOCAST_GEN_TURBULENCE;     gens[5].size = big; gens[5].what = "turbulence (uint8)";
    for (i = 0; i < 6 && n < max; i++) {
        dataset *d = &ds[n];
        if (!wanted(o, gens[i].name)) continue;
        memset(d, 0, sizeof *d);
        snprintf(d->name, sizeof d->name, "%s", gens[i].name);
        fprintf(stderr, "generating %s (%u^3)\n", gens[i].name, gens[i].size);
        d->v = generate(gens[i].g, gens[i].size);
        volume_iso(d);
        snprintf(d->desc, sizeof d->desc, "%s %u^3, iso %g", gens[i].what, gens[i].size, d->iso);
        if (gens[i].g == ISOCAST_GEN_SPHERE) {
            int a;
            d->is_sphere = 1;
            for (a = 0; a < 3; a++) d->sphere_c[a] = 0.5 * ((double)gens[i].size - 1.0);
        }
        n++;
    }
    if (o->scan && wanted(o, "scan") && n < max) {
        dataset *d = &ds[n];
        isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
        memset(d, 0, sizeof *d);
        snprintf(d->name, sizeof d->name, "scan");
        fprintf(stderr, "loading %s\n", o->scan);
        CHECK(isocast_volume_load_nrrd(&d->v, o->scan));
        CHECK(isocast_volume_get_info(d->v, &info));
        d->iso = o->has_scan_iso ? o->scan_iso : 0.5 * (info.value_min + info.value_max);
        snprintf(d->desc, sizeof d->desc, "%s %ux%ux%u (spacing %g %g %g), iso %g",
                 o->scan_name ? o->scan_name : "scan", info.dims[0], info.dims[1], info.dims[2],
                 info.spacing.x, info.spacing.y, info.spacing.z, d->iso);
        n++;
    }
    return n;
}

/* ==== results ================================================================ */
typedef struct result {
    /* time */
    double ms_med, ms_min, ms_max, mrays, evals_per_ray;
    uint64_t rays_cast, hits;
    /* primary rays against the reference */
    double miss_pct, false_pct, off_pct, dt_med, dt_p99, dt_max, ang_med, ang_p99;
    int max_colour;
    uint64_t disagree;           /* pixels where the renderer's CELL/DEPTH differ from the double trace */
    /* grazing rays */
    double g_miss_pct, g_false_pct, g_off_pct, g_med, g_p99, g_max;
} result;

typedef struct normal_row { double vs_true_med, vs_true_p99, vs_tri_med, vs_tri_p99; } normal_row;

typedef struct ds_result {
    result r[NCONF];
    uint64_t pixels, rays_entering, ref_hits, grazing_rays, grazing_ref_hits;
    normal_row normals[4];
    int has_normals;
    double build_ms;
} ds_result;

/* ==== the camera: the orbit of isocast_renderer_set_orbit, rounded to float ====
 * The renderer's camera is set with explicit float vectors, so that the white
 * box can rebuild the identical camera (isocast__camera_setup, the same doubles). */
typedef struct view { isocast_vec3f eye, target, up; float fovy; } view;

static view make_view(const isocast_volume *v, double phi_deg, double theta_deg)
{
    double eye[3], target[3], up[3], fovy;
    view w;
    isocast__orbit(v, phi_deg, theta_deg, 1.0, eye, target, up, &fovy);
    w.eye.x = (float)eye[0]; w.eye.y = (float)eye[1]; w.eye.z = (float)eye[2];
    w.target.x = (float)target[0]; w.target.y = (float)target[1]; w.target.z = (float)target[2];
    w.up.x = (float)up[0]; w.up.y = (float)up[1]; w.up.z = (float)up[2];
    w.fovy = (float)fovy;
    return w;
}

static void set_view(isocast_renderer *r, const view *w)
{
    CHECK(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, w->eye));
    CHECK(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, w->target));
    CHECK(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, w->up));
    CHECK(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY, w->fovy));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_PERSPECTIVE));
}

/* The white box's copy of the renderer's camera, from the renderer's own
 * settings (the doubles of the floats set; ortho height 1, unused).  Read back
 * through the getters, not from our view struct: GCC 12.2 at -O2 was seen to
 * drop the double -> float -> double round trip of make_view's vector when the
 * SLP vectoriser pairs the components, which gave a camera 1/2 ulp away. */
static void camera_of(isocast_renderer *r, uint32_t width, uint32_t height, isocast__camera *cam)
{
    isocast_vec3f ev, tv, uv;
    float fovy;
    double e[3], t[3], u[3];
    CHECK(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_EYE, &ev));
    CHECK(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, &tv));
    CHECK(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_UP, &uv));
    CHECK(isocast_renderer_get_float(r, ISOCAST_PARAM_CAMERA_FOVY, &fovy));
    e[0] = ev.x; e[1] = ev.y; e[2] = ev.z;
    t[0] = tv.x; t[1] = tv.y; t[2] = tv.z;
    u[0] = uv.x; u[1] = uv.y; u[2] = uv.z;
    CHECK(isocast__camera_setup(cam, ISOCAST_PROJECTION_PERSPECTIVE, e, t, u, (double)fovy, 1.0, width, height));
}

static void set_config(isocast_renderer *r, const config *c)
{
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_INTERSECT_METHOD, c->method));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_INTERSECT_STEPS, c->steps));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_PRECISION, c->precision));
}

static void trace_ctx(isocast__trace_ctx *ctx, isocast__counters *cnt, const isocast_index *x, double iso,
                      const config *c)
{
    memset(cnt, 0, sizeof *cnt);
    isocast__trace_ctx_init(ctx, x, iso, cnt);   /* one isovalue, no clipping */
    ctx->solver.method = c->method;
    ctx->solver.steps = c->steps;
    ctx->solver.precision = c->precision;
}

/* ==== the white-box primary trace (threads over rows) =========================== */
typedef struct primary_job {
    const isocast_index *x;
    const isocast__camera *cam;
    double iso;
    const config *c;
    uint32_t width, height, nthreads, thread;
    double *t;                  /* per pixel; +inf: no hit */
    uint32_t *cell;             /* per pixel; UINT32_MAX: no hit */
    float *vox;                 /* per pixel: |d / spacing| (may be NULL) */
    /* normal study (spheres): per pixel angles for the 4 methods, vs true and vs trilinear */
    const double *sphere_c;
    float *ang_true, *ang_tri;  /* 4 per pixel, NaN where no hit */
} primary_job;

static double angle_deg(const double a[3], const double b[3], int unsigned_lines)
{
    double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    double c;
    if (!(la > 0.0) || !(lb > 0.0)) return NAN;
    c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb);
    if (unsigned_lines) c = fabs(c);
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    return acos(c) * (180.0 / 3.14159265358979323846);
}

static void *primary_thread(void *p)
{
    primary_job *j = (primary_job *)p;
    isocast__trace_ctx ctx;
    isocast__counters cnt;
    const isocast_volume *v = j->x->volume;
    uint32_t px, py;
    trace_ctx(&ctx, &cnt, j->x, j->iso, j->c);
    for (py = j->thread; py < j->height; py += j->nthreads)
        for (px = 0; px < j->width; px++) {
            size_t i = (size_t)py * j->width + px;
            double org[3], dir[3];
            isocast__ray ray;
            isocast__hit hit;
            int a;
            isocast__camera_ray(j->cam, px, py, org, dir);
            if (j->vox) {
                double s = 0.0;
                for (a = 0; a < 3; a++) s += (dir[a] / v->spacing[a]) * (dir[a] / v->spacing[a]);
                j->vox[i] = (float)sqrt(s);
            }
            j->t[i] = INFINITY;
            j->cell[i] = UINT32_MAX;
            if (j->ang_true)
                for (a = 0; a < 4; a++) j->ang_true[4 * i + a] = j->ang_tri[4 * i + a] = NAN;
            if (!isocast__ray_setup(&ctx, org, dir, 0.0, INFINITY, &ray)) continue;
            if (!isocast__trace_standard(&ctx, &ray, &hit)) continue;
            j->t[i] = hit.t;
            j->cell[i] = (uint32_t)(hit.cell[0] + (uint64_t)j->x->cells[0] *
                                    (hit.cell[1] + (uint64_t)j->x->cells[1] * hit.cell[2]));
            if (j->ang_true) {
                double p3[3], tn[3], tri[3];
                int m;
                for (a = 0; a < 3; a++) {
                    p3[a] = (double)hit.cell[a] + hit.local[a];
                    tn[a] = p3[a] - j->sphere_c[a];
                }
                isocast__trilinear_gradient(hit.g, hit.local[0], hit.local[1], hit.local[2], tri);
                for (m = 0; m < 4; m++) {
                    float n[3];
                    double nd[3];
                    isocast__hit_normal(j->x, ISOCAST_NORMAL_CENTRAL + m, &hit, dir, n);
                    for (a = 0; a < 3; a++) nd[a] = n[a];
                    j->ang_true[4 * i + m] = (float)angle_deg(nd, tn, 1);
                    j->ang_tri[4 * i + m] = (float)angle_deg(nd, tri, 1);
                }
            }
        }
    return NULL;
}

static void trace_primary(primary_job *tmpl, uint32_t nthreads)
{
    pthread_t th[64];
    primary_job jobs[64];
    uint32_t k;
    if (nthreads < 1) nthreads = 1;
    if (nthreads > 64) nthreads = 64;
    for (k = 0; k < nthreads; k++) {
        jobs[k] = *tmpl;
        jobs[k].nthreads = nthreads;
        jobs[k].thread = k;
        if (k && pthread_create(&th[k], NULL, primary_thread, &jobs[k]) != 0) {
            fprintf(stderr, PROG ": pthread_create failed\n");
            exit(1);
        }
    }
    primary_thread(&jobs[0]);
    for (k = 1; k < nthreads; k++) pthread_join(th[k], NULL);
}

/* ==== grazing rays ================================================================ */
typedef struct grazing_set {
    size_t n;
    double (*ray)[6];           /* world origin, world direction (unit) */
    double *vox;                /* |d / spacing| */
    double *t_ref;              /* +inf: no hit */
} grazing_set;

/* Random world ray from outside the volume's box aimed at a random point in it. */
static void random_world_ray(const isocast_volume *v, uint64_t *seed, double o[3], double d[3])
{
    double tg[3], oi[3], len = 0.0;
    int a, axis;
    for (a = 0; a < 3; a++) {
        double hi = (double)v->dims[a] - 1.0;
        tg[a] = 0.1 * hi + 0.8 * hi * rng_uniform(seed);
        oi[a] = -0.5 * hi + 2.0 * hi * rng_uniform(seed);
    }
    axis = (int)(rng_uniform(seed) * 3.0) % 3;
    oi[axis] = rng_uniform(seed) < 0.5 ? -3.0 : (double)v->dims[axis] + 2.0;
    for (a = 0; a < 3; a++) {
        o[a] = v->origin[a] + oi[a] * v->spacing[a];
        d[a] = (tg[a] - oi[a]) * v->spacing[a];
        len += d[a] * d[a];
    }
    len = sqrt(len);
    for (a = 0; a < 3; a++) d[a] /= len;
}

static void make_grazing(const isocast_index *x, double iso, size_t want, uint64_t seed, grazing_set *gs)
{
    const isocast_volume *v = x->volume;
    const config *ref = &configs[REF_CONF];
    isocast__trace_ctx ctx;
    isocast__counters cnt;
    size_t tries = 0;
    trace_ctx(&ctx, &cnt, x, iso, ref);
    gs->n = 0;
    gs->ray = (double (*)[6])xmalloc(sizeof *gs->ray * (want ? want : 1));
    gs->vox = (double *)xmalloc(sizeof(double) * (want ? want : 1));
    gs->t_ref = (double *)xmalloc(sizeof(double) * (want ? want : 1));
    while (gs->n < want && tries < 200 * want + 1000) {
        double o[3], d[3], p[3], nrm[3], tan_[3], r[3], len, dot, eps, sgn, oi[3], di[3], vox;
        isocast__ray ray;
        isocast__hit hit;
        int a;
        tries++;
        random_world_ray(v, &seed, o, d);
        if (!isocast__ray_setup(&ctx, o, d, 0.0, INFINITY, &ray) || !isocast__trace_standard(&ctx, &ray, &hit))
            continue;
        /* index-space hit point and the trilinear normal there */
        for (a = 0; a < 3; a++) p[a] = (double)hit.cell[a] + hit.local[a];
        isocast__trilinear_gradient(hit.g, hit.local[0], hit.local[1], hit.local[2], nrm);
        len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (!(len > 0.0) || !isfinite(len)) continue;
        for (a = 0; a < 3; a++) nrm[a] /= len;
        /* a random tangent direction */
        for (a = 0; a < 3; a++) r[a] = rng_uniform(&seed) - 0.5;
        dot = r[0] * nrm[0] + r[1] * nrm[1] + r[2] * nrm[2];
        for (a = 0; a < 3; a++) tan_[a] = r[a] - dot * nrm[a];
        len = sqrt(tan_[0] * tan_[0] + tan_[1] * tan_[1] + tan_[2] * tan_[2]);
        if (!(len > 1e-3)) continue;
        for (a = 0; a < 3; a++) tan_[a] /= len;
        eps = pow(10.0, -6.0 + 5.0 * rng_uniform(&seed));
        sgn = rng_uniform(&seed) < 0.5 ? -1.0 : 1.0;
        /* index space: tangent at p + sgn eps n, from 2 voxels before it */
        for (a = 0; a < 3; a++) {
            oi[a] = p[a] + sgn * eps * nrm[a] - 2.0 * tan_[a];
            di[a] = tan_[a];
        }
        /* to world: o = origin + oi * spacing, d = di * spacing (normalised; t in world units) */
        len = 0.0;
        for (a = 0; a < 3; a++) {
            gs->ray[gs->n][a] = v->origin[a] + oi[a] * v->spacing[a];
            gs->ray[gs->n][3 + a] = di[a] * v->spacing[a];
            len += gs->ray[gs->n][3 + a] * gs->ray[gs->n][3 + a];
        }
        len = sqrt(len);
        vox = 0.0;
        for (a = 0; a < 3; a++) {
            gs->ray[gs->n][3 + a] /= len;
            vox += (gs->ray[gs->n][3 + a] / v->spacing[a]) * (gs->ray[gs->n][3 + a] / v->spacing[a]);
        }
        gs->vox[gs->n] = sqrt(vox);
        gs->t_ref[gs->n] = INFINITY;
        if (isocast__ray_setup(&ctx, gs->ray[gs->n], gs->ray[gs->n] + 3, 0.0, INFINITY, &ray) &&
            isocast__trace_standard(&ctx, &ray, &hit))
            gs->t_ref[gs->n] = hit.t;
        gs->n++;
    }
}

static void grazing_free(grazing_set *gs) { free(gs->ray); free(gs->vox); free(gs->t_ref); }

static void run_grazing(const isocast_index *x, double iso, const config *c, const grazing_set *gs, result *res,
                        uint64_t *ref_hits)
{
    isocast__trace_ctx ctx;
    isocast__counters cnt;
    size_t i, nboth = 0, miss = 0, fals = 0, off = 0, nref = 0;
    double *dts = (double *)xmalloc(sizeof(double) * (gs->n ? gs->n : 1));
    trace_ctx(&ctx, &cnt, x, iso, c);
    for (i = 0; i < gs->n; i++) {
        isocast__ray ray;
        isocast__hit hit;
        int has = isocast__ray_setup(&ctx, gs->ray[i], gs->ray[i] + 3, 0.0, INFINITY, &ray) &&
                  isocast__trace_standard(&ctx, &ray, &hit);
        int ref = isfinite(gs->t_ref[i]);
        if (ref) nref++;
        if (ref && !has) miss++;
        else if (!ref && has) fals++;
        else if (ref && has) {
            double dt = fabs(hit.t - gs->t_ref[i]) * gs->vox[i];
            if (dt > 0.1) off++;
            dts[nboth++] = dt;
        }
    }
    qsort(dts, nboth, sizeof *dts, cmp_double);
    res->g_miss_pct = gs->n ? 100.0 * (double)miss / (double)gs->n : NAN;
    res->g_false_pct = gs->n ? 100.0 * (double)fals / (double)gs->n : NAN;
    res->g_off_pct = gs->n ? 100.0 * (double)off / (double)gs->n : NAN;
    res->g_med = quantile(dts, nboth, 0.5);
    res->g_p99 = quantile(dts, nboth, 0.99);
    res->g_max = nboth ? dts[nboth - 1] : NAN;
    *ref_hits = nref;
    free(dts);
}

/* ==== one dataset ================================================================= */
typedef struct frame_bufs {
    uint8_t *rgba;
    float *depth, *normal;
    uint32_t *cell;
} frame_bufs;

static void frame_alloc(frame_bufs *f, size_t n)
{
    f->rgba = (uint8_t *)xmalloc(n * 4);
    f->depth = (float *)xmalloc(n * sizeof(float));
    f->normal = (float *)xmalloc(n * 3 * sizeof(float));
    f->cell = (uint32_t *)xmalloc(n * sizeof(uint32_t));
}

static void frame_free(frame_bufs *f) { free(f->rgba); free(f->depth); free(f->normal); free(f->cell); }

static void frame_read(isocast_renderer *r, frame_bufs *f, size_t n)
{
    CHECK(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, f->rgba, n * 4));
    CHECK(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, f->depth, n * sizeof(float)));
    CHECK(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_NORMAL, f->normal, n * 3 * sizeof(float)));
    CHECK(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_CELL, f->cell, n * sizeof(uint32_t)));
}

static double frame_ms(isocast_renderer *r, isocast_frame_stats *st)
{
    CHECK(isocast_renderer_render_sync(r, NULL, NULL));
    st->size = sizeof *st;
    CHECK(isocast_renderer_get_stats(r, st));
    return st->time_total_ms;
}

static void run_dataset(const options *o, dataset *ds, ds_result *dr)
{
    const uint32_t W = (uint32_t)o->image, H = (uint32_t)o->image;
    const size_t npix = (size_t)W * H;
    const int all_channels = ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                             ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL);
    isocast_index_desc idesc = ISOCAST_INDEX_DESC_INIT;
    isocast_index_info iinfo = ISOCAST_INDEX_INFO_INIT;
    isocast_index *x;
    isocast_renderer *r;
    view w = make_view(ds->v, o->phi, o->theta);
    isocast__camera cam;
    double *ms = (double *)xmalloc(sizeof(double) * NCONF * (size_t)o->repeat);
    frame_bufs ref, cur;
    double *t_ref = (double *)xmalloc(npix * sizeof(double)), *t_cur = (double *)xmalloc(npix * sizeof(double));
    uint32_t *c_ref = (uint32_t *)xmalloc(npix * sizeof(uint32_t)), *c_cur = (uint32_t *)xmalloc(npix * sizeof(uint32_t));
    float *vox = (float *)xmalloc(npix * sizeof(float));
    double *dts = (double *)xmalloc(npix * sizeof(double)), *angs = (double *)xmalloc(npix * sizeof(double));
    grazing_set gs;
    int ci, rep, order[NCONF];
    size_t i;
    memset(dr, 0, sizeof *dr);
    dr->pixels = npix;
    idesc.block_size = (uint32_t)o->block;
    CHECK(isocast_index_build(&x, ds->v, &idesc));
    CHECK(isocast_index_get_info(x, &iinfo));
    dr->build_ms = iinfo.build_ms;
    CHECK(isocast_renderer_create(&r, x));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)W));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)H));
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o->threads));
    CHECK(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, ds->iso));
    set_view(r, &w);
    camera_of(r, W, H, &cam);

    /* ---- time: warm-up pass, then interleaved repeats (default channels) */
    for (ci = 0; ci < NCONF; ci++) order[ci] = ci;
    for (ci = 0; ci < NCONF; ci++) {
        isocast_frame_stats st;
        set_config(r, &configs[ci]);
        frame_ms(r, &st);
    }
    for (rep = 0; rep < o->repeat; rep++) {
        /* rotate the order every pass: no configuration always follows the same one */
        for (ci = 0; ci < NCONF; ci++) {
            int c = order[(ci + rep) % NCONF];
            isocast_frame_stats st;
            set_config(r, &configs[c]);
            ms[c * o->repeat + rep] = frame_ms(r, &st);
            dr->r[c].rays_cast = st.rays_cast;
            dr->r[c].hits = st.hits;
            dr->r[c].evals_per_ray = st.rays_cast ? (double)st.evaluations / (double)st.rays_cast : NAN;
        }
        fprintf(stderr, "  %s: timing pass %d/%d\n", ds->name, rep + 1, o->repeat);
    }
    for (ci = 0; ci < NCONF; ci++) {
        double *m = ms + ci * o->repeat;
        result *res = &dr->r[ci];
        qsort(m, (size_t)o->repeat, sizeof *m, cmp_double);
        res->ms_med = quantile(m, (size_t)o->repeat, 0.5);
        if (o->repeat % 2 == 0) res->ms_med = 0.5 * (m[o->repeat / 2 - 1] + m[o->repeat / 2]);
        res->ms_min = m[0];
        res->ms_max = m[o->repeat - 1];
        res->mrays = res->ms_med > 0.0 ? (double)res->rays_cast / (res->ms_med * 1e3) : NAN;
    }
    dr->rays_entering = dr->r[REF_CONF].rays_cast;

    /* ---- accuracy on primary rays: the reference first */
    CHECK(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, all_channels));
    frame_alloc(&ref, npix);
    frame_alloc(&cur, npix);
    {
        primary_job j;
        float *at = NULL, *atri = NULL;
        isocast_frame_stats st;
        memset(&j, 0, sizeof j);
        set_config(r, &configs[REF_CONF]);
        frame_ms(r, &st);
        frame_read(r, &ref, npix);
        if (ds->is_sphere) {
            at = (float *)xmalloc(npix * 4 * sizeof(float));
            atri = (float *)xmalloc(npix * 4 * sizeof(float));
        }
        j.x = x; j.cam = &cam; j.iso = ds->iso; j.c = &configs[REF_CONF];
        j.width = W; j.height = H; j.t = t_ref; j.cell = c_ref; j.vox = vox;
        j.sphere_c = ds->sphere_c; j.ang_true = at; j.ang_tri = atri;
        trace_primary(&j, (uint32_t)(o->threads > 0 ? o->threads : 1));
        for (i = 0; i < npix; i++) if (isfinite(t_ref[i])) dr->ref_hits++;
        if (ds->is_sphere) {
            int m;
            dr->has_normals = 1;
            for (m = 0; m < 4; m++) {
                size_t n1 = 0, n2 = 0;
                for (i = 0; i < npix; i++) {
                    if (at[4 * i + m] == at[4 * i + m]) dts[n1++] = at[4 * i + m];
                    if (atri[4 * i + m] == atri[4 * i + m]) angs[n2++] = atri[4 * i + m];
                }
                qsort(dts, n1, sizeof *dts, cmp_double);
                qsort(angs, n2, sizeof *angs, cmp_double);
                dr->normals[m].vs_true_med = quantile(dts, n1, 0.5);
                dr->normals[m].vs_true_p99 = quantile(dts, n1, 0.99);
                dr->normals[m].vs_tri_med = quantile(angs, n2, 0.5);
                dr->normals[m].vs_tri_p99 = quantile(angs, n2, 0.99);
            }
            free(at);
            free(atri);
        }
    }
    for (ci = 0; ci < NCONF; ci++) {
        result *res = &dr->r[ci];
        primary_job j;
        isocast_frame_stats st;
        size_t nboth = 0, nang = 0, miss = 0, fals = 0, off = 0, disagree = 0;
        int maxc = 0;
        memset(&j, 0, sizeof j);
        set_config(r, &configs[ci]);
        frame_ms(r, &st);
        frame_read(r, &cur, npix);
        j.x = x; j.cam = &cam; j.iso = ds->iso; j.c = &configs[ci];
        j.width = W; j.height = H; j.t = t_cur; j.cell = c_cur;
        trace_primary(&j, (uint32_t)(o->threads > 0 ? o->threads : 1));
        for (i = 0; i < npix; i++) {
            int rh = isfinite(t_ref[i]), h = isfinite(t_cur[i]), k;
            /* the renderer's image against the double trace of the same configuration */
            if (cur.cell[i] != c_cur[i] || (h ? cur.depth[i] != (float)t_cur[i] : cur.depth[i] != INFINITY))
                disagree++;
            for (k = 0; k < 3; k++) {
                int dc = abs((int)cur.rgba[4 * i + k] - (int)ref.rgba[4 * i + k]);
                if (dc > maxc) maxc = dc;
            }
            if (rh && !h) miss++;
            else if (!rh && h) fals++;
            else if (rh && h) {
                double dt = fabs(t_cur[i] - t_ref[i]) * vox[i];
                double a[3], b[3];
                if (dt > 0.1) off++;
                dts[nboth++] = dt;
                for (k = 0; k < 3; k++) { a[k] = cur.normal[3 * i + k]; b[k] = ref.normal[3 * i + k]; }
                angs[nang] = angle_deg(a, b, 0);
                if (angs[nang] == angs[nang]) nang++;
            }
        }
        qsort(dts, nboth, sizeof *dts, cmp_double);
        qsort(angs, nang, sizeof *angs, cmp_double);
        res->miss_pct = dr->rays_entering ? 100.0 * (double)miss / (double)dr->rays_entering : NAN;
        res->false_pct = dr->rays_entering ? 100.0 * (double)fals / (double)dr->rays_entering : NAN;
        res->off_pct = dr->rays_entering ? 100.0 * (double)off / (double)dr->rays_entering : NAN;
        res->dt_med = quantile(dts, nboth, 0.5);
        res->dt_p99 = quantile(dts, nboth, 0.99);
        res->dt_max = nboth ? dts[nboth - 1] : NAN;
        res->ang_med = quantile(angs, nang, 0.5);
        res->ang_p99 = quantile(angs, nang, 0.99);
        res->max_colour = maxc;
        res->disagree = disagree;
        fprintf(stderr, "  %s: %-12s %-6s  %7.2f ms  miss %.3f%%  p99 |dt| %.3g\n", ds->name,
                configs[ci].method_name, prec_name(configs[ci].precision), res->ms_med, res->miss_pct, res->dt_p99);
    }

    /* ---- grazing rays (white box) */
    fprintf(stderr, "  %s: %d grazing rays\n", ds->name, o->grazing);
    make_grazing(x, ds->iso, (size_t)o->grazing, 0x5eed0000u + (uint64_t)strlen(ds->name) * 7919u, &gs);
    dr->grazing_rays = gs.n;
    for (ci = 0; ci < NCONF; ci++) run_grazing(x, ds->iso, &configs[ci], &gs, &dr->r[ci], &dr->grazing_ref_hits);
    grazing_free(&gs);

    frame_free(&ref);
    frame_free(&cur);
    free(ms); free(t_ref); free(t_cur); free(c_ref); free(c_cur); free(vox); free(dts); free(angs);
    isocast_renderer_release(r);
    isocast_index_release(x);
}

/* ==== report ======================================================================= */
static const char *fmt_g(char *buf, size_t n, double v)
{
    if (v != v) snprintf(buf, n, "-");
    else if (v == 0.0) snprintf(buf, n, "0");
    else snprintf(buf, n, "%.2g", v);
    return buf;
}

static const char *fmt_pct(char *buf, size_t n, double v)
{
    if (v != v) snprintf(buf, n, "-");
    else if (v == 0.0) snprintf(buf, n, "0");
    else if (v < 0.01) snprintf(buf, n, "%.4f", v);
    else snprintf(buf, n, "%.2f", v);
    return buf;
}

static void report_dataset(const dataset *ds, const ds_result *dr, const options *o)
{
    int ci;
    char b[12][32];
    out("\n### %s: %s\n\n", ds->name, ds->desc);
    out("%ux%u pixels, %llu rays enter the volume, %llu hit (reference: exact, double). Index build %.0f ms.\n\n",
        o->image, o->image, (unsigned long long)dr->rays_entering, (unsigned long long)dr->ref_hits, dr->build_ms);
    out("| method | level | prec | ms/frame (min..max) | Mrays/s | evals/ray | miss %% | false %% | >0.1 %% |"
        " median \\|dt\\| | p99 | max | normal med / p99 (deg) | max colour | img≠trace |\n");
    out("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (ci = 0; ci < NCONF; ci++) {
        const result *r = &dr->r[ci];
        out("| %s | %s | %s | %.1f (%.1f..%.1f) | %.2f | %.2f | %s | %s | %s | %s | %s | %s | %s / %s | %d | %llu |\n",
            configs[ci].method_name, configs[ci].level, prec_name(configs[ci].precision), r->ms_med, r->ms_min,
            r->ms_max, r->mrays, r->evals_per_ray, fmt_pct(b[0], 32, r->miss_pct), fmt_pct(b[1], 32, r->false_pct),
            fmt_pct(b[2], 32, r->off_pct), fmt_g(b[3], 32, r->dt_med), fmt_g(b[4], 32, r->dt_p99),
            fmt_g(b[5], 32, r->dt_max), fmt_g(b[6], 32, r->ang_med), fmt_g(b[7], 32, r->ang_p99), r->max_colour,
            (unsigned long long)r->disagree);
    }
    out("\nGrazing rays: %llu rays, %llu of them hit in the reference.\n\n", (unsigned long long)dr->grazing_rays,
        (unsigned long long)dr->grazing_ref_hits);
    out("| method | level | prec | miss %% | false %% | >0.1 %% | median \\|dt\\| | p99 | max |\n");
    out("|---|---|---|---|---|---|---|---|---|\n");
    for (ci = 0; ci < NCONF; ci++) {
        const result *r = &dr->r[ci];
        out("| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", configs[ci].method_name, configs[ci].level,
            prec_name(configs[ci].precision), fmt_pct(b[0], 32, r->g_miss_pct), fmt_pct(b[1], 32, r->g_false_pct),
            fmt_pct(b[2], 32, r->g_off_pct), fmt_g(b[3], 32, r->g_med), fmt_g(b[4], 32, r->g_p99),
            fmt_g(b[5], 32, r->g_max));
    }
    if (dr->has_normals) {
        static const char *nm[4] = {"central (h = 1/2)", "forward (h = 1)", "analytic (trilinear gradient)",
                                    "interp_cd (vertex central differences)"};
        int m;
        out("\nNormal methods at the reference hits, angle in degrees against the true sphere normal and "
            "against the trilinear gradient:\n\n");
        out("| normal | vs true: median | p99 | vs trilinear gradient: median | p99 |\n|---|---|---|---|---|\n");
        for (m = 0; m < 4; m++)
            out("| %s | %s | %s | %s | %s |\n", nm[m], fmt_g(b[0], 32, dr->normals[m].vs_true_med),
                fmt_g(b[1], 32, dr->normals[m].vs_true_p99), fmt_g(b[2], 32, dr->normals[m].vs_tri_med),
                fmt_g(b[3], 32, dr->normals[m].vs_tri_p99));
    }
}

static void report_summary(const dataset *ds, const ds_result *dr, int nds)
{
    /* fast, balanced, exact: in double (the default since 0.2), then in float */
    static const int lv_conf[2][3] = {{8, 11, 13}, {1, 4, 6}};
    static const char *title[2] = {"in double (the default precision)", "in float"};
    int k, lv, pr;
    char b[8][32];
    for (pr = 0; pr < 2; pr++) {
        out("\n## Summary: the three levels %s\n\n", title[pr]);
        out("| dataset | level | ms/frame median (min) | vs exact | evals/ray | miss %% | false %% | >0.1 %% | median \\|dt\\| |"
            " p99 | grazing miss %% | grazing p99 |\n");
        out("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for (k = 0; k < nds; k++)
            for (lv = 0; lv < 3; lv++) {
                int c = lv_conf[pr][lv];
                const result *r = &dr[k].r[c];
                const result *ex = &dr[k].r[lv_conf[pr][2]];
                if (c == REF_CONF) {       /* the reference itself: its errors are 0 by construction */
                    out("| %s | %s | %.1f (%.1f) | 1.00x | %.2f | reference | | | | | | |\n", ds[k].name,
                        configs[c].level, r->ms_med, r->ms_min, r->evals_per_ray);
                    continue;
                }
                out("| %s | %s | %.1f (%.1f) | %.2fx | %.2f | %s | %s | %s | %s | %s | %s | %s |\n", ds[k].name,
                    configs[c].level, r->ms_med, r->ms_min, ex->ms_med > 0 ? r->ms_med / ex->ms_med : NAN,
                    r->evals_per_ray,
                    fmt_pct(b[0], 32, r->miss_pct), fmt_pct(b[1], 32, r->false_pct), fmt_pct(b[2], 32, r->off_pct),
                    fmt_g(b[3], 32, r->dt_med), fmt_g(b[4], 32, r->dt_p99), fmt_pct(b[5], 32, r->g_miss_pct),
                    fmt_g(b[6], 32, r->g_p99));
            }
    }
}

static void write_json(const char *path, const options *o, const dataset *ds, const ds_result *dr, int nds,
                       const char *cpu, int argc, char **argv, double load0, double load1)
{
    FILE *f = fopen(path, "w");
    int k, ci, m, i;
    if (!f) { fprintf(stderr, PROG ": cannot write %s\n", path); exit(1); }
    fprintf(f, "{\n \"program\": \"" PROG "\", \"isocast\": ");
    json_str(f, isocast_version_string());
    fprintf(f, ",\n \"argv\": [");
    for (i = 0; i < argc; i++) { if (i) fputs(", ", f); json_str(f, argv[i]); }
    fprintf(f, "],\n \"cpu\": ");
    json_str(f, cpu);
    fprintf(f, ", \"load_average_start\": ");
    json_num(f, load0);
    fprintf(f, ", \"load_average_end\": ");
    json_num(f, load1);
    fprintf(f, ", \"online_cpus\": %ld, \"threads\": %d, \"image\": %d, \"repeat\": %d, \"grazing\": %d,"
               " \"view\": [%g, %g], \"quick\": %d,\n \"datasets\": [\n",
            sysconf(_SC_NPROCESSORS_ONLN), o->threads, o->image, o->repeat, o->grazing, o->phi, o->theta, o->quick);
    for (k = 0; k < nds; k++) {
        fprintf(f, "  {\"name\": ");
        json_str(f, ds[k].name);
        fprintf(f, ", \"desc\": ");
        json_str(f, ds[k].desc);
        fprintf(f, ", \"iso\": %.17g, \"pixels\": %llu, \"rays_entering\": %llu, \"ref_hits\": %llu,"
                   " \"grazing_rays\": %llu, \"grazing_ref_hits\": %llu, \"index_build_ms\": %.3f,\n   \"configs\": [\n",
                ds[k].iso, (unsigned long long)dr[k].pixels, (unsigned long long)dr[k].rays_entering,
                (unsigned long long)dr[k].ref_hits, (unsigned long long)dr[k].grazing_rays,
                (unsigned long long)dr[k].grazing_ref_hits, dr[k].build_ms);
        for (ci = 0; ci < NCONF; ci++) {
            const result *r = &dr[k].r[ci];
            fprintf(f, "    {\"method\": \"%s\", \"level\": \"%s\", \"precision\": \"%s\", \"steps\": %d",
                    configs[ci].method_name, configs[ci].level, prec_name(configs[ci].precision), configs[ci].steps);
#define JF(name, v) do { fprintf(f, ", \"" name "\": "); json_num(f, v); } while (0)
            JF("ms_median", r->ms_med); JF("ms_min", r->ms_min); JF("ms_max", r->ms_max);
            JF("mrays_per_s", r->mrays); JF("evals_per_ray", r->evals_per_ray);
            fprintf(f, ", \"rays_cast\": %llu, \"hits\": %llu", (unsigned long long)r->rays_cast,
                    (unsigned long long)r->hits);
            JF("miss_pct", r->miss_pct); JF("false_pct", r->false_pct); JF("off01_pct", r->off_pct);
            JF("dt_median", r->dt_med); JF("dt_p99", r->dt_p99); JF("dt_max", r->dt_max);
            JF("normal_deg_median", r->ang_med); JF("normal_deg_p99", r->ang_p99);
            fprintf(f, ", \"max_colour_diff\": %d, \"image_vs_trace_disagree\": %llu", r->max_colour,
                    (unsigned long long)r->disagree);
            JF("grazing_miss_pct", r->g_miss_pct); JF("grazing_false_pct", r->g_false_pct);
            JF("grazing_off01_pct", r->g_off_pct); JF("grazing_dt_median", r->g_med);
            JF("grazing_dt_p99", r->g_p99); JF("grazing_dt_max", r->g_max);
            fprintf(f, "}%s\n", ci + 1 < NCONF ? "," : "");
        }
        fprintf(f, "   ]");
        if (dr[k].has_normals) {
            static const char *nm[4] = {"central", "forward", "analytic", "interp_cd"};
            fprintf(f, ",\n   \"normals\": [");
            for (m = 0; m < 4; m++) {
                fprintf(f, "%s{\"method\": \"%s\"", m ? ", " : "", nm[m]);
                JF("vs_true_median", dr[k].normals[m].vs_true_med); JF("vs_true_p99", dr[k].normals[m].vs_true_p99);
                JF("vs_trilinear_median", dr[k].normals[m].vs_tri_med);
                JF("vs_trilinear_p99", dr[k].normals[m].vs_tri_p99);
                fputc('}', f);
            }
            fputc(']', f);
        }
#undef JF
        fprintf(f, "}%s\n", k + 1 < nds ? "," : "");
    }
    fprintf(f, " ]\n}\n");
    if (fclose(f) != 0) { fprintf(stderr, PROG ": cannot write %s\n", path); exit(1); }
}

/* The 1-minute load average (the machine's other work during the run). */
static double load_average(void)
{
    FILE *f = fopen("/proc/loadavg", "r");
    double l = NAN;
    if (!f) return l;
    if (fscanf(f, "%lf", &l) != 1) l = NAN;
    fclose(f);
    return l;
}

static void cpu_model(char *buf, size_t n)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    snprintf(buf, n, "unknown CPU");
    if (!f) return;
    while (fgets(line, sizeof line, f)) {
        char *c = strchr(line, ':');
        if (!strncmp(line, "model name", 10) && c) {
            size_t len;
            c++;
            while (*c == ' ' || *c == '\t') c++;
            len = strlen(c);
            while (len && (c[len - 1] == '\n' || c[len - 1] == ' ')) c[--len] = '\0';
            snprintf(buf, n, "%s", c);
            break;
        }
    }
    fclose(f);
}

int main(int argc, char **argv)
{
    options o;
    dataset ds[8];
    ds_result *dr;
    int nds, k, rc, i;
    char cpu[160];
    double t0, load0, load1;
    rc = parse_options(argc, argv, &o);
    if (rc) return rc == 1 ? 0 : rc;
    if (o.markdown) {
        md_file = fopen(o.markdown, "w");
        if (!md_file) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    }
    cpu_model(cpu, sizeof cpu);
    nds = make_datasets(&o, ds, 8);
    if (nds == 0) { fprintf(stderr, PROG ": no dataset selected\n"); return 2; }
    dr = (ds_result *)xmalloc(sizeof *dr * (size_t)nds);
    t0 = isocast__now_ms();
    load0 = load_average();
    for (k = 0; k < nds; k++) {
        fprintf(stderr, "%s: %s\n", ds[k].name, ds[k].desc);
        run_dataset(&o, &ds[k], &dr[k]);
    }
    load1 = load_average();
    out("# isocast accuracy benchmark\n\n");
    out("- command:");
    for (i = 0; i < argc; i++) out(" %s", argv[i]);
    out("\n- isocast %s, %s, %ld online CPUs, %d render threads, %dx%d image, view phi %g theta %g\n",
        isocast_version_string(), cpu, sysconf(_SC_NPROCESSORS_ONLN), o.threads, o.image, o.image, o.phi, o.theta);
#if defined(__OPTIMIZE__)
    out("- compiler: %s, optimised build\n", __VERSION__);
#else
    out("- compiler: %s, unoptimised build (times are not representative)\n", __VERSION__);
#endif
    out("- time: median of %d frames per configuration after one warm-up pass, passes interleaved over the "
        "configurations; the range is min..max.  Reference: the exact level in double.\n", o.repeat);
    out("- wall time of the whole run: %.0f s; 1-minute load average %.2f at the start, %.2f at the end (%ld CPUs:"
        " above that, other processes shared the machine and the times are noisy)\n",
        (isocast__now_ms() - t0) / 1000.0, load0, load1, sysconf(_SC_NPROCESSORS_ONLN));
    report_summary(ds, dr, nds);
    out("\n## Per dataset\n");
    for (k = 0; k < nds; k++) report_dataset(&ds[k], &dr[k], &o);
    if (o.json) write_json(o.json, &o, ds, dr, nds, cpu, argc, argv, load0, load1);
    if (md_file && fclose(md_file) != 0) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    for (k = 0; k < nds; k++) isocast_volume_release(ds[k].v);
    free(dr);
    return 0;
}
