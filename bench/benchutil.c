/* benchutil.c - the infrastructure shared by the benchmark programs (benchutil.h). */
#include "benchutil.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

FILE *bench_md;

/* ==== Options ================================================================ */
int bench_usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", bench_prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see %s --help)\n", bench_prog);
    return -1;
}

int bench_parse_int(const char *opt, const char *a, long lo, long hi, int *out)
{
    char *end;
    long v = strtol(a, &end, 10);
    if (end == a || *end || v < lo || v > hi)
        return bench_usage_error("%s: '%s' is not an integer in %ld..%ld", opt, a, lo, hi);
    *out = (int)v;
    return 0;
}

int bench_parse_double(const char *opt, const char *a, double *out)
{
    char *end;
    double v = strtod(a, &end);
    if (end == a || *end || !isfinite(v)) return bench_usage_error("%s: '%s' is not a finite number", opt, a);
    *out = v;
    return 0;
}

/* ==== Library calls and time ==================================================== */
void bench_check(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return;
    fprintf(stderr, "%s: %s failed: %s: %s\n", bench_prog, what, isocast_status_name(st),
            isocast_last_error_message());
    exit(1);
}

double bench_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* ==== Statistics ================================================================== */
int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double bench_median(const double *v, int n)
{
    double buf[256], *s = buf, m;
    if (n <= 0) return NAN;
    if ((size_t)n > sizeof buf / sizeof buf[0]) {
        s = (double *)malloc((size_t)n * sizeof *s);
        if (!s) { fprintf(stderr, "%s: out of memory\n", bench_prog); exit(1); }
    }
    memcpy(s, v, (size_t)n * sizeof *s);
    m = bench_median_inplace(s, n);
    if (s != buf) free(s);
    return m;
}

double bench_median_inplace(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return 0.5 * (v[(n - 1) / 2] + v[n / 2]);
}

double bench_pct(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : 0.0; }

/* ==== Report: stdout + the markdown file ========================================== */
void bench_out(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stdout, fmt, ap);
    va_end(ap);
    if (bench_md) {
        va_start(ap, fmt);
        vfprintf(bench_md, fmt, ap);
        va_end(ap);
    }
}

static char *cell(const bench_table *t, int r, int c)
{
    return t->cells + ((size_t)r * BENCH_MAX_COLS + (size_t)c) * (size_t)t->cell_width;
}

void bench_tbl_init(bench_table *t, int ncols, const char *const *head, int cell_width)
{
    int i;
    memset(t, 0, sizeof *t);
    t->ncols = ncols;
    t->cell_width = cell_width;
    for (i = 0; i < ncols; i++) t->head[i] = head[i];
}

void bench_tbl_row(bench_table *t)
{
    size_t row = (size_t)BENCH_MAX_COLS * (size_t)t->cell_width;
    if (t->nrows == t->cap) {
        int cap = t->cap ? 2 * t->cap : 16;
        void *c = realloc(t->cells, (size_t)cap * row);
        if (!c) { fprintf(stderr, "%s: out of memory\n", bench_prog); exit(1); }
        t->cells = (char *)c;
        t->cap = cap;
    }
    memset(cell(t, t->nrows, 0), 0, row);
    t->nrows++;
}

void bench_tbl_set(bench_table *t, int col, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cell(t, t->nrows - 1, col), (size_t)t->cell_width, fmt, ap);
    va_end(ap);
}

void bench_tbl_print(bench_table *t)
{
    int w[BENCH_MAX_COLS], c, r, i;
    for (c = 0; c < t->ncols; c++) {
        const char *h = t->head[c] + (t->head[c][0] == '<');
        w[c] = (int)strlen(h) > 3 ? (int)strlen(h) : 3;
        for (r = 0; r < t->nrows; r++)
            if ((int)strlen(cell(t, r, c)) > w[c]) w[c] = (int)strlen(cell(t, r, c));
    }
    bench_out("|");
    for (c = 0; c < t->ncols; c++) {
        int left = t->head[c][0] == '<';
        bench_out(left ? " %-*s |" : " %*s |", w[c], t->head[c] + left);
    }
    bench_out("\n|");
    for (c = 0; c < t->ncols; c++) {
        int left = t->head[c][0] == '<';
        bench_out(" ");
        for (i = 0; i < w[c] - 1; i++) bench_out("-");
        bench_out(left ? "- |" : ": |");
    }
    bench_out("\n");
    for (r = 0; r < t->nrows; r++) {
        bench_out("|");
        for (c = 0; c < t->ncols; c++) {
            int left = t->head[c][0] == '<';
            bench_out(left ? " %-*s |" : " %*s |", w[c], cell(t, r, c));
        }
        bench_out("\n");
    }
    bench_out("\n");
    free(t->cells);
    t->cells = NULL;
    t->nrows = t->cap = 0;
}

