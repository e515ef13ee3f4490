/*
 * isocast_internal.h - private declarations shared by the library's files.
 * Never installed.  Cross-file helpers are named isocast__*.
 */
#ifndef ISOCAST_INTERNAL_H
#define ISOCAST_INTERNAL_H

#include <isocast/isocast.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#  define ISOCAST_THREAD_LOCAL _Thread_local
#else
#  define ISOCAST_THREAD_LOCAL __thread           /* GCC and Clang in C99 mode */
#endif

#define ISOCAST_UNUSED(x) ((void)(x))

/* ---- status.c ------------------------------------------------------------- */
isocast_status isocast__fail(isocast_status st, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Reads a versioned struct of the caller into dst (zero-filled first): accepts
 * older (smaller, >= min_size) and newer (larger, extra bytes all zero) callers. */
isocast_status isocast__read_versioned(void *dst, size_t dst_size, const void *src,
                                       size_t min_size, const char *what);
/* Writes the library's struct into a caller's struct of size *(size_t *)dst. */
isocast_status isocast__write_versioned(void *dst, const void *src, size_t src_size,
                                        size_t min_size, const char *what);
double isocast__now_ms(void);
uint32_t isocast__online_cpus(void);

/* ---- reference counts ----------------------------------------------------- */
typedef struct { int32_t n; } isocast__refcount;
static inline void isocast__ref_init(isocast__refcount *r) { __atomic_store_n(&r->n, 1, __ATOMIC_RELAXED); }
static inline void isocast__ref_inc(isocast__refcount *r) { __atomic_add_fetch(&r->n, 1, __ATOMIC_RELAXED); }
/* Returns 1 when the count reached zero. */
static inline int isocast__ref_dec(isocast__refcount *r)
{
    return __atomic_sub_fetch(&r->n, 1, __ATOMIC_ACQ_REL) == 0;
}

/* ---- sample storage (volume.c) --------------------------------------------
 * Two layouts: LINEAR (x fastest, a borrowed caller array read in place) and
 * BRICKED (library-owned: bricks of 4x4x4 samples stored contiguously, bricks
 * x fastest).  A cell's 8 corners are base + {0, dx, dy, dx+dy, dz, ...};
 * only the three offsets depend on the layout and on where the cell sits.   */
#define ISOCAST__BRICK 4
#define ISOCAST__BRICK_SAMPLES 64

enum { ISOCAST__LAYOUT_LINEAR = 0, ISOCAST__LAYOUT_BRICKED = 1 };

typedef struct isocast__samples {
    const unsigned char *base;
    int      type;        /* isocast_scalar_type */
    int      layout;
    uint32_t n[3];        /* samples per axis */
    size_t   sy, sz;      /* element strides: linear rows/slices, or brick rows/slabs */
} isocast__samples;

static inline size_t isocast__sample_offset(const isocast__samples *s, uint32_t x, uint32_t y, uint32_t z)
{
    if (s->layout == ISOCAST__LAYOUT_LINEAR)
        return (size_t)x + s->sy * y + s->sz * z;
    return (size_t)(x >> 2) * ISOCAST__BRICK_SAMPLES + s->sy * (y >> 2) + s->sz * (z >> 2)
         + (x & 3u) + (y & 3u) * 4u + (z & 3u) * 16u;
}

/* Element offsets of the cell (x,y,z): its (0,0,0) corner and the steps to +x, +y, +z. */
static inline size_t isocast__cell_offsets(const isocast__samples *s, uint32_t x, uint32_t y, uint32_t z,
                                           size_t *dx, size_t *dy, size_t *dz)
{
    if (s->layout == ISOCAST__LAYOUT_LINEAR) {
        *dx = 1; *dy = s->sy; *dz = s->sz;
    } else {
        *dx = (x & 3u) != 3u ? 1u : ISOCAST__BRICK_SAMPLES - 3u;
        *dy = (y & 3u) != 3u ? 4u : s->sy - 12u;
        *dz = (z & 3u) != 3u ? 16u : s->sz - 48u;
    }
    return isocast__sample_offset(s, x, y, z);
}

static inline double isocast__load(const isocast__samples *s, size_t i)
{
    switch (s->type) {
    case ISOCAST_SCALAR_U8:  return (double)((const uint8_t *)s->base)[i];
    case ISOCAST_SCALAR_U16: return (double)((const uint16_t *)s->base)[i];
    case ISOCAST_SCALAR_I16: return (double)((const int16_t *)s->base)[i];
    case ISOCAST_SCALAR_F32: return (double)((const float *)s->base)[i];
    default:                 return ((const double *)s->base)[i];
    }
}

/* The 8 corners of cell (x,y,z) as doubles, corner (i,j,k) at c[i + 2j + 4k]. */
static inline void isocast__load_cell(const isocast__samples *s, uint32_t x, uint32_t y, uint32_t z,
                                      double c[8])
{
    size_t dx, dy, dz, b = isocast__cell_offsets(s, x, y, z, &dx, &dy, &dz);
    size_t o[8];
    int i;
    o[0] = b; o[1] = b + dx; o[2] = b + dy; o[3] = b + dx + dy;
    o[4] = b + dz; o[5] = o[1] + dz; o[6] = o[2] + dz; o[7] = o[3] + dz;
    switch (s->type) {
#define ISOCAST__LOAD8(T) { const T *p = (const T *)s->base; for (i = 0; i < 8; i++) c[i] = (double)p[o[i]]; } break;
    case ISOCAST_SCALAR_U8:  ISOCAST__LOAD8(uint8_t)
    case ISOCAST_SCALAR_U16: ISOCAST__LOAD8(uint16_t)
    case ISOCAST_SCALAR_I16: ISOCAST__LOAD8(int16_t)
    case ISOCAST_SCALAR_F32: ISOCAST__LOAD8(float)
    default:                 ISOCAST__LOAD8(double)
#undef ISOCAST__LOAD8
    }
}

/* floor(q) clamped to [0, hi] (hi a non-negative integer; NaN gives 0),
 * without libm: for 0 <= q < hi truncation is floor, and anything below 0
 * or at or above hi clamps anyway.  (Without SSE4.1 floor() is ~20 instructions.) */
static inline double isocast__floor_clamp(double q, double hi)
{
    if (!(q >= 0.0)) return 0.0;
    if (!(q < hi)) return hi;
    return (double)(int64_t)q;
}

static inline int isocast__type_is_float(int type)
{
    return type == ISOCAST_SCALAR_F32 || type == ISOCAST_SCALAR_F64;
}

/* ---- volume.c --------------------------------------------------------------- */
struct isocast_volume {
    isocast__refcount   rc;
    uint32_t            dims[3];
    isocast_scalar_type type;
    double              spacing[3], origin[3];
    isocast__samples    samples;
    void               *owned;          /* library-owned bricked storage */
    size_t              owned_bytes;
    const void         *borrowed;
    isocast_release_fn  release_fn;
    void               *release_user_data;
    double              vmin, vmax;     /* finite range; NaN if none */
    double              suggested_iso;  /* NaN if none */
    uint64_t            nonfinite;
    uint32_t            file_flags;     /* isocast_volume_flag bits, set by loaders */
    isocast_file_format file_format;    /* 0: not read from a file */
};

/* Allocates a library-owned volume with bricked storage (contents zero).
 * spacing/origin may be NULL (1 and 0).  For loaders and generators.       */
isocast_status isocast__volume_alloc(isocast_volume **out, const uint32_t dims[3],
                                     isocast_scalar_type type, const double spacing[3],
                                     const double origin[3]);
/* Writable pointer to the storage (library-owned volumes only). */
static inline void *isocast__volume_storage(isocast_volume *v) { return v->owned; }
/* Stores one row of dims[0] native samples at (y, z). */
void isocast__volume_write_row(isocast_volume *v, uint32_t y, uint32_t z, const void *row);
/* Computes the finite range and the non-finite count once the samples are in. */
void isocast__volume_finish(isocast_volume *v);
/* The same, for a maker that tracked them while writing the samples. */
void isocast__volume_set_range(isocast_volume *v, double lo, double hi, uint64_t nonfinite);
/* Validates dims and returns the sample count, or 0 with the error set in *st. */
uint64_t isocast__checked_count(const uint32_t dims[3], isocast_scalar_type type, isocast_status *st);

/* ---- turbulence.c: the TURBULENCE generator ------------------------------------- */
#define ISOCAST__TURB_MAX_OCTAVES 6
enum { ISOCAST__TURB_VECTOR = 1, ISOCAST__TURB_AVX2 = 2 };   /* how rows are computed */

typedef struct isocast__turb {
    uint32_t n[3];
    double   step;            /* normalised units per voxel */
    double   inv_w;           /* 1 / the layer's half-width */
    double   warp_freq;
    double   zfac;            /* normalised z per isotropic normalised unit */
    double   amp_total;       /* sum of the octave amplitudes */
    int      octaves;
    double   ofreq[ISOCAST__TURB_MAX_OCTAVES], oamp[ISOCAST__TURB_MAX_OCTAVES];
    uint32_t seeds[16];
    double   offs[16][3];
    uint16_t pair[16][8][2];  /* gradient code, corner: its two noise terms (turbulence.c) */
    int      path;            /* ISOCAST__TURB_*: the fastest this CPU runs */
} isocast__turb;

/* half_width and freq_scale must already be validated (synth.c). */
void isocast__turb_setup(isocast__turb *t, const uint32_t n[3], double half_width, double freq_scale,
                         uint64_t seed);
/* The natural values of row (y, z): n[0] doubles in [0, 1]. */
void isocast__turb_row(const isocast__turb *t, uint32_t y, uint32_t z, double *out);
/* 1 if this CPU can run rows on path (tests set t->path to compare the paths). */
int isocast__turb_path_available(int path);

/* ---- phantom.c ------------------------------------------------------------------
 * The CT-like head at normalised point p ([-1,1]^3), boundary ramps w wide. */
double isocast__phantom_sample(const double p[3], double w, uint32_t seed);

/* ---- blocks.c / bono.c / index.c ----------------------------------------------
 * Ranges are stored as 16-bit codes of an affine map value = vmin + code * scale
 * that is exact for integer data spanning <= 65536 values (scale 1) and
 * conservative (floor/ceil) otherwise.  A block's octree nodes store 4-bit
 * codes relative to the block's code range, packed low nibble = min, high
 * nibble = max, also rounded outward.  An empty range (no finite cell) is
 * lo > hi: lo = 0xffff, hi = 0 for codes, 0x0f for nibbles.                  */
#define ISOCAST__EMPTY_NIBBLES 0x0fu

typedef struct isocast__range { uint16_t lo, hi; } isocast__range;

typedef struct isocast__bono_node {
    uint32_t first;       /* index of the first child node; ISOCAST__BLOCK_CHILDREN if the
                             children are blocks (ids computed from org + octant) */
    isocast__range range;
    uint16_t org[3];      /* origin in blocks */
    uint8_t  l2[3];       /* extent = 1 << l2[a] blocks per axis, before clipping */
    uint8_t  mask;        /* existing children by octant (bit i + 2j + 4k)        */
} isocast__bono_node;

#define ISOCAST__BLOCK_CHILDREN 0xffffffffu

/* Set bits of an 8-bit mask (no -mpopcnt assumed): a table, the BONO walk's
 * one memory access per child step. */
extern const uint8_t isocast__popcount8_table[256];
static inline uint32_t isocast__popcount8(uint32_t m) { return isocast__popcount8_table[m & 0xffu]; }

/* ---- bono.c: one step down the BONO tree -------------------------------------------
 * The split planes of node nd (cells along axis a; has[a] = 0 where the node
 * spans one block column, which it never splits).                            */
static inline void isocast__bono_split(const isocast__bono_node *nd, uint32_t block, int has[3], double plane[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        has[a] = nd->l2[a] > 0;
        plane[a] = has[a] ? (double)((nd->org[a] + (1u << (nd->l2[a] - 1))) * block) : 0.0;
    }
}

struct isocast_index {
    isocast__refcount   rc;
    isocast_volume     *volume;
    const isocast__samples *samples;
    uint32_t            cells[3];       /* dims - 1 per axis (0 if dims == 1) */
    uint32_t            block;          /* B: cells per block edge (4 or 8)   */
    uint32_t            block_log2;
    uint32_t            nb[3];          /* blocks per axis */
    uint64_t            num_blocks;
    uint32_t            nodes_per_block;/* octree nodes below the block root: 8 or 72 */
    double              code_min, code_scale; /* value = code_min + code * code_scale */
    isocast__range     *block_range;    /* per block (linear id) */
    uint8_t            *block_nibbles;  /* per block: nodes_per_block nibble pairs */
    isocast__bono_node *nodes;          /* nodes[0] is the root */
    uint32_t            num_nodes;
    uint32_t            depth;
    uint64_t            index_bytes;
    double              build_ms;
};

/* Block octree node layout in block_nibbles: for B = 4, the 8 leaves (2^3
 * cells) by octant; for B = 8, the 8 children (4^3 cells) by octant, then for
 * child c its 8 leaves at 8 + 8c + octant.                                  */

/* The child of node nd in octant oct (a bit of nd->mask): a block (returns 1,
 * its grid coordinates in b and its linear id in *id) or a node (returns 0,
 * its index in *child).  Children are stored consecutively by octant.     */
static inline int isocast__bono_child(const isocast_index *x, const isocast__bono_node *nd, int oct, uint32_t b[3],
                                      uint64_t *id, uint32_t *child)
{
    if (nd->first == ISOCAST__BLOCK_CHILDREN) {
        int a;
        for (a = 0; a < 3; a++) b[a] = nd->org[a] + (uint32_t)((oct >> a) & 1);
        *id = (uint64_t)b[0] + (uint64_t)x->nb[0] * ((uint64_t)b[1] + (uint64_t)x->nb[1] * b[2]);
        return 1;
    }
    *child = nd->first + isocast__popcount8(nd->mask & ((1u << oct) - 1u));
    return 0;
}

/* Builds block ranges and nibbles (blocks.c). */
isocast_status isocast__blocks_build(isocast_index *x, uint32_t num_threads);
/* Builds the BONO tree over the blocks (bono.c). */
isocast_status isocast__bono_build(isocast_index *x);

static inline uint64_t isocast__block_id(const isocast_index *x, uint32_t bx, uint32_t by, uint32_t bz)
{
    return (uint64_t)bx + (uint64_t)x->nb[0] * ((uint64_t)by + (uint64_t)x->nb[1] * bz);
}

/* Integer code interval [lo, hi] that contains the isovalue (conservative). */
typedef struct isocast__iso_codes { int32_t lo, hi; } isocast__iso_codes;
isocast__iso_codes isocast__iso_to_codes(const isocast_index *x, double iso);
static inline int isocast__range_hits(isocast__range r, isocast__iso_codes c)
{
    return (int32_t)r.lo <= c.hi && (int32_t)r.hi >= c.lo && r.lo <= r.hi;
}
/* The frame's isovalues and their code intervals: what a range must overlap
 * to hold a candidate.  n == 1 is the single-isovalue traversal.           */
#define ISOCAST__MAX_ISOS 8
typedef struct isocast__isoset {
    int      n;
    double   v[ISOCAST__MAX_ISOS];
    int32_t  ceil[ISOCAST__MAX_ISOS];     /* ceil(v), clamped: the integer samples' cull */
    isocast__iso_codes codes[ISOCAST__MAX_ISOS];
} isocast__isoset;

void isocast__isoset_init(isocast__isoset *set, const isocast_index *x, const double *isos, int n);
/* 1 if the range may hold any of the isovalues. */
static inline int isocast__isoset_range_hits(const isocast__isoset *set, isocast__range r)
{
    int j;
    for (j = 0; j < set->n; j++)
        if (isocast__range_hits(r, set->codes[j])) return 1;
    return 0;
}

/* Nibble interval [lo, hi] that a block's child must overlap to hold iso. */
typedef struct isocast__iso_nibbles { int32_t lo, hi; } isocast__iso_nibbles;
static inline isocast__iso_nibbles isocast__iso_to_nibbles(isocast__range br, isocast__iso_codes c)
{
    isocast__iso_nibbles n;
    int32_t span = (int32_t)br.hi - (int32_t)br.lo;
    if (span <= 0) { n.lo = 0; n.hi = 0; return n; }   /* every non-empty child is (0,0) */
    /* nibble v covers codes [lo + floor(v*span/15), lo + ceil(v*span/15)] */
    n.lo = (int32_t)(((int64_t)(c.lo - (int32_t)br.lo) * 15) / span);
    n.hi = (int32_t)((((int64_t)(c.hi - (int32_t)br.lo) * 15) + span - 1) / span);
    if (c.lo < (int32_t)br.lo) n.lo = -1;
    if (n.hi < 0) n.hi = -1;
    return n;
}
static inline int isocast__nibble_hits(uint8_t nib, isocast__iso_nibbles n)
{
    int32_t lo = (int32_t)(nib & 15u), hi = (int32_t)(nib >> 4);
    return lo <= n.hi && hi >= n.lo && lo <= hi;
}
/* 1 if a child nibble of a block with range br may hold any of the isovalues. */
static inline int isocast__isoset_nibble_hits(const isocast__isoset *set, isocast__range br, uint8_t nib)
{
    int j;
    for (j = 0; j < set->n; j++)
        if (isocast__nibble_hits(nib, isocast__iso_to_nibbles(br, set->codes[j]))) return 1;
    return 0;
}
/* Decoded value range of codes (for tests and Phase I statistics). */
static inline double isocast__code_value(const isocast_index *x, int32_t code)
{
    return x->code_min + (double)code * x->code_scale;
}

/* ---- camera.c ------------------------------------------------------------------ */
typedef struct isocast__camera {
    int    projection;            /* isocast_projection */
    double eye[3];                /* world */
    double fwd[3], right[3], up[3];  /* orthonormal basis */
    double half_w, half_h;        /* tan(fov/2)*aspect, tan(fov/2); or ortho half extents */
    uint32_t width, height;
} isocast__camera;

isocast_status isocast__camera_setup(isocast__camera *cam, int projection, const double eye[3],
                                     const double target[3], const double up[3], double fovy_deg,
                                     double ortho_height, uint32_t width, uint32_t height);
/* The paper's test views: the eye on a sphere around the volume centre at
 * zenith phi and azimuth theta (degrees, z the zenith axis), far enough for
 * the bounding sphere to fit a 30 degree field of view at zoom 1.          */
void isocast__orbit(const isocast_volume *v, double phi_deg, double theta_deg, double zoom, double eye[3],
                    double target[3], double up[3], double *fovy_deg);
/* World ray through the centre of pixel (px, py), row 0 at the top; |dir| = 1. */
void isocast__camera_ray(const isocast__camera *cam, double px, double py, double org[3], double dir[3]);

/* ---- intersect.c ------------------------------------------------------------------
 * The closed-solid rule: a point is inside iff g = f - iso >= 0.  Given a cell's
 * 8 corner values g (iso already subtracted), the local entry point a and the
 * local exit point e (in [0,1]^3, crossed coordinates snapped), finds the first
 * s in [0,1] at which the class of g(a + s (e - a)) differs from ref_inside.    */
typedef struct isocast__cell_hit {
    double   s;        /* local parameter of the hit in [0,1] */
    double   bracket;  /* width in s of an interval known to hold the crossing */
    int      touch;    /* 1 if a tangency (no sign change) */
    uint32_t evals;    /* interpolant evaluations spent (a cost proxy) */
} isocast__cell_hit;

/* The intersection method, its step count and the evaluation precision. */
typedef struct isocast__solver {
    int method;        /* isocast_intersect_method */
    int steps;         /* refinement steps; 0 = to a few ulps */
    int precision;     /* isocast_precision */
} isocast__solver;

/* The accuracy levels <-> (method, steps), one table both ways; the level of
 * a pair that is none of them is 0. */
void isocast__solver_for_level(isocast__solver *sv, int level);
int isocast__level_of_solver(int method, int steps);

/* Face-consistent trilinear evaluation: lerps along x, then y, then z. */
static inline double isocast__trilerp(const double c[8], double u, double v, double w)
{
    double x00 = (1.0 - u) * c[0] + u * c[1];
    double x10 = (1.0 - u) * c[2] + u * c[3];
    double x01 = (1.0 - u) * c[4] + u * c[5];
    double x11 = (1.0 - u) * c[6] + u * c[7];
    double y0 = (1.0 - v) * x00 + v * x10;
    double y1 = (1.0 - v) * x01 + v * x11;
    return (1.0 - w) * y0 + w * y1;
}

/* The class (1 inside: g >= 0) of the interpolant of g at local point p, in
 * the solver's precision: exactly what the solver finds at a segment's start. */
int isocast__class_at(const double g[8], const double p[3], const isocast__solver *sv);

/* Returns 1 and fills *hit when the class changes within the segment. */
int isocast__intersect_cell(const double g[8], const double a[3], const double e[3],
                            int ref_inside, const isocast__solver *sv, isocast__cell_hit *hit);
/* Gradient of the trilinear interpolant of c at local (u,v,w). */
void isocast__trilinear_gradient(const double c[8], double u, double v, double w, double grad[3]);

/* ---- traverse.c -------------------------------------------------------------------- */
typedef struct isocast__counters {
    uint64_t rays, steps, cells, hits, misses, evals;
} isocast__counters;

typedef struct isocast__ray {
    double   o[3], d[3];          /* index space; t is shared with world space */
    double   inv[3];              /* 1/d, 0 where d == 0 */
    int      zero[3];             /* d[a] == 0 (either sign) */
    int32_t  cc[3];               /* for zero axes: the cell coordinate the ray lies in */
    double   t0, t1;              /* the ray's extent inside the cell domain (and clip region) */
    int      ref_inside;          /* class at t0 (one isovalue) */
    uint32_t ref_mask;            /* class at t0 per isovalue, bit j (several) */
    int      clip_entry;          /* the clip plane (0..5, 6 for the box) that set t0, or -1 */
} isocast__ray;

typedef struct isocast__hit {
    double   t;                   /* ray parameter (world distance for unit world dirs) */
    uint32_t cell[3];
    double   local[3];            /* hit position inside the cell, [0,1]^3 */
    double   g[8];                /* the hit cell's corners minus iso */
    int      surface;             /* which isovalue */
    int      cap;                 /* clip plane of a capped cut face, or -1 */
    double   err;                 /* bound on |t - true crossing| (from the solver's bracket) */
    /* the solved segment, so a hit can be refined later */
    double   a[3], e[3], ta, tb;
    int      ref;                 /* the class the crossing left */
} isocast__hit;

/* Local coordinate of the ray at t in the cell starting at c along axis a,
 * snapped to the face when t is that face's crossing time. */
static inline double isocast__local_coord(const isocast__ray *ray, int a, uint32_t c, double t)
{
    double u;
    if (!ray->zero[a]) {
        if (((double)c - ray->o[a]) * ray->inv[a] == t) return 0.0;
        if (((double)c + 1.0 - ray->o[a]) * ray->inv[a] == t) return 1.0;
    }
    u = ray->o[a] + t * ray->d[a] - (double)c;
    return u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
}

/* 1 unless a corner is NaN or infinite. */
static inline int isocast__cell_all_finite(const double c[8])
{
    double z = 0.0;
    int i;
    for (i = 0; i < 8; i++) z += c[i] * 0.0;   /* NaN for NaN or Inf corners, 0 otherwise */
    return z == 0.0;
}

/* Re-solves a hit's cell at the exact level in double: a tight t and err for
 * the origins of secondary rays, whatever level found the hit. */
void isocast__refine_hit(isocast__hit *hit);

#define ISOCAST__MAX_CLIP 6

typedef struct isocast__trace_ctx {
    const isocast_index *index;
    isocast__isoset isos;         /* isos.n == 1: the single-isovalue traversal */
    int      nclip;               /* world clip planes n.p + d >= 0 keep p */
    double   clip[ISOCAST__MAX_CLIP + 1][4];
    int      clip_box;            /* clip[nclip..]: the box, as min/max in box_lo/hi */
    double   box_lo[3], box_hi[3];
    isocast__solver solver;
    isocast__counters *count;
} isocast__trace_ctx;

/* A context for one isovalue, no clipping, the balanced solver in double. */
void isocast__trace_ctx_init(isocast__trace_ctx *ctx, const isocast_index *x, double iso, isocast__counters *count);
/* Moves the ray's start to t (continuing past a translucent layer): new
 * reference classes from the interpolant at t.  Returns 0 if nothing is left. */
int isocast__ray_restart(const isocast__trace_ctx *ctx, isocast__ray *ray, double t);

/* Prepares an index-space ray from a world ray; returns 0 if it misses the
 * cell domain entirely.  tmin/tmax bound the world ray parameter.           */
int isocast__ray_setup(const isocast__trace_ctx *ctx, const double org[3], const double dir[3],
                       double tmin, double tmax, isocast__ray *ray);
/* walk.c: one block's candidate cells over [t0, t1] (its slab interval). */
int isocast__trace_block(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id,
                         const uint32_t origin[3], double t0, double t1, isocast__hit *hit);
/* The standard method: BONO tree, block octrees, cells, front to back. */
int isocast__trace_standard(const isocast__trace_ctx *ctx, const isocast__ray *ray, isocast__hit *hit);

/* Slab interval of the index-space box [lo, hi] (cells) within [ray->t0, ray->t1];
 * the same plane formula as the subdivision, so the result is bit-identical. */
int isocast__ray_box(const isocast__ray *ray, const uint32_t lo[3], const uint32_t hi[3], double *ta, double *tb);
/* The same with the box's integer corners given as doubles (decoded once). */
static inline int isocast__ray_box_d(const isocast__ray *ray, const double lo[3], const double hi[3], double *ta,
                                     double *tb)
{
    double t0 = ray->t0, t1 = ray->t1;
    int a;
    for (a = 0; a < 3; a++) {
        double tn, tf;
        if (ray->zero[a]) {
            /* never crossed: the ray lies in cell cc[a] along this axis */
            if ((double)ray->cc[a] < lo[a] || (double)ray->cc[a] >= hi[a]) return 0;
            continue;
        }
        tn = (lo[a] - ray->o[a]) * ray->inv[a];
        tf = (hi[a] - ray->o[a]) * ray->inv[a];
        if (ray->d[a] < 0.0) { double t = tn; tn = tf; tf = t; }
        if (tn > t0) t0 = tn;
        if (tf < t1) t1 = tf;
    }
    *ta = t0;
    *tb = t1;
    return t1 > t0;
}
/* A half-size child (octant oct, origin in cells) of a block: a 4^3 node (B = 8)
 * or a 2^3 leaf (B = 4). */
int isocast__trace_sub(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint64_t id, int oct,
                       const uint32_t origin[3], double t0, double t1, isocast__hit *hit);
/* BONO node ni's subtree over [t0, t1] (its slab interval): a listed node. */
int isocast__trace_node(const isocast__trace_ctx *ctx, const isocast__ray *ray, uint32_t ni, double t0, double t1,
                        isocast__hit *hit);
/* Box of BONO node ni in cells, clipped to the cells. */
void isocast__node_box(const isocast_index *x, uint32_t ni, uint32_t lo[3], uint32_t hi[3]);
/* The standard traversal restricted to [t_start, ray->t1]: how a full list resumes. */
int isocast__trace_from(const isocast__trace_ctx *ctx, const isocast__ray *ray, double t_start, isocast__hit *hit);
/* Box of block b (grid coordinates), or of its half-size child oct (oct < 0:
 * the whole block), clipped to the cells; lo is the unclipped origin for every
 * listed entry. */
void isocast__entry_box(const isocast_index *x, const uint32_t b[3], int oct, uint32_t lo[3], uint32_t hi[3]);

/* ---- lists.c: Phase I of the hybrid method ----------------------------------------
 * One list of at most k entries per packet of P x P pixels, front to back.  An
 * entry packs the block's grid coordinates (20 bits each; a volume has at most
 * 16384 blocks per axis) and sub: 0 for the whole block, 1 + oct for its
 * half-size child oct (the adaptive block size in close views), or
 * ISOCAST__SUB_NODE for a whole BONO node whose index sits where the
 * coordinates would (the adaptive size in far views, where blocks are smaller
 * than a packet).  Coordinates rather than a linear id spare Phase II three
 * divisions per entry.                                                       */
typedef uint64_t isocast__entry;
#define ISOCAST__SUB_NODE 15
#define ISOCAST__ENTRY(b, sub) ((uint64_t)(sub) | (uint64_t)(b)[0] << 4 | (uint64_t)(b)[1] << 24 | \
                                (uint64_t)(b)[2] << 44)
