/* test_turbulence_wb.c - the vectorised TURBULENCE rows (every instruction
 * set this CPU runs) against a plain reference written here: the generator's
 * definition one sample at a time, as its first implementation computed it.
 * Rows must agree bit for bit (white box: isocast__turb_*). */
#include "testutil.h"
#include "isocast_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the reference ------------------------------------------------------------------ */
#define R_FREQ 16.0
#define R_BIAS 0.3
#define R_SHARP 2.0
#define R_WARP_FREQ 3.0
#define R_WARP 0.08

typedef struct {
    uint32_t n[3];
    double   scale, inv_w, wf, zfac, amp;
    uint32_t seeds[16];
    double   offs[16][3];
    int      octaves;
    double   ofreq[6], oamp[6];
} ref_turb;

static uint64_t r_splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint32_t r_hash(uint32_t h)
{
    h ^= h >> 16; h *= 0x7feb352du;
    h ^= h >> 15; h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

static double r_fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
static double r_lerp(double a, double b, double t) { return a + t * (b - a); }
static double r_bias(double t) { return R_BIAS * t + (1.0 - R_BIAS) * t * t * t; }

static const double r_grad[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {0, -1, 1}, {-1, 1, 0}, {0, -1, -1}};

static double r_dot(uint32_t k, double x, double y, double z)
{
    const double *g = r_grad[k & 15u];
    return g[0] * x + g[1] * y + g[2] * z;
}

/* Gradient noise at (x, y, z) with the gradient picked by hash bits shift..shift+3. */
static double r_noise(double x, double y, double z, uint32_t seed, unsigned shift)
{
    int32_t ix = (int32_t)floor(x), iy = (int32_t)floor(y), iz = (int32_t)floor(z);
    double tx = x - ix, ty = y - iy, tz = z - iz, u = r_fade(tx), v = r_fade(ty), w = r_fade(tz), r;
    uint32_t x0 = (uint32_t)ix * 0x8da6b343u, x1 = x0 + 0x8da6b343u;
    uint32_t y0 = ((uint32_t)iy * 0xd8163841u) ^ seed, y1 = (((uint32_t)iy + 1u) * 0xd8163841u) ^ seed;
    uint32_t z0 = (uint32_t)iz * 0xcb1ab31fu, z1 = z0 + 0xcb1ab31fu;
    double n000 = r_dot(r_hash(x0 ^ y0 ^ z0) >> shift, tx, ty, tz);
    double n100 = r_dot(r_hash(x1 ^ y0 ^ z0) >> shift, tx - 1.0, ty, tz);
    double n010 = r_dot(r_hash(x0 ^ y1 ^ z0) >> shift, tx, ty - 1.0, tz);
    double n110 = r_dot(r_hash(x1 ^ y1 ^ z0) >> shift, tx - 1.0, ty - 1.0, tz);
    double n001 = r_dot(r_hash(x0 ^ y0 ^ z1) >> shift, tx, ty, tz - 1.0);
    double n101 = r_dot(r_hash(x1 ^ y0 ^ z1) >> shift, tx - 1.0, ty, tz - 1.0);
    double n011 = r_dot(r_hash(x0 ^ y1 ^ z1) >> shift, tx, ty - 1.0, tz - 1.0);
    double n111 = r_dot(r_hash(x1 ^ y1 ^ z1) >> shift, tx - 1.0, ty - 1.0, tz - 1.0);
    r = r_lerp(r_lerp(r_lerp(n000, n100, u), r_lerp(n010, n110, u), v),
               r_lerp(r_lerp(n001, n101, u), r_lerp(n011, n111, u), v), w);
    return r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r);
}

static void ref_setup(ref_turb *R, const uint32_t n[3], double w, double fscale, uint64_t seed)
{
    uint64_t st = seed ^ 0x6a09e667f3bcc908ull;
    uint32_t m = n[0];
    double a = 1.0, f;
    int i, k;
    memset(R, 0, sizeof *R);
    memcpy(R->n, n, sizeof R->n);
    if (n[1] > m) m = n[1];
    if (n[2] > m) m = n[2];
    for (i = 0; i < 16; i++) {
        uint64_t r = r_splitmix(&st);
        R->seeds[i] = (uint32_t)(r >> 32);
        for (k = 0; k < 3; k++) R->offs[i][k] = (double)((r >> (k * 10)) & 1023u) / 16.0;
    }
    R->scale = m > 1 ? 1.0 / (double)(m - 1) : 0.0;
    R->inv_w = 1.0 / w;
    R->wf = R_WARP_FREQ * fscale;
    R->zfac = n[2] > 1 ? (double)(m - 1) / (double)(n[2] - 1) : 0.0;
    f = R_FREQ * fscale;
    for (i = 0; i < 6; i++) {
        double vpc = R->scale > 0.0 ? 1.0 / (f * R->scale) : 1e30;
        double wgt = i == 0 ? 1.0 : (vpc - 2.0) / 2.0;
        if (wgt <= 0.0) break;
        if (wgt > 1.0) wgt = 1.0;
        R->ofreq[i] = f;
        R->oamp[i] = a * wgt;
        R->octaves++;
        R->amp += a * wgt;
        a *= 0.5;
        f *= 2.0;
    }
}

