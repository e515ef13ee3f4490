/* test_effects.c - each effect changes the image where, and only where, it should;
 * the frame plan runs only what the scene asks for. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W 64
#define H 64

static void set_vec(isocast_renderer *r, isocast_param p, double x, double y, double z)
{
    isocast_vec3f v;
    v.x = (float)x; v.y = (float)y; v.z = (float)z;
    assert_ok(isocast_renderer_set_vec3(r, p, v));
}

static isocast_renderer *open_scene(isocast_volume *v, isocast_index **x, int mode)
{
    isocast_renderer *r = NULL;
    assert_ok(isocast_index_build(x, v, NULL));
    assert_ok(isocast_renderer_create(&r, *x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 2));
    return r;
}

static void close_scene(isocast_renderer *r, isocast_index *x, isocast_volume *v)
{
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

static void read(isocast_renderer *r, isocast_channel c, void *dst, size_t n)
{
    assert_ok(isocast_renderer_read_channel(r, c, dst, n));
}

static uint32_t stages(isocast_renderer *r)
{
    isocast_frame_plan p = ISOCAST_FRAME_PLAN_INIT;
    assert_ok(isocast_renderer_get_plan(r, &p));
    return p.stages;
}

static isocast_volume *generate(isocast_generator g, uint32_t n)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = g;
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    d.seed = 11;
    assert_ok(isocast_volume_generate(&v, &d));
    return v;
}

/* The plan holds exactly the stages the scene asks for. */
static void plan_follows_the_scene(void **state)
{
    isocast_volume *v = generate(ISOCAST_GEN_SPHERE, 24);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_HYBRID);
    isocast_light sun = {ISOCAST_LIGHT_DIRECTIONAL, {0.0f, 0.0f, -1.0f}, {1.0f, 1.0f, 1.0f}, 1};
    isocast_isosurface two[2] = {{-2.0, {1.0f, 0.5f, 0.5f}, 0.5f}, {2.0, {0.5f, 1.0f, 0.5f}, 1.0f}};
    float plane[4] = {1.0f, 0.0f, 0.0f, -10.0f};
    isocast_frame_plan p = ISOCAST_FRAME_PLAN_INIT;
    const uint32_t base = ISOCAST_STAGE_TRACE | ISOCAST_STAGE_NORMALS | ISOCAST_STAGE_SHADE;
    (void)state;
    assert_int_equal(stages(r), base);
    assert_ok(isocast_renderer_get_plan(r, &p));
    assert_int_equal(p.secondary_rays_per_hit, 0);
    assert_int_equal(p.num_isosurfaces, 1);
    /* depth only: no normals, no shading */
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH)));
    assert_int_equal(stages(r), ISOCAST_STAGE_TRACE);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK)));
    assert_int_equal(stages(r), ISOCAST_STAGE_TRACE);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR)));
    assert_int_equal(stages(r), base);
    /* each effect adds its own stage and nothing else */
    assert_ok(isocast_renderer_set_lights(r, &sun, 1, sizeof sun));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_LIGHTS | ISOCAST_STAGE_SHADOWS);
    assert_ok(isocast_renderer_get_plan(r, &p));
    assert_int_equal(p.num_shadow_lights, 1);
    assert_int_equal(p.secondary_rays_per_hit, 1);
    assert_ok(isocast_renderer_set_lights(r, NULL, 0, sizeof sun));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.5f));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_SPECULAR);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.0f));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 8));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_AO);
    assert_ok(isocast_renderer_get_plan(r, &p));
    assert_int_equal(p.secondary_rays_per_hit, 8);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 0));
    assert_ok(isocast_renderer_set_isosurfaces(r, two, 2, sizeof two[0]));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_MULTI_ISO | ISOCAST_STAGE_LAYERS);
    assert_ok(isocast_renderer_set_isosurfaces(r, NULL, 0, sizeof two[0]));
    assert_ok(isocast_renderer_set_clip_planes(r, plane, 1));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_CLIP | ISOCAST_STAGE_CAP);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, 0));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_CLIP);
    assert_ok(isocast_renderer_set_clip_planes(r, NULL, 0));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_END, 100.0f));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_FOG);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_END, 0.0f));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1));
    assert_int_equal(stages(r), base | ISOCAST_STAGE_GRADIENT);
    /* misuse */
    assert_int_equal(isocast_renderer_set_lights(r, &sun, 9, sizeof sun), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_renderer_set_lights(r, &sun, 1, sizeof sun - 1), ISOCAST_ERR_INVALID_ARGUMENT);
    two[0].opacity = 0.0f;
    assert_int_equal(isocast_renderer_set_isosurfaces(r, two, 2, sizeof two[0]), ISOCAST_ERR_INVALID_ARGUMENT);
    plane[0] = plane[1] = plane[2] = 0.0f;
    assert_int_equal(isocast_renderer_set_clip_planes(r, plane, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_renderer_set_clip_planes(r, plane, 7), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_renderer_get_plan(NULL, &p), ISOCAST_ERR_INVALID_ARGUMENT);
    close_scene(r, x, v);
}