#define ISOCAST__ENTRY_NODE(ni) ((uint64_t)ISOCAST__SUB_NODE | (uint64_t)(ni) << 4)
static inline int isocast__entry_sub(isocast__entry e) { return (int)(e & 15u); }
static inline uint32_t isocast__entry_node(isocast__entry e) { return (uint32_t)(e >> 4); }
static inline void isocast__entry_block(isocast__entry e, uint32_t b[3])
{
    b[0] = (uint32_t)(e >> 4) & 0xfffffu;
    b[1] = (uint32_t)(e >> 24) & 0xfffffu;
    b[2] = (uint32_t)(e >> 44) & 0xfffffu;
}

typedef struct isocast__lists {
    uint32_t  packet, pw, ph, k;
    uint16_t *count;              /* per packet */
    isocast__entry *entries;      /* per packet, k slots */
    size_t    capacity;           /* packets * k allocated */
    size_t    packets_capacity;
} isocast__lists;

typedef struct isocast__phase1 {
    const isocast_index   *index;
    const isocast__camera *cam;
    const isocast__isoset *isos;          /* a block is a candidate if it holds any */
    isocast__lists        *lists;
    uint32_t row0, row1;          /* this thread's packet rows [row0, row1) */
    int      half_blocks;         /* adaptive: list the half-size children */
    int      small_nodes;         /* adaptive: list a node whose projection fits in 2x2 packets */
    /* camera in index space: image coordinates are affine in the box corners */
    double   F[3], R[3], U[3], f0, r0, u0;
    double   eye_idx[3];
    uint64_t nodes_visited, blocks_projected, nodes_listed;
    const int *cancel;            /* atomic flag, checked every 1024 nodes (may be NULL) */
    int      stopped;
} isocast__phase1;