/* One sample, with no shortcut: all octaves, then the clamp. */
static double ref_sample(const ref_turb *R, uint32_t x, uint32_t y, uint32_t z)
{
    double zn = R->n[2] > 1 ? (double)z / (double)(R->n[2] - 1) : 0.5;
    double px = x * R->scale, py = y * R->scale, pz = z * R->scale, t = (zn - 0.5) * R->inv_w;
    double wx = px * R->wf + R->offs[0][0], wy = py * R->wf + R->offs[0][1], wz = pz * R->wf + R->offs[0][2];
    double qx = px + R_WARP * r_noise(wx, wy, wz, R->seeds[0], 28);
    double qy = py + R_WARP * r_noise(wx, wy, wz, R->seeds[0], 22);
    double dz = R_WARP * r_noise(wx, wy, wz, R->seeds[0], 16), qz = pz + dz;
    double val = 0.5 + R_SHARP * r_bias(t + dz * R->zfac * R->inv_w);
    int o;
    for (o = 0; o < R->octaves; o++) {
        double f = R->ofreq[o];
        val += R_SHARP * R->oamp[o] *
               r_noise(qx * f + R->offs[1 + o][0], qy * f + R->offs[1 + o][1], qz * f + R->offs[1 + o][2],
                       R->seeds[1 + o], 28);
    }
    return val < 0.0 ? 0.0 : (val > 1.0 ? 1.0 : val);
}

/* ---- the comparison ------------------------------------------------------------------ */
/* Every row of an n volume on every path, bit for bit.  (The library stops
 * adding octaves once the clamp decides; the reference never does, so this
 * also checks that those early exits change nothing.) */
static void compare(const uint32_t n[3], double w, double fscale, uint64_t seed, uint32_t row_step)
{
    static const int paths[] = {ISOCAST__TURB_VECTOR, ISOCAST__TURB_AVX2};
    isocast__turb T;
    ref_turb R;
    double *got = (double *)malloc(sizeof(double) * n[0]), *want = (double *)malloc(sizeof(double) * n[0]);
    uint32_t x, y, z;
    size_t p;
    assert_non_null(got);
    assert_non_null(want);
    isocast__turb_setup(&T, n, w, fscale, seed);
    ref_setup(&R, n, w, fscale, seed);
    assert_int_equal(T.octaves, R.octaves);
    for (p = 0; p < sizeof paths / sizeof paths[0]; p++) {
        if (!isocast__turb_path_available(paths[p])) {
            print_message("# path %d not available on this CPU\n", paths[p]);
            continue;
        }
        T.path = paths[p];
        for (z = 0; z < n[2]; z += row_step)
            for (y = 0; y < n[1]; y += row_step) {
                isocast__turb_row(&T, y, z, got);
                for (x = 0; x < n[0]; x++) want[x] = ref_sample(&R, x, y, z);
                for (x = 0; x < n[0]; x++)
                    if (memcmp(&got[x], &want[x], sizeof got[x]) != 0)
                        fail_msg("%ux%ux%u w %g f %g seed %llu path %d: sample (%u,%u,%u) = %.17g, reference %.17g",
                                 n[0], n[1], n[2], w, fscale, (unsigned long long)seed, paths[p], x, y, z, got[x],
                                 want[x]);
            }
    }
    free(got);
    free(want);
}

static void rows_match_the_reference(void **state)
{
    static const uint32_t fixed[][3] = {{1, 1, 1}, {2, 3, 5}, {7, 1, 9}, {64, 64, 64}, {1100, 5, 41}, {2048, 3, 24}};
    uint64_t rng = 77;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof fixed / sizeof fixed[0]; i++) compare(fixed[i], 0.4, 1.0, i, 1);
    /* random sizes (row lengths of every remainder modulo 4), layer widths,
     * frequency scales (up to the 1e3 limit: cells of a fraction of a voxel,
     * many cells inside one group of 4) and seeds */
    for (i = 0; i < 40; i++) {
        uint32_t n[3];
        double w = exp(log(1e-6) + (log(10.0) - log(1e-6)) * tu_uniform(&rng));
        double f = exp(log(1e-6) + (log(1e3) - log(1e-6)) * tu_uniform(&rng));
        n[0] = 1 + (uint32_t)(tu_uniform(&rng) * 300.0);
        n[1] = 1 + (uint32_t)(tu_uniform(&rng) * 12.0);
        n[2] = 1 + (uint32_t)(tu_uniform(&rng) * 40.0);
        if (i % 4 == 0) f = 1.0 + 10.0 * tu_uniform(&rng);
        compare(n, w, f, tu_rand(&rng), 1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rows_match_the_reference),
    };
    return cmocka_run_group_tests_name("turbulence", tests, NULL, NULL);
}