/* A depth-only frame equals the depth of a fully shaded frame, bit for bit. */
static void depth_only_equals_full_frame(void **state)
{
    isocast_volume *v = generate(ISOCAST_GEN_TURBULENCE, 40);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_HYBRID);
    isocast_light sun = {ISOCAST_LIGHT_DIRECTIONAL, {0.3f, 0.2f, -1.0f}, {1.0f, 1.0f, 1.0f}, 1};
    static float full[W * H], only[W * H];
    static uint8_t mask[W * H];
    int i;
    (void)state;
    assert_ok(isocast_renderer_set_lights(r, &sun, 1, sizeof sun));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.5f));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 4));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH)));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    read(r, ISOCAST_CHANNEL_DEPTH, full, sizeof full);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_HIT_MASK)));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    read(r, ISOCAST_CHANNEL_DEPTH, only, sizeof only);
    read(r, ISOCAST_CHANNEL_HIT_MASK, mask, sizeof mask);
    assert_memory_equal(full, only, sizeof full);
    for (i = 0; i < W * H; i++) assert_int_equal(mask[i], full[i] != INFINITY);
    close_scene(r, x, v);
}

typedef struct { double c[3], r; } ball;

static double sphere_field(double px, double py, double pz, void *ud)
{
    const ball *b = (const ball *)ud;
    double dx = px - b->c[0], dy = py - b->c[1], dz = pz - b->c[2];
    return b->r - sqrt(dx * dx + dy * dy + dz * dz);
}

static void ortho_down_z(isocast_renderer *r, const ball *b, double height)
{
    set_vec(r, ISOCAST_PARAM_CAMERA_EYE, b->c[0], b->c[1], b->c[2] + 50.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, b->c[0], b->c[1], b->c[2]);
    set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 1.0, 0.0);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)height));
}

/* A clip plane removes exactly its half-space: parallel to the rays it keeps
 * the kept pixels bit for bit and empties the others; across the rays it
 * shows the cut face (capped) or the solid's far side (open). */
