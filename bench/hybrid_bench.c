/* hybrid_bench.c - isocast-bench-hybrid: the standard method against Wang &
 * JaJa's hybrid method on a generated volume, in the shape of the paper's
 * section 6 (Table 5: traversal steps; Fig. 3: time against the list bound k;
 * Fig. 4/5: resumed rays and non-intersecting rays against k).
 *
 *   (a) per view (the paper's six angles, Far and/or Close) and the mean over
 *       the views: traversal steps, rays cast, misses, cells tested, frame
 *       time, Phase I time and the standard/hybrid ratios; then the time from
 *       "set a new isovalue" to "frame done".
 *   (b) --sweep: k = 0 (the standard mode, as in the paper) and k = 1..kmax.
 *
 * Every time is the median of --repeat frames after one warm-up frame; the
 * frame time is the library's time_total_ms (render() to the DONE event).
 * The report goes to stdout as markdown (and to --markdown FILE), every
 * number to --json FILE; bench/plot.py draws the k sweep figure from that
 * JSON.  Progress goes to stderr.  Only the public API (isocast/isocast.h) is
 * used.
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

#define PROG "isocast-bench-hybrid"
#define EXIT_USAGE 2
#define MAX_REPEAT 100
#define MAX_VIEWS 12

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
    int block, image, threads, views, repeat;
    int k, has_k;                /* hybrid k of the comparison; default: the renderer's */
    int packet, adaptive;        /* 0 / -1: the renderer's default */
    double iso;  int has_iso;
    int sweep, kmax, kstep;
    float sweep_phi, sweep_theta, sweep_zoom;
    const char *markdown, *json;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: " PROG " [options]\n"
        "Standard vs hybrid ray casting on a generated volume (Wang & JaJa, section 6).\n\n"
        "  --dataset NAME      ml|sphere|torus|nested|turbulence (default ml)\n"
        "  --size N            samples per axis (default 256)\n"
        "  --seed S            generator seed (turbulence; default 0)\n"
        "  --iso V             isovalue (default: the volume's suggested one)\n"
        "  --block 4|8         index block edge (default 4)\n"
        "  --image N           square image edge in pixels (default 1024)\n"
        "  --threads N         render threads, 0 = all CPUs (default 1, as in the paper's Fig. 3)\n"
        "  --views far|close|both  the paper's six angles phi 15,45,75 x theta 22.5,45 (default far)\n"
        "  --repeat N          timed frames per measurement, median after one warm-up (default 5)\n"
        "  --k K               hybrid list bound for the comparison (default: the renderer's)\n"
        "  --packet 1|2|4      hybrid packet edge (default: the renderer's)\n"
        "  --adaptive 0|1      hybrid adaptive block size (default: the renderer's)\n"
        "  --sweep             run the k sweep (k = 0: the standard mode, then 1..kmax)\n"
        "  --kmax K            largest k of the sweep (default 42; always included)\n"
        "  --kstep S           k step of the sweep (default 2)\n"
        "  --sweep-view P,T,Z  sweep view: phi, theta (degrees), zoom or far|close (default 45,22.5,far)\n"
        "  --markdown FILE     write the report (markdown tables) to FILE too\n"
        "  --json FILE         write every number as JSON\n"
        "                      (python3 bench/plot.py FILE FIGURE.png draws the k sweep)\n"
        "  -h, --help          this text\n");
}

static int parse_sweep_view(const char *a, options *o)
{
    double phi, theta, zoom = 0.0;
    char rest[32];
    int n = sscanf(a, "%lf,%lf,%31s", &phi, &theta, rest);
    if (n != 3) return bench_usage_error("--sweep-view: '%s' is not PHI,THETA,ZOOM", a);
    if (!strcmp(rest, "far")) zoom = 1.0;
    else if (!strcmp(rest, "close")) zoom = 4.0;
    else if (bench_parse_double("--sweep-view zoom", rest, &zoom) != 0) return -1;
    if (!(zoom > 0.0)) return bench_usage_error("--sweep-view: zoom must be > 0");
    o->sweep_phi = (float)phi;
    o->sweep_theta = (float)theta;
    o->sweep_zoom = (float)zoom;
    return 0;
}

