/* lists.c - Phase I of the hybrid method (Wang & JaJa, section 3 and 4):
 * walk the BONO tree front to back, project the boxes of candidate nodes,
 * and append each candidate block to the lists of the packets under its
 * projection, at most k per packet.
 *
 * Decisions the paper leaves open:
 *  - The projection is the bounding rectangle of the box's 8 projected
 *    corners, widened by 1e-3 pixel, over pixel centres: a ray through a
 *    pixel centre that passes through the box always lies inside it.  A box
 *    that reaches behind the eye plane covers the whole screen; a box entirely
 *    behind it is culled (rays start at the eye: t >= 0).
 *  - Front to back is the octant order relative to the eye (perspective) or
 *    the view direction (orthographic): XOR with the near child.  Every ray
 *    from the eye meets the children it crosses in this order.
 *  - A full list that yields no hit resumes the standard traversal at the
 *    exit of the last listed block its ray crossed (cast.c), which continues
 *    exactly after that block in the front-to-back order.
 *  - Adaptive block size: when a block edge spans more than a threshold of
 *    pixels (close views), the block's half-size octree children are listed
 *    instead of the block (see isocast__block_pixels and the renderer).  The
 *    other way, a BONO node (not the root) whose projection fits in 2x2
 *    packets is listed as one entry instead of its blocks: in far views of
 *    big volumes, where blocks are smaller than a pixel, listing blocks made
 *    Phase I's work grow with the volume and let k entries reach only a
 *    short way along the rays.  Phase II traverses a listed node with the
 *    standard traversal over its slab interval, which is the interval the
 *    standard traversal gives it, so the hits stay the same.               */
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

isocast_status isocast__lists_reserve(isocast__lists *l, uint32_t width, uint32_t height, uint32_t packet,
                                      uint32_t k)
{
    size_t packets, slots;
    l->packet = packet;
    l->pw = (width + packet - 1) / packet;
    l->ph = (height + packet - 1) / packet;
    l->k = k;
    packets = (size_t)l->pw * l->ph;
    slots = packets * k;
    if (packets > l->packets_capacity) {
        uint16_t *c = (uint16_t *)realloc(l->count, packets * sizeof *c);
        if (!c) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "packet lists");
        l->count = c;
        l->packets_capacity = packets;
    }
    if (slots > l->capacity) {
        isocast__entry *e = (isocast__entry *)realloc(l->entries, slots * sizeof *e);
        if (!e) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "packet lists of %zu entries", slots);
        l->entries = e;
        l->capacity = slots;
    }
    return ISOCAST_OK;
}

void isocast__lists_free(isocast__lists *l)
{
    free(l->count);
    free(l->entries);
    memset(l, 0, sizeof *l);
}

void isocast__phase1_setup(isocast__phase1 *p, const isocast_index *x, const isocast__camera *cam,
                           const isocast__trace_ctx *isos, isocast__lists *lists, int half_blocks,
                           int small_nodes)
{
    const isocast_volume *v = x->volume;
    double rel[3];
    int a;
    memset(p, 0, sizeof *p);
    p->index = x;
    p->cam = cam;
    p->isos = &isos->isos;
    p->lists = lists;
    p->half_blocks = half_blocks;
    p->small_nodes = small_nodes;
    /* world = origin + idx * spacing, so each image coordinate is affine in idx */
    for (a = 0; a < 3; a++) {
        rel[a] = v->origin[a] - cam->eye[a];
        p->F[a] = cam->fwd[a] * v->spacing[a];
        p->R[a] = cam->right[a] * v->spacing[a];
        p->U[a] = cam->up[a] * v->spacing[a];
        p->eye_idx[a] = (cam->eye[a] - v->origin[a]) / v->spacing[a];
    }
    p->f0 = rel[0] * cam->fwd[0] + rel[1] * cam->fwd[1] + rel[2] * cam->fwd[2];
    p->r0 = rel[0] * cam->right[0] + rel[1] * cam->right[1] + rel[2] * cam->right[2];
    p->u0 = rel[0] * cam->up[0] + rel[1] * cam->up[1] + rel[2] * cam->up[2];
}

double isocast__block_pixels(const isocast_index *x, const isocast__camera *cam)
{
    const isocast_volume *v = x->volume;
    double c[3], z = 0.0, sp = v->spacing[0];
    int a;
    for (a = 0; a < 3; a++) {
        c[a] = v->origin[a] + 0.5 * (double)(v->dims[a] - 1) * v->spacing[a] - cam->eye[a];
        z += c[a] * cam->fwd[a];
        if (v->spacing[a] < sp) sp = v->spacing[a];
    }
    if (cam->projection == ISOCAST_PROJECTION_ORTHOGRAPHIC)
        return (double)x->block * sp / (2.0 * cam->half_h) * cam->height;
    if (z <= 1e-9) return 1e9;                     /* inside or behind: close */
    return (double)x->block * sp / (2.0 * cam->half_h * z) * cam->height;
}

