/* synth.c - built-in procedural volumes (isocast_volume_generate).
 *
 * Every generator computes a "natural" double value per sample from the
 * integer sample coordinates and has a natural range [a, b].  Float types
 * store the natural value; integer types store
 *     code = round((v - a) / (b - a) * maxcode), clamped to [0, maxcode]
 * (maxcode 255 for U8, 65535 for U16; I16 stores code - 32768), and the
 * suggested isovalue is mapped the same way, without rounding.
 *
 *   generator        params (0 => default)                     natural range   iso
 *   MARSCHNER_LOBB   [0] fM = 6, [1] alpha = 0.25                [0, 1]          0.5
 *   SPHERE           [0] radius fraction 0.7                     [-D, D]         0
 *   TORUS            [0] major fraction 0.5, [1] minor 0.15      [-D, D]         0
 *   NESTED_SPHERES   -                                           [-1, 1]         0.5
 *   TURBULENCE       [0] half-width of the layer 0.4 (<= 10),    [0, 1]          0.5
 *                    [1] feature frequency scale 1 (<= 1000)
 *   HEAD_PHANTOM     -                                           [0, 65535]      500
 * D is half the volume's diagonal in voxels (at least 1); values outside the
 * natural range are clamped by the integer mapping.  Parameters a generator
 * does not use must be zero (reserved for later meanings).
 *
 * Every sample depends only on the desc and its coordinates, so the bytes are
 * the same for any thread count.  Rows (y, z) are generated in parallel.
 */
#include "isocast_internal.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#  define M_PI 3.14159265358979323846
#endif

/* Size of the first isocast_generator_desc layout: everything before the
 * reserved words, which are optional.  Frozen: fields appended later do not
 * change it.                                                                 */
#define ISOCAST__GENERATOR_DESC_V1_SIZE offsetof(isocast_generator_desc, reserved32)

#define SYNTH_DEFAULT_DIM 64u
#define SYNTH_MAX_THREADS 256u

typedef struct synth synth;
/* Natural values of the row (y, z), dims[0] of them. */
typedef void (*synth_row_fn)(const synth *s, uint32_t y, uint32_t z, double *out);

struct synth {
    uint32_t      n[3];
    isocast_scalar_type type;
    synth_row_fn  row;
    double        lo, hi;           /* natural range for the integer mapping */
    double        c[3];             /* centre in voxels */
    double        p[6];             /* generator constants */
    /* turbulence */
    uint32_t      seeds[16];
    double        offs[16][3];
    int           octaves;
    double        ofreq[16], oamp[16];
    double        amp_total;        /* sum of the octave amplitudes */
    isocast_volume *v;
    unsigned char *buffers;         /* per worker: dims[0] doubles + dims[0] samples */
    size_t        buffer_stride;
};

/* ---- Marschner-Lobb ----------------------------------------------------------- */
static double ml_coord(uint32_t i, uint32_t n)
{
    return n > 1 ? -1.0 + 2.0 * (double)i / (double)(n - 1) : 0.0;
}

static void ml_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    const double fm = s->p[0], alpha = s->p[1];
    double yy = ml_coord(y, s->n[1]), zz = ml_coord(z, s->n[2]);
    double zterm = 1.0 - sin(M_PI * zz / 2.0);
    uint32_t x;
    for (x = 0; x < s->n[0]; x++) {
        double xx = ml_coord(x, s->n[0]);
        double r = sqrt(xx * xx + yy * yy);
        double rho_r = cos(2.0 * M_PI * fm * cos(M_PI * r / 2.0));
        out[x] = (zterm + alpha * (1.0 + rho_r)) / (2.0 * (1.0 + alpha));
    }
}

/* ---- spheres and torus ---------------------------------------------------------- */
static void sphere_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    double dy = (double)y - s->c[1], dz = (double)z - s->c[2];
    double yz = dy * dy + dz * dz;
    uint32_t x;
    for (x = 0; x < s->n[0]; x++) {
        double dx = (double)x - s->c[0];
        out[x] = s->p[0] - sqrt(dx * dx + yz);
    }
}

static void nested_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    double dy = (double)y - s->c[1], dz = (double)z - s->c[2];
    double yz = dy * dy + dz * dz;
    uint32_t x;
    for (x = 0; x < s->n[0]; x++) {
        double dx = (double)x - s->c[0];
        out[x] = 1.0 - sqrt(dx * dx + yz) / s->p[0];
    }
}

