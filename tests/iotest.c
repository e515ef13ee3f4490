/* iotest.c - helpers shared by the loader tests: deterministic samples in
 * every file type and byte order, files, gzip and zlib streams built from
 * stored deflate blocks (the tests link only libisocast, not zlib: a stored
 * block stream is ordinary gzip/zlib that the library's zlib must decode), and
 * failure checks. */
#include "iotest.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const isocast_scalar_type all_types[NUM_TYPES] = {
    ISOCAST_SCALAR_U8, ISOCAST_SCALAR_U16, ISOCAST_SCALAR_I16, ISOCAST_SCALAR_F32, ISOCAST_SCALAR_F64,
};

/* ---- sample data ------------------------------------------------------------- */

/* Deterministic values spanning each type's range; exactly representable. */
double sample_value(isocast_scalar_type t, uint32_t i)
{
    uint32_t h = (i + 1u) * 2654435761u;
    switch (t) {
    case ISOCAST_SCALAR_U8:  return (double)(h >> 24);
    case ISOCAST_SCALAR_U16: return (double)(h >> 16);
    case ISOCAST_SCALAR_I16: return (double)((int32_t)(h >> 16) - 32768);
    case ISOCAST_SCALAR_F32: return (double)(float)(sin(i * 0.7) * 1000.0 + i * 0.125);
    default:                 return sin(i * 0.37) * 1e6 + i / 3.0;
    }
}

/* Writes v as one sample of type t in the given byte order. */
void encode(unsigned char *dst, isocast_scalar_type t, double v, int big)
{
    size_t n = isocast_scalar_size(t), i;
    uint64_t bits = 0;
    switch (t) {
    case ISOCAST_SCALAR_U8:  bits = (uint8_t)v; break;
    case ISOCAST_SCALAR_U16: bits = (uint16_t)v; break;
    case ISOCAST_SCALAR_I16: bits = (uint16_t)(int16_t)v; break;
    case ISOCAST_SCALAR_F32: { float f = (float)v; uint32_t u; memcpy(&u, &f, 4); bits = u; break; }
    default:                 memcpy(&bits, &v, 8); break;
    }
    for (i = 0; i < n; i++) dst[big ? n - 1 - i : i] = (unsigned char)(bits >> (8 * i));
}

int host_big_endian(void)
{
    union { uint16_t u; unsigned char c[2]; } probe;
    probe.u = 1;
    return probe.c[0] == 0;
}

/* dims product samples of type t in file order; *n gets the byte count. */
unsigned char *make_samples(isocast_scalar_type t, int big, const uint32_t dims[3], size_t *n)
{
    size_t count = (size_t)dims[0] * dims[1] * dims[2], elem = isocast_scalar_size(t), i;
    unsigned char *buf = malloc(count * elem + 1);
    assert_non_null(buf);
    for (i = 0; i < count; i++) encode(buf + i * elem, t, sample_value(t, (uint32_t)i), big);
    *n = count * elem;
    return buf;
}

/* Checks the info and every sample of a volume made from make_samples(). */
void check_volume(isocast_volume *v, isocast_scalar_type t, const uint32_t dims[3],
                         const double spacing[3], const double origin[3])
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    double lo = INFINITY, hi = -INFINITY;
    uint32_t x, y, z, i = 0;
    assert_non_null(v);
    assert_ok(isocast_volume_get_info(v, &info));
    assert_int_equal(info.type, t);
    assert_int_equal(info.dims[0], dims[0]);
    assert_int_equal(info.dims[1], dims[1]);
    assert_int_equal(info.dims[2], dims[2]);
    assert_float_equal(info.spacing.x, spacing[0], 1e-6);
    assert_float_equal(info.spacing.y, spacing[1], 1e-6);
    assert_float_equal(info.spacing.z, spacing[2], 1e-6);
    assert_float_equal(info.origin.x, origin[0], 1e-6);
    assert_float_equal(info.origin.y, origin[1], 1e-6);
    assert_float_equal(info.origin.z, origin[2], 1e-6);
    for (z = 0; z < dims[2]; z++)
        for (y = 0; y < dims[1]; y++)
            for (x = 0; x < dims[0]; x++, i++) {
                double want = sample_value(t, i), got;
                assert_ok(isocast_volume_get_value(v, x, y, z, &got));
                if (got != want)
                    fail_msg("type %d sample (%u,%u,%u): got %.17g, want %.17g", (int)t, x, y, z, got, want);
                if (want < lo) lo = want;
                if (want > hi) hi = want;
            }
    assert_true(info.value_min == lo);
    assert_true(info.value_max == hi);
    assert_int_equal(info.nonfinite_count, 0);
}

