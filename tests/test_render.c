/* test_render.c - whole frames through the public API against analytic answers. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W 96
#define H 80

typedef struct { double c[3], r; } sphere_params;

static double sphere_field(double x, double y, double z, void *ud)
{
    const sphere_params *p = (const sphere_params *)ud;
    double dx = x - p->c[0], dy = y - p->c[1], dz = z - p->c[2];
    return p->r - sqrt(dx * dx + dy * dy + dz * dz);
}

static double plane_x(double x, double y, double z, void *ud) { (void)y; (void)z; (void)ud; return x; }

static isocast_renderer *make_renderer(isocast_volume *v, uint32_t block, isocast_index **x_out)
{
    isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
    isocast_renderer *r = NULL;
    d.block_size = block;
    assert_ok(isocast_index_build(x_out, v, &d));
    assert_ok(isocast_renderer_create(&r, *x_out));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS,
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL)));
    return r;
}

static void set_vec(isocast_renderer *r, isocast_param p, double x, double y, double z)
{
    isocast_vec3f v;
    v.x = (float)x; v.y = (float)y; v.z = (float)z;
    assert_ok(isocast_renderer_set_vec3(r, p, v));
}

/* Orthographic view down -z through the sphere's centre: pixel (px,py) looks
 * along the line at offset (sx, sy) from the centre, so it hits iff
 * sx^2 + sy^2 <= R^2.  The trilinear sphere differs from the analytic one only
 * near the silhouette (by ~h^2/8R), so mismatches must stay within a pixel. */
static void sphere_mask_matches_projection(void **state)
{
    sphere_params p = {{20.3, 19.6, 21.1}, 13.2};
    isocast_volume *v = tu_volume_f32(42, 40, 44, sphere_field, &p);
    const double ortho_h = 40.0, pix = ortho_h / H;
    float *depth = (float *)malloc(sizeof(float) * W * H);
    float *normal = (float *)malloc(sizeof(float) * 3 * W * H);
    uint32_t block;
    (void)state;
    for (block = 4; block <= 8; block += 4) {
        isocast_index *x = NULL;
        isocast_renderer *r = make_renderer(v, block, &x);
        int px, py, inside = 0, hit_inside = 0;
        set_vec(r, ISOCAST_PARAM_CAMERA_EYE, p.c[0], p.c[1], p.c[2] + 60.0);
        set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, p.c[0], p.c[1], p.c[2]);
        set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 1.0, 0.0);
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)ortho_h));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, sizeof(float) * W * H));
        assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_NORMAL, normal, sizeof(float) * 3 * W * H));
        for (py = 0; py < H; py++)
            for (px = 0; px < W; px++) {
                /* ortho_h is the image height; the camera eye sits at (cx, cy) */
                double sx = (2.0 * (px + 0.5) / W - 1.0) * 0.5 * ortho_h * W / H;
                double sy = (1.0 - 2.0 * (py + 0.5) / H) * 0.5 * ortho_h;
                double rho = sqrt(sx * sx + sy * sy);
                int want = rho <= p.r, got = depth[py * W + px] != INFINITY;
                if (got != want && fabs(rho - p.r) > pix)
                    fail_msg("pixel (%d,%d) at %.3f voxels from the axis: hit %d, expected %d", px, py, rho, got, want);
                if (rho < p.r - pix) {
                    /* depth: the top of the sphere at distance 60 - sqrt(R^2 - rho^2); the
                     * trilinear sphere is within 0.05 voxel radially, which the slope magnifies */
                    double dz = 60.0 - sqrt(p.r * p.r - rho * rho), tol = 0.05 * p.r / sqrt(p.r * p.r - rho * rho);
                    const float *n = normal + 3 * (py * W + px);
                    inside++;
                    hit_inside += got;
                    if (!(fabs(depth[py * W + px] - dz) < tol)) fail_msg("depth %.5f expected %.5f at rho %.3f", depth[py * W + px], dz, rho);
                    /* normals face the eye (+z) and match the sphere's to a few degrees */
                    assert_true(n[2] > 0.0f);
                    assert_true(fabs(n[0] * sx / p.r + n[1] * sy / p.r + n[2] * sqrt(p.r * p.r - rho * rho) / p.r - 1.0) < 0.01);
                }
            }
        assert_true(inside > 1000);
        assert_int_equal(hit_inside, inside);
        isocast_renderer_release(r);
        isocast_index_release(x);
    }
    free(depth);
    free(normal);
    isocast_volume_release(v);
}