/* The head phantom (phantom.c) on [-1,1] per axis; p[0..2] the step per
 * voxel, p[3] the ramp width (3 voxels of the finest axis). */
static void phantom_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    double q[3];
    uint32_t x;
    q[1] = y * s->p[1] - 1.0;
    q[2] = z * s->p[2] - 1.0;
    for (x = 0; x < s->n[0]; x++) {
        q[0] = x * s->p[0] - 1.0;
        out[x] = isocast__phantom_sample(q, s->p[3], s->seeds[0]);
    }
}

static void torus_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    const double major = s->p[0], minor = s->p[1];
    double dy = (double)y - s->c[1], dz = (double)z - s->c[2];
    uint32_t x;
    for (x = 0; x < s->n[0]; x++) {
        double dx = (double)x - s->c[0];
        double q = sqrt(dx * dx + dy * dy) - major;
        out[x] = minor - sqrt(q * q + dz * dz);
    }
}

/* ---- turbulence: gradient noise, domain warping, a mixing layer ------------------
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
 * to [-1, 1], so the early exits below (when the remaining octaves cannot
 * bring the value back into [0, 1]) never change a sample.  Seeds and
 * lattice offsets come from desc->seed through splitmix64: no global state. */
#define TURB_FREQ        16.0   /* lattice cells per normalised unit, octave 0 */
#define TURB_LACUNARITY  2.0
#define TURB_GAIN        0.5
#define TURB_MAX_OCTAVES 6
#define TURB_MIN_VOXELS_PER_CELL 2.0
#define TURB_BIAS        0.3    /* B: weight of the layer's ramp against the noise */
#define TURB_SHARP       2.0    /* S: steepness of the mixed-fluid transition */
#define TURB_HALF_WIDTH  0.4    /* w, default of params[0] (normalised z) */
#define TURB_WARP_FREQ   3.0
#define TURB_WARP        0.08   /* displacement of the domain, normalised units */

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static inline uint32_t hash32(uint32_t h)
{
    h ^= h >> 16; h *= 0x7feb352du;
    h ^= h >> 15; h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

static inline double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
static inline double lerp(double a, double b, double t) { return a + t * (b - a); }
static inline double clamp1(double r) { return r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r); }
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

static inline double grad(uint32_t k, double x, double y, double z)
{
    const double *g = grad_table[k & 15u];
    return g[0] * x + g[1] * y + g[2] * z;
}

#define HX 0x8da6b343u
#define HY 0xd8163841u
#define HZ 0xcb1ab31fu

/* A point's lattice cell: fractions, fade weights and the corner hashes.  The
 * hashes are kept while consecutive points stay in one cell (most of them do:
 * octave 0 spans dozens of voxels), which changes no value.                  */
typedef struct {
    double   t[3], u[3];
    int32_t  i[3];
    int      valid;
    uint32_t h[8];
} lattice;

static inline void lattice_setup(lattice *L, double x, double y, double z, uint32_t seed)
{
    int32_t ix = ifloor(x), iy = ifloor(y), iz = ifloor(z);
    L->t[0] = x - (double)ix; L->t[1] = y - (double)iy; L->t[2] = z - (double)iz;
    L->u[0] = fade(L->t[0]); L->u[1] = fade(L->t[1]); L->u[2] = fade(L->t[2]);
    if (!L->valid || ix != L->i[0] || iy != L->i[1] || iz != L->i[2]) {
        uint32_t x0 = (uint32_t)ix * HX, x1 = x0 + HX;
        uint32_t y0 = ((uint32_t)iy * HY) ^ seed, y1 = (((uint32_t)iy + 1u) * HY) ^ seed;
        uint32_t z0 = (uint32_t)iz * HZ, z1 = z0 + HZ;
        L->h[0] = hash32(x0 ^ y0 ^ z0); L->h[1] = hash32(x1 ^ y0 ^ z0);
        L->h[2] = hash32(x0 ^ y1 ^ z0); L->h[3] = hash32(x1 ^ y1 ^ z0);
        L->h[4] = hash32(x0 ^ y0 ^ z1); L->h[5] = hash32(x1 ^ y0 ^ z1);
        L->h[6] = hash32(x0 ^ y1 ^ z1); L->h[7] = hash32(x1 ^ y1 ^ z1);
        L->i[0] = ix; L->i[1] = iy; L->i[2] = iz;
        L->valid = 1;
    }
}

