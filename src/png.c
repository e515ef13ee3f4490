/* png.c - PNG output through libpng: 8-bit RGBA and 16-bit grey.
 *
 * A file is never left half written: the image goes to a new temporary file
 * beside the target (same directory, so the rename cannot cross file
 * systems), which replaces the target only once every byte is written and
 * the file is closed; on any failure the temporary file is removed and an
 * existing target is untouched.  A symbolic link is followed (the file it
 * names is replaced, the link stays); a target that exists and is not a
 * regular file (a device such as /dev/stdout, a FIFO) is written directly,
 * as there is nothing to replace.  The new file gets the permissions the
 * old one had, or the umask's for a new one.
 *
 * libpng reports errors by longjmp; the jump lands in write_stream(), whose
 * locals are all set before setjmp and never changed afterwards, and the
 * writing itself happens in a separate function, so nothing the handler uses
 * can be clobbered.  Bytes go out through our own write function, so a
 * failed write reports errno's text (e.g. "No space left on device"), and
 * through our own allocator, so an allocation failure is OUT_OF_MEMORY.     */
#include "isocast_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct pngw_ctx {
    FILE    *fp;
    char     msg[160];          /* libpng's error message */
    int      write_errno;       /* set when a write failed */
    int      out_of_memory;     /* set when an allocation failed */
    long     allocs_left;       /* faults: allocations before one fails, < 0: no limit */
    long     bytes_left;        /* faults: bytes before a write fails, < 0: no limit */
} pngw_ctx;

static void on_png_error(png_structp png, png_const_charp msg)
{
    pngw_ctx *c = (pngw_ctx *)png_get_error_ptr(png);
    if (c) snprintf(c->msg, sizeof c->msg, "%s", msg ? msg : "unknown error");
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    ISOCAST_UNUSED(png);
    ISOCAST_UNUSED(msg);   /* warnings are not failures; stay quiet */
}

static png_voidp on_png_malloc(png_structp png, png_alloc_size_t n)
{
    pngw_ctx *c = (pngw_ctx *)png_get_mem_ptr(png);
    void *p = NULL;
    if (c->allocs_left != 0) {
        p = malloc(n ? n : 1);
        if (c->allocs_left > 0) c->allocs_left--;
    }
    if (!p) c->out_of_memory = 1;
    return p;
}

static void on_png_free(png_structp png, png_voidp p)
{
    ISOCAST_UNUSED(png);
    free(p);
}

static void on_png_write(png_structp png, png_bytep data, png_size_t n)
{
    pngw_ctx *c = (pngw_ctx *)png_get_io_ptr(png);
    size_t done;
    if (c->bytes_left >= 0 && (png_size_t)c->bytes_left < n) {
        (void)fwrite(data, 1, (size_t)c->bytes_left, c->fp);   /* a part, then the failure */
        c->bytes_left = 0;
        c->write_errno = ENOSPC;            /* an injected failure, as a full disk */
        png_error(png, "write failed");
    }
    errno = 0;
    done = fwrite(data, 1, n, c->fp);
    if (c->bytes_left > 0) c->bytes_left -= (long)done;
    if (done != n) {
        c->write_errno = errno ? errno : EIO;
        png_error(png, "write failed");
    }
}

static void on_png_flush(png_structp png)
{
    ISOCAST_UNUSED(png);   /* the stream is flushed once, at the end */
}

static int host_is_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static void emit(png_structp png, png_infop info, const isocast__png_image *img)
{
    const unsigned char *pixels = (const unsigned char *)img->pixels;
    size_t row_bytes = (size_t)img->w * (img->gray16 ? 2u : 4u);
    uint32_t y;
    png_set_IHDR(png, info, img->w, img->h, img->gray16 ? 16 : 8,
                 img->gray16 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    /* 16-bit samples are big-endian in a PNG; libpng copies each row before swapping */
    if (img->gray16 && host_is_little_endian()) png_set_swap(png);
    for (y = 0; y < img->h; y++) png_write_row(png, pixels + (size_t)y * row_bytes);
    png_write_end(png, NULL);
}

/* The status of a failed write: out of memory, a write error, or libpng's. */
static isocast_status stream_failure(const pngw_ctx *c, const char *name)
{
    if (c->out_of_memory)
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "writing %s: out of memory in libpng", name);
    if (c->write_errno)
        return isocast__fail(ISOCAST_ERR_IO, "writing %s: %s", name, strerror(c->write_errno));
    return isocast__fail(ISOCAST_ERR_IO, "writing %s: libpng: %s", name, c->msg);
}

static isocast_status write_stream(pngw_ctx *c, const char *name, const isocast__png_image *img)
{
    png_structp png;
    png_infop info;
    png = png_create_write_struct_2(PNG_LIBPNG_VER_STRING, c, on_png_error, on_png_warning, c, on_png_malloc,
                                    on_png_free);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(png ? &png : NULL, NULL);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "writing %s: libpng write structures", name);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return stream_failure(c, name);
    }
    png_set_write_fn(png, c, on_png_write, on_png_flush);
    emit(png, info, img);
    png_destroy_write_struct(&png, &info);
    errno = 0;
    if (fflush(c->fp) != 0 || ferror(c->fp))
        return isocast__fail(ISOCAST_ERR_IO, "writing %s: %s", name, strerror(errno ? errno : EIO));
    return ISOCAST_OK;
}

