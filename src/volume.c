/* volume.c - volumes: validation, sample storage (bricked or borrowed), info. */
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

/* Size of the first published isocast_volume_desc (LP64).  Frozen at release. */
#define ISOCAST__VOLUME_DESC_V1_SIZE offsetof(isocast_volume_desc, reserved)  /* the first layout: reserved words are optional; frozen */
#define ISOCAST__VOLUME_INFO_V1_SIZE offsetof(isocast_volume_info, flags)  /* 0.1's layout (88 on LP64); frozen */

/* The largest volume accepted: 2^40 samples (a TB of u8) and 65535 per axis keep
 * every derived count (cells, blocks, codes) inside its integer type.        */
#define ISOCAST__MAX_AXIS 65535u
#define ISOCAST__MAX_SAMPLES (1ull << 40)

uint64_t isocast__checked_count(const uint32_t dims[3], isocast_scalar_type type, isocast_status *st)
{
    uint64_t n = 1;
    int a;
    if (isocast_scalar_size(type) == 0) {
        *st = isocast__fail(ISOCAST_ERR_UNSUPPORTED, "unknown scalar type %d", (int)type);
        return 0;
    }
    for (a = 0; a < 3; a++) {
        if (dims[a] < 1 || dims[a] > ISOCAST__MAX_AXIS) {
            *st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                "dims[%d] = %u: each axis needs 1..%u samples", a, dims[a],
                                ISOCAST__MAX_AXIS);
            return 0;
        }
        n *= dims[a];   /* at most 2^48: no overflow */
    }
    if (n > ISOCAST__MAX_SAMPLES) {
        *st = isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                            "%ux%ux%u samples exceed the limit of 2^40", dims[0], dims[1], dims[2]);
        return 0;
    }
    *st = ISOCAST_OK;
    return n;
}

/* Every volume's placement, whoever makes it: spacing positive and finite,
 * origin finite, and the far corner origin + (dims - 1) * spacing finite, so
 * that no world coordinate derived from the volume is NaN or infinite.
 * spacing and origin may be NULL (1 and 0). */
static isocast_status check_geometry(const uint32_t dims[3], const double spacing[3], const double origin[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        double sp = spacing ? spacing[a] : 1.0, org = origin ? origin[a] : 0.0;
        if (!(sp > 0.0) || !isfinite(sp))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "spacing[%d] = %g must be positive and finite", a, sp);
        if (!isfinite(org))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "origin[%d] = %g must be finite", a, org);
        if (!isfinite(org + (double)(dims[a] - 1) * sp))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "origin[%d] + (dims[%d] - 1) * spacing[%d] = %g + %u * %g is not finite", a, a,
                                 a, org, dims[a] - 1, sp);
    }
    return ISOCAST_OK;
}

static isocast_volume *volume_new(const uint32_t dims[3], isocast_scalar_type type,
                                  const double spacing[3], const double origin[3])
{
    isocast_volume *v = (isocast_volume *)calloc(1, sizeof *v);
    int a;
    if (!v) return NULL;
    isocast__ref_init(&v->rc);
    for (a = 0; a < 3; a++) {
        v->dims[a] = dims[a];
        v->spacing[a] = spacing ? spacing[a] : 1.0;
        v->origin[a] = origin ? origin[a] : 0.0;
        v->samples.n[a] = dims[a];
    }
    v->type = type;
    v->samples.type = (int)type;
    v->vmin = v->vmax = NAN;
    v->suggested_iso = NAN;
    return v;
}