/* ---- files ------------------------------------------------------------------------ */

/* Concatenates two buffers into a file. */
void write_parts(const char *path, const void *a, size_t na, const void *b, size_t nb)
{
    unsigned char *buf = malloc(na + nb + 1);
    assert_non_null(buf);
    if (na) memcpy(buf, a, na);
    if (nb) memcpy(buf + na, b, nb);
    tu_write_file(path, buf, na + nb);
    free(buf);
}

uint32_t crc32_of(const unsigned char *p, size_t n)
{
    uint32_t crc = 0xffffffffu;
    int k;
    while (n--) {
        crc ^= *p++;
        for (k = 0; k < 8; k++) crc = (crc & 1u) ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
    }
    return ~crc;
}

void put_le32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v; p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16); p[3] = (unsigned char)(v >> 24);
}

/* gzip member holding data in stored deflate blocks (RFC 1951 3.2.4, RFC 1952). */
unsigned char *gzip_stored(const unsigned char *data, size_t n, size_t *out_n)
{
    static const unsigned char head[10] = {0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3};
    unsigned char *buf = malloc(10 + (n / 65535 + 1) * 5 + n + 8), *p;
    size_t left = n;
    assert_non_null(buf);
    memcpy(buf, head, 10);
    p = buf + 10;
    do {
        size_t len = left < 65535 ? left : 65535;
        *p++ = left == len ? 1 : 0;                     /* BFINAL, BTYPE = 00 */
        p[0] = (unsigned char)len; p[1] = (unsigned char)(len >> 8);
        p[2] = (unsigned char)~len; p[3] = (unsigned char)(~len >> 8);
        p += 4;
        memcpy(p, data + (n - left), len);
        p += len;
        left -= len;
    } while (left);
    put_le32(p, crc32_of(data, n));
    put_le32(p + 4, (uint32_t)n);
    *out_n = (size_t)(p + 8 - buf);
    return buf;
}

/* ---- failure checks -------------------------------------------------------------- */

static char poison_target;
static char reset_msg[256];

/* A non-NULL *out that a failing call must overwrite with NULL. */
isocast_volume *poison(void) { return (isocast_volume *)(void *)&poison_target; }

/* Leaves a known message, so that a failure must be seen to set its own. */
void reset_message(void)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    assert_int_equal(isocast_volume_get_info(NULL, &info), ISOCAST_ERR_INVALID_ARGUMENT);
    snprintf(reset_msg, sizeof reset_msg, "%s", isocast_last_error_message());
}

void check_failure(isocast_status got, isocast_status want, const isocast_volume *v,
                          const char *substr)
{
    const char *msg = isocast_last_error_message();
    if (got != want)
        fail_msg("got %s, want %s (%s)", isocast_status_name(got), isocast_status_name(want), msg);
    assert_null(v);
    assert_true(msg[0] != '\0');
    if (!strcmp(msg, reset_msg)) fail_msg("the failure left the previous message '%s'", msg);
    if (substr && !strstr(msg, substr)) fail_msg("message '%s' does not mention '%s'", msg, substr);
}


void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24); p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8); p[3] = (unsigned char)v;
}