/* Returns 0, 1 for --help, or -1 for a usage error. */
static int parse_options(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->dataset = "ml";
    o->gen = ISOCAST_GEN_MARSCHNER_LOBB;
    o->size = 256;
    o->block = 4;
    o->image = 1024;
    o->threads = 1;
    o->views = VIEWS_FAR;
    o->repeat = 5;
    o->adaptive = -1;
    o->kmax = 42;
    o->kstep = 2;
    o->sweep_phi = 45.0f;
    o->sweep_theta = 22.5f;
    o->sweep_zoom = 1.0f;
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
            static const char *const known[] = {"--dataset", "--size", "--seed", "--iso", "--block", "--image",
                                                "--threads", "--views", "--repeat", "--k", "--packet",
                                                "--adaptive", "--kmax", "--kstep", "--sweep-view", "--markdown",
                                                "--json", "--sweep", NULL};
            const char *const *kn;
            for (kn = known; *kn && strcmp(*kn, name) != 0; kn++) {}
            if (!*kn) return bench_usage_error("unknown option '%s'", name);
        }
        if (!strcmp(name, "--sweep")) {
            if (eq) return bench_usage_error("--sweep takes no value");
            o->sweep = 1;
            continue;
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
        } else if (!strcmp(name, "--image")) {
            if (bench_parse_int(name, val, 8, 16384, &o->image)) return -1;
        } else if (!strcmp(name, "--threads")) {
            if (bench_parse_int(name, val, 0, 256, &o->threads)) return -1;
        } else if (!strcmp(name, "--views")) {
            if (!strcmp(val, "far")) o->views = VIEWS_FAR;
            else if (!strcmp(val, "close")) o->views = VIEWS_CLOSE;
            else if (!strcmp(val, "both")) o->views = VIEWS_BOTH;
            else return bench_usage_error("--views: far, close or both");
        } else if (!strcmp(name, "--repeat")) {
            if (bench_parse_int(name, val, 1, MAX_REPEAT, &o->repeat)) return -1;
        } else if (!strcmp(name, "--k")) {
            if (bench_parse_int(name, val, 1, 1024, &o->k)) return -1;
            o->has_k = 1;
        } else if (!strcmp(name, "--packet")) {
            if (bench_parse_int(name, val, 1, 4, &o->packet) || o->packet == 3) return bench_usage_error("--packet: 1, 2 or 4");
        } else if (!strcmp(name, "--adaptive")) {
            if (bench_parse_int(name, val, 0, 1, &o->adaptive)) return -1;
        } else if (!strcmp(name, "--kmax")) {
            if (bench_parse_int(name, val, 1, 1024, &o->kmax)) return -1;
        } else if (!strcmp(name, "--kstep")) {
            if (bench_parse_int(name, val, 1, 1024, &o->kstep)) return -1;
        } else if (!strcmp(name, "--sweep-view")) {
            if (parse_sweep_view(val, o)) return -1;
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

/* ==== Measurements ============================================================== */
typedef struct view {
    char  name[64];              /* "far 15-22.5" */
    const char *group;           /* "far", "close" or "sweep" */
    float phi, theta, zoom;
} view;

typedef struct run {
    int    mode, k;              /* k = 0 in standard mode */
    int    n;                    /* timed frames */
    double total[MAX_REPEAT], phase1[MAX_REPEAT], sched[MAX_REPEAT], phase2[MAX_REPEAT];
    double med_total, med_phase1, med_sched, med_phase2, min_total, max_total;
    isocast_frame_stats st;      /* the last frame's statistics (the counters are per view) */
} run;

/* Median of n values, sorting them in place. */


static void set_view(isocast_renderer *r, const view *v)
{
    bench_check(isocast_renderer_set_orbit(r, v->phi, v->theta, v->zoom), "isocast_renderer_set_orbit");
}

static void set_mode(isocast_renderer *r, int k)
{
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, k ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD),
          "set RENDER_MODE");
    if (k) bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_K, k), "set HYBRID_K");
}

static void frame(isocast_renderer *r, isocast_frame_stats *st)
{
    bench_check(isocast_renderer_render_sync(r, NULL, NULL), "isocast_renderer_render_sync");
    st->size = sizeof *st;
    bench_check(isocast_renderer_get_stats(r, st), "isocast_renderer_get_stats");
}

/* k = 0: the standard mode; otherwise hybrid with list bound k. */
static void measure(isocast_renderer *r, const view *v, int k, int repeat, run *out)
{
    isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
    int i;
    memset(out, 0, sizeof *out);
    out->mode = k ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD;
    out->k = k;
    out->n = repeat;
    set_view(r, v);
    set_mode(r, k);
    frame(r, &st);                                   /* warm-up */
    for (i = 0; i < repeat; i++) {
        frame(r, &st);
        out->total[i] = st.time_total_ms;
        out->phase1[i] = st.time_phase1_ms;
        out->sched[i] = st.time_schedule_ms;
        out->phase2[i] = st.time_phase2_ms;
    }
    out->st = st;
    out->med_total = bench_median(out->total, repeat);
    out->med_phase1 = bench_median(out->phase1, repeat);
    out->med_sched = bench_median(out->sched, repeat);
    out->med_phase2 = bench_median(out->phase2, repeat);
    out->min_total = out->max_total = out->total[0];
    for (i = 1; i < repeat; i++) {
        out->min_total = fmin(out->min_total, out->total[i]);
        out->max_total = fmax(out->max_total, out->total[i]);
    }
}

/* Isovalue change to frame done: wall time of set ISOVALUE + render_sync,
 * alternating between two isovalues so that every frame has a new one. */
typedef struct iso_run {
    int    mode, k, n;
    double iso_a, iso_b;
    double wall[MAX_REPEAT], frame[MAX_REPEAT];
    double med_wall, min_wall, max_wall, med_frame;
    uint64_t hits_a, hits_b;
} iso_run;

