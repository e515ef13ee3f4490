/* oracle_bench.c - isocast-bench-oracle: the physical-limit row of the peers
 * benchmark (bench/peers/README.md, "The oracle row").
 *
 * It is handed, for every pixel, the cell that isocast's frame hit, and does
 * only the per-pixel work that no traversal can avoid: the camera ray, the
 * ray's start class, the slab interval of that one cell, its 8 corners, the
 * solve (BALANCED in double: the renderer's default), the central-difference
 * normal and the diffuse headlight.  Its frame time is therefore a floor
 * under any ray caster that uses the same solver and normals; the base frame
 * divided by it is what traversal and scheduling cost.
 *
 * White box: it links the static copy of the sources and calls the same
 * solver, normal and shading functions as the renderer, so the floor is
 * measured on the library's own per-cell code and its depth agrees with the
 * frame's (the driver compares them).  Timing: wall and process CPU time per
 * frame, pixels handed out in rows through an atomic counter.
 *
 *   isocast-bench-oracle --volume RAW --dims X,Y,Z --type u8|u16|f32
 *       --spacing X,Y,Z --origin X,Y,Z --iso V --width W --height H
 *       --threads T --eye X,Y,Z --target X,Y,Z --up X,Y,Z --fovy DEG
 *       --cells FILE --frames N [--depth-out FILE]
 * prints {"label", "wall_ms", "cpu_ms", "hits", "handed", "ns_per_hit_cpu",
 * "solve_cases", "solve_ns"} as JSON: solve_ns gives, per accuracy level and
 * precision, the CPU ns and interpolant evaluations of one cell solve over
 * the handed cells (the solve alone, one thread). */
#include "../src/render_internal.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct options {
    const char *volume, *cells, *depth_out, *type;
    uint32_t dims[3];
    double spacing[3], origin[3], eye[3], target[3], up[3];
    double iso, fovy;
    uint32_t width, height, threads, frames;
} options;

typedef struct oracle {
    const isocast_index *index;
    isocast__camera cam;
    isocast__trace_ctx ctx;       /* template; each worker copies it (own counters) */
    isocast__shading shade;
    const uint32_t *cells;        /* per pixel, 0xFFFFFFFF: none */
    uint8_t *rgba;
    float *depth;
    uint32_t next_row;            /* atomic */
    uint64_t shaded;              /* atomic: pixels solved and shaded in the last frame */
} oracle;

static void die(const char *what)
{
    fprintf(stderr, "isocast-bench-oracle: %s\n", what);
    exit(2);
}

static void parse_vec(const char *s, double v[3])
{
    char *end;
    int a;
    for (a = 0; a < 3; a++) {
        v[a] = strtod(s, &end);
        if (end == s || (a < 2 && *end != ',') || (a == 2 && *end != '\0')) die("a vector must be X,Y,Z");
        s = end + 1;
    }
}

static uint32_t parse_u32(const char *s)
{
    char *end;
    unsigned long v = strtoul(s, &end, 10);
    if (end == s || *end != '\0' || v == 0 || v > 0xFFFFFFFFul) die("a count must be a positive integer");
    return (uint32_t)v;
}

static void parse(int argc, char **argv, options *o)
{
    int i;
    double d[3];
    memset(o, 0, sizeof *o);
    o->iso = NAN;
    for (i = 1; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--volume")) o->volume = v;
        else if (!strcmp(k, "--cells")) o->cells = v;
        else if (!strcmp(k, "--depth-out")) o->depth_out = v;
        else if (!strcmp(k, "--type")) o->type = v;
        else if (!strcmp(k, "--dims")) {
            parse_vec(v, d);
            for (int a = 0; a < 3; a++) {
                if (!(d[a] >= 2 && d[a] <= 1e6)) die("--dims: 2..1e6 samples per axis");
                o->dims[a] = (uint32_t)d[a];
            }
        }
        else if (!strcmp(k, "--spacing")) parse_vec(v, o->spacing);
        else if (!strcmp(k, "--origin")) parse_vec(v, o->origin);
        else if (!strcmp(k, "--eye")) parse_vec(v, o->eye);
        else if (!strcmp(k, "--target")) parse_vec(v, o->target);
        else if (!strcmp(k, "--up")) parse_vec(v, o->up);
        else if (!strcmp(k, "--iso")) o->iso = strtod(v, NULL);
        else if (!strcmp(k, "--fovy")) o->fovy = strtod(v, NULL);
        else if (!strcmp(k, "--width")) o->width = parse_u32(v);
        else if (!strcmp(k, "--height")) o->height = parse_u32(v);
        else if (!strcmp(k, "--threads")) o->threads = parse_u32(v);
        else if (!strcmp(k, "--frames")) o->frames = parse_u32(v);
        else die("unknown option (see the comment at the top of oracle_bench.c)");
    }
    if (i != argc) die("every option takes a value");
    if (!o->volume || !o->cells || !o->type || !o->dims[0] || !o->width || !o->height || !o->threads ||
        !o->frames || !isfinite(o->iso) || !(o->fovy > 0.0 && o->fovy < 180.0))
        die("missing option: --volume --cells --type --dims --width --height --threads --frames --iso --fovy");
    if (o->threads > 256) die("--threads: at most 256");
}