isocast_status isocast__lists_reserve(isocast__lists *l, uint32_t width, uint32_t height, uint32_t packet, uint32_t k);
void isocast__lists_free(isocast__lists *l);
/* Clears the lists of rows [row0, row1) and builds them. */
void isocast__phase1_setup(isocast__phase1 *p, const isocast_index *x, const isocast__camera *cam,
                           const isocast__trace_ctx *isos, isocast__lists *lists, int half_blocks,
                           int small_nodes);
void isocast__phase1_run(isocast__phase1 *p, uint32_t row0, uint32_t row1);
/* Pixels per projected block edge at the volume centre: drives the adaptive size. */
double isocast__block_pixels(const isocast_index *x, const isocast__camera *cam);

/* Phase II of the hybrid method is cast.c (render_internal.h); its counters: */
typedef struct isocast__hybrid_counters {
    uint64_t miss_after_partial, miss_after_full, resumed;
} isocast__hybrid_counters;

/* ---- shade.c (the rest of it: render_internal.h) ------------------------------------ */
/* World-space unit normal at a hit, facing against the ray direction. */
void isocast__hit_normal(const isocast_index *x, int method, const isocast__hit *hit,
                         const double dir_world[3], float n_out[3]);

/* ---- effects.c: the shading a scene asks for, beyond the base diffuse headlight ------ */
#define ISOCAST__MAX_LIGHTS 8