static void measure_iso_change(isocast_renderer *r, const view *v, int k, int repeat, double iso_a, double iso_b,
                               iso_run *out)
{
    isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
    int i;
    memset(out, 0, sizeof *out);
    out->mode = k ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD;
    out->k = k;
    out->n = repeat;
    out->iso_a = iso_a;
    out->iso_b = iso_b;
    set_view(r, v);
    set_mode(r, k);
    bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso_a), "set ISOVALUE");
    frame(r, &st);                                   /* warm-up at iso_a */
    out->hits_a = st.hits;
    for (i = 0; i < repeat; i++) {
        double iso = (i % 2 == 0) ? iso_b : iso_a, t0 = bench_now_ms();
        bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso), "set ISOVALUE");
        bench_check(isocast_renderer_render_sync(r, NULL, NULL), "isocast_renderer_render_sync");
        out->wall[i] = bench_now_ms() - t0;
        st.size = sizeof st;
        bench_check(isocast_renderer_get_stats(r, &st), "isocast_renderer_get_stats");
        out->frame[i] = st.time_total_ms;
        if (i == 0) out->hits_b = st.hits;
    }
    bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso_a), "set ISOVALUE");
    out->med_wall = bench_median(out->wall, repeat);
    out->med_frame = bench_median(out->frame, repeat);
    out->min_wall = out->max_wall = out->wall[0];
    for (i = 1; i < repeat; i++) {
        out->min_wall = fmin(out->min_wall, out->wall[i]);
        out->max_wall = fmax(out->max_wall, out->wall[i]);
    }
}

/* ==== Report: stdout + the markdown file ========================================== */

/* An aligned markdown table: header names starting with '<' are left-aligned
 * text columns, the others right-aligned numbers. */
#define CELL 40

static const char *mode_name(int mode) { return mode == ISOCAST_MODE_HYBRID ? "hybrid" : "standard"; }

/* Mean over views of one mode's numbers. */
typedef struct mean_row {
    double steps, rays, misses, cells, hits, total, phase1, phase2;
} mean_row;

static void mean_add(mean_row *m, const run *u, int n)
{
    m->steps += (double)u->st.traversal_steps / n;
    m->rays += (double)u->st.rays_cast / n;
    m->misses += (double)u->st.misses / n;
    m->cells += (double)u->st.cells_tested / n;
    m->hits += (double)u->st.hits / n;
    m->total += u->med_total / n;
    m->phase1 += u->med_phase1 / n;
    m->phase2 += u->med_phase2 / n;
}

static void compare_row(bench_table *t, const char *name, int mode, double steps, double rays, double misses,
                        double cells, double hits, double total, double phase1, double std_steps, double std_total)
{
    bench_tbl_row(t);
    bench_tbl_set(t, 0, "%s", name);
    bench_tbl_set(t, 1, "%s", mode_name(mode));
    bench_tbl_set(t, 2, "%.0f", steps);
    bench_tbl_set(t, 3, "%.0f", rays);
    bench_tbl_set(t, 4, "%.0f", misses);
    bench_tbl_set(t, 5, "%.1f", bench_pct(misses, rays));
    bench_tbl_set(t, 6, "%.0f", cells);
    bench_tbl_set(t, 7, "%.0f", hits);
    bench_tbl_set(t, 8, "%.1f", total);
    if (mode == ISOCAST_MODE_HYBRID) {
        bench_tbl_set(t, 9, "%.1f", phase1);
        bench_tbl_set(t, 10, "%.1f", bench_pct(phase1, total));
        bench_tbl_set(t, 11, "%.2f", steps > 0 ? std_steps / steps : 0.0);
        bench_tbl_set(t, 12, "%.2f", total > 0 ? std_total / total : 0.0);
    } else {
        bench_tbl_set(t, 9, "-");
        bench_tbl_set(t, 10, "-");
        bench_tbl_set(t, 11, "%s", "");
        bench_tbl_set(t, 12, "%s", "");
    }
}

/* ==== JSON ======================================================================== */

static void json_stats(FILE *f, const isocast_frame_stats *s)
{
    fprintf(f, "{\"frame_id\": %llu, \"width\": %u, \"height\": %u, \"num_threads\": %u, \"render_mode\": %u, "
               "\"rays_cast\": %llu, \"traversal_steps\": %llu, \"cells_tested\": %llu, \"hits\": %llu, "
               "\"misses\": %llu, \"bono_nodes_visited\": %llu, \"blocks_projected\": %llu, "
               "\"lists_empty\": %llu, \"lists_partial\": %llu, \"lists_full\": %llu, "
               "\"miss_after_partial\": %llu, \"miss_after_full\": %llu, \"resumed\": %llu, ",
            (unsigned long long)s->frame_id, s->width, s->height, s->num_threads, s->render_mode,
            (unsigned long long)s->rays_cast, (unsigned long long)s->traversal_steps,
            (unsigned long long)s->cells_tested, (unsigned long long)s->hits, (unsigned long long)s->misses,
            (unsigned long long)s->bono_nodes_visited, (unsigned long long)s->blocks_projected,
            (unsigned long long)s->lists_empty, (unsigned long long)s->lists_partial,
            (unsigned long long)s->lists_full, (unsigned long long)s->miss_after_partial,
            (unsigned long long)s->miss_after_full, (unsigned long long)s->resumed);
    fputs("\"time_phase1_ms\": ", f); bench_json_ms(f, s->time_phase1_ms);
    fputs(", \"time_schedule_ms\": ", f); bench_json_ms(f, s->time_schedule_ms);
    fputs(", \"time_phase2_ms\": ", f); bench_json_ms(f, s->time_phase2_ms);
    fputs(", \"time_total_ms\": ", f); bench_json_ms(f, s->time_total_ms);
    fputc('}', f);
}