static void *read_file(const char *path, size_t want)
{
    FILE *f = fopen(path, "rb");
    void *buf;
    if (!f) { fprintf(stderr, "isocast-bench-oracle: %s: %s\n", path, strerror(errno)); exit(2); }
    buf = malloc(want ? want : 1);
    if (!buf) die("out of memory");
    if (fread(buf, 1, want, f) != want || fgetc(f) != EOF) {
        fprintf(stderr, "isocast-bench-oracle: %s does not hold exactly %zu bytes\n", path, want);
        exit(2);
    }
    fclose(f);
    return buf;
}

/* The solve of one handed cell: what walk.c does for the cell it hits. */
static int solve_cell(const oracle *or, const isocast__trace_ctx *ctx, const isocast__ray *ray, uint32_t id,
                      isocast__hit *hit)
{
    const uint32_t *n = or->index->cells;
    uint32_t c[3];
    double lo[3], hi[3], g[8], ta, tb, iso = ctx->isos.v[0];
    isocast__cell_hit ch;
    int a, i;
    c[0] = id % n[0];
    c[1] = (id / n[0]) % n[1];
    c[2] = id / n[0] / n[1];
    for (a = 0; a < 3; a++) { lo[a] = (double)c[a]; hi[a] = lo[a] + 1.0; }
    if (!isocast__ray_box_d(ray, lo, hi, &ta, &tb)) return 0;
    isocast__load_cell(or->index->samples, c[0], c[1], c[2], g);
    for (i = 0; i < 8; i++) g[i] -= iso;
    for (a = 0; a < 3; a++) {
        hit->a[a] = isocast__local_coord(ray, a, c[a], ta);
        hit->e[a] = isocast__local_coord(ray, a, c[a], tb);
    }
    ch.evals = 0;
    if (!isocast__intersect_cell(g, hit->a, hit->e, ray->ref_inside, &ctx->solver, &ch)) return 0;
    hit->t = ta + ch.s * (tb - ta);
    hit->ta = ta;
    hit->tb = tb;
    hit->cap = -1;
    hit->surface = 0;
    hit->ref = ray->ref_inside;
    for (a = 0; a < 3; a++) {
        hit->cell[a] = c[a];
        hit->local[a] = hit->a[a] + ch.s * (hit->e[a] - hit->a[a]);
    }
    memcpy(hit->g, g, sizeof g);
    return 1;
}

static void *worker(void *arg)
{
    oracle *or = arg;
    isocast__counters count;
    isocast__trace_ctx ctx = or->ctx;
    uint32_t w = or->cam.width, h = or->cam.height, y;
    uint64_t shaded = 0;
    memset(&count, 0, sizeof count);
    ctx.count = &count;
    while ((y = __atomic_fetch_add(&or->next_row, 1u, __ATOMIC_RELAXED)) < h) {
        uint32_t x;
        for (x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            double org[3], dir[3];
            isocast__ray ray;
            isocast__hit hit;
            float nrm[3];
            or->depth[i] = INFINITY;
            if (or->cells[i] == 0xFFFFFFFFu) {
                isocast__shade_background(&or->shade, y, or->rgba + 4 * i);
                continue;
            }
            isocast__camera_ray(&or->cam, (double)x, (double)y, org, dir);   /* adds the half pixel */
            if (!isocast__ray_setup(&ctx, org, dir, 0.0, INFINITY, &ray) ||
                !solve_cell(or, &ctx, &ray, or->cells[i], &hit)) {
                isocast__shade_background(&or->shade, y, or->rgba + 4 * i);
                continue;
            }
            isocast__hit_normal(or->index, or->shade.normal_method, &hit, dir, nrm);
            isocast__shade_diffuse(&or->shade, nrm, dir, or->rgba + 4 * i);
            or->depth[i] = (float)hit.t;
            shaded++;
        }
    }
    __atomic_fetch_add(&or->shaded, shaded, __ATOMIC_RELAXED);
    return NULL;
}

