/* fuzz_volume.c - isocast_volume_create and isocast_volume_generate with
 * fuzzed descriptors: dims, types, spacing, origin, size fields, reserved
 * words, borrowed or copied data, generator parameters (NaN, infinities,
 * denormals, huge and negative values), seeds and thread counts.
 *
 * Volumes above 2^18 samples are skipped so that one run stays fast and
 * never allocates much (the largest, 2^18 doubles, is 2 MiB).
 *
 * Checks on success:
 *  - create: every sample (or, for large volumes, a sample of them) reads back
 *    as the input holds it; the value range and the non-finite count agree
 *    with an independent pass over the input; a borrowed volume calls its
 *    release_fn exactly once, after the last release, and never on failure.
 *  - generate: every sample is finite, the suggested isovalue is finite, and
 *    small volumes are identical when generated with another thread count.
 * Then the volume is indexed and rendered (fz_exercise_volume).             */
#include "fuzz_common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SAMPLES (1u << 18)

static int releases;
static const void *released_data;

static void on_release(void *ud, const void *p)
{
    (void)ud;
    releases++;
    released_data = p;
}

static double native(const uint8_t *p, isocast_scalar_type t)
{
    switch (t) {
    case ISOCAST_SCALAR_U8:  return *p;
    case ISOCAST_SCALAR_U16: { uint16_t u; memcpy(&u, p, 2); return u; }
    case ISOCAST_SCALAR_I16: { int16_t u; memcpy(&u, p, 2); return u; }
    case ISOCAST_SCALAR_F32: { float u; memcpy(&u, p, 4); return u; }
    default:                 { double u; memcpy(&u, p, 8); return u; }
    }
}

static void check_created(const isocast_volume *v, const isocast_volume_desc *d, fz *f)
{
    isocast_volume_info info;
    size_t elem = isocast_scalar_size(d->type);
    uint64_t count = (uint64_t)d->dims[0] * d->dims[1] * d->dims[2], i, bad = 0;
    double lo = INFINITY, hi = -INFINITY;
    const uint8_t *p = (const uint8_t *)d->data;
    fz_check_volume(v, &info);
    if (memcmp(info.dims, d->dims, sizeof d->dims) != 0) fz_fail("create changed the dims");
    if (count * elem > d->data_size) fz_fail("create accepted %zu bytes for %llu samples", d->data_size,
                                             (unsigned long long)count);
    for (i = 0; i < count; i++) {
        double x = native(p + i * elem, d->type);
        if (!isfinite(x)) { bad++; continue; }
        if (x < lo) lo = x;
        if (x > hi) hi = x;
    }
    if (info.nonfinite_count != (bad > UINT32_MAX ? UINT32_MAX : bad))
        fz_fail("nonfinite_count %u, the data has %llu", info.nonfinite_count, (unsigned long long)bad);
    if (bad < count ? (info.value_min != lo || info.value_max != hi) : !isnan(info.value_min))
        fz_fail("value range %.17g..%.17g, the data spans %.17g..%.17g", info.value_min, info.value_max, lo, hi);
    for (i = 0; i < (count <= 4096 ? count : 256); i++) {
        uint64_t k = count <= 4096 ? i : fz_u64(f) % count;
        uint32_t x = (uint32_t)(k % d->dims[0]), y = (uint32_t)(k / d->dims[0] % d->dims[1]);
        uint32_t z = (uint32_t)(k / ((uint64_t)d->dims[0] * d->dims[1]));
        double want = native(p + k * elem, d->type), got;
        if (isocast_volume_get_value(v, x, y, z, &got) != ISOCAST_OK) fz_fail("get_value(%u,%u,%u)", x, y, z);
        if (!(got == want || (isnan(got) && isnan(want))))
            fz_fail("sample (%u,%u,%u) reads %.17g, the data holds %.17g", x, y, z, got, want);
    }
}

