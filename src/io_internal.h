/*
 * io_internal.h - private helpers shared by the file loaders (io_*.c).
 * Never installed.  One code path turns "a stream of file-order samples" into a
 * volume (io_read.c); the format loaders only work out where the samples start,
 * how they are encoded and where they sit in the world.
 */
#ifndef ISOCAST_IO_INTERNAL_H
#define ISOCAST_IO_INTERNAL_H

#include "isocast_internal.h"

#include <stdio.h>

/* Sample types a file may hold: the five isocast_scalar_type values (held as
 * they are) and three that are converted while reading. */
enum {
    ISOCAST__FILE_I8  = 16,    /* read as I16 (exact) */
    ISOCAST__FILE_I32 = 17,    /* read as F64 (exact) */
    ISOCAST__FILE_U32 = 18     /* read as F64 (exact) */
};

/* Bytes per sample of a file type; 0 if unknown. */
size_t isocast__file_type_size(int file_type);

/* What the samples in a file look like and where they go. */
typedef struct isocast__sample_layout {
    uint32_t            dims[3];
    isocast_scalar_type type;          /* the volume's type */
    int                 file_type;     /* the file's; 0: the same as type */
    int                 big_endian;    /* byte order of the samples in the file */
    int                 flip[3];       /* reverse the samples along this axis */
    int                 scaled;        /* store v * slope + inter */
    double              slope, inter;
    double              spacing[3];    /* positive and finite */
    double              origin[3];
    uint32_t            flags;         /* isocast_volume_flag bits for the volume */
    isocast_file_format format;
} isocast__sample_layout;

/* Sets lay->file_type and the volume type that holds it (and the TYPE_CONVERTED
 * / VALUES_SCALED flags): scaled values are F64 for I32, U32 and F64 files, F32
 * otherwise. */
void isocast__layout_types(isocast__sample_layout *lay, int file_type, int scaled, double slope,
                           double inter);

/* Geometry from axis vectors: column a of m (m[row][a]) is axis a's step in
 * world coordinates, org the world position of the file's first sample (all
 * finite, columns non-zero).  Axis-aligned grids (off-diagonal terms below
 * 1e-4 of their column's length) keep their world coordinates exactly: an axis
 * along -world is flipped.  Others keep file order with the column lengths as
 * spacing (ORIENTATION_DROPPED).  Needs lay->dims. */
void isocast__layout_orient(isocast__sample_layout *lay, double m[3][3], const double org[3]);

/* 1 on a big-endian host.  Detected at run time: no build-system guess. */
int isocast__host_big_endian(void);

/* ---- files (io_common.c) ---------------------------------------------------- */

/* Options every loader takes (from isocast_load_desc). */
typedef struct isocast__load_opts {
    uint32_t flags;                    /* isocast_load_flag bits */
} isocast__load_opts;

/* Opens path for reading, refusing anything but a regular file (checked with
 * fstat on the opened descriptor; a FIFO is opened without blocking).  what
 * names the file in messages ("", "the data file ", ...). */
isocast_status isocast__open_regular(const char *path, const char *what, FILE **out);

/* Opens the data file `name` that the header at hdr_path names: relative to
 * the header's directory unless absolute.  With ISOCAST_LOAD_CONFINE_DATA_FILES
 * the name must be relative without "..", and its resolved path must lie in
 * the header's resolved directory.  *full gets the malloc'd path opened. */
isocast_status isocast__open_data_file(const char *hdr_path, const char *name,
                                       const isocast__load_opts *opts, FILE **fp, char **full);

/* Size of the file behind fp in bytes (fp's position is restored). */
isocast_status isocast__file_size(FILE *fp, const char *name, uint64_t *size);

/* Checks that the file holds `bytes` from `offset` on, then seeks there.
 * what: "the header", "vox_offset", ... for the message. */
isocast_status isocast__seek_data(FILE *fp, const char *name, uint64_t offset, uint64_t bytes,
                                  const char *what);

/* Checks sizes read from a file against the volume limits: FORMAT, naming
 * the file (a bad file is not a bad argument). */