typedef struct { int32_t x0, y0, x1, y1; } rect;

/* Packet rectangle covering the projection of the cell box [lo, hi]; 0 if
 * nothing of it can be seen in this thread's rows. */
static int project(const isocast__phase1 *p, const uint32_t lo[3], const uint32_t hi[3], rect *out)
{
    const isocast__camera *cam = p->cam;
    double fl[3], fh[3], rl[3], rh[3], ul[3], uh[3];
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY, zmax = -INFINITY;
    int behind = 0, i, a;
    const double eps = 1e-3;
    for (a = 0; a < 3; a++) {
        fl[a] = p->F[a] * lo[a]; fh[a] = p->F[a] * hi[a];
        rl[a] = p->R[a] * lo[a]; rh[a] = p->R[a] * hi[a];
        ul[a] = p->U[a] * lo[a]; uh[a] = p->U[a] * hi[a];
    }
    for (i = 0; i < 8; i++) {
        int bx = i & 1, by = (i >> 1) & 1, bz = (i >> 2) & 1;
        double z = p->f0 + (bx ? fh[0] : fl[0]) + (by ? fh[1] : fl[1]) + (bz ? fh[2] : fl[2]);
        double x = p->r0 + (bx ? rh[0] : rl[0]) + (by ? rh[1] : rl[1]) + (bz ? rh[2] : rl[2]);
        double y = p->u0 + (bx ? uh[0] : ul[0]) + (by ? uh[1] : ul[1]) + (bz ? uh[2] : ul[2]);
        if (z > zmax) zmax = z;
        if (cam->projection == ISOCAST_PROJECTION_PERSPECTIVE) {
            if (z <= 1e-12 * (fabs(x) + fabs(y) + 1.0)) { behind = 1; continue; }
            x /= z;
            y /= z;
        }
        if (x < xmin) xmin = x;
        if (x > xmax) xmax = x;
        if (y < ymin) ymin = y;
        if (y > ymax) ymax = y;
    }
    if (zmax < 0.0) return 0;                       /* entirely behind the eye */
    if (behind) {
        out->x0 = 0; out->x1 = (int32_t)p->lists->pw - 1;
        out->y0 = (int32_t)p->row0; out->y1 = (int32_t)p->row1 - 1;
        return out->y1 >= out->y0;
    }
    {
        /* pixel centre px sees sx = (2(px + 0.5)/W - 1) half_w: invert for the range */
        double W = cam->width, H = cam->height, P = p->lists->packet;
        double px0 = (xmin / cam->half_w + 1.0) * 0.5 * W - 0.5 - eps;
        double px1 = (xmax / cam->half_w + 1.0) * 0.5 * W - 0.5 + eps;
        double py0 = (1.0 - ymax / cam->half_h) * 0.5 * H - 0.5 - eps;
        double py1 = (1.0 - ymin / cam->half_h) * 0.5 * H - 0.5 + eps;
        double c0, c1, r0, r1;
        px0 = ceil(px0); px1 = floor(px1); py0 = ceil(py0); py1 = floor(py1);
        if (px1 < 0.0 || py1 < 0.0 || px0 > W - 1.0 || py0 > H - 1.0 || px1 < px0 || py1 < py0) return 0;
        if (px0 < 0.0) px0 = 0.0;
        if (py0 < 0.0) py0 = 0.0;
        if (px1 > W - 1.0) px1 = W - 1.0;
        if (py1 > H - 1.0) py1 = H - 1.0;
        c0 = floor(px0 / P); c1 = floor(px1 / P); r0 = floor(py0 / P); r1 = floor(py1 / P);
        if (r0 < (double)p->row0) r0 = (double)p->row0;
        if (r1 > (double)p->row1 - 1.0) r1 = (double)p->row1 - 1.0;
        if (r1 < r0) return 0;
        out->x0 = (int32_t)c0; out->x1 = (int32_t)c1; out->y0 = (int32_t)r0; out->y1 = (int32_t)r1;
    }
    return 1;
}

static int any_open(const isocast__lists *l, const rect *r)
{
    int32_t x, y;
    for (y = r->y0; y <= r->y1; y++) {
        const uint16_t *c = l->count + (size_t)y * l->pw;
        for (x = r->x0; x <= r->x1; x++)
            if (c[x] < l->k) return 1;
    }
    return 0;
}