isocast_status isocast__volume_alloc(isocast_volume **out, const uint32_t dims[3],
                                     isocast_scalar_type type, const double spacing[3],
                                     const double origin[3])
{
    isocast_status st;
    isocast_volume *v;
    uint64_t nbx, nby, nbz, nbricks;
    size_t elem = isocast_scalar_size(type);
    *out = NULL;
    if (!isocast__checked_count(dims, type, &st)) return st;
    if ((st = check_geometry(dims, spacing, origin)) != ISOCAST_OK) return st;
    v = volume_new(dims, type, spacing, origin);
    if (!v) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "volume");
    nbx = (dims[0] + 3u) / 4u; nby = (dims[1] + 3u) / 4u; nbz = (dims[2] + 3u) / 4u;
    nbricks = nbx * nby * nbz;
    v->owned_bytes = (size_t)(nbricks * ISOCAST__BRICK_SAMPLES * elem);
    v->owned = calloc(1, v->owned_bytes);
    if (!v->owned) {
        size_t want = v->owned_bytes;
        free(v);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%zu bytes of samples", want);
    }
    v->samples.base = (const unsigned char *)v->owned;
    v->samples.layout = ISOCAST__LAYOUT_BRICKED;
    v->samples.sy = (size_t)nbx * ISOCAST__BRICK_SAMPLES;
    v->samples.sz = (size_t)(nbx * nby) * ISOCAST__BRICK_SAMPLES;
    *out = v;
    return ISOCAST_OK;
}

void isocast__volume_write_row(isocast_volume *v, uint32_t y, uint32_t z, const void *row)
{
    size_t elem = isocast_scalar_size(v->type);
    unsigned char *dst = (unsigned char *)v->owned;
    const unsigned char *src = (const unsigned char *)row;
    uint32_t x;
    /* Runs of 4 samples are contiguous inside a brick. */
    for (x = 0; x < v->dims[0]; x += 4) {
        uint32_t run = v->dims[0] - x < 4 ? v->dims[0] - x : 4;
        memcpy(dst + isocast__sample_offset(&v->samples, x, y, z) * elem, src + (size_t)x * elem,
               run * elem);
    }
}

void isocast__volume_finish(isocast_volume *v)
{
    const isocast__samples *s = &v->samples;
    double lo = INFINITY, hi = -INFINITY;
    uint64_t bad = 0;
    uint32_t x, y, z;
    for (z = 0; z < v->dims[2]; z++)
        for (y = 0; y < v->dims[1]; y++) {
            size_t row = isocast__sample_offset(s, 0, y, z);
            for (x = 0; x < v->dims[0]; x++) {
                size_t i = s->layout == ISOCAST__LAYOUT_LINEAR ? row + x
                                                               : isocast__sample_offset(s, x, y, z);
                double f = isocast__load(s, i);
                if (!isfinite(f)) { bad++; continue; }
                if (f < lo) lo = f;
                if (f > hi) hi = f;
            }
        }
    v->nonfinite = bad;
    if (lo <= hi) { v->vmin = lo; v->vmax = hi; }
    else { v->vmin = v->vmax = NAN; }
}

void isocast__volume_set_range(isocast_volume *v, double lo, double hi, uint64_t nonfinite)
{
    v->nonfinite = nonfinite;
    if (lo <= hi) { v->vmin = lo; v->vmax = hi; }
    else { v->vmin = v->vmax = NAN; }
}

