/* io_raw.c - headerless sample files (isocast_volume_load_raw). */
#include "io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Size of the first published isocast_raw_desc (104 on LP64).  Frozen at
 * release: once a field is appended, replace sizeof by that literal so that
 * callers built against 0.1 keep working.                                  */
#define ISOCAST__RAW_DESC_V1_SIZE offsetof(isocast_raw_desc, reserved)  /* the first layout: reserved words are optional; frozen */

/* Bytes of samples a layout needs (dims already validated). */
static uint64_t layout_bytes(const isocast__sample_layout *lay)
{
    return (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] * isocast_scalar_size(lay->type);
}

/* ---- isocast_volume_load_raw -------------------------------------------------- */

/* Validates the desc and turns it into a layout, all before touching the file. */
static isocast_status raw_layout(const isocast_raw_desc *d, isocast__sample_layout *lay)
{
    const float sp[3] = {d->spacing.x, d->spacing.y, d->spacing.z};
    isocast_status st;
    int a;
    memset(lay, 0, sizeof *lay);
    for (a = 0; a < 4; a++)
        if (d->reserved[a])
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved[%d] must be zero", a);
    if (!d->path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->path is NULL");
    switch ((int)d->endian) {
    case ISOCAST_ENDIAN_NATIVE: lay->big_endian = isocast__host_big_endian(); break;
    case ISOCAST_ENDIAN_LITTLE: lay->big_endian = 0; break;
    case ISOCAST_ENDIAN_BIG:    lay->big_endian = 1; break;
    default:
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->endian = %d is not an isocast_endian",
                             (int)d->endian);
    }
    if (!isocast__checked_count(d->dims, d->type, &st)) return st;
    for (a = 0; a < 3; a++) {
        lay->dims[a] = d->dims[a];
        lay->spacing[a] = sp[a] == 0.0f ? 1.0 : (double)sp[a];
        if (!(lay->spacing[a] > 0.0) || !isfinite(lay->spacing[a]))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "desc->spacing[%d] = %g must be positive and finite", a, lay->spacing[a]);
    }
    lay->origin[0] = d->origin.x; lay->origin[1] = d->origin.y; lay->origin[2] = d->origin.z;
    lay->type = d->type;
    return ISOCAST_OK;
}

isocast_status isocast_volume_load_raw(isocast_volume **out, const isocast_raw_desc *desc)
{
    isocast_raw_desc d;
    isocast__sample_layout lay;
    isocast_status st;
    FILE *fp;

    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    st = isocast__read_versioned(&d, sizeof d, desc, ISOCAST__RAW_DESC_V1_SIZE, "raw desc");
    if (st != ISOCAST_OK) return st;
    if ((st = raw_layout(&d, &lay)) != ISOCAST_OK) return st;
    lay.format = ISOCAST_FORMAT_RAW;
    if ((st = isocast__open_regular(d.path, "", &fp)) != ISOCAST_OK) return st;
    st = isocast__seek_data(fp, d.path, d.header_offset, layout_bytes(&lay), "header_offset");
    if (st == ISOCAST_OK) st = isocast__read_samples(out, fp, d.path, &lay);
    fclose(fp);
    return st;
}