static void clip_plane_removes_its_half_space(void **state)
{
    ball b = {{15.3, 14.8, 15.6}, 9.0};
    isocast_volume *v = tu_volume_f32(32, 32, 32, sphere_field, &b);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_HYBRID);
    static float ref[W * H], clipped[W * H], pos[3 * W * H];
    const double height = 30.0;
    float keep_x[4] = {1.0f, 0.0f, 0.0f, (float)-b.c[0]};          /* x >= cx */
    float below[4] = {0.0f, 0.0f, -1.0f, (float)b.c[2]};           /* z <= cz */
    int px, py, cap, cut = 0, kept = 0;
    (void)state;
    ortho_down_z(r, &b, height);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION)));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    read(r, ISOCAST_CHANNEL_DEPTH, ref, sizeof ref);
    assert_ok(isocast_renderer_set_clip_planes(r, keep_x, 1));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    read(r, ISOCAST_CHANNEL_DEPTH, clipped, sizeof clipped);
    for (py = 0; py < H; py++)
        for (px = 0; px < W; px++) {
            double sx = (2.0 * (px + 0.5) / W - 1.0) * 0.5 * height;   /* the ray's x offset from cx */
            int i = py * W + px;
            if (sx > 1e-6) { assert_memory_equal(&ref[i], &clipped[i], sizeof(float)); kept += ref[i] != INFINITY; }
            else if (sx < -1e-6) { assert_true(clipped[i] == INFINITY); cut += ref[i] != INFINITY; }
        }
    assert_true(kept > 100 && cut > 100);
    /* across the rays: the kept region starts at z = cz, 50 below the eye */
    for (cap = 1; cap >= 0; cap--) {
        int caps = 0;
        assert_ok(isocast_renderer_set_clip_planes(r, below, 1));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, cap));
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        read(r, ISOCAST_CHANNEL_DEPTH, clipped, sizeof clipped);
        read(r, ISOCAST_CHANNEL_POSITION, pos, sizeof pos);
        for (py = 0; py < H; py++)
            for (px = 0; px < W; px++) {
                double sx = (2.0 * (px + 0.5) / W - 1.0) * 0.5 * height, sy = (1.0 - 2.0 * (py + 0.5) / H) * 0.5 * height;
                double rho = sqrt(sx * sx + sy * sy);
                int i = py * W + px;
                if (clipped[i] != INFINITY) assert_true(pos[3 * i + 2] <= b.c[2] + 1e-3);   /* nothing above the plane */
                if (rho > b.r - 0.5) continue;
                if (cap) {
                    /* the cut face: exactly at the plane */
                    assert_true(fabs(clipped[i] - 50.0) < 1e-4);
                    caps++;
                } else {
                    /* open: through the cut, the inside of the far hemisphere */
                    double want = 50.0 + sqrt(b.r * b.r - rho * rho);
                    assert_true(fabs(clipped[i] - want) < 0.1 * b.r / sqrt(b.r * b.r - rho * rho) + 0.05);
                    caps++;
                }
            }
        assert_true(caps > 500);
    }
    close_scene(r, x, v);
}

/* Two isovalues of the nested-spheres field: the inner sphere shows through
 * the translucent outer one, composited front to back. */
static void translucent_outer_sphere_over_inner(void **state)
{
    isocast_volume *v = generate(ISOCAST_GEN_NESTED_SPHERES, 48);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_HYBRID);
    const float a = 0.4f;
    isocast_isosurface s[2] = {{0.3, {1.0f, 0.0f, 0.0f}, 0.4f}, {0.7, {0.0f, 0.0f, 1.0f}, 1.0f}};
    static uint8_t rgba[4 * W * H];
    static int32_t sid[W * H];
    const uint8_t *c;
    (void)state;
    assert_ok(isocast_renderer_set_isosurfaces(r, s, 2, sizeof s[0]));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, 0.0f));
    ortho_down_z(r, &(ball){{23.5, 23.5, 23.5}, 1.0}, 50.0);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_SURFACE_ID)));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    read(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
    read(r, ISOCAST_CHANNEL_SURFACE_ID, sid, sizeof sid);
    /* the centre ray meets both spheres head on (lambert 1): a*red + (1-a)*blue */
    c = rgba + 4 * (H / 2 * W + W / 2);
    assert_int_equal(sid[H / 2 * W + W / 2], 0);
    assert_true(abs((int)c[0] - (int)(a * 255.0f + 0.5f)) <= 3);
    assert_true(c[1] <= 2);
    assert_true(abs((int)c[2] - (int)((1.0f - a) * 255.0f + 0.5f)) <= 3);
    assert_true(abs((int)c[3] - 255) <= 1);
    /* a ray through the outer shell only meets its front and back faces: red,
     * alpha 1 - (1 - a)^2 */
    c = rgba + 4 * (H / 2 * W + W / 2 + (int)(0.55 * 23.5 / 50.0 * W));
    assert_true(c[2] == 0 && c[0] > 40);
    assert_true(abs((int)c[3] - (int)((1.0f - (1.0f - a) * (1.0f - a)) * 255.0f + 0.5f)) <= 2);
    close_scene(r, x, v);
}

/* The floor and wall of a concave corner: f >= 0 for x <= 10 or y <= 10. */
static double corner_field(double px, double py, double pz, void *ud)
{
    (void)pz; (void)ud;
    return fmax(10.0 - px, 10.0 - py);
}

/* AO darkens a concave corner more than an open flat face; without AO the two
 * are lit alike. */
