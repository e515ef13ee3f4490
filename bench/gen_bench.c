/* gen_bench.c - isocast-bench-gen: throughput of isocast_volume_generate, in
 * samples per second and per thread, median of several runs.  It also prints
 * an FNV-1a hash of the samples, so a faster generator can be checked to give
 * the same bytes.
 *
 *   isocast-bench-gen [--gen turbulence|ml|sphere|torus|nested|phantom]
 *                     [--dims X,Y,Z | --size N] [--type natural|u8|u16|i16|f32|f64]
 *                     [--threads N] [--repeat N] [--seed S] [--params P0,P1,P2,P3] [--no-hash]
 */
#include "benchutil.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char bench_prog[] = "isocast-bench-gen";

#define MAX_REPEAT 64

static const char *const gen_names[] = {NULL, "ml", "sphere", "torus", "nested", "turbulence", "phantom"};
static const char *const type_names[] = {"natural", "u8", "u16", "i16", "f32", "f64"};

static int find_name(const char *opt, const char *const *names, int n, const char *a, int *out)
{
    int i;
    for (i = 0; i < n; i++)
        if (names[i] && !strcmp(names[i], a)) { *out = i; return 0; }
    return bench_usage_error("%s: unknown value '%s'", opt, a);
}

static int parse_dims(const char *a, uint32_t d[3])
{
    unsigned long x, y, z;
    char tail;
    if (sscanf(a, "%lu,%lu,%lu%c", &x, &y, &z, &tail) != 3 || !x || !y || !z || x > 65535 || y > 65535 ||
        z > 65535)
        return bench_usage_error("--dims: '%s' is not X,Y,Z with 1..65535 each", a);
    d[0] = (uint32_t)x; d[1] = (uint32_t)y; d[2] = (uint32_t)z;
    return 0;
}

/* FNV-1a over the samples as doubles, x fastest: independent of the layout. */
static uint64_t sample_hash(const isocast_volume *v, const uint32_t n[3])
{
    uint64_t h = 0xcbf29ce484222325ull;
    uint32_t x, y, z;
    for (z = 0; z < n[2]; z++)
        for (y = 0; y < n[1]; y++)
            for (x = 0; x < n[0]; x++) {
                double f;
                unsigned char b[sizeof f];
                size_t i;
                bench_check(isocast_volume_get_value(v, x, y, z, &f), "get_value");
                memcpy(b, &f, sizeof b);
                for (i = 0; i < sizeof b; i++) { h ^= b[i]; h *= 0x100000001b3ull; }
            }
    return h;
}

/* CPU time of the whole process (all its threads), ms: on a shared machine
 * it counts only the time the generator actually ran. */
static double cpu_ms(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0.0;
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static void help(void)
{
    printf("Usage: %s [--gen NAME] [--dims X,Y,Z | --size N] [--type T] [--threads N] [--repeat N]\n"
           "       [--seed S] [--params P0[,P1,P2,P3]] [--no-hash]\n"
           "  --gen      turbulence (default), ml, sphere, torus, nested, phantom\n"
           "  --size N   an N^3 volume (default 256)\n"
           "  --type     natural (default), u8, u16, i16, f32, f64\n"
           "  --threads  generator threads (default 1; 0: all CPUs)\n"
           "  --repeat   runs, the median is reported (default 5)\n"
           "  --params   the generator's params[] (0: default; see the README)\n"
           "  --no-hash  skip the sample hash (it reads every sample once more)\n", bench_prog);
}

int main(int argc, char **argv)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    bench_machine mach;
    double ms[MAX_REPEAT], cpu[MAX_REPEAT], med, med_cpu, samples;
    uint32_t dims[3] = {256, 256, 256};
    int gen = ISOCAST_GEN_TURBULENCE, type = 0, threads = 1, repeat = 5, hash = 1, a, i, size;
    char cmd[512];
    for (a = 1; a < argc; a++) {
        const char *opt = argv[a], *val = a + 1 < argc ? argv[a + 1] : NULL;
        if (!strcmp(opt, "--help")) { help(); return 0; }
        if (!strcmp(opt, "--no-hash")) { hash = 0; continue; }
        if (!val) { bench_usage_error("%s needs a value", opt); return 2; }
        a++;
        if (!strcmp(opt, "--gen")) { if (find_name(opt, gen_names, 7, val, &gen)) return 2; }
        else if (!strcmp(opt, "--type")) { if (find_name(opt, type_names, 6, val, &type)) return 2; }
        else if (!strcmp(opt, "--dims")) { if (parse_dims(val, dims)) return 2; }
        else if (!strcmp(opt, "--size")) {
            if (bench_parse_int(opt, val, 1, 65535, &size)) return 2;
            dims[0] = dims[1] = dims[2] = (uint32_t)size;
        }
        else if (!strcmp(opt, "--threads")) { if (bench_parse_int(opt, val, 0, 256, &threads)) return 2; }
        else if (!strcmp(opt, "--repeat")) { if (bench_parse_int(opt, val, 1, MAX_REPEAT, &repeat)) return 2; }
        else if (!strcmp(opt, "--seed")) { d.seed = strtoull(val, NULL, 10); }
        else if (!strcmp(opt, "--params")) {
            char tail;
            int np = sscanf(val, "%lf,%lf,%lf,%lf%c", &d.params[0], &d.params[1], &d.params[2], &d.params[3], &tail);
            if (np < 1 || np > 4) { bench_usage_error("--params: '%s' is not 1 to 4 numbers", val); return 2; }
        }
        else { bench_usage_error("unknown option %s", opt); return 2; }
    }
    bench_machine_info(&mach);
    bench_command_line(cmd, sizeof cmd, argc, argv);
    d.generator = (isocast_generator)gen;
    memcpy(d.dims, dims, sizeof d.dims);
    d.type = (isocast_scalar_type)type;      /* the names are in enum order */
    d.num_threads = (uint32_t)threads;
    samples = (double)dims[0] * dims[1] * dims[2];
    for (i = 0; i < repeat; i++) {
        isocast_volume *v = NULL;
        double t0 = bench_now_ms(), c0 = cpu_ms();
        bench_check(isocast_volume_generate(&v, &d), "generate");
        ms[i] = bench_now_ms() - t0;
        cpu[i] = cpu_ms() - c0;
        if (i == 0 && hash) bench_out("sample hash (FNV-1a of the values as doubles): %016llx\n",
                                      (unsigned long long)sample_hash(v, dims));
        isocast_volume_release(v);
    }
    med = bench_median(ms, repeat);
    med_cpu = bench_median(cpu, repeat);
    bench_out("command: %s\n", cmd);
    bench_out("machine: %s, %ld online CPUs\n", mach.cpu_model, mach.online_cpus);
    bench_out("%s %ux%ux%u %s, %d thread(s): runs", gen_names[gen], dims[0], dims[1], dims[2], type_names[type],
              threads);
    for (i = 0; i < repeat; i++) bench_out(" %.1f", ms[i]);
    bench_out(" ms wall, CPU");
    for (i = 0; i < repeat; i++) bench_out(" %.1f", cpu[i]);
    bench_out(" ms\nmedian %.1f ms wall: %.1f M samples/s, %.1f M samples/s per thread\n", med, samples / med / 1e3,
              samples / med / 1e3 / (threads ? threads : mach.online_cpus));
    bench_out("median %.1f ms CPU (all threads): %.1f M samples per CPU second\n", med_cpu,
              med_cpu > 0.0 ? samples / med_cpu / 1e3 : 0.0);
    if (!bench_read_loadavg(mach.load_after)) mach.have_load = 0;
    bench_out_loadavg(&mach);
    return 0;
}
