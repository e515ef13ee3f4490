/* synth.c - built-in procedural volumes (isocast_volume_generate).
 *
 * Every generator computes a "natural" double value per sample from the
 * integer sample coordinates and has a natural range [a, b].  Float types
 * store the natural value; integer types store
 *     code = round((v - a) / (b - a) * maxcode), clamped to [0, maxcode]
 * (maxcode 255 for U8, 65535 for U16; I16 stores code - 32768), and the
 * suggested isovalue is mapped the same way, without rounding.
 *
 *   generator        params: 0 => default, else within [min, max]     natural range   iso
 *   MARSCHNER_LOBB   [0] fM 6 [1e-6, 1e4], [1] alpha 0.25 [1e-6, 1e6]   [0, 1]          0.5
 *   SPHERE           [0] radius fraction 0.7 [1e-6, 1e3]                [-D, D]         0
 *   TORUS            [0] major fraction 0.5 [1e-6, 1e3],                [-D, D]         0
 *                    [1] minor fraction 0.15 [1e-6, 1e3]
 *   NESTED_SPHERES   -                                                  [-1, 1]         0.5
 *   TURBULENCE       [0] half-width of the layer 0.4 [1e-6, 10],        [0, 1]          0.5
 *                    [1] feature frequency scale 1 [1e-6, 1e3]
 *   HEAD_PHANTOM     -                                                  [0, 65535]      500
 * D is half the volume's diagonal in voxels (at least 1); values outside the
 * natural range are clamped by the integer mapping.  Parameters a generator
 * does not use must be zero (reserved for later meanings).  The ranges keep
 * every intermediate value finite and far from overflow (the largest radius
 * is 1e3 * 32767 voxels; turbulence lattice coordinates stay below 2^20 and
 * its layer ramp below 1e30), so a generated volume never holds a NaN or an
 * infinity: isocast_volume_generate checks that before returning it.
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
    uint32_t      seed32;           /* head phantom */
    isocast__turb turb;             /* turbulence */
    isocast_volume *v;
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
        out[x] = isocast__phantom_sample(q, s->p[3], s->seed32);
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

/* ---- turbulence (turbulence.c) ------------------------------------------------------ */
static void turb_row(const synth *s, uint32_t y, uint32_t z, double *out)
{
    isocast__turb_row(&s->turb, y, z, out);
}

/* ---- rows in parallel (pool.c) -------------------------------------------------------
 * Rows (y, z) are independent: each chunk of rows gets its own buffers.    */
/* The stored values' range, as isocast__volume_finish would find it. */
typedef struct { double lo, hi; uint64_t bad; } row_stats;

static void stats_add(row_stats *st, double v)
{
    if (!isfinite(v)) { st->bad++; return; }
    if (v < st->lo) st->lo = v;
    if (v > st->hi) st->hi = v;
}

/* round() for 0 <= x <= 65535, without a libm call: the fraction is exact. */
static double round_code(double x)
{
    double i = (double)(int32_t)x;
    return i + (x - i >= 0.5 ? 1.0 : 0.0);
}