static void ao_darkens_a_concave_corner(void **state)
{
    isocast_volume *v = tu_volume_f32(32, 32, 16, corner_field, NULL);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_STANDARD);
    static uint8_t rgba[4 * W * H];
    static float pos[3 * W * H];
    double sum[2][2] = {{0, 0}, {0, 0}};
    int n[2][2] = {{0, 0}, {0, 0}}, ao, i;
    (void)state;
    /* orthographic along (-1,-1,0): both faces meet the headlight at 45 degrees */
    set_vec(r, ISOCAST_PARAM_CAMERA_EYE, 40.0, 40.0, 8.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, 10.0, 10.0, 8.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 0.0, 1.0);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 30.0f));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_AO_RADIUS, 6.0f));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION)));
    for (ao = 0; ao <= 1; ao++) {
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, ao ? 32 : 0));
        assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
        read(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
        read(r, ISOCAST_CHANNEL_POSITION, pos, sizeof pos);
        for (i = 0; i < W * H; i++) {
            const float *p = pos + 3 * i;
            double zc = p[2] - 8.0;
            if (rgba[4 * i + 3] == 0 || fabs(zc) > 4.0) continue;
            /* near the corner line, or far out on the y = 10 face */
            if (fabs(p[0] - 10.0) < 1.5 && fabs(p[1] - 10.0) < 1.5) { sum[ao][0] += rgba[4 * i]; n[ao][0]++; }
            else if (fabs(p[1] - 10.0) < 0.5 && p[0] > 22.0) { sum[ao][1] += rgba[4 * i]; n[ao][1]++; }
        }
    }
    for (ao = 0; ao <= 1; ao++) assert_true(n[ao][0] > 10 && n[ao][1] > 10);
    print_message("corner %.1f face %.1f without AO, corner %.1f face %.1f with\n", sum[0][0] / n[0][0],
                  sum[0][1] / n[0][1], sum[1][0] / n[1][0], sum[1][1] / n[1][1]);
    /* AO leaves the open face (no occluder within the radius) as it was and
     * darkens the corner (the normals there round the corner, so compare each
     * region with itself without AO) */
    assert_true(fabs(sum[1][1] / n[1][1] - sum[0][1] / n[0][1]) < 3.0);
    assert_true((sum[1][0] / n[1][0]) / (sum[0][0] / n[0][0]) < 0.85);
    close_scene(r, x, v);
}

/* Multi-isovalue scenes with layers, caps and effects: the hybrid mode still
 * returns the standard mode's image, bit for bit, for every k and packet. */
