/* benchutil.h - the infrastructure shared by the benchmark programs: option
 * parsing helpers, timing, medians, the report (stdout + the markdown file,
 * aligned markdown tables), JSON writing helpers and the machine description.
 *
 * Each program defines its name for the messages:
 *     const char bench_prog[] = "isocast-bench-...";                         */
#ifndef ISOCAST_BENCHUTIL_H
#define ISOCAST_BENCHUTIL_H

#include <isocast/isocast.h>

#include <stddef.h>
#include <stdio.h>
#include <sys/utsname.h>

#if defined(__GNUC__)
#define BENCH_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define BENCH_PRINTF(f, a)
#endif

/* The program's name, defined by each benchmark. */
extern const char bench_prog[];

/* ---- Options: each prints "PROG: message\n(see PROG --help)" and returns -1 on error. */
int bench_usage_error(const char *fmt, ...) BENCH_PRINTF(1, 2);
int bench_parse_int(const char *opt, const char *a, long lo, long hi, int *out);
int bench_parse_double(const char *opt, const char *a, double *out);

/* ---- Library calls and time */
void bench_check(isocast_status st, const char *what);   /* exit(1) unless ISOCAST_OK */
double bench_now_ms(void);                                /* CLOCK_MONOTONIC */

/* ---- Statistics */
int bench_cmp_double(const void *a, const void *b);
double bench_median(const double *v, int n);              /* v is left as it is */
double bench_median_inplace(double *v, int n);            /* sorts v */
double bench_pct(double part, double whole);

/* ---- Report: stdout and, when bench_md is set, the markdown file */
extern FILE *bench_md;
void bench_out(const char *fmt, ...) BENCH_PRINTF(1, 2);

/* An aligned markdown table: header names starting with '<' are left-aligned
 * text columns, the others right-aligned numbers.  Each cell holds at most
 * cell_width - 1 characters; bench_tbl_print prints and frees the rows. */
#define BENCH_MAX_COLS 16
typedef struct bench_table {
    int    ncols, nrows, cap, cell_width;
    const char *head[BENCH_MAX_COLS];
    char  *cells;                /* nrows x BENCH_MAX_COLS x cell_width */
} bench_table;

void bench_tbl_init(bench_table *t, int ncols, const char *const *head, int cell_width);
void bench_tbl_row(bench_table *t);
void bench_tbl_set(bench_table *t, int col, const char *fmt, ...) BENCH_PRINTF(3, 4);
void bench_tbl_print(bench_table *t);

/* ---- JSON */
void bench_json_str(FILE *f, const char *s);
void bench_json_num(FILE *f, double v);                   /* %.6g or null */
void bench_json_ms(FILE *f, double v);                    /* %.4f or null */
void bench_json_array(FILE *f, const double *v, int n);   /* [ms, ...] */

/* ---- Machine */
typedef struct bench_machine {
    long online_cpus, configured_cpus;
    char cpu_model[128];
    struct utsname un;
    int have_un;
    double load_before[3], load_after[3];
    int have_load;
    char timestamp[32];
} bench_machine;

int bench_read_loadavg(double l[3]);
void bench_machine_info(bench_machine *m);                /* also reads load_before */
void bench_command_line(char *buf, size_t n, int argc, char **argv);
/* ", \"loadavg_before\": [..], \"loadavg_after\": [..]" when m->have_load. */
void bench_json_loadavg(FILE *f, const bench_machine *m);
/* {"online_cpus": .., "configured_cpus": .., "cpu_model": .., "sysname": ..,
 *  "release": .., "arch": ..[, loadavg]} */
void bench_json_machine(FILE *f, const bench_machine *m);
/* "- load average (1/5/15 min) before: .., after: ..\n" when m->have_load. */
void bench_out_loadavg(const bench_machine *m);

#endif