/* f = x, iso 5.5: perspective rays from x = -10 hit the plane x = 5.5 where they
 * enter the volume at x < 5.5; rays that enter at x >= 5.5 start inside the solid
 * and never leave it.  Depth is the distance along the unit ray. */
static void plane_depth(void **state)
{
    isocast_volume *v = tu_volume_f32(16, 16, 16, plane_x, NULL);
    isocast_index *x = NULL;
    isocast_renderer *r = make_renderer(v, 4, &x);
    float *depth = (float *)malloc(sizeof(float) * W * H);
    const double eye[3] = {-10.0, 7.3, 8.1}, iso = 5.5;
    double f[3] = {1.0, 0.0, 0.0}, up[3] = {0.0, 0.0, 1.0}, right[3], half_h = tan(25.0 * 3.14159265358979323846 / 180.0);
    int px, py, hits = 0;
    (void)state;
    right[0] = f[1] * up[2] - f[2] * up[1]; right[1] = f[2] * up[0] - f[0] * up[2]; right[2] = f[0] * up[1] - f[1] * up[0];
    set_vec(r, ISOCAST_PARAM_CAMERA_EYE, eye[0], eye[1], eye[2]);
    set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, 0.0, eye[1], eye[2]);
    set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 0.0, 1.0);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY, 50.0f));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, (float)iso));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, sizeof(float) * W * H));
    for (py = 0; py < H; py++)
        for (px = 0; px < W; px++) {
            double sx = (2.0 * (px + 0.5) / W - 1.0) * half_h * W / H, sy = (1.0 - 2.0 * (py + 0.5) / H) * half_h;
            double d[3], len = 0.0, t, p[3];
            int a, want = 1;
            for (a = 0; a < 3; a++) { d[a] = f[a] + sx * right[a] + sy * up[a]; len += d[a] * d[a]; }
            len = sqrt(len);
            t = (iso - eye[0]) / (d[0] / len);
            for (a = 0; a < 3; a++) p[a] = eye[a] + t * d[a] / len;
            if (p[1] < 0.0 || p[1] > 15.0 || p[2] < 0.0 || p[2] > 15.0) want = 0;
            if (!want) {
                /* outside the plane's face the ray misses, or enters through a side inside the solid */
                if (fabs(p[1]) > 0.01 && fabs(p[1] - 15.0) > 0.01 && fabs(p[2]) > 0.01 && fabs(p[2] - 15.0) > 0.01)
                    assert_true(depth[py * W + px] == INFINITY);
                continue;
            }
            if (fabs(p[1]) < 0.01 || fabs(p[1] - 15.0) < 0.01 || fabs(p[2]) < 0.01 || fabs(p[2] - 15.0) < 0.01) continue;
            hits++;
            assert_true(fabs(depth[py * W + px] - t) < 1e-4);
        }
    assert_true(hits > 500);
    free(depth);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* An isovalue outside the data range hits nothing, and casts through culled trees only. */
static void isovalue_outside_range_hits_nothing(void **state)
{
    sphere_params p = {{10.0, 10.0, 10.0}, 6.0};
    isocast_volume *v = tu_volume_f32(21, 21, 21, sphere_field, &p);
    isocast_index *x = NULL;
    isocast_renderer *r = make_renderer(v, 4, &x);
    isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
    float *depth = (float *)malloc(sizeof(float) * W * H);
    const float isos[2] = {100.0f, -100.0f};
    int i, k;
    (void)state;
    for (k = 0; k < 2; k++) {
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, isos[k]));
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        assert_ok(isocast_renderer_get_stats(r, &st));
        assert_int_equal(st.hits, 0);
        assert_int_equal(st.cells_tested, 0);
        assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, sizeof(float) * W * H));
        for (i = 0; i < W * H; i++) assert_true(depth[i] == INFINITY);
    }
    /* and the same renderer finds the sphere again without rebuilding anything */
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_get_stats(r, &st));
    assert_true(st.hits > 0);
    free(depth);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_mask_matches_projection),
        cmocka_unit_test(plane_depth),
        cmocka_unit_test(isovalue_outside_range_hits_nothing),
    };
    return cmocka_run_group_tests_name("render", tests, NULL, NULL);
}