static void effects_keep_hybrid_exact(void **state)
{
    static const int ks[] = {1, 3, 16};
    static const int packets[] = {1, 2, 4};
    isocast_volume *v = generate(ISOCAST_GEN_NESTED_SPHERES, 37);
    isocast_index *x = NULL;
    isocast_renderer *r[2];
    isocast_isosurface s[3] = {{0.2, {0.9f, 0.6f, 0.5f}, 0.3f}, {0.5, {0.5f, 0.9f, 0.6f}, 0.6f}, {0.8, {0.9f, 0.9f, 0.9f}, 1.0f}};
    isocast_light l[2] = {{ISOCAST_LIGHT_POINT, {40.0f, 10.0f, 50.0f}, {0.8f, 0.8f, 0.8f}, 1},
                          {ISOCAST_LIGHT_HEADLIGHT, {0.0f, 0.0f, 0.0f}, {0.3f, 0.3f, 0.3f}, 0}};
    float plane[4] = {0.3f, -1.0f, 0.2f, 18.0f};
    static uint8_t c[2][4 * W * H];
    static float d[2][W * H];
    static int32_t id[2][W * H];
    int m, k, p;
    (void)state;
    assert_ok(isocast_index_build(&x, v, NULL));
    for (m = 0; m < 2; m++) {
        /* both renderers share the one index */
        assert_ok(isocast_renderer_create(&r[m], x));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_IMAGE_WIDTH, W));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_IMAGE_HEIGHT, H));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_NUM_THREADS, 2));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_RENDER_MODE, m ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD));
        assert_ok(isocast_renderer_set_isosurfaces(r[m], s, 3, sizeof s[0]));
        assert_ok(isocast_renderer_set_lights(r[m], l, 2, sizeof l[0]));
        assert_ok(isocast_renderer_set_clip_planes(r[m], plane, 1));
        assert_ok(isocast_renderer_set_float(r[m], ISOCAST_PARAM_SPECULAR, 0.3f));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_AO_SAMPLES, 4));
        assert_ok(isocast_renderer_set_orbit(r[m], 50.0f, 35.0f, 1.3f));
        assert_ok(isocast_renderer_set_int(r[m], ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                           ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_SURFACE_ID)));
    }
    assert_ok(isocast_renderer_render_sync(r[0], NULL, NULL));
    read(r[0], ISOCAST_CHANNEL_COLOR, c[0], sizeof c[0]);
    read(r[0], ISOCAST_CHANNEL_DEPTH, d[0], sizeof d[0]);
    read(r[0], ISOCAST_CHANNEL_SURFACE_ID, id[0], sizeof id[0]);
    for (k = 0; k < 3; k++)
        for (p = 0; p < 3; p++) {
            assert_ok(isocast_renderer_set_int(r[1], ISOCAST_PARAM_HYBRID_K, ks[k]));
            assert_ok(isocast_renderer_set_int(r[1], ISOCAST_PARAM_HYBRID_PACKET, packets[p]));
            assert_ok(isocast_renderer_render_sync(r[1], NULL, NULL));
            read(r[1], ISOCAST_CHANNEL_COLOR, c[1], sizeof c[1]);
            read(r[1], ISOCAST_CHANNEL_DEPTH, d[1], sizeof d[1]);
            read(r[1], ISOCAST_CHANNEL_SURFACE_ID, id[1], sizeof id[1]);
            assert_memory_equal(d[0], d[1], sizeof d[0]);
            assert_memory_equal(id[0], id[1], sizeof id[0]);
            assert_memory_equal(c[0], c[1], sizeof c[0]);
        }
    isocast_renderer_release(r[0]);
    isocast_renderer_release(r[1]);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* ---- ambient occlusion against closed forms ------------------------------------------ */
static void set_int_checked(isocast_renderer *r, isocast_param p, int32_t value)
{
    int32_t got = -12345;
    assert_ok(isocast_renderer_set_int(r, p, value));
    assert_ok(isocast_renderer_get_int(r, p, &got));
    assert_int_equal(got, value);
}

static void set_float_checked(isocast_renderer *r, isocast_param p, float value)
{
    float got = -12345.0f;
    assert_ok(isocast_renderer_set_float(r, p, value));
    assert_ok(isocast_renderer_get_float(r, p, &got));
    assert_true(got == value);
}

/* A tilted plane: f >= 0 below it. */
static double tilted_plane(double px, double py, double pz, void *ud)
{
    (void)ud;
    return 10.0 - (pz + 0.3 * (px - 19.5) - 0.2 * (py - 19.5));
}

/* Nothing but an infinite plane can occlude a point on it from above: with
 * the AO radius shorter than the way to the volume's border, every AO ray
 * escapes, so the AO image equals the image without AO, bit for bit. */