/* Stored deflate blocks of data at p; returns the end. */
static unsigned char *stored_blocks(unsigned char *p, const unsigned char *data, size_t n)
{
    size_t left = n;
    do {
        size_t len = left < 65535 ? left : 65535;
        *p++ = left == len ? 1 : 0;                     /* BFINAL, BTYPE = 00 */
        p[0] = (unsigned char)len; p[1] = (unsigned char)(len >> 8);
        p[2] = (unsigned char)~len; p[3] = (unsigned char)(~len >> 8);
        p += 4;
        memcpy(p, data + (n - left), len);
        p += len;
        left -= len;
    } while (left);
    return p;
}

static uint32_t adler32_of(const unsigned char *p, size_t n)
{
    uint32_t a = 1, b = 0;
    while (n--) {
        a = (a + *p++) % 65521u;
        b = (b + a) % 65521u;
    }
    return b << 16 | a;
}

/* zlib stream (RFC 1950): header 78 01, stored blocks, Adler-32. */
unsigned char *zlib_stored(const unsigned char *data, size_t n, size_t *out_n)
{
    unsigned char *buf = malloc(2 + (n / 65535 + 1) * 5 + n + 4), *p;
    assert_non_null(buf);
    buf[0] = 0x78;
    buf[1] = 0x01;
    p = stored_blocks(buf + 2, data, n);
    put_be32(p, adler32_of(data, n));
    *out_n = (size_t)(p + 4 - buf);
    return buf;
}

/* ---- file sample types ------------------------------------------------------------ */

size_t ft_size(int ft)
{
    switch (ft) {
    case FT_U8: case FT_I8: return 1;
    case FT_U16: case FT_I16: return 2;
    case FT_I32: case FT_U32: case FT_F32: return 4;
    default: return 8;
    }
}

double ft_value(int ft, uint32_t i)
{
    uint32_t h = (i + 1u) * 2654435761u;
    switch (ft) {
    case FT_U8:  return (double)(h >> 24);
    case FT_I8:  return (double)((int32_t)(h >> 24) - 128);
    case FT_U16: return (double)(h >> 16);
    case FT_I16: return (double)((int32_t)(h >> 16) - 32768);
    case FT_I32: return (double)(int32_t)h;                 /* the full range, both signs */
    case FT_U32: return (double)h;
    case FT_F32: return (double)(float)(sin(i * 0.7) * 1000.0 + i * 0.125);
    default:     return sin(i * 0.37) * 1e6 + i / 3.0;
    }
}

void ft_encode(unsigned char *dst, int ft, double v, int big)
{
    size_t n = ft_size(ft), i;
    uint64_t bits = 0;
    switch (ft) {
    case FT_U8:  bits = (uint8_t)v; break;
    case FT_I8:  bits = (uint8_t)(int8_t)v; break;
    case FT_U16: bits = (uint16_t)v; break;
    case FT_I16: bits = (uint16_t)(int16_t)v; break;
    case FT_I32: bits = (uint32_t)(int32_t)v; break;
    case FT_U32: bits = (uint32_t)v; break;
    case FT_F32: { float f = (float)v; uint32_t u; memcpy(&u, &f, 4); bits = u; break; }
    default:     memcpy(&bits, &v, 8); break;
    }
    for (i = 0; i < n; i++) dst[big ? n - 1 - i : i] = (unsigned char)(bits >> (8 * i));
}

unsigned char *ft_samples(int ft, int big, const uint32_t dims[3], size_t *n)
{
    size_t count = (size_t)dims[0] * dims[1] * dims[2], elem = ft_size(ft), i;
    unsigned char *buf = malloc(count * elem + 1);
    assert_non_null(buf);
    for (i = 0; i < count; i++) ft_encode(buf + i * elem, ft, ft_value(ft, (uint32_t)i), big);
    *n = count * elem;
    return buf;
}

isocast_volume_info info_of(const isocast_volume *v)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    assert_ok(isocast_volume_get_info(v, &info));
    return info;
}
