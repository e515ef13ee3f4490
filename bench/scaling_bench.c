/* scaling_bench.c - isocast-bench-scaling: multithreaded scalability of Wang &
 * JaJa's hybrid method (the paper's section 5, and section 6.6: Tables 10, 11).
 *
 * For each image size, each of the paper's views (six angles, Far and/or
 * Close), each scheduler and each thread count 1..--threads-max:
 *
 *   schedulers   hybrid + ISOCAST_SCHEDULE_GROUPS  (the paper: weighted W/2,
 *                         W/4, ... groups of Z-ordered 8x8 tiles, default)
 *                hybrid + ISOCAST_SCHEDULE_STATIC  (p equal contiguous bands)
 *                hybrid + ISOCAST_SCHEDULE_DYNAMIC, TILE_SIZE 16 (one 16x16
 *                         tile at a time)
 *                standard mode (its dynamic 16x16 tile scheduler), reference
 *
 *   Table 10     frames per second = 1000 / median time_total_ms, averaged
 *                over the views of a group (far, close, all), and the
 *                parallel efficiency fps(N) / (N * fps(1)) against the same
 *                scheduler's 1-thread run;
 *   Table 11     at the largest thread count: per thread, the rays cast,
 *                traversal steps, cells tested, hits, blocks projected, tasks,
 *                Phase I ms, Phase II ms and their sum, averaged over the
 *                views of a group, with sigma/mean x 100% (population sigma)
 *                across the threads for every column; also the mean over the
 *                views of the per-view sigma/mean.
 *
 * Every time is the median of --repeat frames after one warm-up frame; the
 * per-thread numbers are those of the median frame.  The report goes to
 * stdout as markdown (and to --markdown FILE), every number to --json FILE,
 * progress to stderr.  Only the public API (isocast/isocast.h) is used.
 *
 * Exit status: 0 success (and --help), 1 a library call or an output failed,
 * 2 bad usage. */
#include <isocast/isocast.h>

#include "benchutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#define PROG "isocast-bench-scaling"
#define EXIT_USAGE 2
#define MAX_REPEAT 100
#define MAX_VIEWS 12
#define MAX_IMAGES 8
#define MAX_THREADS 256

const char bench_prog[] = PROG;

/* ==== Options ================================================================ */
typedef struct name_value { const char *name; int value; } name_value;

static const name_value gen_names[] = {
    {"ml", ISOCAST_GEN_MARSCHNER_LOBB}, {"sphere", ISOCAST_GEN_SPHERE}, {"torus", ISOCAST_GEN_TORUS},
    {"nested", ISOCAST_GEN_NESTED_SPHERES}, {"turbulence", ISOCAST_GEN_TURBULENCE}, {NULL, 0}};

enum { VIEWS_FAR = 1, VIEWS_CLOSE = 2, VIEWS_BOTH = 3 };

typedef struct options {
    const char *dataset;
    int gen;
    int size;
    unsigned long long seed;
    double iso;  int has_iso;
    int block, threads_max, views, repeat;
    int images[MAX_IMAGES], nimages;
    const char *markdown, *json;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [options]\n"
        "Thread scaling of the hybrid method per scheduler (Wang & JaJa, section 6.6: Tables 10, 11).\n\n"
        "  --dataset NAME      ml|sphere|torus|nested|turbulence (default ml)\n"
        "  --size N            samples per axis (default 256)\n"
        "  --seed S            generator seed (turbulence; default 0)\n"
        "  --iso V             isovalue (default: the volume's suggested one)\n"
        "  --block 4|8         index block edge (default 4)\n"
        "  --threads-max N     thread counts 1..N are measured (default: online CPUs)\n"
        "  --images A,B,...    square image edges in pixels (default 512,1024)\n"
        "  --views far|close|both  the paper's six angles phi 15,45,75 x theta 22.5,45 (default both)\n"
        "  --repeat N          timed frames per measurement, median after one warm-up (default 5)\n"
        "  --markdown FILE     write the report (markdown tables) to FILE too\n"
        "  --json FILE         write every number as JSON\n"
        "  -h, --help          this text\n\n"
        "Schedulers: hybrid groups (the paper's weighted W/2, W/4 groups of Z-ordered 8x8 tiles),\n"
        "hybrid static (equal contiguous row bands), hybrid dynamic 16x16 (one tile at a time),\n"
        "and the standard mode (dynamic 16x16 tiles) for reference.\n");
}

static int parse_images(const char *a, options *o)
{
    char buf[256], *p, *save = NULL;
    if (strlen(a) >= sizeof buf) return bench_usage_error("--images: list too long");
    snprintf(buf, sizeof buf, "%s", a);
    o->nimages = 0;
    for (p = strtok_r(buf, ",", &save); p; p = strtok_r(NULL, ",", &save)) {
        if (o->nimages == MAX_IMAGES) return bench_usage_error("--images: at most %d sizes", MAX_IMAGES);
        if (bench_parse_int("--images", p, 8, 16384, &o->images[o->nimages])) return -1;
        o->nimages++;
    }
    if (!o->nimages) return bench_usage_error("--images: '%s' names no size", a);
    return 0;
}