/* ==== JSON ======================================================================== */
void bench_json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c == '\n') fputs("\\n", f);
        else if (c == '\t') fputs("\\t", f);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

void bench_json_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.6g", v);
    else fputs("null", f);
}

void bench_json_ms(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.4f", v);
    else fputs("null", f);
}

void bench_json_array(FILE *f, const double *v, int n)
{
    int i;
    fputc('[', f);
    for (i = 0; i < n; i++) {
        if (i) fputs(", ", f);
        bench_json_ms(f, v[i]);
    }
    fputc(']', f);
}

/* ==== Machine ======================================================================= */
int bench_read_loadavg(double l[3])
{
    FILE *f = fopen("/proc/loadavg", "r");
    int n;
    if (!f) return 0;
    n = fscanf(f, "%lf %lf %lf", &l[0], &l[1], &l[2]);
    fclose(f);
    return n == 3;
}

void bench_machine_info(bench_machine *m)
{
    FILE *f;
    time_t t = time(NULL);
    struct tm tm;
    memset(m, 0, sizeof *m);
    m->online_cpus = sysconf(_SC_NPROCESSORS_ONLN);
    m->configured_cpus = sysconf(_SC_NPROCESSORS_CONF);
    m->have_un = uname(&m->un) == 0;
    snprintf(m->cpu_model, sizeof m->cpu_model, "unknown");
    f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[512];
        while (fgets(line, sizeof line, f)) {
            char *colon = strchr(line, ':');
            if (!strncmp(line, "model name", 10) && colon) {
                char *s = colon + 1, *e;
                while (*s == ' ' || *s == '\t') s++;
                e = s + strlen(s);
                while (e > s && (e[-1] == '\n' || e[-1] == ' ')) *--e = '\0';
                snprintf(m->cpu_model, sizeof m->cpu_model, "%s", s);
                break;
            }
        }
        fclose(f);
    }
    m->have_load = bench_read_loadavg(m->load_before);
    if (gmtime_r(&t, &tm)) strftime(m->timestamp, sizeof m->timestamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

void bench_command_line(char *buf, size_t n, int argc, char **argv)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < argc && used + 1 < n; i++) {
        int w = snprintf(buf + used, n - used, "%s%s", i ? " " : "", argv[i]);
        if (w < 0) break;
        used += (size_t)w;
    }
}

void bench_json_loadavg(FILE *f, const bench_machine *m)
{
    if (m->have_load)
        fprintf(f, ", \"loadavg_before\": [%.2f, %.2f, %.2f], \"loadavg_after\": [%.2f, %.2f, %.2f]",
                m->load_before[0], m->load_before[1], m->load_before[2], m->load_after[0], m->load_after[1],
                m->load_after[2]);
}

void bench_json_machine(FILE *f, const bench_machine *m)
{
    fprintf(f, "{\"online_cpus\": %ld, \"configured_cpus\": %ld, \"cpu_model\": ", m->online_cpus,
            m->configured_cpus);
    bench_json_str(f, m->cpu_model);
    fputs(", \"sysname\": ", f); bench_json_str(f, m->have_un ? m->un.sysname : "");
    fputs(", \"release\": ", f); bench_json_str(f, m->have_un ? m->un.release : "");
    fputs(", \"arch\": ", f); bench_json_str(f, m->have_un ? m->un.machine : "");
    bench_json_loadavg(f, m);
    fputc('}', f);
}

void bench_out_loadavg(const bench_machine *m)
{
    if (m->have_load)
        bench_out("- load average (1/5/15 min) before: %.2f %.2f %.2f, after: %.2f %.2f %.2f\n", m->load_before[0],
                  m->load_before[1], m->load_before[2], m->load_after[0], m->load_after[1], m->load_after[2]);
}