static void append(isocast__lists *l, const rect *r, isocast__entry entry)
{
    int32_t x, y;
    for (y = r->y0; y <= r->y1; y++)
        for (x = r->x0; x <= r->x1; x++) {
            size_t pk = (size_t)y * l->pw + (size_t)x;
            uint16_t n = l->count[pk];
            if (n >= l->k) continue;
            l->entries[pk * l->k + n] = entry;
            l->count[pk] = (uint16_t)(n + 1);
        }
}

/* The octant of the child nearest to the viewer, for split planes plane[a]. */
static int near_octant(const isocast__phase1 *p, const int has[3], const double plane[3])
{
    int oct = 0, a;
    for (a = 0; a < 3; a++) {
        if (!has[a]) continue;
        if (p->cam->projection == ISOCAST_PROJECTION_PERSPECTIVE) {
            if (p->eye_idx[a] >= plane[a]) oct |= 1 << a;
        } else if (p->F[a] < 0.0) {
            oct |= 1 << a;
        }
    }
    return oct;
}

static void visit_block(isocast__phase1 *p, uint64_t id, const uint32_t b[3])
{
    const isocast_index *x = p->index;
    uint32_t lo[3], hi[3];
    rect r;
    p->blocks_projected++;
    isocast__entry_box(x, b, -1, lo, hi);
    if (!project(p, lo, hi, &r)) return;
    if (!p->half_blocks) {
        append(p->lists, &r, ISOCAST__ENTRY(b, 0));
        return;
    }
    if (!any_open(p->lists, &r)) return;
    {
        static const int has[3] = {1, 1, 1};
        const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
        double plane[3];
        int a, i, first;
        for (a = 0; a < 3; a++) plane[a] = (double)lo[a] + 0.5 * (double)x->block;
        first = near_octant(p, has, plane);
        for (i = 0; i < 8; i++) {
            int oct = i ^ first;
            if (!isocast__isoset_nibble_hits(p->isos, x->block_range[id], nib[oct])) continue;
            isocast__entry_box(x, b, oct, lo, hi);
            if (project(p, lo, hi, &r)) append(p->lists, &r, ISOCAST__ENTRY(b, 1 + oct));
        }
    }
}

static void visit_node(isocast__phase1 *p, uint32_t ni)
{
    const isocast_index *x = p->index;
    const isocast__bono_node *nd = &x->nodes[ni];
    uint32_t lo[3], hi[3];
    int has[3], a, i, first, split = 0;
    double plane[3];
    rect r;
    if (p->stopped) return;
    if ((++p->nodes_visited & 1023u) == 0 && p->cancel && __atomic_load_n(p->cancel, __ATOMIC_RELAXED)) {
        p->stopped = 1;
        return;
    }
    isocast__bono_split(nd, x->block, has, plane);
    isocast__node_box(x, ni, lo, hi);
    for (a = 0; a < 3; a++)
        if (has[a]) split |= 1 << a;
    if (!project(p, lo, hi, &r) || !any_open(p->lists, &r)) return;
    if (p->small_nodes && ni != 0 && (r.x1 - r.x0) <= 1 && (r.y1 - r.y0) <= 1) {
        /* Smaller than 2x2 packets: one entry for the whole node, which Phase
         * II traverses per ray, instead of one per block (far views of big
         * volumes, where blocks are smaller than a pixel). */
        append(p->lists, &r, ISOCAST__ENTRY_NODE(ni));
        p->nodes_listed++;
        return;
    }
    first = near_octant(p, has, plane);
    for (i = 0; i < 8; i++) {
        int oct = i ^ first;
        uint32_t b[3], child;
        uint64_t id;
        if ((oct & ~split) || !(nd->mask & (1u << oct))) continue;
        if (isocast__bono_child(x, nd, oct, b, &id, &child)) {
            if (isocast__isoset_range_hits(p->isos, x->block_range[id])) visit_block(p, id, b);
        } else if (isocast__isoset_range_hits(p->isos, x->nodes[child].range)) {
            visit_node(p, child);
        }
    }
}

void isocast__phase1_run(isocast__phase1 *p, uint32_t row0, uint32_t row1)
{
    isocast__lists *l = p->lists;
    const isocast_index *x = p->index;
    p->row0 = row0;
    p->row1 = row1;
    if (row1 > row0) memset(l->count + (size_t)row0 * l->pw, 0, (size_t)(row1 - row0) * l->pw * sizeof *l->count);
    if (row1 <= row0 || !x->num_blocks || !isocast__isoset_range_hits(p->isos, x->nodes[0].range)) return;
    visit_node(p, 0);
}
