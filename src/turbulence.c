/* turbulence.c - the TURBULENCE generator: gradient noise, domain warping, a
 * mixing layer.
 *
 * A layer of "heavy" fluid (1) above "light" fluid (0), mixed by noise:
 *     val = clamp01(0.5 + S * (bias(t) + fbm(q))),  bias(t) = B t + (1 - B) t^3
 * with t = (z_n - 0.5) / w the height in the layer (z_n = z / (nz - 1), w its
 * half-width: at |t| = 1 the ramp outweighs nearly all of the noise), fbm a
 * sum of octaves of 3D gradient noise and q the sample's position displaced
 * by a low-frequency vector noise (domain warping; the displacement also
 * bends the layer, so the interface overhangs and folds into bubbles and
 * spikes).  Coordinates are normalised isotropically (voxel / (max(dims) - 1))
 * so the features keep their size and shape at every resolution; octaves
 * with fewer than 2 * TURB_MIN_VOXELS_PER_CELL voxels per lattice cell fade
 * out and those under TURB_MIN_VOXELS_PER_CELL are dropped (they would only
 * alias), which also keeps small volumes cheap.  Every noise value is clamped
 * to [-1, 1], so the early exits (when the remaining octaves cannot bring the
 * value back into [0, 1]) never change a sample.  Seeds and lattice offsets
 * come from desc->seed through splitmix64: no global state.
 *
 * Speed: a row is computed 4 samples at a time on GCC/Clang vectors
 * (turbulence_impl.h), compiled twice: for the baseline instruction set and,
 * on x86-64, for AVX2, chosen at run time.  Both do, lane by lane, the
 * double operations of the first (one sample at a time) implementation in
 * the same order, without fused multiply-adds, so every path gives the same
 * bytes as it did (tests/test_synth.c pins them).                          */
#include "isocast_internal.h"

#include <string.h>

#if defined(__clang__)
#  pragma STDC FP_CONTRACT OFF   /* GCC: -std=c99 already means -ffp-contract=off */
#endif
/* The vector helpers are all inlined: no vector crosses a call, so the
 * calling convention for 32-byte vectors without AVX does not matter. */
#pragma GCC diagnostic ignored "-Wpsabi"

#define TURB_FREQ        16.0   /* lattice cells per normalised unit, octave 0 */
#define TURB_LACUNARITY  2.0
#define TURB_GAIN        0.5
#define TURB_MIN_VOXELS_PER_CELL 2.0
#define TURB_BIAS        0.3    /* B: weight of the layer's ramp against the noise */
#define TURB_SHARP       2.0    /* S: steepness of the mixed-fluid transition */
#define TURB_WARP_FREQ   3.0
#define TURB_WARP        0.08   /* displacement of the domain, normalised units */

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static inline double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
static inline double layer_bias(double t) { return TURB_BIAS * t + (1.0 - TURB_BIAS) * t * t * t; }
/* floor() without a libm call (no SSE4.1 on the x86-64 baseline). */
static inline int32_t ifloor(double v)
{
    int32_t i = (int32_t)v;
    return i - (v < (double)i);
}

/* Perlin's 12 edge gradients, 4 of them twice; chosen by 4 bits of a hash. */
static const double grad_table[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {0, -1, 1}, {-1, 1, 0}, {0, -1, -1}};

#define HX 0x8da6b343u
#define HY 0xd8163841u
#define HZ 0xcb1ab31fu

/* The noise of a corner is the gradient's dot product with the offset to the
 * corner, d = (t_x - i, t_y - j, t_z - k), defined as (g_x d_x + g_y d_y) +
 * g_z d_z.  Each gradient has two components +-1 and one 0, and the products
 * are exact, so this is (+-d_a) + (+-d_b) over its two non-zero axes: the
 * same number, and the same bits unless it is zero, where only the sign of
 * the zero can differ.  No sample depends on the sign of a zero: a lerp of
 * values that differ only so differs only so, and every noise value ends up
 * scaled and added to a non-zero value or to a coordinate >= +0.  So the
 * 12 signed offsets TURB_TERM(axis, bit, negated) of a lattice point are
 * computed once, and a corner's noise is one addition of two of them.     */
#define TURB_TERM(axis, bit, neg) ((axis) * 4 + (bit) * 2 + (neg))

