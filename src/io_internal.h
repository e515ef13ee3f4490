/*
 * io_internal.h - private helpers shared by the file loaders (io_raw.c, io_nrrd.c).
 * Never installed.  One code path turns "a stream of file-order samples" into a
 * volume; the loaders only work out where the samples start and how they are
 * encoded.
 */
#ifndef ISOCAST_IO_INTERNAL_H
#define ISOCAST_IO_INTERNAL_H

#include "isocast_internal.h"

#include <stdio.h>

/* What the samples in a file look like and where they go. */
typedef struct isocast__sample_layout {
    uint32_t            dims[3];
    isocast_scalar_type type;
    int                 big_endian;     /* byte order of the samples in the file */
    double              spacing[3];     /* positive and finite */
    double              origin[3];
} isocast__sample_layout;

/* 1 on a big-endian host.  Detected at run time: no build-system guess. */
int isocast__host_big_endian(void);

/* Size of the file behind fp in bytes (fp's position is restored). */
isocast_status isocast__file_size(FILE *fp, const char *name, uint64_t *size);

/* Reads dims[0]*dims[1]*dims[2] samples, x fastest, from fp (positioned at the
 * first sample; it stays owned by the caller) into a new volume.  A short file
 * is ISOCAST_ERR_FORMAT, a read error ISOCAST_ERR_IO.  name is for messages. */
isocast_status isocast__read_samples(isocast_volume **out, FILE *fp, const char *name,
                                     const isocast__sample_layout *lay);

/* The same from a gzip stream that starts at fp's position: skip_bytes of the
 * decompressed data are dropped first (NRRD's byte skip for compressed data).
 * Truncated or corrupt gzip data is ISOCAST_ERR_FORMAT.  fp stays owned by the
 * caller (the gzip reader works on a duplicate of its descriptor).          */
isocast_status isocast__read_samples_gzip(isocast_volume **out, FILE *fp, const char *name,
                                          uint64_t skip_bytes, const isocast__sample_layout *lay);

#endif /* ISOCAST_IO_INTERNAL_H */
