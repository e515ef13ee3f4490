/* fuzz_raw.c - isocast_volume_load_raw with a fuzzed descriptor.
 *
 * Input: the descriptor (size field variant, path variant, dims, type,
 * endian, header offset, spacing, origin, reserved words) decoded from the
 * first bytes, then the file's bytes.  A load that succeeds is checked
 * sample by sample against an independent decoding of the file, then the
 * volume is indexed and rendered (fz_exercise_volume).                     */
#include "fuzz_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Sample i of the file, decoded here without the library. */
static double decode(const uint8_t *p, isocast_scalar_type t, int big)
{
    size_t n = isocast_scalar_size(t), i;
    uint64_t bits = 0;
    for (i = 0; i < n; i++) bits |= (uint64_t)p[big ? n - 1 - i : i] << (8 * i);
    switch (t) {
    case ISOCAST_SCALAR_U8:  return (double)(uint8_t)bits;
    case ISOCAST_SCALAR_U16: return (double)(uint16_t)bits;
    case ISOCAST_SCALAR_I16: return (double)(int16_t)(uint16_t)bits;
    case ISOCAST_SCALAR_F32: { uint32_t u = (uint32_t)bits; float x; memcpy(&x, &u, 4); return x; }
    default:                 { double x; memcpy(&x, &bits, 8); return x; }
    }
}

static int host_big(void)
{
    union { uint16_t u; unsigned char c[2]; } probe;
    probe.u = 1;
    return probe.c[0] == 0;
}

static void check_samples(const isocast_volume *v, const isocast_raw_desc *d, const uint8_t *file,
                          size_t file_size, fz *f)
{
    size_t elem = isocast_scalar_size(d->type);
    int big = d->endian == ISOCAST_ENDIAN_BIG || (d->endian == ISOCAST_ENDIAN_NATIVE && host_big());
    uint64_t count = (uint64_t)d->dims[0] * d->dims[1] * d->dims[2], k;
    int probes;
    if (d->header_offset > file_size || count * elem > file_size - d->header_offset)
        fz_fail("load_raw accepted %llu samples after offset %llu from a %zu-byte file",
                (unsigned long long)count, (unsigned long long)d->header_offset, file_size);
    /* every sample of small volumes, else the corners and some chosen by the input */
    probes = count <= 4096 ? (int)count : 64;
    for (k = 0; k < (uint64_t)probes; k++) {
        uint64_t i = count <= 4096 ? k : (k < 2 ? k * (count - 1) : fz_u64(f) % count);
        uint32_t x = (uint32_t)(i % d->dims[0]), y = (uint32_t)(i / d->dims[0] % d->dims[1]);
        uint32_t z = (uint32_t)(i / ((uint64_t)d->dims[0] * d->dims[1]));
        double want = decode(file + d->header_offset + i * elem, d->type, big), got;
        isocast_status st = isocast_volume_get_value(v, x, y, z, &got);
        if (st != ISOCAST_OK) fz_fail("get_value(%u,%u,%u): %s", x, y, z, isocast_status_name(st));
        if (!(got == want || (isnan(got) && isnan(want))))
            fz_fail("sample (%u,%u,%u) is %.17g, the file holds %.17g", x, y, z, got, want);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_volume_info info;
    isocast_status st;
    uint8_t flags, b;
    const char *path;
    fz f;
    int a, dirty;
    fz_init(&f, data, size);
    flags = fz_u8(&f);
    for (a = 0; a < 3; a++) d.dims[a] = fz_dim(&f);
    b = fz_u8(&f);
    d.type = b < 0xf0 ? (isocast_scalar_type)(b % 7u) : (isocast_scalar_type)fz_int(&f);
    b = fz_u8(&f);
    d.endian = b < 0xf0 ? (isocast_endian)(b % 4u) : (isocast_endian)fz_int(&f);
    b = fz_u8(&f);
    d.header_offset = b < 0xe0 ? b % 64u : b < 0xf0 ? UINT64_MAX - (b & 15u) : fz_u64(&f);
    d.spacing.x = fz_float(&f); d.spacing.y = fz_float(&f); d.spacing.z = fz_float(&f);
    d.origin.x = fz_float(&f);  d.origin.y = fz_float(&f);  d.origin.z = fz_float(&f);
    if (flags & 0x04) d.reserved[fz_u8(&f) & 3] = fz_u64(&f) | 1u;
    switch (flags & 3) {                   /* the size field: this, the first layout, any */
    case 0: break;
    case 1: d.size = offsetof(isocast_raw_desc, reserved); break;
    case 2: d.size = fz_u16(&f); break;
    default: d.size = sizeof d + 8 + fz_u8(&f); break;   /* a newer caller */
    }
    switch (flags >> 4 & 3) {
    case 0: case 1: path = fz_write(0, "v.raw", f.p, f.n); break;
    case 2: path = (flags & 0x40) ? fz_dir() : "/nonexistent/isocast-fuzz.raw"; break;
    default: path = NULL; break;
    }
    d.path = path;
    dirty = d.size > sizeof d && (flags & 0x08);
    st = isocast_volume_load_raw(&v, (const isocast_raw_desc *)fz_versioned(&d, sizeof d, d.size, dirty));
    fz_check_out(st, v, "load_raw");
    if (st == ISOCAST_OK && dirty) fz_fail("load_raw accepted non-zero bytes of a newer caller");
    if (st == ISOCAST_OK) {
        if (!path || path == fz_dir()) fz_fail("load_raw accepted a %s path", path ? "directory" : "NULL");
        fz_check_volume(v, &info);
        if (memcmp(info.dims, d.dims, sizeof d.dims) != 0) fz_fail("dims changed on load");
        if (info.type != d.type) fz_fail("type changed on load");
        check_samples(v, &d, f.p, f.n, &f);
        if (flags & 0x80) fz_exercise_volume(v, &f);
    }
    isocast_volume_release(v);
    return 0;
}