/* The noise of the lattice with the gradients taken from hash bits shift..shift+3;
 * clamped to [-1, 1] so the bound used by the early exits is exact.          */
static inline double lattice_eval(const lattice *L, unsigned shift)
{
    double tx = L->t[0], ty = L->t[1], tz = L->t[2];
    double n000 = grad(L->h[0] >> shift, tx, ty, tz);
    double n100 = grad(L->h[1] >> shift, tx - 1.0, ty, tz);
    double n010 = grad(L->h[2] >> shift, tx, ty - 1.0, tz);
    double n110 = grad(L->h[3] >> shift, tx - 1.0, ty - 1.0, tz);
    double n001 = grad(L->h[4] >> shift, tx, ty, tz - 1.0);
    double n101 = grad(L->h[5] >> shift, tx - 1.0, ty, tz - 1.0);
    double n011 = grad(L->h[6] >> shift, tx, ty - 1.0, tz - 1.0);
    double n111 = grad(L->h[7] >> shift, tx - 1.0, ty - 1.0, tz - 1.0);
    double u = L->u[0], v = L->u[1], w = L->u[2];
    return clamp1(lerp(lerp(lerp(n000, n100, u), lerp(n010, n110, u), v),
                       lerp(lerp(n001, n101, u), lerp(n011, n111, u), v), w));
}

/* The layer's ramp: slope B in the middle, +-1 at its edges; monotonic. */
static inline double layer_bias(double t)
{
    return TURB_BIAS * t + (1.0 - TURB_BIAS) * t * t * t;
}

static double clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

static void turb_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    const double scale = s->p[0], inv_w = s->p[1], wf = s->p[2], zfac = s->p[4];
    const double amp = s->amp_total;
    double zn = s->n[2] > 1 ? (double)z / (double)(s->n[2] - 1) : 0.5;
    double py = (double)y * scale, pz = (double)z * scale;
    double t = (zn - 0.5) * inv_w;
    double t_slack = TURB_WARP * zfac * inv_w;       /* |displacement| <= TURB_WARP */
    const double S = TURB_SHARP;
    lattice cells[1 + TURB_MAX_OCTAVES];
    uint32_t x;
    int o;

    /* Far from the layer no noise can reach the [0, 1] band. */
    if (0.5 + S * (layer_bias(t - t_slack) - amp) > 1.0 ||
        0.5 + S * (layer_bias(t + t_slack) + amp) < 0.0) {
        double c = t > 0.0 ? 1.0 : 0.0;
        for (x = 0; x < s->n[0]; x++) out[x] = c;
        return;
    }
    memset(cells, 0, sizeof cells);
    for (x = 0; x < s->n[0]; x++) {
        double px = (double)x * scale;
        double qx, qy, qz, dz, val, rest;
        /* the warp: three noises on one lattice (different hash bits) */
        lattice_setup(&cells[0], px * wf + s->offs[0][0], py * wf + s->offs[0][1],
                      pz * wf + s->offs[0][2], s->seeds[0]);
        qx = px + TURB_WARP * lattice_eval(&cells[0], 28);
        qy = py + TURB_WARP * lattice_eval(&cells[0], 22);
        dz = TURB_WARP * lattice_eval(&cells[0], 16);
        qz = pz + dz;
        val = 0.5 + S * layer_bias(t + dz * zfac * inv_w);
        rest = S * amp;
        for (o = 0; o < s->octaves; o++) {
            double f = s->ofreq[o];
            lattice *L = &cells[1 + o];
            if (val - rest > 1.0 || val + rest < 0.0) break;   /* the clamp decides */
            lattice_setup(L, qx * f + s->offs[1 + o][0], qy * f + s->offs[1 + o][1],
                          qz * f + s->offs[1 + o][2], s->seeds[1 + o]);
            val += S * s->oamp[o] * lattice_eval(L, 28);
            rest -= S * s->oamp[o];
        }
        out[x] = clamp01(val);
    }
}

