/* tool_png.c - one function: 8-bit grey, RGB or RGBA PNG through libpng. */
#include "tool_png.h"
#include "tool_options.h"

#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <string.h>

/* libpng reports errors by longjmp; the cleanup lives in one place. */
static int write_rows(FILE *f, png_structp png, png_infop info, uint32_t width, uint32_t height, int channels,
                      const uint8_t *pixels)
{
    static const int color_types[5] = {0, PNG_COLOR_TYPE_GRAY, 0, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGBA};
    uint32_t y;
    if (setjmp(png_jmpbuf(png))) return 1;
    png_init_io(png, f);
    png_set_IHDR(png, info, width, height, 8, color_types[channels], PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++)
        png_write_row(png, (png_const_bytep)(pixels + (size_t)y * width * (size_t)channels));
    png_write_end(png, info);
    return 0;
}

int tool_write_png(const char *path, uint32_t width, uint32_t height, int channels, const uint8_t *pixels)
{
    png_structp png;
    png_infop info = NULL;
    FILE *f;
    int bad;
    if (channels != 1 && channels != 3 && channels != 4) return 1;
    f = fopen(path, "wb");
    if (!f) {
        fprintf(stderr, "%s: cannot write %s: %s\n", tool_program_name(), path, strerror(errno));
        return 1;
    }
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    if (png) info = png_create_info_struct(png);
    bad = !png || !info || write_rows(f, png, info, width, height, channels, pixels);
    png_destroy_write_struct(&png, &info);
    if (fclose(f) != 0) bad = 1;
    if (bad) fprintf(stderr, "%s: cannot write %s\n", tool_program_name(), path);
    return bad;
}