static void convert_row(const synth *s, const double *val, void *dst, row_stats *st)
{
    uint32_t x, n = s->n[0];
    double scale, maxcode = 0.0, off = 0.0;
    switch (s->type) {
    case ISOCAST_SCALAR_F32:
        for (x = 0; x < n; x++) {
            ((float *)dst)[x] = (float)val[x];
            stats_add(st, (double)((float *)dst)[x]);
        }
        return;
    case ISOCAST_SCALAR_F64:
        memcpy(dst, val, n * sizeof(double));
        for (x = 0; x < n; x++) stats_add(st, val[x]);
        return;
    case ISOCAST_SCALAR_U8:  maxcode = 255.0; break;
    case ISOCAST_SCALAR_U16: maxcode = 65535.0; break;
    default:                 maxcode = 65535.0; off = -32768.0; break;
    }
    scale = maxcode / (s->hi - s->lo);
    /* clamped first, then rounded: the same code as round then clamp (the
     * bounds are integers), and a NaN (never produced: the parameters are
     * validated) still becomes a code, not a cast; codes are finite */
#define SYNTH_CODES(T)                                                  \
    for (x = 0; x < n; x++) {                                           \
        double c = (val[x] - s->lo) * scale;                            \
        if (!(c >= 0.0)) c = 0.0;                                       \
        else if (c > maxcode) c = maxcode;                              \
        c = round_code(c) + off;                                        \
        ((T *)dst)[x] = (T)c;                                           \
        lo = c < lo ? c : lo;                                           \
        hi = c > hi ? c : hi;                                           \
    }
    {
        double lo = st->lo, hi = st->hi;
        if (s->type == ISOCAST_SCALAR_U8) { SYNTH_CODES(uint8_t) }
        else if (s->type == ISOCAST_SCALAR_U16) { SYNTH_CODES(uint16_t) }
        else { SYNTH_CODES(int16_t) }
        st->lo = lo;
        st->hi = hi;
    }
#undef SYNTH_CODES
}

typedef struct {
    const synth    *s;
    int             failed;   /* a chunk could not get its buffers */
    pthread_mutex_t lock;     /* guards range */
    row_stats       range;
} row_job;

static void rows_range(void *ctx, uint64_t begin, uint64_t end)
{
    row_job *job = (row_job *)ctx;
    const synth *s = job->s;
    /* the natural values, then the native row (at most 8 bytes a sample) */
    double *val = (double *)malloc((size_t)s->n[0] * 2u * sizeof(double));
    row_stats st = {INFINITY, -INFINITY, 0};
    uint64_t r;
    if (!val) {
        __atomic_store_n(&job->failed, 1, __ATOMIC_RELAXED);
        return;
    }
    for (r = begin; r < end; r++) {
        uint32_t y = (uint32_t)(r % s->n[1]), z = (uint32_t)(r / s->n[1]);
        s->row(s, y, z, val);
        convert_row(s, val, val + s->n[0], &st);
        isocast__volume_write_row(s->v, y, z, val + s->n[0]);
    }
    free(val);
    pthread_mutex_lock(&job->lock);
    if (st.lo < job->range.lo) job->range.lo = st.lo;
    if (st.hi > job->range.hi) job->range.hi = st.hi;
    job->range.bad += st.bad;
    pthread_mutex_unlock(&job->lock);
}

/* Generates every row and records the stored values' range in the volume. */
static isocast_status run_rows(synth *s, uint32_t num_threads)
{
    row_job job;
    isocast_status st;
    job.s = s;
    job.failed = 0;
    job.range.lo = INFINITY;
    job.range.hi = -INFINITY;
    job.range.bad = 0;
    pthread_mutex_init(&job.lock, NULL);
    if (num_threads > SYNTH_MAX_THREADS) num_threads = SYNTH_MAX_THREADS;
    st = isocast__parallel_for((uint64_t)s->n[1] * s->n[2], num_threads, rows_range, &job);
    pthread_mutex_destroy(&job.lock);
    if (st != ISOCAST_OK) return st;
    if (job.failed) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "generator row buffers");
    isocast__volume_set_range(s->v, job.range.lo, job.range.hi, job.range.bad);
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

/* One parameter: its default (for 0) and its accepted range. */
typedef struct { const char *name; double def, min, max; } param_spec;

/* params[i] for the generator's n parameters: 0 => the default, else within
 * [min, max] (which excludes NaN and the infinities); the others must be zero. */