/* Returns 0, 1 for --help, or -1 for a usage error. */
static int parse_options(int argc, char **argv, options *o)
{
    int i;
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    memset(o, 0, sizeof *o);
    o->dataset = "ml";
    o->gen = ISOCAST_GEN_MARSCHNER_LOBB;
    o->size = 256;
    o->block = 4;
    o->threads_max = cpus < 1 ? 1 : cpus > MAX_THREADS ? MAX_THREADS : (int)cpus;
    o->views = VIEWS_BOTH;
    o->repeat = 5;
    o->images[0] = 512;
    o->images[1] = 1024;
    o->nimages = 2;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL, *eq;
        char name[32];
        size_t len;
        if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) return 1;
        if (strncmp(arg, "--", 2) != 0) return bench_usage_error("unexpected argument '%s'", arg);
        eq = strchr(arg, '=');
        len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof name) return bench_usage_error("unknown option '%s'", arg);
        memcpy(name, arg, len);
        name[len] = '\0';
        {
            static const char *const known[] = {"--dataset", "--size", "--seed", "--iso", "--block",
                                                "--threads-max", "--images", "--views", "--repeat",
                                                "--markdown", "--json", NULL};
            const char *const *kn;
            for (kn = known; *kn && strcmp(*kn, name) != 0; kn++) {}
            if (!*kn) return bench_usage_error("unknown option '%s'", name);
        }
        if (eq) val = eq + 1;
        else if (i + 1 < argc) val = argv[++i];
        else return bench_usage_error("%s needs a value", name);
        if (!strcmp(name, "--dataset")) {
            const name_value *g;
            for (g = gen_names; g->name && strcmp(g->name, val) != 0; g++) {}
            if (!g->name) return bench_usage_error("--dataset: unknown dataset '%s' (ml|sphere|torus|nested|turbulence)", val);
            o->dataset = g->name;
            o->gen = g->value;
        } else if (!strcmp(name, "--size")) {
            if (bench_parse_int(name, val, 2, 4096, &o->size)) return -1;
        } else if (!strcmp(name, "--seed")) {
            char *end;
            o->seed = strtoull(val, &end, 10);
            if (end == val || *end || *val == '-') return bench_usage_error("--seed: '%s' is not an unsigned integer", val);
        } else if (!strcmp(name, "--iso")) {
            if (bench_parse_double(name, val, &o->iso)) return -1;
            o->has_iso = 1;
        } else if (!strcmp(name, "--block")) {
            if (bench_parse_int(name, val, 4, 8, &o->block) || (o->block != 4 && o->block != 8))
                return bench_usage_error("--block: 4 or 8");
        } else if (!strcmp(name, "--threads-max")) {
            if (bench_parse_int(name, val, 1, MAX_THREADS, &o->threads_max)) return -1;
        } else if (!strcmp(name, "--images")) {
            if (parse_images(val, o)) return -1;
        } else if (!strcmp(name, "--views")) {
            if (!strcmp(val, "far")) o->views = VIEWS_FAR;
            else if (!strcmp(val, "close")) o->views = VIEWS_CLOSE;
            else if (!strcmp(val, "both")) o->views = VIEWS_BOTH;
            else return bench_usage_error("--views: far, close or both");
        } else if (!strcmp(name, "--repeat")) {
            if (bench_parse_int(name, val, 1, MAX_REPEAT, &o->repeat)) return -1;
        } else if (!strcmp(name, "--markdown")) {
            o->markdown = val;
        } else if (!strcmp(name, "--json")) {
            o->json = val;
        } else {
            return bench_usage_error("unknown option '%s'", name);
        }
    }
    return 0;
}

/* ==== Library calls ============================================================ */

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (!p) { fprintf(stderr, PROG ": out of memory\n"); exit(1); }
    return p;
}

/* ==== Schedulers ================================================================ */
typedef struct config {
    const char *name;            /* JSON key */
    const char *label;           /* report */
    int mode, schedule, tile;    /* tile 0: the mode's default */
} config;

#define NCFG 4
static const config cfgs[NCFG] = {
    {"groups", "hybrid groups (W/2, W/4; Z 8x8)", ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_GROUPS, 0},
    {"static", "hybrid static (row bands)", ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_STATIC, 0},
    {"dynamic16", "hybrid dynamic 16x16", ISOCAST_MODE_HYBRID, ISOCAST_SCHEDULE_DYNAMIC, 16},
    {"standard", "standard dynamic 16x16", ISOCAST_MODE_STANDARD, ISOCAST_SCHEDULE_GROUPS, 0}};

static const char *schedule_name(int s)
{
    return s == ISOCAST_SCHEDULE_STATIC ? "static" : s == ISOCAST_SCHEDULE_DYNAMIC ? "dynamic" : "groups";
}

/* ==== Measurements ============================================================== */
typedef struct view {
    char  name[64];              /* "far 15-22.5" */
    const char *group;           /* "far" or "close" */
    float phi, theta, zoom;
} view;

/* One scheduler, view, image size and thread count. */
typedef struct meas {
    int    n, threads, median_frame;
    double *total, *phase1, *sched, *phase2;   /* n samples each */
    double med_total, med_phase1, med_sched, med_phase2, min_total, max_total;
    isocast_frame_stats st;      /* the median frame's statistics */
    isocast_thread_stats *ts;    /* the median frame's per-thread statistics (threads_max only) */
    double cpu_ms, wall_ms;      /* process CPU time and wall time of the timed frames */
    double cpu_util;             /* cpu_ms / (wall_ms x threads): the share of the threads' time on a CPU */
} meas;


/* Population sigma / mean x 100% of n values; NaN when the mean is 0. */
static double cv_pct(const double *v, int n)
{
    double mean = 0.0, var = 0.0;
    int i;
    if (n < 1) return NAN;
    for (i = 0; i < n; i++) mean += v[i] / n;
    if (!(fabs(mean) > 0.0)) return NAN;
    for (i = 0; i < n; i++) var += (v[i] - mean) * (v[i] - mean) / n;
    return 100.0 * sqrt(var) / fabs(mean);
}

static void configure(isocast_renderer *r, const config *c, int threads, const view *v)
{
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, c->mode), "set RENDER_MODE");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_SCHEDULE, c->schedule), "set SCHEDULE");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_TILE_SIZE, c->tile), "set TILE_SIZE");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, threads), "set NUM_THREADS");
    bench_check(isocast_renderer_set_orbit(r, v->phi, v->theta, v->zoom), "isocast_renderer_set_orbit");
}

static double cpu_time_ms(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0) return NAN;
    return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
}

static void frame(isocast_renderer *r, isocast_frame_stats *st)
{
    bench_check(isocast_renderer_render_sync(r, NULL, NULL), "isocast_renderer_render_sync");
    st->size = sizeof *st;
    bench_check(isocast_renderer_get_stats(r, st), "isocast_renderer_get_stats");
}

