/* io_raw.c - headerless sample files, and the one "stream of file-order
 * samples -> volume" reader that every loader (raw, NRRD raw, NRRD gzip) uses. */
#include "io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>
#include <zlib.h>

/* Size of the first published isocast_raw_desc (104 on LP64).  Frozen at
 * release: once a field is appended, replace sizeof by that literal so that
 * callers built against 0.1 keep working.                                  */
#define ISOCAST__RAW_DESC_V1_SIZE offsetof(isocast_raw_desc, reserved)  /* the first layout: reserved words are optional; frozen */

/* Samples are read in chunks of whole rows of about this many bytes.  Not a
 * z-slice: one slice can be 65535^2 doubles (32 GiB), a row is <= 512 KiB.  */
#define ISOCAST__READ_CHUNK (1u << 20)

/* ---- the shared reader ------------------------------------------------------ */

/* Fills buf with exactly n bytes, or fails with the message set. */
typedef isocast_status (*read_fn)(void *ctx, void *buf, size_t n);

int isocast__host_big_endian(void)
{
    union { uint16_t u; unsigned char c[2]; } probe;
    probe.u = 1;
    return probe.c[0] == 0;
}

static void swap_bytes(unsigned char *p, size_t count, size_t elem)
{
    size_t i, j;
    for (i = 0; i < count; i++, p += elem)
        for (j = 0; j < elem / 2; j++) {
            unsigned char t = p[j];
            p[j] = p[elem - 1 - j];
            p[elem - 1 - j] = t;
        }
}

/* Reads the samples chunk by chunk and scatters each row into the bricks,
 * so the whole file never has to sit in memory next to the volume. */
static isocast_status read_volume(isocast_volume **out, const isocast__sample_layout *lay,
                                  read_fn rd, void *ctx)
{
    size_t elem = isocast_scalar_size(lay->type);
    int swap = elem > 1 && lay->big_endian != isocast__host_big_endian();
    uint64_t rows, r, i, n, chunk_rows;
    size_t row_bytes;
    unsigned char *buf;
    isocast_volume *v;
    isocast_status st;

    *out = NULL;
    if (!isocast__checked_count(lay->dims, lay->type, &st)) return st;
    row_bytes = (size_t)lay->dims[0] * elem;
    rows = (uint64_t)lay->dims[1] * lay->dims[2];
    chunk_rows = ISOCAST__READ_CHUNK / row_bytes;   /* >= 2: a row is <= 512 KiB */
    if (chunk_rows > rows) chunk_rows = rows;
    st = isocast__volume_alloc(&v, lay->dims, lay->type, lay->spacing, lay->origin);
    if (st != ISOCAST_OK) return st;
    buf = (unsigned char *)malloc((size_t)chunk_rows * row_bytes);
    if (!buf) {
        isocast_volume_release(v);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%zu-byte read buffer",
                             (size_t)chunk_rows * row_bytes);
    }
    for (r = 0; r < rows; r += n) {
        n = rows - r < chunk_rows ? rows - r : chunk_rows;
        st = rd(ctx, buf, (size_t)n * row_bytes);
        if (st != ISOCAST_OK) break;
        if (swap) swap_bytes(buf, (size_t)n * lay->dims[0], elem);
        for (i = 0; i < n; i++)
            isocast__volume_write_row(v, (uint32_t)((r + i) % lay->dims[1]),
                                      (uint32_t)((r + i) / lay->dims[1]), buf + (size_t)i * row_bytes);
    }
    free(buf);
    if (st != ISOCAST_OK) {
        isocast_volume_release(v);
        return st;
    }
    isocast__volume_finish(v);
    *out = v;
    return ISOCAST_OK;
}

/* Bytes of samples a layout needs (dims already validated). */
static uint64_t layout_bytes(const isocast__sample_layout *lay)
{
    return (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] * isocast_scalar_size(lay->type);
}

/* ---- stdio source ----------------------------------------------------------- */

typedef struct stdio_src {
    FILE       *fp;
    const char *name;
    uint64_t    done, total;   /* sample bytes read so far / expected */
} stdio_src;

static isocast_status stdio_read(void *ctx, void *buf, size_t n)
{
    stdio_src *s = (stdio_src *)ctx;
    size_t got = fread(buf, 1, n, s->fp);
    s->done += got;
    if (got == n) return ISOCAST_OK;
    if (ferror(s->fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error after %llu bytes of samples: %s", s->name,
                             (unsigned long long)s->done, strerror(errno));
    /* Sizes were checked up front, so this means the file shrank meanwhile. */
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the samples end after %llu of %llu bytes", s->name,
                         (unsigned long long)s->done, (unsigned long long)s->total);
}

isocast_status isocast__read_samples(isocast_volume **out, FILE *fp, const char *name,
                                     const isocast__sample_layout *lay)
{
    stdio_src s;
    isocast_status st;
    *out = NULL;
    if (!isocast__checked_count(lay->dims, lay->type, &st)) return st;
    s.fp = fp;
    s.name = name;
    s.done = 0;
    s.total = layout_bytes(lay);
    return read_volume(out, lay, stdio_read, &s);
}

isocast_status isocast__file_size(FILE *fp, const char *name, uint64_t *size)
{
    off_t here = ftello(fp), end = -1;
    if (here < 0 || fseeko(fp, 0, SEEK_END) != 0 || (end = ftello(fp)) < 0 ||
        fseeko(fp, here, SEEK_SET) != 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot determine the file size: %s", name,
                             strerror(errno));
    *size = (uint64_t)end;
    return ISOCAST_OK;
}

/* ---- gzip source ------------------------------------------------------------ */