isocast_status isocast_volume_create(isocast_volume **out, const isocast_volume_desc *desc)
{
    isocast_volume_desc d;
    isocast_status st;
    isocast_volume *v;
    uint64_t count;
    size_t bytes;
    double spacing[3], origin[3];
    int a;
    uint32_t y, z;

    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    st = isocast__read_versioned(&d, sizeof d, desc, ISOCAST__VOLUME_DESC_V1_SIZE, "volume desc");
    if (st != ISOCAST_OK) return st;
    for (a = 0; a < 4; a++)
        if (d.reserved[a])
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved[%d] must be zero", a);
    count = isocast__checked_count(d.dims, d.type, &st);
    if (!count) return st;
    bytes = (size_t)(count * isocast_scalar_size(d.type));
    if (!d.data)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->data is NULL");
    if (d.data_size < bytes)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                             "desc->data_size %zu < %zu bytes for %ux%ux%u samples", d.data_size,
                             bytes, d.dims[0], d.dims[1], d.dims[2]);
    spacing[0] = d.spacing.x ? d.spacing.x : 1.0;
    spacing[1] = d.spacing.y ? d.spacing.y : 1.0;
    spacing[2] = d.spacing.z ? d.spacing.z : 1.0;
    origin[0] = d.origin.x; origin[1] = d.origin.y; origin[2] = d.origin.z;
    if ((st = check_geometry(d.dims, spacing, origin)) != ISOCAST_OK) return st;

    if (d.release_fn) {
        /* Borrowed: read in place, in the caller's linear layout. */
        v = volume_new(d.dims, d.type, spacing, origin);
        if (!v) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "volume");
        v->borrowed = d.data;
        v->release_fn = d.release_fn;
        v->release_user_data = d.release_user_data;
        v->samples.base = (const unsigned char *)d.data;
        v->samples.layout = ISOCAST__LAYOUT_LINEAR;
        v->samples.sy = d.dims[0];
        v->samples.sz = (size_t)d.dims[0] * d.dims[1];
    } else {
        size_t row = (size_t)d.dims[0] * isocast_scalar_size(d.type);
        st = isocast__volume_alloc(&v, d.dims, d.type, spacing, origin);
        if (st != ISOCAST_OK) return st;
        for (z = 0; z < d.dims[2]; z++)
            for (y = 0; y < d.dims[1]; y++)
                isocast__volume_write_row(v, y, z, (const unsigned char *)d.data +
                                                       row * ((size_t)y + (size_t)d.dims[1] * z));
    }
    isocast__volume_finish(v);
    *out = v;
    return ISOCAST_OK;
}

isocast_volume *isocast_volume_retain(isocast_volume *v)
{
    if (v) isocast__ref_inc(&v->rc);
    return v;
}

void isocast_volume_release(isocast_volume *v)
{
    if (!v || !isocast__ref_dec(&v->rc)) return;
    if (v->release_fn) v->release_fn(v->release_user_data, v->borrowed);
    free(v->owned);
    free(v);
}

isocast_status isocast_volume_get_info(const isocast_volume *v, isocast_volume_info *out)
{
    isocast_volume_info info;
    if (!v) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "volume is NULL");
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    memcpy(info.dims, v->dims, sizeof info.dims);
    info.type = v->type;
    info.spacing.x = (float)v->spacing[0]; info.spacing.y = (float)v->spacing[1];
    info.spacing.z = (float)v->spacing[2];
    info.origin.x = (float)v->origin[0]; info.origin.y = (float)v->origin[1];
    info.origin.z = (float)v->origin[2];
    info.value_min = v->vmin;
    info.value_max = v->vmax;
    info.suggested_isovalue = v->suggested_iso;
    info.sample_bytes = v->owned ? v->owned_bytes
                                 : (uint64_t)v->dims[0] * v->dims[1] * v->dims[2] *
                                       isocast_scalar_size(v->type);
    info.borrowed = v->release_fn != NULL;
    info.nonfinite_count = v->nonfinite > UINT32_MAX ? UINT32_MAX : (uint32_t)v->nonfinite;
    info.flags = v->file_flags;
    info.format = v->file_format;
    return isocast__write_versioned(out, &info, sizeof info, offsetof(isocast_volume_info, value_min),
                                    "volume info");
}

isocast_status isocast_volume_get_value(const isocast_volume *v, uint32_t x, uint32_t y, uint32_t z,
                                        double *out)
{
    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = 0.0;
    if (!v) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "volume is NULL");
    if (x >= v->dims[0] || y >= v->dims[1] || z >= v->dims[2])
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "sample (%u,%u,%u) outside %ux%ux%u", x, y,
                             z, v->dims[0], v->dims[1], v->dims[2]);
    *out = isocast__load(&v->samples, isocast__sample_offset(&v->samples, x, y, z));
    return ISOCAST_OK;
}