static void measure(isocast_renderer *r, const view *v, const config *c, int threads, int repeat, int keep_threads,
                    meas *m)
{
    isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT, *sts;
    isocast_thread_stats *tsf = NULL;
    double sorted[MAX_REPEAT], med, cpu0, wall0;
    int i, j;
    m->n = repeat;
    m->threads = threads;
    m->total = (double *)xcalloc((size_t)repeat * 4, sizeof(double));
    m->phase1 = m->total + repeat;
    m->sched = m->phase1 + repeat;
    m->phase2 = m->sched + repeat;
    sts = (isocast_frame_stats *)xcalloc((size_t)repeat, sizeof *sts);
    if (keep_threads) tsf = (isocast_thread_stats *)xcalloc((size_t)repeat * (size_t)threads, sizeof *tsf);
    configure(r, c, threads, v);
    frame(r, &st);                                   /* warm-up */
    cpu0 = cpu_time_ms();
    wall0 = bench_now_ms();
    for (i = 0; i < repeat; i++) {
        frame(r, &sts[i]);
        if (sts[i].num_threads != (uint32_t)threads) {
            fprintf(stderr, PROG ": the frame ran %u threads, not %d\n", sts[i].num_threads, threads);
            exit(1);
        }
        m->total[i] = sts[i].time_total_ms;
        m->phase1[i] = sts[i].time_phase1_ms;
        m->sched[i] = sts[i].time_schedule_ms;
        m->phase2[i] = sts[i].time_phase2_ms;
        for (j = 0; keep_threads && j < threads; j++) {
            isocast_thread_stats *t = &tsf[(size_t)i * (size_t)threads + (size_t)j];
            t->size = sizeof *t;
            bench_check(isocast_renderer_get_thread_stats(r, (uint32_t)j, t), "isocast_renderer_get_thread_stats");
        }
    }
    m->wall_ms = bench_now_ms() - wall0;
    m->cpu_ms = cpu_time_ms() - cpu0;
    m->cpu_util = m->wall_ms > 0 ? m->cpu_ms / (m->wall_ms * threads) : NAN;
    m->med_total = bench_median(m->total, repeat);
    m->med_phase1 = bench_median(m->phase1, repeat);
    m->med_sched = bench_median(m->sched, repeat);
    m->med_phase2 = bench_median(m->phase2, repeat);
    /* The median frame: the one whose total is the (lower) median. */
    memcpy(sorted, m->total, (size_t)repeat * sizeof *sorted);
    qsort(sorted, (size_t)repeat, sizeof *sorted, bench_cmp_double);
    med = sorted[(repeat - 1) / 2];
    m->median_frame = 0;
    for (i = 0; i < repeat; i++)
        if (m->total[i] == med) { m->median_frame = i; break; }
    m->st = sts[m->median_frame];
    m->min_total = sorted[0];
    m->max_total = sorted[repeat - 1];
    if (keep_threads) {
        m->ts = (isocast_thread_stats *)xcalloc((size_t)threads, sizeof *m->ts);
        memcpy(m->ts, &tsf[(size_t)m->median_frame * (size_t)threads], (size_t)threads * sizeof *m->ts);
    }
    free(tsf);
    free(sts);
}

/* ==== Report: stdout + the markdown file ========================================== */

/* An aligned markdown table: header names starting with '<' are left-aligned
 * text columns, the others right-aligned numbers. */
#define CELL 40

/* A number, or "-" when it is not finite. */
static void tbl_num(bench_table *t, int col, const char *fmt, double v)
{
    char buf[CELL];
    if (!isfinite(v)) { bench_tbl_set(t, col, "-"); return; }
    snprintf(buf, sizeof buf, fmt, v);   /* fmt is one of this file's literals */
    bench_tbl_set(t, col, "%s", buf);
}

/* ==== JSON ======================================================================== */

static void json_stats(FILE *f, const isocast_frame_stats *s)
{
    fprintf(f, "{\"frame_id\": %llu, \"width\": %u, \"height\": %u, \"num_threads\": %u, \"render_mode\": %u, "
               "\"rays_cast\": %llu, \"traversal_steps\": %llu, \"cells_tested\": %llu, \"hits\": %llu, "
               "\"misses\": %llu, \"bono_nodes_visited\": %llu, \"blocks_projected\": %llu, "
               "\"lists_empty\": %llu, \"lists_partial\": %llu, \"lists_full\": %llu, "
               "\"miss_after_partial\": %llu, \"miss_after_full\": %llu, \"resumed\": %llu, \"evaluations\": %llu, ",
            (unsigned long long)s->frame_id, s->width, s->height, s->num_threads, s->render_mode,
            (unsigned long long)s->rays_cast, (unsigned long long)s->traversal_steps,
            (unsigned long long)s->cells_tested, (unsigned long long)s->hits, (unsigned long long)s->misses,
            (unsigned long long)s->bono_nodes_visited, (unsigned long long)s->blocks_projected,
            (unsigned long long)s->lists_empty, (unsigned long long)s->lists_partial,
            (unsigned long long)s->lists_full, (unsigned long long)s->miss_after_partial,
            (unsigned long long)s->miss_after_full, (unsigned long long)s->resumed,
            (unsigned long long)s->evaluations);
    fputs("\"time_phase1_ms\": ", f); bench_json_ms(f, s->time_phase1_ms);
    fputs(", \"time_schedule_ms\": ", f); bench_json_ms(f, s->time_schedule_ms);
    fputs(", \"time_phase2_ms\": ", f); bench_json_ms(f, s->time_phase2_ms);
    fputs(", \"time_total_ms\": ", f); bench_json_ms(f, s->time_total_ms);
    fputc('}', f);
}

static void json_thread(FILE *f, uint32_t i, const isocast_thread_stats *t)
{
    fprintf(f, "{\"thread\": %u, \"rays_cast\": %llu, \"traversal_steps\": %llu, \"cells_tested\": %llu, "
               "\"hits\": %llu, \"blocks_projected\": %llu, \"tasks\": %llu, \"time_phase1_ms\": ",
            i, (unsigned long long)t->rays_cast, (unsigned long long)t->traversal_steps,
            (unsigned long long)t->cells_tested, (unsigned long long)t->hits,
            (unsigned long long)t->blocks_projected, (unsigned long long)t->tasks);
    bench_json_ms(f, t->time_phase1_ms);
    fputs(", \"time_phase2_ms\": ", f);
    bench_json_ms(f, t->time_phase2_ms);
    fputc('}', f);
}

static void json_meas(FILE *f, const meas *m, const char *indent)
{
    double rays = (double)m->st.rays_cast;
    int i;
    fprintf(f, "{\"threads\": %d, \"repeat\": %d, \"median_frame\": %d, \"fps\": ", m->threads, m->n,
            m->median_frame);
    bench_json_num(f, m->med_total > 0 ? 1000.0 / m->med_total : NAN);
    fputs(", \"median_total_ms\": ", f); bench_json_ms(f, m->med_total);
    fputs(", \"median_phase1_ms\": ", f); bench_json_ms(f, m->med_phase1);
    fputs(", \"median_schedule_ms\": ", f); bench_json_ms(f, m->med_sched);
    fputs(", \"median_phase2_ms\": ", f); bench_json_ms(f, m->med_phase2);
    fputs(", \"min_total_ms\": ", f); bench_json_ms(f, m->min_total);
    fputs(", \"max_total_ms\": ", f); bench_json_ms(f, m->max_total);
    fprintf(f, ",\n%s \"samples_total_ms\": ", indent); bench_json_array(f, m->total, m->n);
    fputs(", \"samples_phase1_ms\": ", f); bench_json_array(f, m->phase1, m->n);
    fprintf(f, ",\n%s \"samples_schedule_ms\": ", indent); bench_json_array(f, m->sched, m->n);
    fputs(", \"samples_phase2_ms\": ", f); bench_json_array(f, m->phase2, m->n);
    fputs(", \"cpu_ms\": ", f); bench_json_ms(f, m->cpu_ms);
    fputs(", \"wall_ms\": ", f); bench_json_ms(f, m->wall_ms);
    fputs(", \"cpu_util\": ", f); bench_json_num(f, m->cpu_util);
    fprintf(f, ",\n%s \"misses_pct\": ", indent); bench_json_num(f, bench_pct((double)m->st.misses, rays));
    fputs(", \"phase1_pct\": ", f); bench_json_num(f, bench_pct(m->med_phase1, m->med_total));
    fprintf(f, ",\n%s \"stats\": ", indent);
    json_stats(f, &m->st);
    if (m->ts) {
        fprintf(f, ",\n%s \"thread_stats\": [", indent);
        for (i = 0; i < m->threads; i++) {
            fprintf(f, "%s\n%s  ", i ? "," : "", indent);
            json_thread(f, (uint32_t)i, &m->ts[i]);
        }
        fprintf(f, "]");
    }
    fputc('}', f);
}