static void faults_init(pngw_ctx *c, FILE *fp, const isocast__png_faults *f)
{
    memset(c, 0, sizeof *c);
    c->fp = fp;
    c->allocs_left = f ? f->allocs_before_failure : -1;
    c->bytes_left = f ? f->bytes_before_failure : -1;
}

isocast_status isocast__png_write_stream(FILE *fp, const char *name, const isocast__png_image *img,
                                         const isocast__png_faults *faults)
{
    pngw_ctx c;
    faults_init(&c, fp, faults);
    return write_stream(&c, name, img);
}

/* A new file beside `target`: target.tmpXXXXXX, created exclusively with mode
 * `mode` masked by the umask (mkstemp would give 0600 whatever the umask).
 * Returns the descriptor, or -1 with errno. */
static int create_beside(const char *target, char *tmp, size_t tmp_size, mode_t mode)
{
    static unsigned counter;
    unsigned long seed = (unsigned long)getpid() * 2654435761ul ^ (unsigned long)time(NULL);
    int tries, fd = -1;
    for (tries = 0; tries < 100; tries++) {
        unsigned long k = seed + (unsigned long)__atomic_fetch_add(&counter, 1u, __ATOMIC_RELAXED) * 40503ul;
        if (snprintf(tmp, tmp_size, "%s.tmp%06lx", target, k & 0xfffffful) >= (int)tmp_size) {
            errno = ENAMETOOLONG;
            return -1;
        }
        fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, mode);
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    return -1;
}

static isocast_status write_file(const char *path, const isocast__png_image *img, const isocast__png_faults *faults)
{
    char target[PATH_MAX], tmp[PATH_MAX + 16];
    struct stat st;
    int existed = 0, fd;
    pngw_ctx c;
    isocast_status s;
    FILE *fp;

    if (snprintf(target, sizeof target, "%s", path) >= (int)sizeof target)
        return isocast__fail(ISOCAST_ERR_IO, "cannot write %s: %s", path, strerror(ENAMETOOLONG));
    if (stat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode)) {
            /* a device or a FIFO: nothing to replace, write to it */
            fp = fopen(path, "wb");
            if (!fp)
                return isocast__fail(ISOCAST_ERR_IO, "cannot open %s for writing: %s", path, strerror(errno));
            faults_init(&c, fp, faults);
            s = write_stream(&c, path, img);
            errno = 0;
            if (fclose(fp) != 0 && s == ISOCAST_OK)
                s = isocast__fail(ISOCAST_ERR_IO, "writing %s: %s", path, strerror(errno ? errno : EIO));
            return s;
        }
        existed = 1;
        if (!realpath(path, target))       /* a link: replace the file it names */
            return isocast__fail(ISOCAST_ERR_IO, "cannot write %s: %s", path, strerror(errno));
    }
    fd = create_beside(target, tmp, sizeof tmp, 0666);
    if (fd < 0)
        return isocast__fail(ISOCAST_ERR_IO, "cannot open %s for writing: %s", path, strerror(errno));
    if (existed) (void)fchmod(fd, st.st_mode & 07777);    /* the replaced file's permissions */
    fp = fdopen(fd, "wb");
    if (!fp) {
        int e = errno;
        close(fd);
        unlink(tmp);
        return isocast__fail(e == ENOMEM ? ISOCAST_ERR_OUT_OF_MEMORY : ISOCAST_ERR_IO, "writing %s: %s", path,
                             strerror(e));
    }
    faults_init(&c, fp, faults);
    s = write_stream(&c, path, img);
    errno = 0;
    if (fclose(fp) != 0 && s == ISOCAST_OK)
        s = isocast__fail(ISOCAST_ERR_IO, "writing %s: %s", path, strerror(errno ? errno : EIO));
    if (s == ISOCAST_OK && rename(tmp, target) != 0)
        s = isocast__fail(ISOCAST_ERR_IO, "cannot replace %s: %s", path, strerror(errno));
    if (s != ISOCAST_OK) unlink(tmp);
    return s;
}

static isocast_status check_args(const char *path, uint32_t w, uint32_t h, const void *pixels)
{
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if (!pixels) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "pixels are NULL");
    if (w == 0 || h == 0 || w > PNG_UINT_31_MAX || h > PNG_UINT_31_MAX)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "image size %ux%u is out of range", w, h);
    return ISOCAST_OK;
}

isocast_status isocast__png_write_file(const char *path, const isocast__png_image *img,
                                       const isocast__png_faults *faults)
{
    isocast_status st = check_args(path, img->w, img->h, img->pixels);
    if (st != ISOCAST_OK) return st;
    return write_file(path, img, faults);
}

isocast_status isocast__png_write_rgba8(const char *path, uint32_t w, uint32_t h, const uint8_t *rgba)
{
    isocast__png_image img;
    img.w = w; img.h = h;
    img.gray16 = 0;
    img.pixels = rgba;
    return isocast__png_write_file(path, &img, NULL);
}

isocast_status isocast__png_write_gray16(const char *path, uint32_t w, uint32_t h, const uint16_t *gray)
{
    isocast__png_image img;
    img.w = w; img.h = h;
    img.gray16 = 1;
    img.pixels = gray;
    return isocast__png_write_file(path, &img, NULL);
}