static void fuzz_create(fz *f, uint8_t flags)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_status st;
    uint8_t b;
    uint64_t count;
    uint8_t *copy;
    int a, dirty = 0;
    for (a = 0; a < 3; a++) d.dims[a] = fz_dim(f);
    b = fz_u8(f);
    d.type = b < 0xf0 ? (isocast_scalar_type)(b % 7u) : (isocast_scalar_type)fz_int(f);
    d.spacing.x = fz_float(f); d.spacing.y = fz_float(f); d.spacing.z = fz_float(f);
    d.origin.x = fz_float(f);  d.origin.y = fz_float(f);  d.origin.z = fz_float(f);
    if (flags & 0x10) d.reserved[fz_u8(f) & 3] = fz_u64(f) | 1u;
    if (flags & 0x20) d.size = (flags & 0x40) ? offsetof(isocast_volume_desc, reserved) : fz_u16(f);
    dirty = (flags & 0x60) == 0x20 && (fz_u8(f) & 1);
    count = (uint64_t)(d.dims[0] ? d.dims[0] : 1) * (d.dims[1] ? d.dims[1] : 1) * (d.dims[2] ? d.dims[2] : 1);
    if (d.dims[0] <= 65535u && d.dims[1] <= 65535u && d.dims[2] <= 65535u && count > MAX_SAMPLES) return;
    /* the rest of the input is the data, in a buffer of exactly its size */
    copy = (uint8_t *)malloc(f->n ? f->n : 1);
    if (!copy) abort();
    memcpy(copy, f->p, f->n);
    d.data = (flags & 0x80) && f->n == 0 ? NULL : copy;
    d.data_size = f->n;
    if (flags & 0x08) d.release_fn = on_release;
    releases = 0;
    released_data = NULL;
    st = isocast_volume_create(&v, (const isocast_volume_desc *)fz_versioned(&d, sizeof d, d.size, dirty));
    fz_check_out(st, v, "volume_create");
    if (st == ISOCAST_OK && dirty && d.size > sizeof d) fz_fail("create accepted non-zero bytes of a newer caller");
    if (st == ISOCAST_OK) {
        isocast_volume_info info;
        fz_check_volume(v, &info);
        if (info.borrowed != (d.release_fn != NULL)) fz_fail("borrowed is %u", info.borrowed);
        check_created(v, &d, f);
        fz_exercise_volume(v, f);
        if (releases) fz_fail("release_fn called while the volume is alive");
    }
    isocast_volume_release(v);
    if (releases != (st == ISOCAST_OK && d.release_fn ? 1 : 0))
        fz_fail("release_fn called %d times (create %s, borrowed %d)", releases, isocast_status_name(st),
                d.release_fn != NULL);
    if (releases && released_data != d.data) fz_fail("release_fn got another pointer");
    free(copy);
}

/* Same samples with another thread count. */
static void check_threads(const isocast_volume *v, isocast_generator_desc g)
{
    isocast_volume *w = NULL;
    isocast_volume_info info;
    uint32_t x, y, z;
    fz_check_volume(v, &info);
    g.num_threads = g.num_threads == 1 ? 3 : 1;
    if (isocast_volume_generate(&w, (const isocast_generator_desc *)fz_versioned(&g, sizeof g, g.size, 0)) !=
        ISOCAST_OK)
        fz_fail("generate failed with %u threads after succeeding with another count", g.num_threads);
    for (z = 0; z < info.dims[2]; z++)
        for (y = 0; y < info.dims[1]; y++)
            for (x = 0; x < info.dims[0]; x++) {
                double a, b;
                isocast_volume_get_value(v, x, y, z, &a);
                isocast_volume_get_value(w, x, y, z, &b);
                if (memcmp(&a, &b, sizeof a) != 0)
                    fz_fail("sample (%u,%u,%u): %.17g, with %u threads %.17g", x, y, z, a, g.num_threads, b);
            }
    isocast_volume_release(w);
}

static void fuzz_generate(fz *f, uint8_t flags)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_volume_info info;
    isocast_status st;
    uint64_t count = 1;
    uint8_t b;
    int a;
    b = fz_u8(f);
    g.generator = b < 0xf0 ? (isocast_generator)(b % 8u) : (isocast_generator)fz_int(f);
    for (a = 0; a < 3; a++) {
        g.dims[a] = fz_dim(f);
        count *= g.dims[a] ? g.dims[a] : 64u;
    }
    if (count > MAX_SAMPLES) return;
    b = fz_u8(f);
    g.type = b < 0xf0 ? (isocast_scalar_type)(b % 7u) : (isocast_scalar_type)fz_int(f);
    g.seed = (flags & 0x10) ? fz_u64(f) : fz_u8(f);
    for (a = 0; a < 4; a++) g.params[a] = (flags >> (a + 4) & 1) ? fz_double(f) : 0.0;
    b = fz_u8(f);
    g.num_threads = b < 0xf8 ? b % 4u : fz_u32(f) % 1024u;
    if (flags & 0x02) g.reserved32 = fz_u32(f) | 1u;
    if (flags & 0x04) g.reserved[fz_u8(f) % 3] = fz_u64(f) | 1u;
    if (flags & 0x08) g.size = fz_u16(f);
    st = isocast_volume_generate(&v, (const isocast_generator_desc *)fz_versioned(&g, sizeof g, g.size, 0));
    fz_check_out(st, v, "volume_generate");
    if (st == ISOCAST_OK) {
        fz_check_volume(v, &info);
        if (info.nonfinite_count != 0)
            fz_fail("generator %d made %u non-finite samples (params %g %g %g %g)", (int)g.generator,
                    info.nonfinite_count, g.params[0], g.params[1], g.params[2], g.params[3]);
        if (!isfinite(info.suggested_isovalue)) fz_fail("suggested isovalue %g", info.suggested_isovalue);
        if (count <= 4096) check_threads(v, g);
        fz_exercise_volume(v, f);
    }
    isocast_volume_release(v);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz f;
    uint8_t flags;
    fz_init(&f, data, size);
    flags = fz_u8(&f);
    if (flags & 1) fuzz_generate(&f, flags);
    else fuzz_create(&f, flags);
    return 0;
}
