/* framebuffer.c - the output channels of a renderer: their storage, the
 * miss value of each, their read-out and the 16-bit depth image. */
#include "render_internal.h"

#include <stdlib.h>
#include <string.h>

size_t isocast_channel_pixel_size(isocast_channel channel)
{
    switch (channel) {
    case ISOCAST_CHANNEL_COLOR:  return 4;
    case ISOCAST_CHANNEL_DEPTH:  return sizeof(float);
    case ISOCAST_CHANNEL_NORMAL: return 3 * sizeof(float);
    case ISOCAST_CHANNEL_CELL:   return sizeof(uint32_t);
    case ISOCAST_CHANNEL_POSITION: return 3 * sizeof(float);
    case ISOCAST_CHANNEL_SURFACE_ID: return sizeof(int32_t);
    case ISOCAST_CHANNEL_HIT_MASK: return 1;
    case ISOCAST_CHANNEL_POSITION64: return 3 * sizeof(double);
    }
    return 0;
}

static isocast_status grow(void **p, size_t bytes, int want)
{
    void *q;
    if (!want) { free(*p); *p = NULL; return ISOCAST_OK; }
    q = realloc(*p, bytes ? bytes : 1);
    if (!q) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "framebuffer of %zu bytes", bytes);
    *p = q;
    return ISOCAST_OK;
}

isocast_status isocast__fb_resize(isocast__framebuffer *fb, uint32_t w, uint32_t h, int channels)
{
    size_t n = (size_t)w * h;
    isocast_status st;
    if (fb->width == w && fb->height == h && fb->channels == channels) return ISOCAST_OK;
    fb->channels = 0;
    if ((st = grow((void **)&fb->rgba, n * 4, channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR))) ||
        (st = grow((void **)&fb->depth, n * sizeof(float), channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH))) ||
        (st = grow((void **)&fb->normal, n * 3 * sizeof(float), channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL))) ||
        (st = grow((void **)&fb->cell, n * sizeof(uint32_t), channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL))) ||
        (st = grow((void **)&fb->position, n * 3 * sizeof(float), channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION))) ||
        (st = grow((void **)&fb->surface, n * sizeof(int32_t), channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_SURFACE_ID))) ||
        (st = grow((void **)&fb->mask, n, channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK))) ||
        (st = grow((void **)&fb->position64, n * 3 * sizeof(double),
                   channels & ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION64))))
        return st;
    fb->width = w;
    fb->height = h;
    fb->channels = channels;
    return ISOCAST_OK;
}

void isocast__fb_free(isocast__framebuffer *fb)
{
    free(fb->rgba);
    free(fb->depth);
    free(fb->normal);
    free(fb->cell);
    free(fb->position);
    free(fb->position64);
    free(fb->surface);
    free(fb->mask);
    memset(fb, 0, sizeof *fb);
}

void isocast__fb_clear_pixel(const isocast__framebuffer *fb, size_t i, const uint8_t background[4])
{
    if (fb->rgba) memcpy(fb->rgba + 4 * i, background, 4);
    if (fb->depth) fb->depth[i] = INFINITY;
    if (fb->normal) fb->normal[3 * i] = fb->normal[3 * i + 1] = fb->normal[3 * i + 2] = 0.0f;
    if (fb->cell) fb->cell[i] = UINT32_MAX;
    if (fb->position) fb->position[3 * i] = fb->position[3 * i + 1] = fb->position[3 * i + 2] = 0.0f;
    if (fb->position64) fb->position64[3 * i] = fb->position64[3 * i + 1] = fb->position64[3 * i + 2] = 0.0;
    if (fb->surface) fb->surface[i] = -1;
    if (fb->mask) fb->mask[i] = 0;
}

const void *isocast__fb_channel(const isocast__framebuffer *fb, isocast_channel channel)
{
    switch (channel) {
    case ISOCAST_CHANNEL_COLOR:      return fb->rgba;
    case ISOCAST_CHANNEL_DEPTH:      return fb->depth;
    case ISOCAST_CHANNEL_NORMAL:     return fb->normal;
    case ISOCAST_CHANNEL_CELL:       return fb->cell;
    case ISOCAST_CHANNEL_POSITION:   return fb->position;
    case ISOCAST_CHANNEL_SURFACE_ID: return fb->surface;
    case ISOCAST_CHANNEL_HIT_MASK:   return fb->mask;
    case ISOCAST_CHANNEL_POSITION64: return fb->position64;
    }
    return NULL;
}

isocast_status isocast__fb_write_depth_png(const isocast__framebuffer *fb, const char *path)
{
    size_t i, n = (size_t)fb->width * fb->height;
    float lo = INFINITY, hi = -INFINITY;
    uint16_t *gray = (uint16_t *)malloc(n * sizeof *gray + 1);
    isocast_status st;
    if (!gray) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "depth image");
    for (i = 0; i < n; i++) {
        float d = fb->depth[i];
        if (d == INFINITY) continue;
        if (d < lo) lo = d;
        if (d > hi) hi = d;
    }
    /* Near hits bright, far hits dark, no hit black. */
    for (i = 0; i < n; i++) {
        float d = fb->depth[i];
        if (d == INFINITY) { gray[i] = 0; continue; }
        gray[i] = hi > lo ? (uint16_t)(65535.0 - 65534.0 * (double)(d - lo) / (double)(hi - lo)) : 65535;
    }
    st = isocast__png_write_gray16(path, fb->width, fb->height, gray);
    free(gray);
    return st;
}
