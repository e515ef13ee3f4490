/* test_shadows_wb.c - shadowed pixels are exactly those whose shadow ray, traced
 * by brute force through the standard traversal, meets a surface (white box). */
#include "testutil.h"
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

#define W 64
#define H 64

/* A floor (z <= 5) and a ball above it: f >= 0 inside either. */
static double floor_and_ball(double x, double y, double z, void *ud)
{
    double dx = x - 16.2, dy = y - 15.7, dz = z - 15.3;
    (void)ud;
    return fmax(5.0 - z, 6.0 - sqrt(dx * dx + dy * dy + dz * dz));
}

static void shadows_match_brute_force(void **state)
{
    isocast_volume *v = tu_volume_f32(32, 32, 32, floor_and_ball, NULL);
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    isocast_light sun = {ISOCAST_LIGHT_DIRECTIONAL, {0.45f, 0.3f, -1.0f}, {1.0f, 1.0f, 1.0f}, 1};
    isocast_vec3f white = {1.0f, 1.0f, 1.0f}, eye, target, up;
    static uint8_t rgba[4 * W * H];
    const double ambient = 0.2;
    double L[3] = {-0.45, -0.3, 1.0}, len, eyed[3], targetd[3], upd[3];
    float fov;
    isocast__camera cam;
    isocast__counters count;
    isocast__trace_ctx ctx;
    int px, py, mode, a, shadowed = 0, lit = 0;
    (void)state;
    len = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
    for (a = 0; a < 3; a++) L[a] /= len;
    assert_ok(isocast_index_build(&x, v, NULL));
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        assert_ok(isocast_renderer_create(&r, x));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, W));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, (float)ambient));
        assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_SURFACE_COLOR, white));
        assert_ok(isocast_renderer_set_lights(r, &sun, 1, sizeof sun));
        assert_ok(isocast_renderer_set_orbit(r, 40.0f, 30.0f, 1.0f));   /* looking at the shadow side */
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba));
        /* the same camera and solver, by hand */
        assert_ok(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_EYE, &eye));
        assert_ok(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, &target));
        assert_ok(isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_UP, &up));
        assert_ok(isocast_renderer_get_float(r, ISOCAST_PARAM_CAMERA_FOVY, &fov));
        eyed[0] = eye.x; eyed[1] = eye.y; eyed[2] = eye.z;
        targetd[0] = target.x; targetd[1] = target.y; targetd[2] = target.z;
        upd[0] = up.x; upd[1] = up.y; upd[2] = up.z;
        {
            double dfov;
            assert_ok(isocast_renderer_get_double(r, ISOCAST_PARAM_CAMERA_FOVY, &dfov));
            assert_ok(isocast__camera_setup(&cam, ISOCAST_PROJECTION_PERSPECTIVE, eyed, targetd, upd, dfov, 1.0, W, H));
        }
        (void)fov;
        memset(&count, 0, sizeof count);
        isocast__trace_ctx_init(&ctx, x, 0.0, &count);
        ctx.solver.precision = ISOCAST_PRECISION_FLOAT;
        for (py = 0; py < H; py++)
            for (px = 0; px < W; px++) {
                double org[3], dir[3], p[3], so[3], tmin, ndl;
                isocast__ray ray;
                isocast__hit hit;
                float n[3];
                const uint8_t *c = rgba + 4 * (py * W + px);
                int blocked;
                isocast__camera_ray(&cam, px, py, org, dir);
                if (!isocast__ray_setup(&ctx, org, dir, 0.0, INFINITY, &ray) || !isocast__trace_standard(&ctx, &ray, &hit)) {
                    assert_int_equal(c[3], 0);
                    continue;
                }
                isocast__hit_normal(x, ISOCAST_NORMAL_CENTRAL, &hit, dir, n);
                ndl = n[0] * L[0] + n[1] * L[1] + n[2] * L[2];
                if (ndl < 0.05) continue;                     /* unlit or too dim to tell apart */
                /* the renderer's rule: the shadow ray leaves from the exact crossing */
                isocast__refine_hit(&hit);
                for (a = 0; a < 3; a++) p[a] = org[a] + hit.t * dir[a];
                isocast__secondary_origin(x, &hit, p, n, L, so, &tmin);
                blocked = isocast__occluded(&ctx, so, L, tmin, INFINITY);
                if (blocked) {
                    shadowed++;
                    assert_true(abs((int)c[0] - (int)(ambient * 255.0 + 0.5)) <= 1);
                } else {
                    lit++;
                    assert_true(abs((int)c[0] - (int)((ambient + (1.0 - ambient) * ndl) * 255.0 + 0.5)) <= 1);
                }
            }
        isocast_renderer_release(r);
    }
    print_message("shadowed %d lit %d\n", shadowed, lit);
    assert_true(shadowed > 100);
    assert_true(lit > 500);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shadows_match_brute_force),
    };
    return cmocka_run_group_tests_name("shadows", tests, NULL, NULL);
}
