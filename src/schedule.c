/* schedule.c - the paper's Phase II work distribution (section 5, step 2):
 * small tiles along a space-filling curve (Z-order by default, Hilbert as an
 * option), weighted by their non-empty lists; the first W/2 of weight cut
 * into p equal contiguous groups, the next W/4 into p more, and so on, so the
 * groups shrink towards the end and the last ones balance the threads.      */
#include "render_internal.h"

#include <stdlib.h>
#include <string.h>

static uint64_t morton2(uint32_t x, uint32_t y)
{
    uint64_t m = 0;
    int b;
    for (b = 0; b < 32; b++)
        m |= (uint64_t)((x >> b) & 1u) << (2 * b) | (uint64_t)((y >> b) & 1u) << (2 * b + 1);
    return m;
}

/* Position of (x, y) along the Hilbert curve of side 2^order. */
static uint64_t hilbert2(uint32_t order, uint32_t x, uint32_t y)
{
    uint64_t d = 0;
    uint32_t s;
    for (s = 1u << (order - 1); s > 0; s >>= 1) {
        uint32_t rx = (x & s) > 0, ry = (y & s) > 0;
        d += (uint64_t)s * s * ((3u * rx) ^ ry);
        if (ry == 0) {
            if (rx == 1) { x = s - 1 - x; y = s - 1 - y; }
            { uint32_t t = x; x = y; y = t; }
        }
    }
    return d;
}

typedef struct { uint64_t key; uint32_t tile; } keyed;

static int cmp_keyed(const void *a, const void *b)
{
    const keyed *p = (const keyed *)a, *q = (const keyed *)b;
    return p->key < q->key ? -1 : p->key > q->key;
}

isocast_status isocast__schedule_tiles(isocast__schedule *s, uint32_t tiles_x, uint32_t tiles_y, uint32_t curve)
{
    uint32_t n = tiles_x * tiles_y, i, order = 1;
    keyed *k;
    if (s->order && s->tiles_x == tiles_x && s->tiles_y == tiles_y && s->curve == curve) return ISOCAST_OK;
    isocast__schedule_free(s);
    s->order = (uint32_t *)malloc((n ? n : 1) * sizeof *s->order);
    s->weight = (uint32_t *)calloc(n ? n : 1, sizeof *s->weight);
    s->group_end = (uint32_t *)malloc((n ? n : 1) * sizeof *s->group_end);
    k = (keyed *)malloc((n ? n : 1) * sizeof *k);
    if (!s->order || !s->weight || !s->group_end || !k) {
        free(k);
        isocast__schedule_free(s);
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "tile schedule");
    }
    while ((1u << order) < tiles_x || (1u << order) < tiles_y) order++;
    for (i = 0; i < n; i++) {
        uint32_t x = i % tiles_x, y = i / tiles_x;
        k[i].key = curve == 1 ? hilbert2(order, x, y) : morton2(x, y);
        k[i].tile = i;
    }
    qsort(k, n, sizeof *k, cmp_keyed);
    for (i = 0; i < n; i++) s->order[i] = k[i].tile;
    free(k);
    s->tiles_x = tiles_x;
    s->tiles_y = tiles_y;
    s->n = n;
    s->curve = curve;
    return ISOCAST_OK;
}

void isocast__schedule_weigh(isocast__schedule *s, const isocast__lists *l, uint32_t tile, uint64_t counts[3])
{
    uint32_t per = tile / l->packet ? tile / l->packet : 1, t;
    for (t = 0; t < s->n; t++) {
        uint32_t c0 = (t % s->tiles_x) * per, r0 = (t / s->tiles_x) * per, x, y, w = 0;
        for (y = r0; y < r0 + per && y < l->ph; y++)
            for (x = c0; x < c0 + per && x < l->pw; x++) {
                uint16_t n = l->count[(size_t)y * l->pw + x];
                w += n > 0;
                counts[n == 0 ? 0 : (n == l->k ? 2 : 1)]++;
            }
        s->weight[t] = w;
    }
}

isocast_status isocast__schedule_groups(isocast__schedule *s, uint32_t p)
{
    uint64_t left = 0;
    uint32_t pos = 0, i;
    if (p < 1) p = 1;
    for (i = 0; i < s->n; i++) left += s->weight[i];
    s->ngroups = 0;
    while (pos < s->n && left > 0) {
        /* this round: half of the weight left, cut into p groups; all of it once small */
        uint64_t round = left / 2 >= p ? left / 2 : left;
        uint64_t target = round / p ? round / p : 1;
        uint32_t g;
        for (g = 0; g < p && pos < s->n && left > 0; g++) {
            uint64_t w = 0;
            while (pos < s->n && w < target) w += s->weight[s->order[pos++]];
            left -= w < left ? w : left;
            s->group_end[s->ngroups++] = pos;
        }
    }
    if (pos < s->n) {
        /* the trailing tiles hold no lists and only clear their pixels */
        uint32_t step = (s->n - pos + p - 1) / p;
        while (pos < s->n) {
            pos = pos + step < s->n ? pos + step : s->n;
            s->group_end[s->ngroups++] = pos;
        }
    }
    return ISOCAST_OK;
}

void isocast__schedule_free(isocast__schedule *s)
{
    free(s->order);
    free(s->weight);
    free(s->group_end);
    memset(s, 0, sizeof *s);
}
