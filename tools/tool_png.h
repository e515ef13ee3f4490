/* tool_png.h - 8-bit PNG files written through libpng, for the outputs the
 * library does not write itself (the hit mask, the viewer's screenshots). */
#ifndef ISOCAST_TOOL_PNG_H
#define ISOCAST_TOOL_PNG_H

#include <stdint.h>

/* channels 1 (grey), 3 (RGB) or 4 (RGBA); rows of width*channels bytes,
 * row 0 at the top.  Returns 0, or 1 after printing why. */
int tool_write_png(const char *path, uint32_t width, uint32_t height, int channels, const uint8_t *pixels);

#endif