static void json_run(FILE *f, const run *u, const char *indent)
{
    double rays = (double)u->st.rays_cast;
    fprintf(f, "{\"mode\": \"%s\", \"k\": %d, \"repeat\": %d,\n%s \"median_total_ms\": ", mode_name(u->mode), u->k,
            u->n, indent);
    bench_json_ms(f, u->med_total);
    fputs(", \"median_phase1_ms\": ", f); bench_json_ms(f, u->med_phase1);
    fputs(", \"median_schedule_ms\": ", f); bench_json_ms(f, u->med_sched);
    fputs(", \"median_phase2_ms\": ", f); bench_json_ms(f, u->med_phase2);
    fputs(", \"min_total_ms\": ", f); bench_json_ms(f, u->min_total);
    fputs(", \"max_total_ms\": ", f); bench_json_ms(f, u->max_total);
    fprintf(f, ",\n%s \"samples_total_ms\": ", indent); bench_json_array(f, u->total, u->n);
    fputs(", \"samples_phase1_ms\": ", f); bench_json_array(f, u->phase1, u->n);
    fprintf(f, ",\n%s \"samples_schedule_ms\": ", indent); bench_json_array(f, u->sched, u->n);
    fputs(", \"samples_phase2_ms\": ", f); bench_json_array(f, u->phase2, u->n);
    fprintf(f, ",\n%s \"misses_pct\": ", indent); bench_json_num(f, bench_pct((double)u->st.misses, rays));
    fputs(", \"phase1_pct\": ", f); bench_json_num(f, bench_pct(u->med_phase1, u->med_total));
    fputs(", \"resumed_pct\": ", f); bench_json_num(f, bench_pct((double)u->st.resumed, rays));
    fputs(", \"miss_after_partial_pct\": ", f); bench_json_num(f, bench_pct((double)u->st.miss_after_partial, rays));
    fputs(", \"miss_after_full_pct\": ", f); bench_json_num(f, bench_pct((double)u->st.miss_after_full, rays));
    fprintf(f, ",\n%s \"stats\": ", indent);
    json_stats(f, &u->st);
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

static void json_iso(FILE *f, const iso_run *u)
{
    fprintf(f, "{\"mode\": \"%s\", \"k\": %d, \"repeat\": %d, \"iso_a\": ", mode_name(u->mode), u->k, u->n);
    bench_json_num(f, u->iso_a);
    fputs(", \"iso_b\": ", f); bench_json_num(f, u->iso_b);
    fprintf(f, ", \"hits_a\": %llu, \"hits_b\": %llu", (unsigned long long)u->hits_a, (unsigned long long)u->hits_b);
    fputs(", \"median_wall_ms\": ", f); bench_json_ms(f, u->med_wall);
    fputs(", \"min_wall_ms\": ", f); bench_json_ms(f, u->min_wall);
    fputs(", \"max_wall_ms\": ", f); bench_json_ms(f, u->max_wall);
    fputs(", \"median_frame_ms\": ", f); bench_json_ms(f, u->med_frame);
    fputs(", \"samples_wall_ms\": ", f); bench_json_array(f, u->wall, u->n);
    fputs(", \"samples_frame_ms\": ", f); bench_json_array(f, u->frame, u->n);
    fputc('}', f);
}

/* ==== Machine ======================================================================= */

/* ==== Main ============================================================================ */
typedef struct sweep_point { run u; } sweep_point;

static double spread(const run *u) { return u->med_total > 0 ? (u->max_total - u->min_total) / u->med_total : 0.0; }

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
    view views[MAX_VIEWS], sv;
    run std_runs[MAX_VIEWS], hyb_runs[MAX_VIEWS];
    iso_run iso_std, iso_hyb;
    sweep_point *sw = NULL;
    int nviews = 0, ns = 0, best = 0, i, rc, k_default, packet, adaptive, hits_ok = 1, worst_i = -1;
    double iso, iso_b, gen_ms, t0, spreads[2 * MAX_VIEWS + 1100], worst = 0.0, spread_median = NAN;
    int nspreads = 0;
    char cmd[2048];
    const char *worst_name = "";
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
                view *v = &views[nviews++];
                v->group = i == 0 ? "far" : "close";
                v->phi = phis[a];
                v->theta = thetas[b];
                v->zoom = zoom;
                snprintf(v->name, sizeof v->name, "%s %g-%g", v->group, v->phi, v->theta);
            }
    }
    sv.group = "sweep";
    sv.phi = o.sweep_phi;
    sv.theta = o.sweep_theta;
    sv.zoom = o.sweep_zoom;
    if (o.sweep_zoom == 1.0f) snprintf(sv.name, sizeof sv.name, "far %g-%g", sv.phi, sv.theta);
    else if (o.sweep_zoom == 4.0f) snprintf(sv.name, sizeof sv.name, "close %g-%g", sv.phi, sv.theta);
    else snprintf(sv.name, sizeof sv.name, "zoom %g %g-%g", sv.zoom, sv.phi, sv.theta);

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
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o.image), "set IMAGE_WIDTH");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o.image), "set IMAGE_HEIGHT");
    bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o.threads), "set NUM_THREADS");
    if (o.has_iso) bench_check(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, o.iso), "set ISOVALUE");
    if (o.packet) bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_PACKET, o.packet), "set HYBRID_PACKET");
    if (o.adaptive >= 0) bench_check(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_ADAPTIVE, o.adaptive), "set HYBRID_ADAPTIVE");
    {
        int32_t v;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_K, &v), "get HYBRID_K");
        k_default = (int)v;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_PACKET, &v), "get HYBRID_PACKET");
        packet = (int)v;
        bench_check(isocast_renderer_get_int(r, ISOCAST_PARAM_HYBRID_ADAPTIVE, &v), "get HYBRID_ADAPTIVE");
        adaptive = (int)v;
        bench_check(isocast_renderer_get_double(r, ISOCAST_PARAM_ISOVALUE, &iso), "get ISOVALUE");
    }
    if (!o.has_k) o.k = k_default;
    {   /* The second isovalue of the isovalue-change test: 2% of the range away. */
        double d = 0.02 * (vi.value_max - vi.value_min);
        if (!(d > 0.0)) d = 0.01;
        iso_b = iso + d <= vi.value_max ? iso + d : iso - d;
    }

    /* (a) Standard vs hybrid per view. */
    for (i = 0; i < nviews; i++) {
        fprintf(stderr, PROG ": [%d/%d] %s: standard", i + 1, nviews, views[i].name);
        measure(r, &views[i], 0, o.repeat, &std_runs[i]);
        fprintf(stderr, " %.1f ms, hybrid k=%d", std_runs[i].med_total, o.k);
        measure(r, &views[i], o.k, o.repeat, &hyb_runs[i]);
        fprintf(stderr, " %.1f ms\n", hyb_runs[i].med_total);
        if (std_runs[i].st.hits != hyb_runs[i].st.hits) {
            hits_ok = 0;
            fprintf(stderr, PROG ": warning: %s: standard hits %llu != hybrid hits %llu\n", views[i].name,
                    (unsigned long long)std_runs[i].st.hits, (unsigned long long)hyb_runs[i].st.hits);
        }
    }
    fprintf(stderr, PROG ": isovalue change (%.4g <-> %.4g) at %s\n", iso, iso_b, sv.name);
    measure_iso_change(r, &sv, 0, o.repeat, iso, iso_b, &iso_std);
    measure_iso_change(r, &sv, o.k, o.repeat, iso, iso_b, &iso_hyb);

    /* (b) The k sweep. */
    if (o.sweep) {
        int k, cap = 2 + (o.kmax - 1) / o.kstep + 1;
        sw = (sweep_point *)calloc((size_t)cap, sizeof *sw);
        if (!sw) { fprintf(stderr, PROG ": out of memory\n"); return 1; }
        for (k = 0; k <= o.kmax;) {
            fprintf(stderr, PROG ": sweep %s k=%d", sv.name, k);
            measure(r, &sv, k, o.repeat, &sw[ns].u);
            fprintf(stderr, ": %.1f ms\n", sw[ns].u.med_total);
            if (sw[ns].u.med_total < sw[best].u.med_total) best = ns;
            ns++;
            if (k == o.kmax) break;
            k = k == 0 ? 1 : k + o.kstep;
            if (k > o.kmax) k = o.kmax;                 /* kmax is always swept */
        }
    }
    mach.have_load = mach.have_load && bench_read_loadavg(mach.load_after);

    /* Timing spread over the repeats, to flag a noisy machine. */
    for (i = 0; i < nviews; i++) {
        const run *u2[2];
        int j;
        u2[0] = &std_runs[i];
        u2[1] = &hyb_runs[i];
        for (j = 0; j < 2; j++) {
            double s = spread(u2[j]);
            spreads[nspreads++] = s;
            if (s > worst) { worst = s; worst_i = i; worst_name = mode_name(u2[j]->mode); }
        }
    }
    for (i = 0; i < ns; i++) {
        double s = spread(&sw[i].u);
        spreads[nspreads++] = s;
        if (s > worst) { worst = s; worst_i = -2 - i; worst_name = ""; }
    }

    if (nspreads) spread_median = bench_median_inplace(spreads, nspreads);

    /* ---- Report ---- */
    if (o.markdown) {
        bench_md = fopen(o.markdown, "w");
        if (!bench_md) { fprintf(stderr, PROG ": cannot write %s\n", o.markdown); return 1; }
    }
    bench_out("# isocast hybrid benchmark: %s %d^3, %dx%d image, %d thread%s\n\n", o.dataset, o.size, o.image, o.image,
        o.threads, o.threads == 1 ? "" : "s");
    bench_out("- command: `%s`\n", cmd);
    bench_out("- isocast %s; %s; %ld online CPUs", isocast_version_string(), mach.cpu_model, mach.online_cpus);
    if (mach.have_un) bench_out("; %s %s %s", mach.un.sysname, mach.un.release, mach.un.machine);
    bench_out("; %s\n", mach.timestamp);
    bench_out_loadavg(&mach);
    bench_out("- volume: %s %ux%ux%u (seed %llu, generated in %.0f ms), isovalue %g; index: block %u, %llu blocks, "
        "%llu BONO nodes (depth %u), built in %.0f ms\n",
        o.dataset, vi.dims[0], vi.dims[1], vi.dims[2], o.seed, gen_ms, iso, xi.block_size,
        (unsigned long long)xi.num_blocks, (unsigned long long)xi.num_bono_nodes, xi.bono_depth, xi.build_ms);
    bench_out("- frames: median of %d after one warm-up; ms/frame is time_total_ms (render() to DONE); hybrid packet %d, "
        "adaptive %s; rays cast counts rays that entered the volume's box\n\n",
        o.repeat, packet, adaptive ? "auto" : "off");

    if (nviews) {
        static const char *const head[13] = {"<view", "<mode", "traversal steps", "rays cast", "misses",
                                             "misses %", "cells tested", "hits", "ms/frame", "Phase I ms",
                                             "Phase I %", "steps std/hyb", "time std/hyb"};
        bench_table t;
        int g;
        bench_out("## Standard vs hybrid (k = %d)\n\n", o.k);
        bench_tbl_init(&t, 13, head, CELL);
        for (i = 0; i < nviews; i++) {
            const run *s = &std_runs[i], *h = &hyb_runs[i];
            compare_row(&t, views[i].name, s->mode, (double)s->st.traversal_steps, (double)s->st.rays_cast,
                        (double)s->st.misses, (double)s->st.cells_tested, (double)s->st.hits, s->med_total, 0.0,
                        0.0, 0.0);
            compare_row(&t, "", h->mode, (double)h->st.traversal_steps, (double)h->st.rays_cast,
                        (double)h->st.misses, (double)h->st.cells_tested, (double)h->st.hits, h->med_total,
                        h->med_phase1, (double)s->st.traversal_steps, s->med_total);
        }
        for (g = 0; g < 3; g++) {
            mean_row ms, mh;
            int n = 0, j;
            char name[32];
            const char *gname = g == 0 ? "far" : g == 1 ? "close" : "all";
            if (g == 2 && o.views != VIEWS_BOTH) continue;
            for (j = 0; j < nviews; j++)
                if (g == 2 || !strcmp(views[j].group, gname)) n++;
            if (!n) continue;
            memset(&ms, 0, sizeof ms);
            memset(&mh, 0, sizeof mh);
            for (j = 0; j < nviews; j++)
                if (g == 2 || !strcmp(views[j].group, gname)) {
                    mean_add(&ms, &std_runs[j], n);
                    mean_add(&mh, &hyb_runs[j], n);
                }
            snprintf(name, sizeof name, "**%s mean**", gname);
            compare_row(&t, name, ISOCAST_MODE_STANDARD, ms.steps, ms.rays, ms.misses, ms.cells, ms.hits, ms.total,
                        0.0, 0.0, 0.0);
            compare_row(&t, "", ISOCAST_MODE_HYBRID, mh.steps, mh.rays, mh.misses, mh.cells, mh.hits, mh.total,
                        mh.phase1, ms.steps, ms.total);
        }
        bench_tbl_print(&t);
        bench_out("Ratios are standard / hybrid (on the mean rows: of the means). Hits %s between the modes.\n\n",
            hits_ok ? "agree in every view" : "DIFFER in some views (see stderr)");
    }

    {
        static const char *const head[8] = {"<mode", "<view", "<isovalues", "set+render median ms", "min ms",
                                            "max ms", "frame ms (stats)", "hits"};
        bench_table t;
        const iso_run *u2[2];
        int j;
        u2[0] = &iso_std;
        u2[1] = &iso_hyb;
        bench_out("## Isovalue change to frame done\n\n");
        bench_tbl_init(&t, 8, head, CELL);
        for (j = 0; j < 2; j++) {
            bench_tbl_row(&t);
            if (u2[j]->k) bench_tbl_set(&t, 0, "hybrid k=%d", u2[j]->k);
            else bench_tbl_set(&t, 0, "standard");
            bench_tbl_set(&t, 1, "%s", sv.name);
            bench_tbl_set(&t, 2, "%.4g <-> %.4g", u2[j]->iso_a, u2[j]->iso_b);
            bench_tbl_set(&t, 3, "%.1f", u2[j]->med_wall);
            bench_tbl_set(&t, 4, "%.1f", u2[j]->min_wall);
            bench_tbl_set(&t, 5, "%.1f", u2[j]->max_wall);
            bench_tbl_set(&t, 6, "%.1f", u2[j]->med_frame);
            bench_tbl_set(&t, 7, "%llu / %llu", (unsigned long long)u2[j]->hits_a, (unsigned long long)u2[j]->hits_b);
        }
        bench_tbl_print(&t);
        bench_out("Each timed frame sets the other isovalue (isocast_renderer_set_double) and renders "
            "(isocast_renderer_render_sync); the index is never rebuilt.\n\n");
    }

    if (o.sweep) {
        static const char *const head[12] = {"k", "<mode", "Phase I ms", "schedule ms", "Phase II ms", "total ms",
                                             "traversal steps", "rays cast", "resumed %", "miss after partial %",
                                             "miss after full %", "misses %"};
        bench_table t;
        bench_out("## k sweep (view %s; Fig. 3-5)\n\n", sv.name);
        bench_tbl_init(&t, 12, head, CELL);
        for (i = 0; i < ns; i++) {
            const run *u = &sw[i].u;
            double rays = (double)u->st.rays_cast;
            bench_tbl_row(&t);
            bench_tbl_set(&t, 0, "%d%s", u->k, i == best ? " *" : "");
            bench_tbl_set(&t, 1, "%s", mode_name(u->mode));
            bench_tbl_set(&t, 2, "%.1f", u->med_phase1);
            bench_tbl_set(&t, 3, "%.2f", u->med_sched);
            bench_tbl_set(&t, 4, "%.1f", u->med_phase2);
            bench_tbl_set(&t, 5, "%.1f", u->med_total);
            bench_tbl_set(&t, 6, "%llu", (unsigned long long)u->st.traversal_steps);
            bench_tbl_set(&t, 7, "%llu", (unsigned long long)u->st.rays_cast);
            if (u->k) {
                bench_tbl_set(&t, 8, "%.2f", bench_pct((double)u->st.resumed, rays));
                bench_tbl_set(&t, 9, "%.2f", bench_pct((double)u->st.miss_after_partial, rays));
                bench_tbl_set(&t, 10, "%.2f", bench_pct((double)u->st.miss_after_full, rays));
            } else {
                bench_tbl_set(&t, 8, "-");
                bench_tbl_set(&t, 9, "-");
                bench_tbl_set(&t, 10, "-");
            }
            bench_tbl_set(&t, 11, "%.2f", bench_pct((double)u->st.misses, rays));
        }
        bench_tbl_print(&t);
        bench_out("Percentages are of the rays cast at that k. Best k (lowest median total, marked *): **k = %d**, "
            "%.1f ms; the standard mode (k = 0) takes %.1f ms (%.2fx).\n\n",
            sw[best].u.k, sw[best].u.med_total, sw[0].u.med_total,
            sw[best].u.med_total > 0 ? sw[0].u.med_total / sw[best].u.med_total : 0.0);
    }

    if (nspreads) {
        char where[96];
        if (worst_i >= 0) snprintf(where, sizeof where, "%s %s", views[worst_i].name, worst_name);
        else if (worst_i <= -2) snprintf(where, sizeof where, "sweep k=%d", sw[-2 - worst_i].u.k);
        else snprintf(where, sizeof where, "-");
        bench_out("Timing spread (max - min) / median over the %d repeats: median %.1f%%, worst %.1f%% (%s).\n",
            o.repeat, 100.0 * spread_median, 100.0 * worst, where);
    }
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
        fprintf(jf, ", \"block\": %d, \"image\": %d, \"threads\": %d, \"views\": \"%s\", \"repeat\": %d, "
                    "\"warmup\": 1, \"k\": %d, \"k_default\": %d, \"packet\": %d, \"adaptive\": %d, \"sweep\": %s, "
                    "\"kmax\": %d, \"kstep\": %d, \"sweep_view\": ",
                o.block, o.image, o.threads, o.views == VIEWS_FAR ? "far" : o.views == VIEWS_CLOSE ? "close" : "both",
                o.repeat, o.k, k_default, packet, adaptive, o.sweep ? "true" : "false", o.kmax, o.kstep);
        json_view(jf, &sv);
        fputs("},\n", jf);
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
        fputs("},\n \"views\": [", jf);
        for (i = 0; i < nviews; i++) {
            const run *s = &std_runs[i], *h = &hyb_runs[i];
            fputs(i ? ",\n  {\"view\": " : "\n  {\"view\": ", jf);
            json_view(jf, &views[i]);
            fputs(",\n   \"standard\": ", jf);
            json_run(jf, s, "   ");
            fputs(",\n   \"hybrid\": ", jf);
            json_run(jf, h, "   ");
            fputs(",\n   \"ratio_steps\": ", jf);
            bench_json_num(jf, h->st.traversal_steps ? (double)s->st.traversal_steps / (double)h->st.traversal_steps : NAN);
            fputs(", \"ratio_time\": ", jf);
            bench_json_num(jf, h->med_total > 0 ? s->med_total / h->med_total : NAN);
            fprintf(jf, ", \"hits_match\": %s}", s->st.hits == h->st.hits ? "true" : "false");
        }
        fputs("\n ],\n \"means\": [", jf);
        {
            int g, first = 1;
            for (g = 0; g < 3; g++) {
                mean_row ms, mh;
                int n = 0, j;
                const char *gname = g == 0 ? "far" : g == 1 ? "close" : "all";
                if (g == 2 && o.views != VIEWS_BOTH) continue;
                memset(&ms, 0, sizeof ms);
                memset(&mh, 0, sizeof mh);
                for (j = 0; j < nviews; j++)
                    if (g == 2 || !strcmp(views[j].group, gname)) n++;
                if (!n) continue;
                for (j = 0; j < nviews; j++)
                    if (g == 2 || !strcmp(views[j].group, gname)) {
                        mean_add(&ms, &std_runs[j], n);
                        mean_add(&mh, &hyb_runs[j], n);
                    }
                fprintf(jf, "%s\n  {\"group\": \"%s\", \"views\": %d", first ? "" : ",", gname, n);
                first = 0;
                {
                    const mean_row *m2[2];
                    int q;
                    m2[0] = &ms;
                    m2[1] = &mh;
                    for (q = 0; q < 2; q++) {
                        const mean_row *m = m2[q];
                        fprintf(jf, ",\n   \"%s\": {\"traversal_steps\": ", q ? "hybrid" : "standard");
                        bench_json_num(jf, m->steps);
                        fputs(", \"rays_cast\": ", jf); bench_json_num(jf, m->rays);
                        fputs(", \"misses\": ", jf); bench_json_num(jf, m->misses);
                        fputs(", \"misses_pct\": ", jf); bench_json_num(jf, bench_pct(m->misses, m->rays));
                        fputs(", \"cells_tested\": ", jf); bench_json_num(jf, m->cells);
                        fputs(", \"hits\": ", jf); bench_json_num(jf, m->hits);
                        fputs(", \"total_ms\": ", jf); bench_json_ms(jf, m->total);
                        fputs(", \"phase1_ms\": ", jf); bench_json_ms(jf, m->phase1);
                        fputs(", \"phase2_ms\": ", jf); bench_json_ms(jf, m->phase2);
                        fputs(", \"phase1_pct\": ", jf); bench_json_num(jf, bench_pct(m->phase1, m->total));
                        fputc('}', jf);
                    }
                }
                fputs(",\n   \"ratio_steps\": ", jf);
                bench_json_num(jf, mh.steps > 0 ? ms.steps / mh.steps : NAN);
                fputs(", \"ratio_time\": ", jf);
                bench_json_num(jf, mh.total > 0 ? ms.total / mh.total : NAN);
                fputc('}', jf);
            }
        }
        fputs("\n ],\n \"iso_change\": {\"view\": ", jf);
        json_view(jf, &sv);
        fputs(",\n  \"standard\": ", jf);
        json_iso(jf, &iso_std);
        fputs(",\n  \"hybrid\": ", jf);
        json_iso(jf, &iso_hyb);
        fputs("},\n \"sweep\": ", jf);
        if (o.sweep) {
            fputs("{\"view\": ", jf);
            json_view(jf, &sv);
            fputs(", \"points\": [", jf);
            for (i = 0; i < ns; i++) {
                fputs(i ? ",\n  " : "\n  ", jf);
                json_run(jf, &sw[i].u, "  ");
            }
            fprintf(jf, "\n ], \"best_k\": %d, \"best_total_ms\": ", sw[best].u.k);
            bench_json_ms(jf, sw[best].u.med_total);
            fputs(", \"standard_total_ms\": ", jf);
            bench_json_ms(jf, sw[0].u.med_total);
            fputc('}', jf);
        } else {
            fputs("null", jf);
        }
        fputs(",\n \"timing_spread\": {\"median\": ", jf);
        bench_json_num(jf, spread_median);
        fputs(", \"worst\": ", jf);
        bench_json_num(jf, worst);
        fputs("}\n}\n", jf);
        if (fclose(jf) != 0) { fprintf(stderr, PROG ": error writing %s\n", o.json); return 1; }
        fprintf(stderr, PROG ": wrote %s\n", o.json);
    }
    if (o.markdown) fprintf(stderr, PROG ": wrote %s\n", o.markdown);

    free(sw);
    isocast_renderer_release(r);
    isocast_index_release(idx);
    isocast_volume_release(vol);
    return 0;
}