typedef struct gz_src {
    gzFile      gz;
    const char *name;
    uint64_t    done, total;   /* decompressed bytes consumed / expected (skip + samples) */
} gz_src;

/* Turns a failed or short gzread into a status: zlib reports truncation as
 * Z_BUF_ERROR and a bad CRC or stream as Z_DATA_ERROR, both FORMAT. */
static isocast_status gz_failure(const gz_src *s)
{
    int err = Z_OK;
    const char *msg = gzerror(s->gz, &err);
    unsigned long long done = (unsigned long long)s->done, total = (unsigned long long)s->total;
    switch (err) {
    case Z_OK:
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: gzip data ends after %llu of %llu bytes",
                             s->name, done, total);
    case Z_ERRNO:
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error in gzip data: %s", s->name,
                             strerror(errno));
    case Z_MEM_ERROR:
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%s: zlib: %s", s->name, msg);
    default:
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: bad gzip data after %llu of %llu bytes: %s",
                             s->name, done, total, msg);
    }
}

static isocast_status gz_read(void *ctx, void *buf, size_t n)
{
    gz_src *s = (gz_src *)ctx;
    unsigned char *p = (unsigned char *)buf;
    while (n) {
        /* gzread takes an unsigned length; chunks are far below its limit. */
        unsigned part = n > (1u << 30) ? (1u << 30) : (unsigned)n;
        int got = gzread(s->gz, p, part);
        if (got <= 0) return gz_failure(s);
        s->done += (unsigned)got;
        p += got;
        n -= (size_t)got;
    }
    return ISOCAST_OK;
}

static isocast_status gz_skip(gz_src *s, uint64_t skip)
{
    unsigned char scratch[4096];
    isocast_status st = ISOCAST_OK;
    while (skip && st == ISOCAST_OK) {
        size_t part = skip < sizeof scratch ? (size_t)skip : sizeof scratch;
        st = gz_read(s, scratch, part);
        skip -= part;
    }
    return st;
}

/* Opens a gzip reader at fp's logical position.  A duplicate descriptor lets
 * gzclose close its own fd while the caller keeps (and closes) fp. */
static isocast_status gz_open(gz_src *s, FILE *fp, const char *name)
{
    off_t pos = ftello(fp);
    int fd;
    if (pos < 0 || (fd = dup(fileno(fp))) < 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: %s", name, strerror(errno));
    /* stdio may have read ahead of pos; the duplicate shares the offset, so set it. */
    if (lseek(fd, pos, SEEK_SET) != pos) {
        int e = errno;
        close(fd);
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot seek to the gzip data: %s", name, strerror(e));
    }
    s->gz = gzdopen(fd, "rb");
    if (!s->gz) {
        close(fd);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "%s: cannot start a gzip reader", name);
    }
    gzbuffer(s->gz, 1u << 17);
    /* zlib passes data without a gzip header through unchanged; a file that
     * says gzip but is not must not load as if it were raw. */
    if (gzdirect(s->gz)) {
        gzclose(s->gz);
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the data is not gzip-compressed", name);
    }
    return ISOCAST_OK;
}

/* Asks for one byte past the samples so that zlib reaches the trailer when the
 * samples fill the stream: a bad CRC fails the read, and a stream cut short
 * leaves Z_BUF_ERROR even when the read itself returned data or 0.  Extra data
 * after the samples is fine. */
static int gz_ends_well(const gz_src *s)
{
    unsigned char probe;
    int err = Z_OK;
    if (gzread(s->gz, &probe, 1) < 0) return 0;
    gzerror(s->gz, &err);
    return err != Z_BUF_ERROR;
}

isocast_status isocast__read_samples_gzip(isocast_volume **out, FILE *fp, const char *name,
                                          uint64_t skip_bytes, const isocast__sample_layout *lay)
{
    gz_src s;
    isocast_status st;
    *out = NULL;
    if (!isocast__checked_count(lay->dims, lay->type, &st)) return st;
    if ((st = gz_open(&s, fp, name)) != ISOCAST_OK) return st;
    s.name = name;
    s.done = 0;
    s.total = skip_bytes + layout_bytes(lay);
    st = gz_skip(&s, skip_bytes);
    if (st == ISOCAST_OK) st = read_volume(out, lay, gz_read, &s);
    if (st == ISOCAST_OK && !gz_ends_well(&s)) {
        st = gz_failure(&s);
        isocast_volume_release(*out);
        *out = NULL;
    }
    gzclose(s.gz);
    return st;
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

/* Checks that the file holds header_offset + the samples, then seeks there. */
static isocast_status raw_seek(FILE *fp, const char *path, uint64_t offset, uint64_t bytes)
{
    uint64_t size, need;
    isocast_status st = isocast__file_size(fp, path, &size);
    if (st != ISOCAST_OK) return st;
    need = offset > UINT64_MAX - bytes ? UINT64_MAX : offset + bytes;
    if (size < need)
        return isocast__fail(ISOCAST_ERR_FORMAT,
                             "%s is %llu bytes, needs %llu (header_offset %llu + %llu bytes of samples)",
                             path, (unsigned long long)size, (unsigned long long)need,
                             (unsigned long long)offset, (unsigned long long)bytes);
    if (fseeko(fp, (off_t)offset, SEEK_SET) != 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot seek to %llu: %s", path,
                             (unsigned long long)offset, strerror(errno));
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
    fp = fopen(d.path, "rb");
    if (!fp) return isocast__fail(ISOCAST_ERR_IO, "cannot open %s: %s", d.path, strerror(errno));
    st = raw_seek(fp, d.path, d.header_offset, layout_bytes(&lay));
    if (st == ISOCAST_OK) st = isocast__read_samples(out, fp, d.path, &lay);
    fclose(fp);
    return st;
}