typedef struct isocast__light {
    int    type;                  /* isocast_light_type */
    double vec[3];                /* unit travel direction, or position */
    double color[3];
    int    shadows;
} isocast__light;

typedef struct isocast__surface {
    double value, color[3], opacity;
} isocast__surface;

typedef struct isocast__effects {
    int    nlights;
    isocast__light lights[ISOCAST__MAX_LIGHTS];
    int    nsurf;                 /* >= 1: surf[0] is ISOVALUE/SURFACE_COLOR by default */
    isocast__surface surf[ISOCAST__MAX_ISOS];
    int    normal_method;
    double ambient, specular, shininess;
    int    ao_samples;
    double ao_radius;
    uint32_t ao_seed;
    double clip[ISOCAST__MAX_CLIP][4];   /* the planes, for cap normals */
} isocast__effects;

/* Where a secondary ray leaves a hit: off the surface toward `toward` (unit,
 * world) by a bound derived from the hit's error, so the ray neither starts
 * behind the surface it leaves nor skips a nearby one. */
void isocast__secondary_origin(const isocast_index *x, const isocast__hit *hit, const double p[3],
                               const float n[3], const double toward[3], double org[3], double *tmin);
/* 1 if a surface blocks the segment from org along dir within [tmin, tmax]. */
int isocast__occluded(const isocast__trace_ctx *ctx, const double org[3], const double dir[3], double tmin,
                      double tmax);