/* p[1] = 1 / w and p[3] (the frequency scale) are set by the caller. */
static void turb_setup(synth *s, uint64_t seed)
{
    uint64_t st = seed ^ 0x6a09e667f3bcc908ull;
    uint32_t m = s->n[0];
    double a = 1.0, f;
    int i, k;
    if (s->n[1] > m) m = s->n[1];
    if (s->n[2] > m) m = s->n[2];
    for (i = 0; i < 16; i++) {
        uint64_t r = splitmix64(&st);
        s->seeds[i] = (uint32_t)(r >> 32);
        for (k = 0; k < 3; k++)   /* lattice offsets in [0, 64): no octave shares a corner */
            s->offs[i][k] = (double)((r >> (k * 10)) & 1023u) / 16.0;
    }
    s->p[0] = m > 1 ? 1.0 / (double)(m - 1) : 0.0;    /* normalised units per voxel */
    s->p[2] = TURB_WARP_FREQ * s->p[3];
    /* z_n per isotropic normalised unit */
    s->p[4] = s->n[2] > 1 ? (double)(m - 1) / (double)(s->n[2] - 1) : 0.0;
    s->octaves = 0;
    s->amp_total = 0.0;
    f = TURB_FREQ * s->p[3];
    for (i = 0; i < TURB_MAX_OCTAVES; i++) {
        /* Octave 0 always; finer ones fade in between TURB_MIN_VOXELS_PER_CELL
         * and twice that, so the field changes smoothly with the resolution. */
        double vpc = s->p[0] > 0.0 ? 1.0 / (f * s->p[0]) : 1e30;   /* voxels per cell */
        double wgt = i == 0 ? 1.0 : (vpc - TURB_MIN_VOXELS_PER_CELL) / TURB_MIN_VOXELS_PER_CELL;
        if (wgt <= 0.0) break;
        if (wgt > 1.0) wgt = 1.0;
        s->ofreq[i] = f;
        s->oamp[i] = a * wgt;
        s->octaves++;
        s->amp_total += a * wgt;
        a *= TURB_GAIN;
        f *= TURB_LACUNARITY;
    }
}

/* ---- parallel rows ---------------------------------------------------------------
 * A tiny self-contained loop: chunks of rows handed out through an atomic
 * counter; the caller is worker 0.  If a thread cannot be created the others
 * simply take its share.  (Same contract as isocast__parallel_for.)          */
typedef struct {
    synth   *s;
    uint64_t n, chunk, next;
    uint32_t next_worker;
} row_loop;

static void convert_row(const synth *s, const double *val, void *dst)
{
    uint32_t x, n = s->n[0];
    double scale, maxcode = 0.0, off = 0.0;
    switch (s->type) {
    case ISOCAST_SCALAR_F32:
        for (x = 0; x < n; x++) ((float *)dst)[x] = (float)val[x];
        return;
    case ISOCAST_SCALAR_F64:
        memcpy(dst, val, n * sizeof(double));
        return;
    case ISOCAST_SCALAR_U8:  maxcode = 255.0; break;
    case ISOCAST_SCALAR_U16: maxcode = 65535.0; break;
    default:                 maxcode = 65535.0; off = -32768.0; break;
    }
    scale = maxcode / (s->hi - s->lo);
    for (x = 0; x < n; x++) {
        double c = round((val[x] - s->lo) * scale);
        c = c < 0.0 ? 0.0 : (c > maxcode ? maxcode : c);
        if (s->type == ISOCAST_SCALAR_U8) ((uint8_t *)dst)[x] = (uint8_t)c;
        else if (s->type == ISOCAST_SCALAR_U16) ((uint16_t *)dst)[x] = (uint16_t)c;
        else ((int16_t *)dst)[x] = (int16_t)(c + off);
    }
}

static void *row_worker(void *arg)
{
    row_loop *L = (row_loop *)arg;
    const synth *s = L->s;
    uint32_t w = __atomic_fetch_add(&L->next_worker, 1u, __ATOMIC_RELAXED);
    double *val = (double *)(void *)(s->buffers + (size_t)w * s->buffer_stride);
    void *native = val + s->n[0];
    for (;;) {
        uint64_t b = __atomic_fetch_add(&L->next, L->chunk, __ATOMIC_RELAXED), r, e;
        if (b >= L->n) break;
        e = b + L->chunk < L->n ? b + L->chunk : L->n;
        for (r = b; r < e; r++) {
            uint32_t y = (uint32_t)(r % s->n[1]), z = (uint32_t)(r / s->n[1]);
            s->row(s, y, z, val);
            convert_row(s, val, native);
            isocast__volume_write_row(s->v, y, z, native);
        }
    }
    return NULL;
}

