/* test_layers.c - translucent layers: every crossing along a ray is one
 * composited layer at every accuracy level and precision, even where the
 * coarse levels' brackets are wide (grazing rays through a quantised
 * surface).  The reference counts the class changes of the trilinear
 * interpolant along each ray by dense sampling, written here from the
 * samples (independent of the library's traversal and solver). */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N 49
#define W 64
#define H 64
#define MAX_LAYERS 6

static double sample(const double *s, int x, int y, int z)
{
    x = x < 0 ? 0 : (x > N - 1 ? N - 1 : x);
    y = y < 0 ? 0 : (y > N - 1 ? N - 1 : y);
    z = z < 0 ? 0 : (z > N - 1 ? N - 1 : z);
    return s[x + N * (y + N * z)];
}

static double interp(const double *s, double x, double y, double z)
{
    int i = (int)floor(x), j = (int)floor(y), k = (int)floor(z);
    double u, v, w, c[8];
    int n;
    if (i > N - 2) i = N - 2;
    if (j > N - 2) j = N - 2;
    if (k > N - 2) k = N - 2;
    u = x - i; v = y - j; w = z - k;
    for (n = 0; n < 8; n++) c[n] = sample(s, i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2));
    return (1 - w) * ((1 - v) * ((1 - u) * c[0] + u * c[1]) + v * ((1 - u) * c[2] + u * c[3])) +
           w * ((1 - v) * ((1 - u) * c[4] + u * c[5]) + v * ((1 - u) * c[6] + u * c[7]));
}

/* Crossings of f >= iso along the ray o + t d inside the volume; -1 if two
 * lie closer than `gap` (layers that close merge by design, or the sampling
 * cannot tell). */
static int crossings(const double *s, double iso, const double o[3], const double d[3], double gap)
{
    const double step = 1e-3;
    double t0 = 0.0, t1 = INFINITY, t, last = -1.0;
    int a, inside, n = 0;
    for (a = 0; a < 3; a++) {
        double tn, tf;
        if (d[a] == 0.0) {
            if (o[a] < 0.0 || o[a] > N - 1) return 0;
            continue;
        }
        tn = (0.0 - o[a]) / d[a];
        tf = (N - 1 - o[a]) / d[a];
        if (tn > tf) { double tt = tn; tn = tf; tf = tt; }
        if (tn > t0) t0 = tn;
        if (tf < t1) t1 = tf;
    }
    if (!(t1 > t0)) return 0;
#define AT(t) interp(s, o[0] + (t) * d[0], o[1] + (t) * d[1], o[2] + (t) * d[2])
    inside = AT(t0) >= iso;
    for (t = t0 + step; t <= t1; t += step) {
        int in = AT(t) >= iso;
        if (in == inside) continue;
        if (last >= 0.0 && t - last < gap) return -1;
        last = t;
        inside = in;
        n++;
    }
#undef AT
    return n;
}

static void normalize(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= l; v[1] /= l; v[2] /= l;
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static int layers_of_alpha(uint8_t a)
{
    int k;
    for (k = 0; k <= MAX_LAYERS; k++) {
        double cov = 1.0 - pow(0.5, k);
        if (a == (uint8_t)(cov * 255.0 + 0.5)) return k;
    }
    return -1;
}

static void every_crossing_is_a_layer(void **state)
{
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    double *s = (double *)malloc(sizeof(double) * N * N * N), iso = 128.0;
    uint8_t *rgba = (uint8_t *)malloc(W * H * 4);
    int *want = (int *)malloc(sizeof(int) * W * H);
    int lv, prec, px, py, i, checked = 0;
    (void)state;
    gd.generator = ISOCAST_GEN_SPHERE;
    gd.dims[0] = gd.dims[1] = gd.dims[2] = N;
    gd.type = ISOCAST_SCALAR_U8;
    assert_ok(isocast_volume_generate(&v, &gd));
    for (i = 0; i < N * N * N; i++) assert_ok(isocast_volume_get_value(v, i % N, i / N % N, i / N / N, &s[i]));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_MAX_LAYERS, MAX_LAYERS));
    {
        /* orthographic, obliquely through the cells (the interpolant along a ray
         * is then a true cubic in each cell) */
        isocast_vec3f eye = {-20.0f, 14.0f, 17.0f}, target = {24.0f, 24.0f, 24.0f}, up = {0.0f, 0.0f, 1.0f};
        isocast_isosurface surf = {128.0, {1.0f, 1.0f, 1.0f}, 0.5f};
        assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, eye));
        assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, target));
        assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
        assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 48.0));
        assert_ok(isocast_renderer_set_isosurfaces(r, &surf, 1, sizeof surf));
    }
    {
        /* the camera's rays, rebuilt here: orthographic, 48 units tall */
        double eye[3] = {-20.0, 14.0, 17.0}, f[3], rt[3], u[3], up[3] = {0.0, 0.0, 1.0};
        f[0] = 24.0 - eye[0]; f[1] = 24.0 - eye[1]; f[2] = 24.0 - eye[2];
        normalize(f);
        cross(f, up, rt);
        normalize(rt);
        cross(rt, f, u);
        for (py = 0; py < H; py++)
            for (px = 0; px < W; px++) {
                double sx = (2.0 * (px + 0.5) / W - 1.0) * 24.0, sy = (1.0 - 2.0 * (py + 0.5) / H) * 24.0, o[3];
                int a, n;
                for (a = 0; a < 3; a++) o[a] = eye[a] + sx * rt[a] + sy * u[a];
                n = crossings(s, iso, o, f, 0.02);
                want[py * W + px] = n > MAX_LAYERS ? MAX_LAYERS : n;
            }
    }
    for (lv = ISOCAST_ACCURACY_FAST; lv <= ISOCAST_ACCURACY_EXACT; lv++)
        for (prec = ISOCAST_PRECISION_FLOAT; prec <= ISOCAST_PRECISION_DOUBLE; prec++) {
            int32_t got;
            int wrong = 0;
            assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_ACCURACY, lv));
            assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_PRECISION, prec));
            assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_ACCURACY, &got));
            assert_int_equal(got, lv);
            assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
            assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, W * H * 4));
            for (py = 0; py < H; py++)
                for (px = 0; px < W; px++) {
                    int w = want[py * W + px], have = layers_of_alpha(rgba[4 * (py * W + px) + 3]);
                    if (w < 0) continue;
                    checked++;
                    if (have != w && wrong++ < 5)
                        print_message("level %d precision %d pixel (%d,%d): %d layers, the field crosses %d times\n",
                                      lv, prec, px, py, have, w);
                }
            if (wrong) fail_msg("level %d precision %d: %d pixels lost or gained layers", lv, prec, wrong);
        }
    assert_true(checked > 4 * W * H);
    free(s);
    free(want);
    free(rgba);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_crossing_is_a_layer),
    };
    return cmocka_run_group_tests_name("layers", tests, NULL, NULL);
}