static void json_view(FILE *f, const view *v)
{
    fputs("{\"name\": ", f);
    bench_json_str(f, v->name);
    fputs(", \"group\": ", f);
    bench_json_str(f, v->group);
    fprintf(f, ", \"phi\": %g, \"theta\": %g, \"zoom\": %g}", v->phi, v->theta, v->zoom);
}

/* ==== Machine ======================================================================= */

/* ==== Aggregates ===================================================================== */
/* The whole result set: meas[((img * nviews + v) * NCFG + c) * tmax + (t - 1)]. */
typedef struct results {
    int nimages, nviews, tmax;
    const view *views;
    meas *m;
} results;

static meas *at(const results *R, int img, int v, int c, int t)
{
    return &R->m[(((size_t)img * (size_t)R->nviews + (size_t)v) * NCFG + (size_t)c) * (size_t)R->tmax +
                 (size_t)(t - 1)];
}

static const char *const group_names[3] = {"far", "close", "all"};

static int in_group(const view *v, int g) { return g == 2 || !strcmp(v->group, group_names[g]); }

static int group_count(const results *R, int g)
{
    int v, n = 0;
    for (v = 0; v < R->nviews; v++) n += in_group(&R->views[v], g);
    return n;
}

/* Mean over the views of a group: Table 10's frame rate and a few companions. */
typedef struct gmean {
    int    views;
    double fps, ms, phase1_ms, phase2_ms, misses_pct, steps, rays, cpu_util;
    double efficiency, speedup;  /* against the same scheduler's 1-thread fps */
} gmean;

static void group_mean(const results *R, int img, int c, int t, int g, gmean *out)
{
    int v;
    memset(out, 0, sizeof *out);
    for (v = 0; v < R->nviews; v++) {
        const meas *m;
        if (!in_group(&R->views[v], g)) continue;
        m = at(R, img, v, c, t);
        out->views++;
        out->fps += m->med_total > 0 ? 1000.0 / m->med_total : 0.0;
        out->ms += m->med_total;
        out->phase1_ms += m->med_phase1;
        out->phase2_ms += m->med_phase2;
        out->misses_pct += bench_pct((double)m->st.misses, (double)m->st.rays_cast);
        out->steps += (double)m->st.traversal_steps;
        out->rays += (double)m->st.rays_cast;
        out->cpu_util += m->cpu_util;
    }
    if (!out->views) {
        out->fps = out->ms = out->efficiency = out->speedup = NAN;
        return;
    }
    out->fps /= out->views;
    out->ms /= out->views;
    out->phase1_ms /= out->views;
    out->phase2_ms /= out->views;
    out->misses_pct /= out->views;
    out->steps /= out->views;
    out->rays /= out->views;
    out->cpu_util /= out->views;
    if (t == 1) {
        out->efficiency = 1.0;
        out->speedup = 1.0;
    } else {
        gmean one;
        group_mean(R, img, c, 1, g, &one);
        out->speedup = one.fps > 0 ? out->fps / one.fps : NAN;
        out->efficiency = out->speedup / t;
    }
}

/* Table 11: per-thread columns. */
enum { F_RAYS, F_STEPS, F_CELLS, F_HITS, F_BLOCKS, F_TASKS, F_P1, F_P2, F_TOT, NF };
static const char *const field_names[NF] = {"rays_cast", "traversal_steps", "cells_tested", "hits",
                                            "blocks_projected", "tasks", "phase1_ms", "phase2_ms", "total_ms"};

static double tfield(const isocast_thread_stats *t, int f)
{
    switch (f) {
    case F_RAYS: return (double)t->rays_cast;
    case F_STEPS: return (double)t->traversal_steps;
    case F_CELLS: return (double)t->cells_tested;
    case F_HITS: return (double)t->hits;
    case F_BLOCKS: return (double)t->blocks_projected;
    case F_TASKS: return (double)t->tasks;
    case F_P1: return t->time_phase1_ms;
    case F_P2: return t->time_phase2_ms;
    default: return t->time_phase1_ms + t->time_phase2_ms;
    }
}

/* Per thread, the mean over the group's views (val[thread * NF + f]); the
 * sigma/mean across threads of those means (cv); and the mean over the views
 * of each view's own sigma/mean (cvv). */
typedef struct ttable {
    int     threads, views;
    double *val;
    double  cv[NF], cvv[NF];
} ttable;

static void thread_table(const results *R, int img, int c, int g, ttable *tt)
{
    int t = R->tmax, v, j, f, ncv[NF];
    double *col = (double *)xcalloc((size_t)t, sizeof *col);
    memset(tt, 0, sizeof *tt);
    tt->threads = t;
    tt->val = (double *)xcalloc((size_t)t * NF, sizeof *tt->val);
    memset(ncv, 0, sizeof ncv);
    for (v = 0; v < R->nviews; v++) {
        const meas *m;
        if (!in_group(&R->views[v], g)) continue;
        m = at(R, img, v, c, t);
        if (!m->ts) continue;
        tt->views++;
        for (f = 0; f < NF; f++) {
            double cv;
            for (j = 0; j < t; j++) {
                col[j] = tfield(&m->ts[j], f);
                tt->val[j * NF + f] += col[j];
            }
            cv = cv_pct(col, t);
            if (isfinite(cv)) { tt->cvv[f] += cv; ncv[f]++; }
        }
    }
    for (f = 0; f < NF; f++) {
        for (j = 0; j < t; j++) {
            if (tt->views) tt->val[j * NF + f] /= tt->views;
            col[j] = tt->val[j * NF + f];
        }
        tt->cv[f] = cv_pct(col, t);
        tt->cvv[f] = ncv[f] ? tt->cvv[f] / ncv[f] : NAN;
    }
    free(col);
}