static isocast_status run_rows(synth *s, uint32_t num_threads)
{
    row_loop L;
    pthread_t tid[SYNTH_MAX_THREADS];
    uint32_t started = 0, i;
    L.s = s;
    L.n = (uint64_t)s->n[1] * s->n[2];
    L.next = 0;
    L.next_worker = 0;
    if (num_threads == 0) num_threads = isocast__online_cpus();
    if (num_threads > SYNTH_MAX_THREADS) num_threads = SYNTH_MAX_THREADS;
    if ((uint64_t)num_threads > L.n) num_threads = (uint32_t)L.n;
    L.chunk = L.n / ((uint64_t)num_threads * 16u);
    if (L.chunk < 1) L.chunk = 1;
    /* Doubles first, then room for the native row (at most 8 bytes a sample). */
    s->buffer_stride = (size_t)s->n[0] * 2u * sizeof(double);
    s->buffers = (unsigned char *)malloc(s->buffer_stride * num_threads);
    if (!s->buffers)
        return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "generator row buffers");
    for (i = 1; i < num_threads; i++) {
        if (pthread_create(&tid[started], NULL, row_worker, &L) != 0) break;
        started++;
    }
    row_worker(&L);
    for (i = 0; i < started; i++) pthread_join(tid[i], NULL);
    free(s->buffers);
    s->buffers = NULL;
    return ISOCAST_OK;
}

/* ---- the public entry point ---------------------------------------------------------- */
static const char *generator_name(isocast_generator g)
{
    switch (g) {
    case ISOCAST_GEN_MARSCHNER_LOBB: return "MARSCHNER_LOBB";
    case ISOCAST_GEN_SPHERE:         return "SPHERE";
    case ISOCAST_GEN_TORUS:          return "TORUS";
    case ISOCAST_GEN_NESTED_SPHERES: return "NESTED_SPHERES";
    case ISOCAST_GEN_TURBULENCE:     return "TURBULENCE";
    case ISOCAST_GEN_HEAD_PHANTOM:   return "HEAD_PHANTOM";
    }
    return "?";
}

/* params[i] for i < used: finite and >= 0, 0 => defs[i]; the others must be zero. */
static isocast_status get_params(const isocast_generator_desc *d, int used, const double defs[],
                                 double out[])
{
    int i;
    for (i = 0; i < 4; i++) {
        double p = d->params[i];
        if (i >= used) {
            if (p != 0.0)
                return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                     "desc->params[%d] is not used by %s and must be zero", i,
                                     generator_name(d->generator));
            continue;
        }
        if (!isfinite(p) || p < 0.0)
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "desc->params[%d] = %g must be finite and positive (0: default)",
                                 i, p);
        out[i] = p != 0.0 ? p : defs[i];
    }
    return ISOCAST_OK;
}