/* pair[code][corner]: byte offsets in turb_lat.term of the two terms. */
static void build_term_pairs(uint16_t pair[16][8][2])
{
    int k, c, a;
    for (k = 0; k < 16; k++)
        for (c = 0; c < 8; c++) {
            int n = 0;
            for (a = 0; a < 3; a++)
                if (grad_table[k][a] != 0.0)
                    pair[k][c][n++] = (uint16_t)(TURB_TERM(a, (c >> a) & 1, grad_table[k][a] < 0.0) * 32);
        }
}

/* A small cache of lattice cells per lattice and row: the terms of the last
 * three cells met.  Consecutive samples mostly stay in one cell
 * (octave 0 spans dozens of voxels); caching changes no value.  A cell's
 * corner c = i + 2j + 4k hashes
 *     hash32(((ix + i) HX) ^ (((iy + j) HY) ^ seed) ^ ((iz + k) HZ))
 * (32-bit wrapping products) and takes its code from 4 bits of that.       */
#define TURB_MAX_SHIFTS 3
static const unsigned warp_shifts[3] = {28, 22, 16};
static const unsigned octave_shift[1] = {28};

/* GCC/Clang vectors (the library needs one of them anyway: __atomic builtins). */
typedef double  turb_vd __attribute__((vector_size(32)));
typedef int64_t turb_vm __attribute__((vector_size(32)));
typedef int32_t turb_vi __attribute__((vector_size(16)));
typedef uint32_t turb_vu __attribute__((vector_size(32)));   /* the 8 corners of a cell */

/* One lattice at 4 lanes: the cell, the 12 signed corner offsets (see
 * TURB_TERM) and the fade weights. */
typedef struct turb_lat {
    turb_vd term[12];
    turb_vd f[3], u[3];
} turb_lat;

/* A cached cell: per shift and corner, the byte offsets in turb_lat.term of
 * the two terms of its noise. */
typedef struct turb_slot {
    uint16_t off[TURB_MAX_SHIFTS][8][2];
    double   cell[3];
} turb_slot;

#define TURB_SLOTS 3
typedef struct turb_cache {
    turb_slot slot[TURB_SLOTS];   /* an empty slot's cell is NaN: it matches no lane */
    int       newest;
} turb_cache;

static void cache_clear(turb_cache *C)
{
    int k;
    for (k = 0; k < TURB_SLOTS; k++) C->slot[k].cell[0] = C->slot[k].cell[1] = C->slot[k].cell[2] = NAN;
    C->newest = 0;
}

/* Lane masks from 4 bits. */
static const turb_vm turb_lane_mask[16] = {
    {0, 0, 0, 0}, {-1, 0, 0, 0}, {0, -1, 0, 0}, {-1, -1, 0, 0}, {0, 0, -1, 0}, {-1, 0, -1, 0},
    {0, -1, -1, 0}, {-1, -1, -1, 0}, {0, 0, 0, -1}, {-1, 0, 0, -1}, {0, -1, 0, -1}, {-1, -1, 0, -1},
    {0, 0, -1, -1}, {-1, 0, -1, -1}, {0, -1, -1, -1}, {-1, -1, -1, -1}};

/* The portable build: floor through a truncating conversion, as ifloor(). */
#define TURB_FN(name) name##_base
#define TURB_TARGET
#define TURB_FLOOR(v) turb_floor_base(v)
#define TURB_MASK(m) ((int)((m)[0] & 1) | (int)((m)[1] & 2) | (int)((m)[2] & 4) | (int)((m)[3] & 8))
#define TURB_CLAMP1(r) turb_clamp1_base(r)
static inline __attribute__((always_inline)) turb_vd turb_clamp1_base(turb_vd r)
{
    const turb_vd one = {1.0, 1.0, 1.0, 1.0};
    r = (turb_vd)(((turb_vm)one & (r > 1.0)) | ((turb_vm)r & ~(r > 1.0)));
    return (turb_vd)(((turb_vm)-one & (r < -1.0)) | ((turb_vm)r & ~(r < -1.0)));
}
static inline __attribute__((always_inline)) turb_vd turb_floor_base(turb_vd v)
{
    turb_vd i = __builtin_convertvector(__builtin_convertvector(v, turb_vi), turb_vd);
    return i - (turb_vd)((turb_vm)(v < i) & (turb_vm)((turb_vd){1.0, 1.0, 1.0, 1.0}));
}
#include "turbulence_impl.h"
#undef TURB_FN
#undef TURB_TARGET
#undef TURB_FLOOR
#undef TURB_MASK
#undef TURB_CLAMP1