/* ---- the solve alone, per accuracy level and precision ----------------------------
 * Every handed cell's corners, segment and start class are gathered once;
 * then each solver configuration solves all of them, timed on one thread
 * (the median of 5 passes).  This is the "ns per cell solve" of
 * docs/accuracy.md: the part of a hit that the accuracy level changes.      */
typedef struct solve_case { double g[8], a[3], e[3]; int ref; } solve_case;

static size_t gather_cases(const oracle *or, solve_case **out)
{
    uint32_t w = or->cam.width, h = or->cam.height, x, y;
    size_t n = 0, cap = 0;
    solve_case *cs = NULL;
    isocast__counters count;
    isocast__trace_ctx ctx = or->ctx;
    memset(&count, 0, sizeof count);
    ctx.count = &count;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            double org[3], dir[3];
            isocast__ray ray;
            isocast__hit hit;
            if (or->cells[i] == 0xFFFFFFFFu) continue;
            isocast__camera_ray(&or->cam, (double)x, (double)y, org, dir);
            if (!isocast__ray_setup(&ctx, org, dir, 0.0, INFINITY, &ray) || !solve_cell(or, &ctx, &ray, or->cells[i], &hit))
                continue;
            if (n == cap) {
                solve_case *grown;
                cap = cap ? 2 * cap : 4096;
                grown = realloc(cs, cap * sizeof *cs);
                if (!grown) die("out of memory");
                cs = grown;
            }
            memcpy(cs[n].g, hit.g, sizeof hit.g);
            memcpy(cs[n].a, hit.a, sizeof hit.a);
            memcpy(cs[n].e, hit.e, sizeof hit.e);
            cs[n].ref = hit.ref;
            n++;
        }
    *out = cs;
    return n;
}

static double now_ms(clockid_t clock);
static int cmp_double(const void *a, const void *b);

/* Prints "solve_ns": {level_precision: ns per solve, ...} and the mean evaluations. */
static void print_solve_costs(const oracle *or)
{
    static const char *levels[] = {"fast", "balanced", "exact"}, *precs[] = {"float", "double"};
    solve_case *cs = NULL;
    size_t n = gather_cases(or, &cs), i;
    int l, q, pass;
    printf("\"solve_cases\": %zu, \"solve_ns\": {", n);
    for (l = 0; l < 3; l++)
        for (q = 0; q < 2; q++) {
            isocast__solver sv;
            double t[5], sink = 0.0;
            uint64_t evals = 0;
            isocast__solver_for_level(&sv, ISOCAST_ACCURACY_FAST + l);
            sv.precision = q ? ISOCAST_PRECISION_DOUBLE : ISOCAST_PRECISION_FLOAT;
            for (pass = 0; pass < 5; pass++) {
                double t0 = now_ms(CLOCK_THREAD_CPUTIME_ID);
                evals = 0;
                for (i = 0; i < n; i++) {
                    isocast__cell_hit ch;
                    ch.evals = 0;
                    if (isocast__intersect_cell(cs[i].g, cs[i].a, cs[i].e, cs[i].ref, &sv, &ch)) sink += ch.s;
                    evals += ch.evals;
                }
                t[pass] = now_ms(CLOCK_THREAD_CPUTIME_ID) - t0;
            }
            qsort(t, 5, sizeof t[0], cmp_double);
            printf("%s\"%s_%s\": {\"ns\": %.2f, \"evals\": %.3f, \"checksum\": %.6g}", l || q ? ", " : "",
                   levels[l], precs[q], n ? t[2] * 1e6 / (double)n : 0.0, n ? (double)evals / (double)n : 0.0, sink);
        }
    printf("}, ");
    free(cs);
}