isocast_status isocast_volume_generate(isocast_volume **out, const isocast_generator_desc *desc)
{
    isocast_generator_desc d;
    isocast_status st;
    synth s;
    double prm[4] = {0, 0, 0, 0};
    double iso, half_diag, maxcode, mapped;
    uint32_t mn;
    int a;

    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    st = isocast__read_versioned(&d, sizeof d, desc, ISOCAST__GENERATOR_DESC_V1_SIZE,
                                 "generator desc");
    if (st != ISOCAST_OK) return st;
    if (d.reserved32 || d.reserved[0] || d.reserved[1] || d.reserved[2])
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "desc->reserved fields must be zero");

    memset(&s, 0, sizeof s);
    for (a = 0; a < 3; a++) s.n[a] = d.dims[a] ? d.dims[a] : SYNTH_DEFAULT_DIM;
    mn = s.n[0] < s.n[1] ? s.n[0] : s.n[1];
    if (s.n[2] < mn) mn = s.n[2];
    half_diag = 0.0;
    for (a = 0; a < 3; a++) {
        s.c[a] = ((double)s.n[a] - 1.0) / 2.0;
        half_diag += s.c[a] * s.c[a];
    }
    half_diag = sqrt(half_diag);
    if (half_diag < 1.0) half_diag = 1.0;

    switch (d.generator) {
    case ISOCAST_GEN_MARSCHNER_LOBB: {
        static const double defs[4] = {6.0, 0.25, 0, 0};
        if ((st = get_params(&d, 2, defs, prm)) != ISOCAST_OK) return st;
        s.row = ml_row;
        s.p[0] = prm[0]; s.p[1] = prm[1];
        s.lo = 0.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_SPHERE: {
        static const double defs[4] = {0.7, 0, 0, 0};
        if ((st = get_params(&d, 1, defs, prm)) != ISOCAST_OK) return st;
        s.row = sphere_row;
        s.p[0] = prm[0] * ((double)mn - 1.0) / 2.0;
        s.lo = -half_diag; s.hi = half_diag; iso = 0.0;
        break;
    }
    case ISOCAST_GEN_TORUS: {
        static const double defs[4] = {0.5, 0.15, 0, 0};
        uint32_t mxy = s.n[0] < s.n[1] ? s.n[0] : s.n[1];
        if ((st = get_params(&d, 2, defs, prm)) != ISOCAST_OK) return st;
        s.row = torus_row;
        s.p[0] = prm[0] * ((double)mxy - 1.0) / 2.0;
        s.p[1] = prm[1] * ((double)mn - 1.0) / 2.0;
        s.lo = -half_diag; s.hi = half_diag; iso = 0.0;
        break;
    }
    case ISOCAST_GEN_NESTED_SPHERES: {
        static const double defs[4] = {0, 0, 0, 0};
        if ((st = get_params(&d, 0, defs, prm)) != ISOCAST_OK) return st;
        s.row = nested_row;
        s.p[0] = ((double)mn - 1.0) / 2.0;
        if (s.p[0] < 0.5) s.p[0] = 0.5;     /* thin volumes: keep it finite */
        s.lo = -1.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_TURBULENCE: {
        static const double defs[4] = {TURB_HALF_WIDTH, 1.0, 0, 0};
        if ((st = get_params(&d, 2, defs, prm)) != ISOCAST_OK) return st;
        if (prm[0] > 10.0 || prm[1] > 1000.0)   /* keeps every lattice coordinate small */
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "TURBULENCE: params[0] = %g (<= 10), params[1] = %g (<= 1000)",
                                 prm[0], prm[1]);
        s.row = turb_row;
        s.p[1] = 1.0 / prm[0];
        s.p[3] = prm[1];
        s.lo = 0.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_HEAD_PHANTOM: {
        static const double defs[4] = {0, 0, 0, 0};
        double hmin = 2.0;
        if ((st = get_params(&d, 0, defs, prm)) != ISOCAST_OK) return st;
        s.row = phantom_row;
        for (a = 0; a < 3; a++) {
            s.p[a] = s.n[a] > 1 ? 2.0 / (double)(s.n[a] - 1) : 1.0;
            if (s.p[a] < hmin) hmin = s.p[a];
        }
        s.p[3] = 3.0 * hmin;
        s.seeds[0] = (uint32_t)(d.seed ^ (d.seed >> 32));
        /* the values are CT-like numbers: u16 stores them as they are */
        s.lo = 0.0; s.hi = 65535.0; iso = 500.0;
        break;
    }
    default:
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "unknown generator %d", (int)d.generator);
    }

    s.type = d.type ? d.type
                    : (d.generator == ISOCAST_GEN_TURBULENCE ? ISOCAST_SCALAR_U8
                       : d.generator == ISOCAST_GEN_HEAD_PHANTOM ? ISOCAST_SCALAR_U16 : ISOCAST_SCALAR_F32);
    if (isocast_scalar_size(s.type) == 0)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "unknown scalar type %d", (int)s.type);
    st = isocast__volume_alloc(&s.v, s.n, s.type, NULL, NULL);
    if (st != ISOCAST_OK) return st;
    if (d.generator == ISOCAST_GEN_TURBULENCE) turb_setup(&s, d.seed);

    st = run_rows(&s, d.num_threads);
    if (st != ISOCAST_OK) {
        isocast_volume_release(s.v);
        return st;
    }
    isocast__volume_finish(s.v);

    switch (s.type) {
    case ISOCAST_SCALAR_U8:  maxcode = 255.0; break;
    case ISOCAST_SCALAR_U16:
    case ISOCAST_SCALAR_I16: maxcode = 65535.0; break;
    default:                 maxcode = 0.0; break;
    }
    mapped = iso;
    if (maxcode > 0.0) {
        mapped = (iso - s.lo) / (s.hi - s.lo) * maxcode;
        if (s.type == ISOCAST_SCALAR_I16) mapped -= 32768.0;
    }
    s.v->suggested_iso = mapped;
    *out = s.v;
    return ISOCAST_OK;
}