#if defined(__x86_64__)
#  include <immintrin.h>
#  define TURB_HAVE_AVX2 1
/* floor(v) equals ifloor(v) for the lattice coordinates (|v| < 2^31, never -0). */
#  define TURB_FN(name) name##_avx2
#  define TURB_TARGET __attribute__((target("avx2")))
#  define TURB_FLOOR(v) ((turb_vd)_mm256_floor_pd((__m256d)(v)))
#  define TURB_MASK(m) _mm256_movemask_pd((__m256d)(m))
/* min(max(r, -1), 1) is the clamp for every r that is not NaN (none is) */
#  define TURB_CLAMP1(r) ((turb_vd)_mm256_min_pd(_mm256_max_pd((__m256d)(r), _mm256_set1_pd(-1.0)), \
                                                 _mm256_set1_pd(1.0)))
#  include "turbulence_impl.h"
#  undef TURB_FN
#  undef TURB_TARGET
#  undef TURB_FLOOR
#  undef TURB_MASK
#  undef TURB_CLAMP1
#endif

void isocast__turb_setup(isocast__turb *T, const uint32_t n[3], double half_width, double freq_scale,
                         uint64_t seed)
{
    uint64_t st = seed ^ 0x6a09e667f3bcc908ull;
    uint32_t m = n[0];
    double a = 1.0, f;
    int i, k;
    memset(T, 0, sizeof *T);
    memcpy(T->n, n, sizeof T->n);
    if (n[1] > m) m = n[1];
    if (n[2] > m) m = n[2];
    for (i = 0; i < 16; i++) {
        uint64_t r = splitmix64(&st);
        T->seeds[i] = (uint32_t)(r >> 32);
        for (k = 0; k < 3; k++)   /* lattice offsets in [0, 64): no octave shares a corner */
            T->offs[i][k] = (double)((r >> (k * 10)) & 1023u) / 16.0;
    }
    T->step = m > 1 ? 1.0 / (double)(m - 1) : 0.0;    /* normalised units per voxel */
    T->inv_w = 1.0 / half_width;
    T->warp_freq = TURB_WARP_FREQ * freq_scale;
    /* z_n per isotropic normalised unit */
    T->zfac = n[2] > 1 ? (double)(m - 1) / (double)(n[2] - 1) : 0.0;
    f = TURB_FREQ * freq_scale;
    for (i = 0; i < ISOCAST__TURB_MAX_OCTAVES; i++) {
        /* Octave 0 always; finer ones fade in between TURB_MIN_VOXELS_PER_CELL
         * and twice that, so the field changes smoothly with the resolution. */
        double vpc = T->step > 0.0 ? 1.0 / (f * T->step) : 1e30;   /* voxels per cell */
        double wgt = i == 0 ? 1.0 : (vpc - TURB_MIN_VOXELS_PER_CELL) / TURB_MIN_VOXELS_PER_CELL;
        if (wgt <= 0.0) break;
        if (wgt > 1.0) wgt = 1.0;
        T->ofreq[i] = f;
        T->oamp[i] = a * wgt;
        T->octaves++;
        T->amp_total += a * wgt;
        a *= TURB_GAIN;
        f *= TURB_LACUNARITY;
    }
    build_term_pairs(T->pair);
    T->path = ISOCAST__TURB_VECTOR;
#if defined(TURB_HAVE_AVX2)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) T->path = ISOCAST__TURB_AVX2;
#endif
}

int isocast__turb_path_available(int path)
{
    if (path == ISOCAST__TURB_VECTOR) return 1;
#if defined(TURB_HAVE_AVX2)
    __builtin_cpu_init();
    if (path == ISOCAST__TURB_AVX2) return __builtin_cpu_supports("avx2") != 0;
#endif
    return 0;
}

void isocast__turb_row(const isocast__turb *T, uint32_t y, uint32_t z, double *out)
{
#if defined(TURB_HAVE_AVX2)
    if (T->path == ISOCAST__TURB_AVX2) { turb_row_avx2(T, y, z, out); return; }
#endif
    turb_row_base(T, y, z, out);
}