static double now_ms(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void print_list(const char *name, const double *v, uint32_t n)
{
    uint32_t i;
    printf("\"%s\": [", name);
    for (i = 0; i < n; i++) printf("%s%.4f", i ? ", " : "", v[i]);
    printf("], ");
}

int main(int argc, char **argv)
{
    options o;
    isocast_volume_desc vd = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *vol = NULL;
    isocast_index *index = NULL;
    isocast__counters unused;
    oracle or;
    size_t bytes, pixels, i;
    uint64_t hits, handed = 0;
    double *wall, *cpu, *sorted;
    pthread_t tid[256];
    uint32_t f, t;
    void *samples;
    int a;

    parse(argc, argv, &o);
    if (!strcmp(o.type, "u8")) vd.type = ISOCAST_SCALAR_U8;
    else if (!strcmp(o.type, "u16")) vd.type = ISOCAST_SCALAR_U16;
    else if (!strcmp(o.type, "f32")) vd.type = ISOCAST_SCALAR_F32;
    else die("--type: u8, u16 or f32");
    bytes = (size_t)o.dims[0] * o.dims[1] * o.dims[2] * isocast_scalar_size(vd.type);
    samples = read_file(o.volume, bytes);
    for (a = 0; a < 3; a++) vd.dims[a] = o.dims[a];
    vd.spacing = (isocast_vec3f){(float)o.spacing[0], (float)o.spacing[1], (float)o.spacing[2]};
    vd.origin = (isocast_vec3f){(float)o.origin[0], (float)o.origin[1], (float)o.origin[2]};
    vd.data = samples;
    vd.data_size = bytes;
    /* copied into the bricked layout, as the peers driver's isocast route does */
    if (isocast_volume_create(&vol, &vd) != ISOCAST_OK || isocast_index_build(&index, vol, NULL) != ISOCAST_OK)
        die(isocast_last_error_message());
    free(samples);

    memset(&or, 0, sizeof or);
    or.index = index;
    pixels = (size_t)o.width * o.height;
    /* The driver sets isocast's camera through the float setters: round the
     * same way so that both trace the same rays. */
    for (a = 0; a < 3; a++) {
        o.eye[a] = (float)o.eye[a];
        o.target[a] = (float)o.target[a];
        o.up[a] = (float)o.up[a];
    }
    o.fovy = (float)o.fovy;
    if (isocast__camera_setup(&or.cam, ISOCAST_PROJECTION_PERSPECTIVE, o.eye, o.target, o.up, o.fovy, 1.0,
                              o.width, o.height) != ISOCAST_OK)
        die(isocast_last_error_message());
    isocast__trace_ctx_init(&or.ctx, index, o.iso, &unused);
    isocast__solver_for_level(&or.ctx.solver, ISOCAST_ACCURACY_BALANCED);
    or.ctx.solver.precision = ISOCAST_PRECISION_DOUBLE;    /* the renderer's default */
    /* the renderer's defaults: central differences, the default surface and ambient */
    or.shade.normal_method = ISOCAST_NORMAL_CENTRAL;
    or.shade.surface[0] = 0.9; or.shade.surface[1] = 0.85; or.shade.surface[2] = 0.75;
    or.shade.ambient = 0.1;
    or.shade.height = o.height;
    or.cells = read_file(o.cells, pixels * sizeof(uint32_t));
    or.rgba = malloc(pixels * 4);
    or.depth = malloc(pixels * sizeof(float));
    wall = calloc(o.frames, sizeof *wall);
    cpu = calloc(o.frames, sizeof *cpu);
    sorted = calloc(o.frames, sizeof *sorted);
    if (!or.rgba || !or.depth || !wall || !cpu || !sorted) die("out of memory");

    for (f = 0; f < o.frames; f++) {
        double w0 = now_ms(CLOCK_MONOTONIC), c0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
        or.next_row = 0;
        or.shaded = 0;
        for (t = 0; t < o.threads; t++)
            if (pthread_create(&tid[t], NULL, worker, &or) != 0) die("cannot start a thread");
        for (t = 0; t < o.threads; t++) pthread_join(tid[t], NULL);
        cpu[f] = now_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
        wall[f] = now_ms(CLOCK_MONOTONIC) - w0;
    }
    for (i = 0; i < pixels; i++) handed += or.cells[i] != 0xFFFFFFFFu;
    hits = or.shaded;   /* the driver fails the row when a handed cell was not solved */
    if (o.depth_out) {
        FILE *df = fopen(o.depth_out, "wb");
        if (!df || fwrite(or.depth, sizeof(float), pixels, df) != pixels || fclose(df) != 0)
            die("cannot write --depth-out");
    }
    memcpy(sorted, cpu, o.frames * sizeof *cpu);
    qsort(sorted, o.frames, sizeof *sorted, cmp_double);
    printf("{\"label\": \"oracle: the handed cell solved (balanced, double), central normal, diffuse\", ");
    print_list("wall_ms", wall, o.frames);
    print_list("cpu_ms", cpu, o.frames);
    print_solve_costs(&or);
    printf("\"hits\": %llu, \"handed\": %llu, \"ns_per_hit_cpu\": %.2f}\n", (unsigned long long)hits,
           (unsigned long long)handed,
           hits ? sorted[o.frames / 2] * 1e6 / (double)hits : 0.0);
    free(wall); free(cpu); free(sorted);
    free(or.rgba); free(or.depth); free((void *)or.cells);
    isocast_index_release(index);
    isocast_volume_release(vol);
    return 0;
}