static void ao_of_an_open_plane_is_one(void **state)
{
    static const int precs[] = {ISOCAST_PRECISION_FLOAT, ISOCAST_PRECISION_DOUBLE};
    static const int modes[] = {ISOCAST_MODE_STANDARD, ISOCAST_MODE_HYBRID};
    const float radius = 4.0f;
    isocast_volume *v = tu_volume_f32(40, 40, 24, tilted_plane, NULL);
    isocast_index *x = NULL;
    isocast_renderer *r = open_scene(v, &x, ISOCAST_MODE_STANDARD);
    static uint8_t base[4 * W * H], ao[4 * W * H];
    static float pos[3 * W * H];
    size_t m, p;
    int failures = 0;
    (void)state;
    set_vec(r, ISOCAST_PARAM_CAMERA_EYE, 19.5, 19.5, 60.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, 19.5, 19.5, 10.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 1.0, 0.0);
    set_int_checked(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC);
    set_float_checked(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 38.0f);
    set_float_checked(r, ISOCAST_PARAM_ISOVALUE, 0.0f);
    set_float_checked(r, ISOCAST_PARAM_AO_RADIUS, radius);
    set_int_checked(r, ISOCAST_PARAM_NORMAL_METHOD, ISOCAST_NORMAL_CENTRAL);
    set_int_checked(r, ISOCAST_PARAM_ACCURACY, ISOCAST_ACCURACY_BALANCED);
    set_int_checked(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                                   ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION));
    for (m = 0; m < 2; m++)
        for (p = 0; p < sizeof precs / sizeof precs[0]; p++) {
            int i, compared = 0, differ = 0;
            set_int_checked(r, ISOCAST_PARAM_RENDER_MODE, modes[m]);
            set_int_checked(r, ISOCAST_PARAM_PRECISION, precs[p]);
            set_int_checked(r, ISOCAST_PARAM_AO_SAMPLES, 0);
            assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
            read(r, ISOCAST_CHANNEL_COLOR, base, sizeof base);
            read(r, ISOCAST_CHANNEL_POSITION, pos, sizeof pos);
            set_int_checked(r, ISOCAST_PARAM_AO_SAMPLES, 64);
            assert_int_equal(stages(r) & ISOCAST_STAGE_AO, ISOCAST_STAGE_AO);
            assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
            read(r, ISOCAST_CHANNEL_COLOR, ao, sizeof ao);
            for (i = 0; i < W * H; i++) {
                const float *q = pos + 3 * i;
                if (base[4 * i + 3] == 0) continue;
                if (q[0] < radius || q[0] > 39.0f - radius || q[1] < radius || q[1] > 39.0f - radius ||
                    q[2] < radius || q[2] > 23.0f - radius)
                    continue;
                compared++;
                if (memcmp(base + 4 * i, ao + 4 * i, 4) != 0) differ++;
            }
            print_message("# open plane, mode %d precision %d: %d of %d pixels darkened by AO\n", modes[m],
                          precs[p], differ, compared);
            assert_true(compared > W * H / 4);
            failures += differ;
        }
    close_scene(r, x, v);
    if (failures) fail_msg("AO darkened %d pixels of an open plane (see above)", failures);
}

/* A round well: solid outside radius R of the axis and below the floor at
 * z = WELL_FLOOR; open up to the volume's top face. */
#define WELL_FLOOR 3.5
typedef struct { double cx, cy, R; } well;

static double well_field(double px, double py, double pz, void *ud)
{
    const well *w = (const well *)ud;
    double r = sqrt((px - w->cx) * (px - w->cx) + (py - w->cy) * (py - w->cy));
    return fmax(r - w->R, WELL_FLOOR - pz);
}

/* The centre of the well's floor, depth D (to the volume's top face),
 * radius R: a ray at angle theta from the vertical escapes iff theta <
 * atan(R / D).  The library's AO rays are cosine-weighted with
 * sin^2(theta) = u, and the n values of u are a shifted lattice
 * (i + 0.5) / n + u0 mod 1, so the number that escape is floor(n s) or
 * ceil(n s) for s = sin^2(atan(R / D)) = R^2 / (R^2 + D^2), for every seed,
 * whatever the rotation of the pattern around the normal (the well is round).
 * The tolerance adds 1/n (that discretisation), 0.5/255 (the 8-bit colour)
 * and 0.002 for the interpolated wall (within ~0.02 voxel of the true
 * cylinder, ds/dR <= 0.05 per voxel here). */