isocast_status isocast__file_dims(const char *name, const uint64_t sizes[3],
                                  isocast_scalar_type type, uint32_t dims[3]);

/* Bytes from a file, made safe for a message: printable ASCII as it is (a
 * backslash doubled), every other byte as \xNN.  Escapes the n bytes at s
 * (NULs included) into buf of `size` bytes; "..." marks a cut.  Returns buf. */
const char *isocast__esc(char *buf, size_t size, const char *s, size_t n);
/* A text field of a header, escaped into a 64-character buffer. */
#define ISOCAST__ESC_FIELD 64
/* A path, escaped into a 160-character buffer. */
#define ISOCAST__ESC_PATH 160

/* ---- the shared reader (io_read.c) -------------------------------------------- */

/* Fills buf with exactly n bytes, or fails with the message set. */
typedef isocast_status (*isocast__read_fn)(void *ctx, void *buf, size_t n);

/* Reads dims[0]*dims[1]*dims[2] samples, x fastest, through rd into a new
 * volume, converting, scaling and flipping as the layout says. */
isocast_status isocast__read_volume(isocast_volume **out, const isocast__sample_layout *lay,
                                    isocast__read_fn rd, void *ctx);

/* Reads the samples from fp (positioned at the first sample; it stays owned by
 * the caller).  A short file is ISOCAST_ERR_FORMAT, a read error ISOCAST_ERR_IO.
 * name is for messages. */
isocast_status isocast__read_samples(isocast_volume **out, FILE *fp, const char *name,
                                     const isocast__sample_layout *lay);

/* A zlib or gzip stream from fp's position on (fp stays the caller's).
 * Concatenated gzip members are read as one stream.  Errors: truncated or
 * corrupt data FORMAT, a read error IO, zlib out of memory OUT_OF_MEMORY. */
typedef struct isocast__zsrc isocast__zsrc;
enum { ISOCAST__Z_GZIP = 0, ISOCAST__Z_ZLIB_OR_GZIP = 1 };
isocast_status isocast__zsrc_open(isocast__zsrc **out, FILE *fp, const char *name, int kind);
/* Exactly n decompressed bytes (an isocast__read_fn). */
isocast_status isocast__zsrc_read(void *zsrc, void *buf, size_t n);
isocast_status isocast__zsrc_skip(isocast__zsrc *s, uint64_t n);
/* Up to n bytes; *got may be less at the end of the data (no error then). */
isocast_status isocast__zsrc_peek(isocast__zsrc *s, void *buf, size_t n, size_t *got);
/* Decompresses to the end of the current member so that its check value is
 * verified (extra data after the samples is fine). */
isocast_status isocast__zsrc_finish(isocast__zsrc *s);
/* For messages: decompressed bytes expected in all (0: unknown). */
void isocast__zsrc_expect(isocast__zsrc *s, uint64_t total);
void isocast__zsrc_close(isocast__zsrc *s);

/* The samples from a compressed stream starting at fp's position:
 * skip_bytes decompressed bytes are dropped first, and the stream's check
 * value is verified after the samples. */
isocast_status isocast__read_samples_z(isocast_volume **out, FILE *fp, const char *name, int kind,
                                       uint64_t skip_bytes, const isocast__sample_layout *lay);

/* Test hook (white-box tests only): when set, zlib allocates through it. */
extern void *(*isocast__zalloc_hook)(void *opaque, unsigned items, unsigned size);

/* ---- the format loaders, on an opened header (io_nrrd.c, ...) ------------------- */
isocast_status isocast__load_nrrd(isocast_volume **out, FILE *fp, const char *path,
                                  const isocast__load_opts *opts);
isocast_status isocast__load_nifti(isocast_volume **out, FILE *fp, const char *path,
                                   const isocast__load_opts *opts);
isocast_status isocast__load_metaimage(isocast_volume **out, FILE *fp, const char *path,
                                       const isocast__load_opts *opts);

#endif /* ISOCAST_IO_INTERNAL_H */