/* Linear RGB of one hit lit by the scene's lights (shadows, specular, AO as asked). */
void isocast__shade_effects(const isocast__effects *fx, const isocast__trace_ctx *ctx, const isocast__hit *hit,
                            const double org[3], const double dir[3], uint32_t px, uint32_t py,
                            const float n[3], double rgb[3]);

/* ---- pool.c: a persistent pool of pthreads ----------------------------------------------- */
typedef struct isocast__pool isocast__pool;
typedef void (*isocast__job_fn)(void *ctx, uint32_t thread_index);
isocast_status isocast__pool_create(isocast__pool **out, uint32_t num_threads);
uint32_t isocast__pool_size(const isocast__pool *p);
/* Runs fn(ctx, i) for i in [0, size) on the pool; the caller runs i = 0. */
void isocast__pool_run(isocast__pool *p, isocast__job_fn fn, void *ctx);
void isocast__pool_destroy(isocast__pool *p);
/* One-shot parallel loop for builders: fn(ctx, begin, end) over [0, n). */
typedef void (*isocast__range_fn)(void *ctx, uint64_t begin, uint64_t end);
isocast_status isocast__parallel_for(uint64_t n, uint32_t num_threads, isocast__range_fn fn, void *ctx);

/* ---- png.c ----------------------------------------------------------------------------------- */
/* Write the image to path (replaced only once the whole file is written; see png.c). */
isocast_status isocast__png_write_rgba8(const char *path, uint32_t w, uint32_t h, const uint8_t *rgba);
isocast_status isocast__png_write_gray16(const char *path, uint32_t w, uint32_t h, const uint16_t *gray);

typedef struct isocast__png_image {
    uint32_t    w, h;
    int         gray16;           /* 1: 16-bit grey (host order), 0: 8-bit RGBA */
    const void *pixels;           /* rows top to bottom, tightly packed */
} isocast__png_image;

/* Failures made on purpose, for tests: after this many libpng allocations or
 * bytes written (-1: never). */
typedef struct isocast__png_faults {
    long allocs_before_failure;
    long bytes_before_failure;
} isocast__png_faults;

/* The writers behind the two above (faults may be NULL); _stream writes to
 * an open stream and flushes it, naming it `name` in messages. */
isocast_status isocast__png_write_file(const char *path, const isocast__png_image *img,
                                       const isocast__png_faults *faults);
isocast_status isocast__png_write_stream(FILE *fp, const char *name, const isocast__png_image *img,
                                         const isocast__png_faults *faults);

#endif /* ISOCAST_INTERNAL_H */