static void ao_at_the_bottom_of_a_well(void **state)
{
    static const struct { uint32_t nz; double R; } wells[] = {{16, 11.5}, {20, 7.75}, {12, 15.0}};
    static const int precs[] = {ISOCAST_PRECISION_DOUBLE, ISOCAST_PRECISION_FLOAT};
    enum { N = 9 };                        /* odd: the centre pixel looks down the axis */
    const int n = 256;
    size_t k, p;
    int failures = 0;
    (void)state;
    for (k = 0; k < sizeof wells / sizeof wells[0]; k++) {
        well w;
        isocast_volume *v;
        isocast_index *x = NULL;
        isocast_renderer *r = NULL;
        double D = wells[k].nz - 1.0 - WELL_FLOOR, s, tol = 1.0 / n + 0.5 / 255.0 + 0.002;
        uint8_t rgba[4 * N * N];
        float pos[3 * N * N];
        const int c = (N / 2) * N + N / 2;
        int seed;
        w.cx = w.cy = 24.0;
        w.R = wells[k].R;
        s = w.R * w.R / (w.R * w.R + D * D);
        v = tu_volume_f32(49, 49, wells[k].nz, well_field, &w);
        assert_ok(isocast_index_build(&x, v, NULL));
        assert_ok(isocast_renderer_create(&r, x));
        set_int_checked(r, ISOCAST_PARAM_IMAGE_WIDTH, N);
        set_int_checked(r, ISOCAST_PARAM_IMAGE_HEIGHT, N);
        set_int_checked(r, ISOCAST_PARAM_NUM_THREADS, 2);
        set_vec(r, ISOCAST_PARAM_CAMERA_EYE, w.cx, w.cy, wells[k].nz + 30.0);
        set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, w.cx, w.cy, WELL_FLOOR);
        set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 1.0, 0.0);
        set_vec(r, ISOCAST_PARAM_SURFACE_COLOR, 1.0, 1.0, 1.0);
        set_int_checked(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC);
        set_float_checked(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 8.0f);
        set_float_checked(r, ISOCAST_PARAM_ISOVALUE, 0.0f);
        set_float_checked(r, ISOCAST_PARAM_AMBIENT, 0.25f);
        set_int_checked(r, ISOCAST_PARAM_NORMAL_METHOD, ISOCAST_NORMAL_CENTRAL);
        set_int_checked(r, ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_STANDARD);
        set_int_checked(r, ISOCAST_PARAM_ACCURACY, ISOCAST_ACCURACY_EXACT);
        /* longer than every occluded ray: sqrt(R^2 + D^2) at the cone's edge */
        set_float_checked(r, ISOCAST_PARAM_AO_RADIUS, (float)(2.0 * sqrt(w.R * w.R + D * D)));
        set_int_checked(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION));
        for (p = 0; p < 2; p++) {
            set_int_checked(r, ISOCAST_PARAM_PRECISION, precs[p]);
            /* without AO the headlight meets the floor head on: white */
            set_int_checked(r, ISOCAST_PARAM_AO_SAMPLES, 0);
            assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
            read(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
            read(r, ISOCAST_CHANNEL_POSITION, pos, sizeof pos);
            assert_int_equal(rgba[4 * c], 255);
            assert_true(fabs(pos[3 * c] - w.cx) < 1e-4 && fabs(pos[3 * c + 1] - w.cy) < 1e-4);
            assert_true(fabs(pos[3 * c + 2] - WELL_FLOOR) < 1e-4);
            set_int_checked(r, ISOCAST_PARAM_AO_SAMPLES, n);
            for (seed = 0; seed < 6; seed++) {
                double vis;
                set_int_checked(r, ISOCAST_PARAM_AO_SEED, seed * 7919);
                assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
                read(r, ISOCAST_CHANNEL_COLOR, rgba, sizeof rgba);
                vis = rgba[4 * c] / 255.0;
                if (seed == 0 || fabs(vis - s) > tol)
                    print_message("# well R %.2f D %.2f precision %d seed %d: visibility %.4f, closed form %.4f "
                                  "(tolerance %.4f)\n", w.R, D, precs[p], seed * 7919, vis, s, tol);
                if (fabs(vis - s) > tol) failures++;
            }
        }
        isocast_renderer_release(r);
        isocast_index_release(x);
        isocast_volume_release(v);
    }
    if (failures) fail_msg("%d AO estimates outside the closed form's tolerance (see above)", failures);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(plan_follows_the_scene),
        cmocka_unit_test(depth_only_equals_full_frame),
        cmocka_unit_test(clip_plane_removes_its_half_space),
        cmocka_unit_test(translucent_outer_sphere_over_inner),
        cmocka_unit_test(ao_darkens_a_concave_corner),
        cmocka_unit_test(effects_keep_hybrid_exact),
        cmocka_unit_test(ao_of_an_open_plane_is_one),
        cmocka_unit_test(ao_at_the_bottom_of_a_well),
    };
    return cmocka_run_group_tests_name("effects", tests, NULL, NULL);
}
