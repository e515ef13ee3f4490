/* peers_samples.c - isocast-peers-samples: writes the samples of one of the
 * library's generated volumes as a headerless file (x fastest, the natural
 * scalar type), so that the peers benchmark hands the mesh route exactly the
 * samples isocast renders.  The public API has no bulk read, so the samples
 * come out one by one through isocast_volume_get_value (exact for every
 * scalar type: u8, u16 and f32 all fit a double).
 *
 *   isocast-peers-samples --gen NAME --size N [--seed S] [--threads T] --out PATH
 *     NAME: sphere, ml (Marschner-Lobb), phantom (the CT head), turbulence
 *   prints one JSON line: dims, type, spacing, origin and the value range
 * Exit status: 0 success, 1 a library call failed, 2 bad usage.             */
#include <isocast/isocast.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "isocast-peers-samples"

static const struct { const char *name; isocast_generator gen; } generators[] = {
    {"sphere", ISOCAST_GEN_SPHERE}, {"ml", ISOCAST_GEN_MARSCHNER_LOBB},
    {"phantom", ISOCAST_GEN_HEAD_PHANTOM}, {"turbulence", ISOCAST_GEN_TURBULENCE},
};

static void check(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return;
    fprintf(stderr, PROG ": %s failed: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    exit(1);
}

static int usage(const char *msg, const char *arg)
{
    fprintf(stderr, PROG ": %s%s\nusage: " PROG " --gen sphere|ml|phantom|turbulence --size N "
            "[--seed S] [--threads T] --out PATH\n", msg, arg);
    return 2;
}

static const char *type_name(isocast_scalar_type t)
{
    switch (t) {
    case ISOCAST_SCALAR_U8: return "u8";
    case ISOCAST_SCALAR_U16: return "u16";
    case ISOCAST_SCALAR_I16: return "i16";
    case ISOCAST_SCALAR_F32: return "f32";
    case ISOCAST_SCALAR_F64: return "f64";
    }
    return "?";
}

static void json_num(double v)
{
    if (isfinite(v)) printf("%.17g", v);
    else printf("null");
}

/* Stores one sample in its type; the value came from that type, so it is exact. */
static void store(unsigned char *dst, isocast_scalar_type t, double v)
{
    uint8_t u8 = (uint8_t)v;
    uint16_t u16 = (uint16_t)v;
    int16_t i16 = (int16_t)v;
    float f = (float)v;
    switch (t) {
    case ISOCAST_SCALAR_U8: memcpy(dst, &u8, 1); break;
    case ISOCAST_SCALAR_U16: memcpy(dst, &u16, 2); break;
    case ISOCAST_SCALAR_I16: memcpy(dst, &i16, 2); break;
    case ISOCAST_SCALAR_F32: memcpy(dst, &f, 4); break;
    case ISOCAST_SCALAR_F64: memcpy(dst, &v, 8); break;
    }
}

static void write_samples(const isocast_volume *v, const isocast_volume_info *info, const char *path)
{
    size_t es = isocast_scalar_size(info->type), row = (size_t)info->dims[0] * es;
    unsigned char *buf = malloc(row ? row : 1);
    uint32_t x, y, z;
    FILE *f = fopen(path, "wb");
    if (!f || !buf) { fprintf(stderr, PROG ": cannot write %s\n", path); exit(1); }
    for (z = 0; z < info->dims[2]; z++)
        for (y = 0; y < info->dims[1]; y++) {
            for (x = 0; x < info->dims[0]; x++) {
                double s;
                check(isocast_volume_get_value(v, x, y, z, &s), "isocast_volume_get_value");
                store(buf + x * es, info->type, s);
            }
            if (fwrite(buf, 1, row, f) != row) { fprintf(stderr, PROG ": cannot write %s\n", path); exit(1); }
        }
    if (fclose(f) != 0) { fprintf(stderr, PROG ": cannot write %s\n", path); exit(1); }
    free(buf);
}

int main(int argc, char **argv)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    isocast_volume *v = NULL;
    const char *out = NULL;
    size_t g;
    int i;
    for (i = 1; i + 1 < argc; i += 2) {
        const char *a = argv[i + 1];
        char *end;
        unsigned long long n = strtoull(a, &end, 10);
        int numeric = end != a && *end == '\0';
        if (!strcmp(argv[i], "--gen")) {
            for (g = 0; g < sizeof generators / sizeof generators[0]; g++)
                if (!strcmp(a, generators[g].name)) d.generator = generators[g].gen;
            if (!d.generator) return usage("unknown generator ", a);
        } else if (!strcmp(argv[i], "--size")) {
            if (!numeric || n < 2 || n > 4096) return usage("--size: not 2..4096: ", a);
            d.dims[0] = d.dims[1] = d.dims[2] = (uint32_t)n;
        } else if (!strcmp(argv[i], "--seed")) {
            if (!numeric) return usage("--seed: not an unsigned integer: ", a);
            d.seed = n;
        } else if (!strcmp(argv[i], "--threads")) {
            if (!numeric || n > 256) return usage("--threads: not 0..256: ", a);
            d.num_threads = (uint32_t)n;
        } else if (!strcmp(argv[i], "--out")) {
            out = a;
        } else {
            return usage("unknown option ", argv[i]);
        }
    }
    if (i != argc) return usage("missing value after ", argv[argc - 1]);
    if (!d.generator || !d.dims[0] || !out) return usage("give --gen, --size and --out", "");
    check(isocast_volume_generate(&v, &d), "isocast_volume_generate");
    check(isocast_volume_get_info(v, &info), "isocast_volume_get_info");
    write_samples(v, &info, out);
    printf("{\"dims\": [%u, %u, %u], \"type\": \"%s\", \"spacing\": [%.9g, %.9g, %.9g], "
           "\"origin\": [%.9g, %.9g, %.9g], \"value_min\": ",
           info.dims[0], info.dims[1], info.dims[2], type_name(info.type), info.spacing.x, info.spacing.y,
           info.spacing.z, info.origin.x, info.origin.y, info.origin.z);
    json_num(info.value_min);
    printf(", \"value_max\": ");
    json_num(info.value_max);
    printf("}\n");
    isocast_volume_release(v);
    return 0;
}
