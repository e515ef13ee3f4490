/* png.c - PNG output through libpng: 8-bit RGBA and 16-bit grey.
 *
 * libpng reports errors by longjmp; the jump lands in write_png_file(), whose
 * locals are all set before setjmp and never changed afterwards, and the
 * writing itself happens in a separate function, so nothing the handler uses
 * can be clobbered.  A failed write may leave a partial file behind: the path
 * is the caller's (it may be a device or a link), so it is never removed.    */
#include "isocast_internal.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

typedef struct pngw_err {
    char msg[160];
} pngw_err;

static void on_png_error(png_structp png, png_const_charp msg)
{
    pngw_err *e = (pngw_err *)png_get_error_ptr(png);
    if (e) snprintf(e->msg, sizeof e->msg, "%s", msg ? msg : "unknown error");
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    ISOCAST_UNUSED(png);
    ISOCAST_UNUSED(msg);   /* warnings are not failures; stay quiet */
}

static int host_is_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

typedef struct pngw_job {
    uint32_t w, h;
    int bit_depth, color_type;
    const unsigned char *pixels;
    size_t row_bytes;
    int swap16;               /* 16-bit samples in little-endian host order */
} pngw_job;

static void emit(png_structp png, png_infop info, const pngw_job *job)
{
    uint32_t y;
    png_set_IHDR(png, info, job->w, job->h, job->bit_depth, job->color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (job->swap16) png_set_swap(png);     /* libpng copies each row before swapping */
    for (y = 0; y < job->h; y++)
        png_write_row(png, job->pixels + (size_t)y * job->row_bytes);
    png_write_end(png, NULL);
}

static isocast_status write_png_file(const char *path, const pngw_job *job)
{
    pngw_err err;
    png_structp png;
    png_infop info;
    FILE *fp;
    int closed;

    fp = fopen(path, "wb");
    if (!fp)
        return isocast__fail(ISOCAST_ERR_IO, "cannot open %s for writing: %s", path, strerror(errno));
    err.msg[0] = '\0';
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(png ? &png : NULL, NULL);
        fclose(fp);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "libpng write structures");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(fp);
        return isocast__fail(ISOCAST_ERR_IO, "writing %s: libpng: %s", path, err.msg);
    }
    png_init_io(png, fp);
    emit(png, info, job);
    png_destroy_write_struct(&png, &info);
    errno = 0;
    closed = ferror(fp) == 0;
    if (fclose(fp) != 0) closed = 0;
    if (!closed)
        return isocast__fail(ISOCAST_ERR_IO, "writing %s: %s", path,
                             errno ? strerror(errno) : "write error");
    return ISOCAST_OK;
}

static isocast_status check_args(const char *path, uint32_t w, uint32_t h, const void *pixels)
{
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if (!pixels) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "pixels are NULL");
    if (w == 0 || h == 0 || w > PNG_UINT_31_MAX || h > PNG_UINT_31_MAX)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "image size %ux%u is out of range", w, h);
    return ISOCAST_OK;
}

isocast_status isocast__png_write_rgba8(const char *path, uint32_t w, uint32_t h, const uint8_t *rgba)
{
    pngw_job job;
    isocast_status st = check_args(path, w, h, rgba);
    if (st != ISOCAST_OK) return st;
    job.w = w; job.h = h;
    job.bit_depth = 8;
    job.color_type = PNG_COLOR_TYPE_RGBA;
    job.pixels = rgba;
    job.row_bytes = (size_t)w * 4u;
    job.swap16 = 0;
    return write_png_file(path, &job);
}

isocast_status isocast__png_write_gray16(const char *path, uint32_t w, uint32_t h, const uint16_t *gray)
{
    pngw_job job;
    isocast_status st = check_args(path, w, h, gray);
    if (st != ISOCAST_OK) return st;
    job.w = w; job.h = h;
    job.bit_depth = 16;
    job.color_type = PNG_COLOR_TYPE_GRAY;
    job.pixels = (const unsigned char *)gray;
    job.row_bytes = (size_t)w * 2u;
    job.swap16 = host_is_little_endian();
    return write_png_file(path, &job);
}