static isocast_status get_params(const isocast_generator_desc *d, int n, const param_spec spec[],
                                 double out[])
{
    int i;
    for (i = 0; i < 4; i++) {
        double p = d->params[i];
        if (i >= n) {
            if (p != 0.0)
                return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                     "desc->params[%d] = %g is not used by %s and must be zero", i, p,
                                     generator_name(d->generator));
            continue;
        }
        if (p == 0.0) { out[i] = spec[i].def; continue; }
        if (!(p >= spec[i].min && p <= spec[i].max))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT,
                                 "%s: desc->params[%d] (%s) = %g must be 0 (default %g) or within [%g, %g]",
                                 generator_name(d->generator), i, spec[i].name, p, spec[i].def,
                                 spec[i].min, spec[i].max);
        out[i] = p;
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
        static const param_spec spec[2] = {{"fM", 6.0, 1e-6, 1e4}, {"alpha", 0.25, 1e-6, 1e6}};
        if ((st = get_params(&d, 2, spec, prm)) != ISOCAST_OK) return st;
        s.row = ml_row;
        s.p[0] = prm[0]; s.p[1] = prm[1];
        s.lo = 0.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_SPHERE: {
        static const param_spec spec[1] = {{"radius fraction", 0.7, 1e-6, 1e3}};
        if ((st = get_params(&d, 1, spec, prm)) != ISOCAST_OK) return st;
        s.row = sphere_row;
        s.p[0] = prm[0] * ((double)mn - 1.0) / 2.0;
        s.lo = -half_diag; s.hi = half_diag; iso = 0.0;
        break;
    }
    case ISOCAST_GEN_TORUS: {
        static const param_spec spec[2] = {{"major radius fraction", 0.5, 1e-6, 1e3},
                                           {"minor radius fraction", 0.15, 1e-6, 1e3}};
        uint32_t mxy = s.n[0] < s.n[1] ? s.n[0] : s.n[1];
        if ((st = get_params(&d, 2, spec, prm)) != ISOCAST_OK) return st;
        s.row = torus_row;
        s.p[0] = prm[0] * ((double)mxy - 1.0) / 2.0;
        s.p[1] = prm[1] * ((double)mn - 1.0) / 2.0;
        s.lo = -half_diag; s.hi = half_diag; iso = 0.0;
        break;
    }
    case ISOCAST_GEN_NESTED_SPHERES: {
        if ((st = get_params(&d, 0, NULL, prm)) != ISOCAST_OK) return st;
        s.row = nested_row;
        s.p[0] = ((double)mn - 1.0) / 2.0;
        if (s.p[0] < 0.5) s.p[0] = 0.5;     /* thin volumes: keep it finite */
        s.lo = -1.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_TURBULENCE: {
        static const param_spec spec[2] = {{"half-width of the layer", 0.4, 1e-6, 10.0},
                                           {"feature frequency scale", 1.0, 1e-6, 1e3}};
        if ((st = get_params(&d, 2, spec, prm)) != ISOCAST_OK) return st;
        s.row = turb_row;
        s.lo = 0.0; s.hi = 1.0; iso = 0.5;
        break;
    }
    case ISOCAST_GEN_HEAD_PHANTOM: {
        double hmin = 2.0;
        if ((st = get_params(&d, 0, NULL, prm)) != ISOCAST_OK) return st;
        s.row = phantom_row;
        for (a = 0; a < 3; a++) {
            s.p[a] = s.n[a] > 1 ? 2.0 / (double)(s.n[a] - 1) : 1.0;
            if (s.p[a] < hmin) hmin = s.p[a];
        }
        s.p[3] = 3.0 * hmin;
        s.seed32 = (uint32_t)(d.seed ^ (d.seed >> 32));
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
    if (d.generator == ISOCAST_GEN_TURBULENCE) isocast__turb_setup(&s.turb, s.n, prm[0], prm[1], d.seed);

    st = run_rows(&s, d.num_threads);
    if (st != ISOCAST_OK) {
        isocast_volume_release(s.v);
        return st;
    }
    if (s.v->nonfinite) {   /* the parameter ranges exclude this: a bug if it happens */
        uint64_t bad = s.v->nonfinite;
        isocast_volume_release(s.v);
        return isocast__fail(ISOCAST_ERR_INTERNAL, "%s produced %llu non-finite samples",
                             generator_name(d.generator), (unsigned long long)bad);
    }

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