static void json_fields(FILE *f, const double *v)
{
    int i;
    fputc('{', f);
    for (i = 0; i < NF; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", field_names[i]);
        bench_json_num(f, v[i]);
    }
    fputc('}', f);
}

/* ==== Main ============================================================================ */
int main(int argc, char **argv)
{
    options o;
    bench_machine mach;
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_index_desc xd = ISOCAST_INDEX_DESC_INIT;
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    isocast_index_info xi = ISOCAST_INDEX_INFO_INIT;
    isocast_volume *vol = NULL;
    isocast_index *idx = NULL;
    isocast_renderer *r = NULL;
    view views[MAX_VIEWS];
    results R;
    int nviews = 0, i, v, c, t, g, img, rc, k, packet, adaptive, hits_mismatch = 0, ngroups_present = 0;
    int groups_present[3];
    double iso, gen_ms, t0, t_start, *spreads, spread_median = NAN, worst = 0.0;
    size_t nspreads = 0, nmeas;
    char cmd[2048], worst_where[160] = "-";
    FILE *jf = NULL;
    static const float phis[3] = {15.0f, 45.0f, 75.0f}, thetas[2] = {22.5f, 45.0f};

    rc = parse_options(argc, argv, &o);
    if (rc == 1) { usage(stdout); return 0; }
    if (rc < 0) return EXIT_USAGE;
    bench_command_line(cmd, sizeof cmd, argc, argv);
    bench_machine_info(&mach);

    /* Views: the paper's six angles at Far (zoom 1) and/or Close (zoom 4). */
    for (i = 0; i < 2; i++) {
        int a, b;
        float zoom = i == 0 ? 1.0f : 4.0f;
        if (!(o.views & (i == 0 ? VIEWS_FAR : VIEWS_CLOSE))) continue;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 2; b++) {
                view *w = &views[nviews++];
                w->group = i == 0 ? "far" : "close";
                w->phi = phis[a];
                w->theta = thetas[b];
                w->zoom = zoom;
                snprintf(w->name, sizeof w->name, "%s %g-%g", w->group, w->phi, w->theta);
            }
    }

    /* Volume, index, renderer. */
    fprintf(stderr, PROG ": generating %s %d^3 ...\n", o.dataset, o.size);
    gd.generator = (isocast_generator)o.gen;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = (uint32_t)o.size;
    gd.seed = (uint64_t)o.seed;
    t0 = bench_now_ms();
    bench_check(isocast_volume_generate(&vol, &gd), "isocast_volume_generate");
    gen_ms = bench_now_ms() - t0;
    bench_check(isocast_volume_get_info(vol, &vi), "isocast_volume_get_info");
    xd.block_size = (uint32_t)o.block;
    bench_check(isocast_index_build(&idx, vol, &xd), "isocast_index_build");
    bench_check(isocast_index_get_info(idx, &xi), "isocast_index_get_info");
    bench_check(isocast_renderer_create(&r, idx), "isocast_renderer_create");
    if (o.has_iso) bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, o.iso), "set ISOVALUE");
    {
        int32_t val;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_K, &val), "get HYBRID_K");
        k = (int)val;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_PACKET, &val), "get HYBRID_PACKET");
        packet = (int)val;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_ADAPTIVE, &val), "get HYBRID_ADAPTIVE");
        adaptive = (int)val;
        bench_check(isocast_renderer_get_double(r, ISOCAST_PARAM_ISOVALUE, &iso), "get ISOVALUE");
    }

    /* Measure: image -> view -> scheduler -> threads 1..N, so that a
     * scheduler's 1-thread and N-thread runs of one view are adjacent in time. */
    R.nimages = o.nimages;
    R.nviews = nviews;
    R.tmax = o.threads_max;
    R.views = views;
    nmeas = (size_t)o.nimages * (size_t)nviews * NCFG * (size_t)o.threads_max;
    R.m = (meas *)xcalloc(nmeas, sizeof *R.m);
    t_start = bench_now_ms();
    for (img = 0; img < o.nimages; img++) {
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o.images[img]), "set IMAGE_WIDTH");
        bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o.images[img]), "set IMAGE_HEIGHT");
        for (v = 0; v < nviews; v++) {
            fprintf(stderr, PROG ": %d^2 [%d/%d] %s:", o.images[img], v + 1, nviews, views[v].name);
            for (c = 0; c < NCFG; c++) {
                fprintf(stderr, " %s", cfgs[c].name);
                for (t = 1; t <= o.threads_max; t++) {
                    meas *m = at(&R, img, v, c, t);
                    measure(r, &views[v], &cfgs[c], t, o.repeat, t == o.threads_max, m);
                    fprintf(stderr, " %.0f", m->med_total);
                    if (m->st.hits != at(&R, img, v, 0, 1)->st.hits) {
                        hits_mismatch++;
                        fprintf(stderr, "\n" PROG ": warning: %d^2 %s %s %d threads: hits %llu != %llu\n",
                                o.images[img], views[v].name, cfgs[c].name, t, (unsigned long long)m->st.hits,
                                (unsigned long long)at(&R, img, v, 0, 1)->st.hits);
                    }
                }
            }
            fprintf(stderr, " ms\n");
        }
    }
    fprintf(stderr, PROG ": measured in %.0f s\n", (bench_now_ms() - t_start) / 1000.0);
    mach.have_load = mach.have_load && bench_read_loadavg(mach.load_after);

    /* Timing spread over the repeats, to flag a noisy machine. */
    spreads = (double *)xcalloc(nmeas, sizeof *spreads);
    for (img = 0; img < o.nimages; img++)
        for (v = 0; v < nviews; v++)
            for (c = 0; c < NCFG; c++)
                for (t = 1; t <= o.threads_max; t++) {
                    const meas *m = at(&R, img, v, c, t);
                    double s = m->med_total > 0 ? (m->max_total - m->min_total) / m->med_total : 0.0;
                    spreads[nspreads++] = s;
                    if (s > worst) {
                        worst = s;
                        snprintf(worst_where, sizeof worst_where, "%d^2 %.63s %.15s %d thread%s", o.images[img],
                                 views[v].name, cfgs[c].name, t, t == 1 ? "" : "s");
                    }
                }
    if (nspreads) {
        qsort(spreads, nspreads, sizeof *spreads, bench_cmp_double);
        spread_median = 0.5 * (spreads[(nspreads - 1) / 2] + spreads[nspreads / 2]);
    }
    free(spreads);
    for (g = 0; g < 3; g++)
        if (group_count(&R, g) && (g < 2 || o.views == VIEWS_BOTH)) groups_present[ngroups_present++] = g;

    /* ---- Report ---- */
    if (o.markdown) {
        bench_md = fopen(o.markdown, "w");
        if (!bench_md) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    }
    bench_out("# isocast scaling benchmark: %s %d^3, 1..%d threads\n\n", o.dataset, o.size, o.threads_max);
    bench_out("- command: `%s`\n", cmd);
    bench_out("- isocast %s; %s; %ld online CPUs", isocast_version_string(), mach.cpu_model, mach.online_cpus);
    if (mach.have_un) bench_out("; %s %s %s", mach.un.sysname, mach.un.release, mach.un.machine);
    bench_out("; %s\n", mach.timestamp);
    bench_out_loadavg(&mach);
    bench_out("- volume: %s %ux%ux%u (seed %llu, generated in %.0f ms), isovalue %g; index: block %u, %llu blocks, "
        "%llu BONO nodes (depth %u), built in %.0f ms\n",
        o.dataset, vi.dims[0], vi.dims[1], vi.dims[2], o.seed, gen_ms, iso, xi.block_size,
        (unsigned long long)xi.num_blocks, (unsigned long long)xi.num_bono_nodes, xi.bono_depth, xi.build_ms);
    bench_out("- frames: median of %d after one warm-up; fps = 1000 / median time_total_ms (render() to DONE), "
        "averaged over the views of a group; efficiency = fps(N) / (N x fps(1)) of the same scheduler; "
        "hybrid k %d, packet %d, adaptive %s\n",
        o.repeat, k, packet, adaptive ? "auto" : "off");
    bench_out("- schedulers: **groups** = the paper's weighted W/2, W/4, ... groups of Z-ordered 8x8 tiles; "
        "**static** = %d equal contiguous bands of 8x8-tile rows; **dynamic16** = one 16x16 tile at a time; "
        "**standard** = the standard mode (one ray per pixel, dynamic 16x16 tiles)\n\n", o.threads_max);

    for (img = 0; img < o.nimages; img++) {
        const char *head[BENCH_MAX_COLS];
        static const char *const fps_h[3] = {"far fps", "close fps", "all fps"};
        static const char *const eff_h[3] = {"far eff %", "close eff %", "all eff %"};
        static const char *const ms_h[3] = {"far ms", "close ms", "all ms"};
        bench_table tb;
        int nc = 0, q;
        head[nc++] = "<scheduler";
        head[nc++] = "threads";
        for (q = 0; q < ngroups_present; q++) {
            head[nc++] = fps_h[groups_present[q]];
            head[nc++] = eff_h[groups_present[q]];
        }
        for (q = 0; q < ngroups_present && q < 2; q++) head[nc++] = ms_h[groups_present[q]];
        head[nc++] = "Phase I %";
        head[nc++] = "misses %";
        head[nc++] = "CPU %";
        bench_out("## Frame rate and parallel efficiency, %dx%d (Table 10)\n\n", o.images[img], o.images[img]);
        bench_tbl_init(&tb, nc, head, CELL);
        for (c = 0; c < NCFG; c++)
            for (t = 1; t <= o.threads_max; t++) {
                gmean gm;
                int col = 0, gl = groups_present[ngroups_present - 1];
                bench_tbl_row(&tb);
                bench_tbl_set(&tb, col++, "%s", t == 1 ? cfgs[c].label : "");
                bench_tbl_set(&tb, col++, "%d", t);
                for (q = 0; q < ngroups_present; q++) {
                    group_mean(&R, img, c, t, groups_present[q], &gm);
                    tbl_num(&tb, col++, "%.2f", gm.fps);
                    tbl_num(&tb, col++, "%.1f", 100.0 * gm.efficiency);
                }
                for (q = 0; q < ngroups_present && q < 2; q++) {
                    group_mean(&R, img, c, t, groups_present[q], &gm);
                    tbl_num(&tb, col++, "%.1f", gm.ms);
                }
                group_mean(&R, img, c, t, gl, &gm);
                if (cfgs[c].mode == ISOCAST_MODE_HYBRID) tbl_num(&tb, col++, "%.1f", bench_pct(gm.phase1_ms, gm.ms));
                else bench_tbl_set(&tb, col++, "-");
                tbl_num(&tb, col++, "%.1f", gm.misses_pct);
                tbl_num(&tb, col++, "%.0f", 100.0 * gm.cpu_util);
            }
        bench_tbl_print(&tb);
    }
    bench_out("Phase I %%, misses %% (of the rays cast) and CPU %% are over the %s views. CPU %% = process CPU time / "
        "(wall time x threads) over the timed frames: below 100%% the threads were waiting for a core (other "
        "load on the machine) or idle at the frame's barriers.\n\n",
        group_names[groups_present[ngroups_present - 1]]);

    {
        static const char *const head[9] = {"<scheduler", "image", "far eff %", "close eff %", "all eff %",
                                            "Phase II sigma/mean % far", "Phase II sigma/mean % close",
                                            "total sigma/mean % far", "total sigma/mean % close"};
        bench_table tb;
        bench_out("## Summary at %d threads: parallel efficiency and Phase II balance\n\n", o.threads_max);
        bench_tbl_init(&tb, 9, head, CELL);
        for (c = 0; c < NCFG; c++)
            for (img = 0; img < o.nimages; img++) {
                bench_tbl_row(&tb);
                bench_tbl_set(&tb, 0, "%s", img == 0 ? cfgs[c].name : "");
                bench_tbl_set(&tb, 1, "%d^2", o.images[img]);
                for (g = 0; g < 3; g++) {
                    gmean gm;
                    if (!group_count(&R, g) || (g == 2 && o.views != VIEWS_BOTH)) { bench_tbl_set(&tb, 2 + g, "-"); continue; }
                    group_mean(&R, img, c, o.threads_max, g, &gm);
                    tbl_num(&tb, 2 + g, "%.1f", 100.0 * gm.efficiency);
                }
                for (g = 0; g < 2; g++) {
                    ttable tt;
                    if (!group_count(&R, g)) { bench_tbl_set(&tb, 5 + g, "-"); bench_tbl_set(&tb, 7 + g, "-"); continue; }
                    thread_table(&R, img, c, g, &tt);
                    tbl_num(&tb, 5 + g, "%.2f", tt.cvv[F_P2]);
                    tbl_num(&tb, 7 + g, "%.2f", tt.cvv[F_TOT]);
                    free(tt.val);
                }
            }
        bench_tbl_print(&tb);
        bench_out("sigma/mean here is the mean over the views of each view's per-thread sigma/mean (population "
            "sigma; median frame). Efficiency = fps(%d) / (%d x fps(1)) of the group's mean fps.\n\n",
            o.threads_max, o.threads_max);
    }

    for (img = 0; img < o.nimages; img++) {
        static const char *const head[12] = {"<scheduler", "<views", "<thread", "rays cast", "traversal steps",
                                             "cells tested", "hits", "blocks projected", "tasks", "Phase I ms",
                                             "Phase II ms", "total ms"};
        static const char *const fmt[NF] = {"%.0f", "%.0f", "%.0f", "%.0f", "%.0f", "%.1f", "%.1f", "%.1f", "%.1f"};
        bench_table tb;
        bench_out("## Per-thread work at %d threads, %dx%d (Table 11)\n\n", o.threads_max, o.images[img], o.images[img]);
        bench_tbl_init(&tb, 12, head, CELL);
        for (c = 0; c < NCFG; c++)
            for (g = 0; g < 2; g++) {
                ttable tt;
                int j, f;
                if (!group_count(&R, g)) continue;
                thread_table(&R, img, c, g, &tt);
                for (j = 0; j < tt.threads; j++) {
                    bench_tbl_row(&tb);
                    bench_tbl_set(&tb, 0, "%s", j == 0 && g == groups_present[0] ? cfgs[c].name : "");
                    bench_tbl_set(&tb, 1, "%s", j == 0 ? group_names[g] : "");
                    bench_tbl_set(&tb, 2, "%d", j);
                    for (f = 0; f < NF; f++) tbl_num(&tb, 3 + f, fmt[f], tt.val[j * NF + f]);
                }
                bench_tbl_row(&tb);
                bench_tbl_set(&tb, 2, "sigma/mean %%");
                for (f = 0; f < NF; f++) tbl_num(&tb, 3 + f, "%.2f", tt.cv[f]);
                bench_tbl_row(&tb);
                bench_tbl_set(&tb, 2, "per view: sigma/mean %%");
                for (f = 0; f < NF; f++) tbl_num(&tb, 3 + f, "%.2f", tt.cvv[f]);
                free(tt.val);
            }
        bench_tbl_print(&tb);
    }
    bench_out("Per thread: the median frame's counters and busy times (Phase II includes shading), averaged over "
        "the group's views; total = Phase I + Phase II busy time of the thread. \"sigma/mean %%\" is across "
        "the threads of those means, \"per view\" the mean over the views of each view's sigma/mean.\n\n");

    for (img = 0; img < o.nimages; img++) {
        static const char *const head[9] = {"<view", "<scheduler", "ms 1 thread", "ms N threads", "fps 1",
                                            "fps N", "speedup", "eff %", "hits"};
        bench_table tb;
        const int tm = o.threads_max;
        bench_out("## Per view, %dx%d (N = %d)\n\n", o.images[img], o.images[img], tm);
        bench_tbl_init(&tb, 9, head, CELL);
        for (v = 0; v < nviews; v++)
            for (c = 0; c < NCFG; c++) {
                const meas *m1 = at(&R, img, v, c, 1), *mn = at(&R, img, v, c, tm);
                double f1 = m1->med_total > 0 ? 1000.0 / m1->med_total : NAN;
                double fn = mn->med_total > 0 ? 1000.0 / mn->med_total : NAN;
                bench_tbl_row(&tb);
                bench_tbl_set(&tb, 0, "%s", c == 0 ? views[v].name : "");
                bench_tbl_set(&tb, 1, "%s", cfgs[c].name);
                tbl_num(&tb, 2, "%.1f", m1->med_total);
                tbl_num(&tb, 3, "%.1f", mn->med_total);
                tbl_num(&tb, 4, "%.2f", f1);
                tbl_num(&tb, 5, "%.2f", fn);
                tbl_num(&tb, 6, "%.2f", fn / f1);
                tbl_num(&tb, 7, "%.1f", 100.0 * fn / (tm * f1));
                bench_tbl_set(&tb, 8, "%llu", (unsigned long long)mn->st.hits);
            }
        bench_tbl_print(&tb);
    }
    bench_out("Hits %s.\n", hits_mismatch ? "DIFFER between schedulers or thread counts in some runs (see stderr)"
                                    : "agree across every scheduler and thread count in every view");
    bench_out("Timing spread (max - min) / median over the %d repeats: median %.1f%%, worst %.1f%% (%s).\n", o.repeat,
        100.0 * spread_median, 100.0 * worst, worst_where);
    if (bench_md && fclose(bench_md) != 0) { fprintf(stderr, PROG ": error writing %s\n", o.markdown); return 1; }
    bench_md = NULL;

    /* ---- JSON ---- */
    if (o.json) {
        jf = fopen(o.json, "w");
        if (!jf) { fprintf(stderr, PROG ": cannot write %s\n", o.json); return 1; }
        fprintf(jf, "{\n \"benchmark\": \"" PROG "\",\n \"isocast_version\": ");
        bench_json_str(jf, isocast_version_string());
        fputs(",\n \"command\": ", jf);
        bench_json_str(jf, cmd);
        fputs(",\n \"argv\": [", jf);
        for (i = 0; i < argc; i++) {
            if (i) fputs(", ", jf);
            bench_json_str(jf, argv[i]);
        }
        fputs("],\n \"timestamp_utc\": ", jf);
        bench_json_str(jf, mach.timestamp);
        fputs(",\n \"machine\": ", jf);
        bench_json_machine(jf, &mach);
        fputs(",\n", jf);
        fprintf(jf, " \"settings\": {\"dataset\": \"%s\", \"size\": %d, \"seed\": %llu, \"isovalue\": ", o.dataset,
                o.size, o.seed);
        bench_json_num(jf, iso);
        fprintf(jf, ", \"block\": %d, \"threads_max\": %d, \"images\": [", o.block, o.threads_max);
        for (img = 0; img < o.nimages; img++) fprintf(jf, "%s%d", img ? ", " : "", o.images[img]);
        fprintf(jf, "], \"views\": \"%s\", \"repeat\": %d, \"warmup\": 1, \"k\": %d, \"packet\": %d, "
                    "\"adaptive\": %d, \"sigma\": \"population\"},\n",
                o.views == VIEWS_FAR ? "far" : o.views == VIEWS_CLOSE ? "close" : "both", o.repeat, k, packet,
                adaptive);
        fprintf(jf, " \"volume\": {\"dims\": [%u, %u, %u], \"type\": %d, \"value_min\": ", vi.dims[0], vi.dims[1],
                vi.dims[2], (int)vi.type);
        bench_json_num(jf, vi.value_min);
        fputs(", \"value_max\": ", jf); bench_json_num(jf, vi.value_max);
        fputs(", \"suggested_isovalue\": ", jf); bench_json_num(jf, vi.suggested_isovalue);
        fprintf(jf, ", \"sample_bytes\": %llu, \"generate_ms\": ", (unsigned long long)vi.sample_bytes);
        bench_json_ms(jf, gen_ms);
        fprintf(jf, "},\n \"index\": {\"block_size\": %u, \"blocks\": [%u, %u, %u], \"num_blocks\": %llu, "
                    "\"num_bono_nodes\": %llu, \"bono_depth\": %u, \"index_bytes\": %llu, \"build_ms\": ",
                xi.block_size, xi.blocks[0], xi.blocks[1], xi.blocks[2], (unsigned long long)xi.num_blocks,
                (unsigned long long)xi.num_bono_nodes, xi.bono_depth, (unsigned long long)xi.index_bytes);
        bench_json_ms(jf, xi.build_ms);
        fputs("},\n \"schedulers\": [", jf);
        for (c = 0; c < NCFG; c++) {
            fprintf(jf, "%s\n  {\"name\": \"%s\", \"label\": ", c ? "," : "", cfgs[c].name);
            bench_json_str(jf, cfgs[c].label);
            fprintf(jf, ", \"render_mode\": \"%s\", \"schedule\": \"%s\", \"tile_size\": %d}",
                    cfgs[c].mode == ISOCAST_MODE_HYBRID ? "hybrid" : "standard",
                    cfgs[c].mode == ISOCAST_MODE_HYBRID ? schedule_name(cfgs[c].schedule) : "dynamic",
                    cfgs[c].tile ? cfgs[c].tile : cfgs[c].mode == ISOCAST_MODE_HYBRID ? 8 : 16);
        }
        fputs("\n ],\n \"views\": [", jf);
        for (v = 0; v < nviews; v++) {
            fputs(v ? ", " : "", jf);
            json_view(jf, &views[v]);
        }
        fputs("],\n \"results\": [", jf);
        for (img = 0; img < o.nimages; img++) {
            fprintf(jf, "%s\n  {\"image\": %d, \"schedulers\": [", img ? "," : "", o.images[img]);
            for (c = 0; c < NCFG; c++) {
                fprintf(jf, "%s\n   {\"name\": \"%s\", \"threads\": [", c ? "," : "", cfgs[c].name);
                for (t = 1; t <= o.threads_max; t++) {
                    int q;
                    fprintf(jf, "%s\n    {\"threads\": %d, \"means\": [", t > 1 ? "," : "", t);
                    for (q = 0; q < ngroups_present; q++) {
                        gmean gm;
                        group_mean(&R, img, c, t, groups_present[q], &gm);
                        fprintf(jf, "%s{\"group\": \"%s\", \"views\": %d, \"fps\": ", q ? ", " : "",
                                group_names[groups_present[q]], gm.views);
                        bench_json_num(jf, gm.fps);
                        fputs(", \"ms\": ", jf); bench_json_ms(jf, gm.ms);
                        fputs(", \"speedup\": ", jf); bench_json_num(jf, gm.speedup);
                        fputs(", \"efficiency\": ", jf); bench_json_num(jf, gm.efficiency);
                        fputs(", \"phase1_ms\": ", jf); bench_json_ms(jf, gm.phase1_ms);
                        fputs(", \"phase2_ms\": ", jf); bench_json_ms(jf, gm.phase2_ms);
                        fputs(", \"phase1_pct\": ", jf); bench_json_num(jf, bench_pct(gm.phase1_ms, gm.ms));
                        fputs(", \"misses_pct\": ", jf); bench_json_num(jf, gm.misses_pct);
                        fputs(", \"traversal_steps\": ", jf); bench_json_num(jf, gm.steps);
                        fputs(", \"rays_cast\": ", jf); bench_json_num(jf, gm.rays);
                        fputs(", \"cpu_util\": ", jf); bench_json_num(jf, gm.cpu_util);
                        fputc('}', jf);
                    }
                    fputs("],\n     \"views\": [", jf);
                    for (v = 0; v < nviews; v++) {
                        const meas *m = at(&R, img, v, c, t), *m1 = at(&R, img, v, c, 1);
                        double f1 = m1->med_total > 0 ? 1000.0 / m1->med_total : NAN;
                        double fn = m->med_total > 0 ? 1000.0 / m->med_total : NAN;
                        fprintf(jf, "%s\n      {\"view\": ", v ? "," : "");
                        bench_json_str(jf, views[v].name);
                        fputs(", \"efficiency\": ", jf);
                        bench_json_num(jf, fn / (t * f1));
                        fputs(",\n       \"run\": ", jf);
                        json_meas(jf, m, "       ");
                        fputc('}', jf);
                    }
                    fputs("]}", jf);
                }
                fputs("],\n    \"per_thread\": [", jf);
                {
                    int first = 1;
                    for (g = 0; g < 2; g++) {
                        ttable tt;
                        int j;
                        if (!group_count(&R, g)) continue;
                        thread_table(&R, img, c, g, &tt);
                        fprintf(jf, "%s\n     {\"group\": \"%s\", \"threads\": %d, \"views\": %d, \"mean_over_views\": [",
                                first ? "" : ",", group_names[g], tt.threads, tt.views);
                        first = 0;
                        for (j = 0; j < tt.threads; j++) {
                            fprintf(jf, "%s\n      ", j ? "," : "");
                            json_fields(jf, &tt.val[j * NF]);
                        }
                        fputs("],\n      \"sigma_over_mean_pct\": ", jf);
                        json_fields(jf, tt.cv);
                        fputs(",\n      \"per_view_sigma_over_mean_pct_mean\": ", jf);
                        json_fields(jf, tt.cvv);
                        fputc('}', jf);
                        free(tt.val);
                    }
                }
                fputs("]}", jf);
            }
            fputs("]}", jf);
        }
        fprintf(jf, "\n ],\n \"hits_mismatches\": %d,\n \"timing_spread\": {\"median\": ", hits_mismatch);
        bench_json_num(jf, spread_median);
        fputs(", \"worst\": ", jf);
        bench_json_num(jf, worst);
        fputs(", \"worst_at\": ", jf);
        bench_json_str(jf, worst_where);
        fputs("}\n}\n", jf);
        if (fclose(jf) != 0) { fprintf(stderr, PROG ": error writing %s\n", o.json); return 1; }
        fprintf(stderr, PROG ": wrote %s\n", o.json);
    }
    if (o.markdown) fprintf(stderr, PROG ": wrote %s\n", o.markdown);

    for (i = 0; i < (int)nmeas; i++) {
        free(R.m[i].total);
        free(R.m[i].ts);
    }
    free(R.m);
    isocast_renderer_release(r);
    isocast_index_release(idx);
    isocast_volume_release(vol);
    return 0;
}
