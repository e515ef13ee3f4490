/* test_shadows_wb.c - hard shadows against references that share no code
 * with the renderer:
 *   - a closed form: a ball over a floor under a directional light; the
 *     shadow on the floor is the ellipse where the light's cylinder around
 *     the ball meets the floor;
 *   - a brute-force march of each shadow ray, in small steps, through a
 *     trilinear interpolant of the samples written here;
 *   - a light-leak check: a 1.5-voxel thin spherical shell between the light
 *     and the floor must shadow it at every accuracy level.
 * Every frame sets its mode, accuracy level and precision and reads them
 * back; only the public API is used. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W 96
#define H 96
#define AMBIENT 0.2
#define FLOOR_Z 4.3

typedef struct { double c[3], r; } ball;

/* The scene fields, f >= 0 inside; all have the floor z <= FLOOR_Z. */
typedef struct {
    ball   b[3];
    int    nb;
    double ring_c[3], ring_R, ring_r;  /* a horizontal torus; ring_r = 0: none */
    double shell;                      /* > 0: b[0] is a hollow shell this thick */
} scene;

static double scene_field(double x, double y, double z, void *ud)
{
    const scene *s = (const scene *)ud;
    double f = FLOOR_Z - z;
    int i;
    for (i = 0; i < s->nb; i++) {
        double dx = x - s->b[i].c[0], dy = y - s->b[i].c[1], dz = z - s->b[i].c[2];
        double d = sqrt(dx * dx + dy * dy + dz * dz);
        double g = i == 0 && s->shell > 0.0 ? 0.5 * s->shell - fabs(d - s->b[i].r) : s->b[i].r - d;
        if (g > f) f = g;
    }
    if (s->ring_r > 0.0) {
        double dx = x - s->ring_c[0], dy = y - s->ring_c[1], dz = z - s->ring_c[2];
        double q = sqrt(dx * dx + dy * dy) - s->ring_R, g = s->ring_r - sqrt(q * q + dz * dz);
        if (g > f) f = g;
    }
    return f;
}

static uint8_t to8(double c) { return (uint8_t)((c <= 0.0 ? 0.0 : (c >= 1.0 ? 1.0 : c)) * 255.0 + 0.5); }

/* ---- the frames --------------------------------------------------------------------- */
typedef struct {
    int mode, level, prec;
} config;

/* Every mode and level, in both solve precisions. */
static const int shadow_precs[] = {ISOCAST_PRECISION_DOUBLE, ISOCAST_PRECISION_FLOAT};
#define NPRECS (sizeof shadow_precs / sizeof shadow_precs[0])
#define NCONFIGS (6 * NPRECS)

static config config_at(size_t k)
{
    config c;
    c.mode = k % 2 ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD;
    c.level = ISOCAST_ACCURACY_FAST + (int)(k / 2 % 3);
    c.prec = shadow_precs[k / 6];
    return c;
}

static void set_vec(isocast_renderer *r, isocast_param p, double x, double y, double z)
{
    isocast_vec3f v;
    v.x = (float)x; v.y = (float)y; v.z = (float)z;
    assert_ok(isocast_renderer_set_vec3(r, p, v));
}

static void set_int_checked(isocast_renderer *r, isocast_param p, int32_t value)
{
    int32_t got = -12345;
    assert_ok(isocast_renderer_set_int(r, p, value));
    assert_ok(isocast_renderer_get_int(r, p, &got));
    assert_int_equal(got, value);
}

/* A renderer looking straight down on the floor (orthographic) under one
 * shadow-casting directional light travelling along `dir`. */
static isocast_renderer *open_view(isocast_index *x, const uint32_t n[3], const double dir[3])
{
    isocast_renderer *r = NULL;
    isocast_light sun;
    float amb = -1.0f;
    double cx = 0.5 * (n[0] - 1), cy = 0.5 * (n[1] - 1);
    memset(&sun, 0, sizeof sun);
    sun.type = ISOCAST_LIGHT_DIRECTIONAL;
    sun.vector.x = (float)dir[0]; sun.vector.y = (float)dir[1]; sun.vector.z = (float)dir[2];
    sun.color.x = sun.color.y = sun.color.z = 1.0f;
    sun.cast_shadows = 1;
    assert_ok(isocast_renderer_create(&r, x));
    set_int_checked(r, ISOCAST_PARAM_IMAGE_WIDTH, W);
    set_int_checked(r, ISOCAST_PARAM_IMAGE_HEIGHT, H);
    set_int_checked(r, ISOCAST_PARAM_NUM_THREADS, 2);
    set_int_checked(r, ISOCAST_PARAM_NORMAL_METHOD, ISOCAST_NORMAL_CENTRAL);
    set_int_checked(r, ISOCAST_PARAM_CHANNELS,
                    ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_POSITION));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_ISOVALUE, 0.0f));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, (float)AMBIENT));
    assert_ok(isocast_renderer_get_float(r, ISOCAST_PARAM_AMBIENT, &amb));
    assert_true(amb == (float)AMBIENT);
    set_vec(r, ISOCAST_PARAM_SURFACE_COLOR, 1.0, 1.0, 1.0);
    assert_ok(isocast_renderer_set_lights(r, &sun, 1, sizeof sun));
    set_vec(r, ISOCAST_PARAM_CAMERA_EYE, cx, cy, FLOOR_Z + 60.0);
    set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, cx, cy, FLOOR_Z);
    set_vec(r, ISOCAST_PARAM_CAMERA_UP, 0.0, 1.0, 0.0);
    set_int_checked(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)(n[1] + 2)));
    {
        isocast_frame_plan p = ISOCAST_FRAME_PLAN_INIT;
        assert_ok(isocast_renderer_get_plan(r, &p));
        assert_true(p.stages & ISOCAST_STAGE_SHADOWS);
        assert_int_equal(p.num_shadow_lights, 1);
    }
    return r;
}

/* Sets a configuration, reads it back, renders, reads colour and positions. */
static void render_config(isocast_renderer *r, const config *c, uint8_t *rgba, float *pos)
{
    set_int_checked(r, ISOCAST_PARAM_RENDER_MODE, c->mode);
    set_int_checked(r, ISOCAST_PARAM_ACCURACY, c->level);
    set_int_checked(r, ISOCAST_PARAM_PRECISION, c->prec);
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, rgba, 4u * W * H));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_POSITION, pos, 3u * sizeof(float) * W * H));
}

static void unit(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= l; v[1] /= l; v[2] /= l;
}

/* The floor's two colours: only ambient, or lit by the light at angle ndl. */
static void floor_colours(const double dir[3], uint8_t *dark, uint8_t *lit)
{
    double d[3] = {dir[0], dir[1], dir[2]};
    unit(d);
    *dark = to8(AMBIENT);
    *lit = to8(AMBIENT + (1.0 - AMBIENT) * -d[2]);   /* normal (0,0,1), L = -d */
}

/* 1 if the pixel shows the floor; p gets its hit point. */
static int floor_pixel(const uint8_t *rgba, const float *pos, int i, double p[3])
{
    if (rgba[4 * i + 3] == 0) return 0;
    p[0] = pos[3 * i]; p[1] = pos[3 * i + 1]; p[2] = pos[3 * i + 2];
    return fabs(p[2] - FLOOR_Z) < 0.01;
}

/* ---- closed form ------------------------------------------------------------------------
 * Point p on the floor is in the shadow of ball (c, R) iff the ray from p
 * towards the light (along -d) passes within R of c while c lies towards
 * the light: |(c - p) x d| < R and (c - p).(-d) > 0.  So the signed
 * distance to the shadow's edge, in voxels across the light, is
 * R - |(c - p) x d|. */
static double shadow_margin(const ball *b, const double dir[3], const double p[3])
{
    double d[3] = {dir[0], dir[1], dir[2]}, q[3], x[3];
    int a;
    unit(d);
    for (a = 0; a < 3; a++) q[a] = b->c[a] - p[a];
    if (-(q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) <= 0.0) return -1e9;
    x[0] = q[1] * d[2] - q[2] * d[1];
    x[1] = q[2] * d[0] - q[0] * d[2];
    x[2] = q[0] * d[1] - q[1] * d[0];
    return b->r - sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
}

/* Pixels clearly inside the analytic shadow (margin > m) are dark, those
 * clearly outside (< -m) lit, in every configuration. */
static void check_against_ellipse(const scene *s, const ball *outline, const double dir[3], double m, const char *what)
{
    const uint32_t n[3] = {48, 40, 26};
    isocast_volume *v = tu_volume_f32(n[0], n[1], n[2], scene_field, (void *)s);
    isocast_index *x = NULL;
    isocast_renderer *r;
    static uint8_t rgba[4 * W * H];
    static float pos[3 * W * H];
    uint8_t dark, lit;
    size_t k;
    int failures = 0;
    assert_ok(isocast_index_build(&x, v, NULL));
    r = open_view(x, n, dir);
    floor_colours(dir, &dark, &lit);
    for (k = 0; k < NCONFIGS; k++) {
        int i, in = 0, out = 0, leaks = 0, dark_out = 0;
        double first[2] = {0.0, 0.0};
        const config cf = config_at(k);
        render_config(r, &cf, rgba, pos);
        for (i = 0; i < W * H; i++) {
            double p[3], e;
            int c, bad = 0;
            if (!floor_pixel(rgba, pos, i, p)) continue;
            e = shadow_margin(outline, dir, p);
            c = rgba[4 * i];
            if (e > m) { in++; if (abs(c - dark) > 1) { leaks++; bad = 1; } }
            else if (e < -m) { out++; if (abs(c - lit) > 1) { dark_out++; bad = 1; } }
            if (bad && leaks + dark_out == 1) { first[0] = p[0]; first[1] = p[1]; }
        }
        print_message("# %s, mode %d level %d precision %d: %d floor pixels inside the shadow (%d lit), "
                      "%d outside (%d not lit)\n", what, cf.mode, cf.level, cf.prec, in, leaks, out, dark_out);
        if (leaks + dark_out) print_message("#   the first wrong one at (%.2f, %.2f)\n", first[0], first[1]);
        failures += leaks + dark_out;
        assert_true(in > 150);
        assert_true(out > 1500);
    }
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
    if (failures) fail_msg("%s: %d floor pixels with the wrong light (see above)", what, failures);
}

static void ball_shadow_is_the_ellipse(void **state)
{
    scene s;
    const double dir[3] = {1.0, 0.4, -0.8};
    (void)state;
    memset(&s, 0, sizeof s);
    s.nb = 1;
    s.b[0].c[0] = 14.2; s.b[0].c[1] = 18.7; s.b[0].c[2] = FLOOR_Z + 9.4;
    s.b[0].r = 5.5;
    /* the interpolated ball is within ~0.1 voxel of the true one: 1 voxel is a safe margin */
    check_against_ellipse(&s, &s.b[0], dir, 1.0, "ball");
}

/* Light leaks: a hollow ball whose skin is 1.5 voxels thick shadows the
 * floor like a solid one (outline: its outer radius), at every level. */
static void thin_shell_lets_no_light_through(void **state)
{
    scene s;
    ball outer;
    const double dir[3] = {0.9, -0.3, -0.8};
    (void)state;
    memset(&s, 0, sizeof s);
    s.nb = 1;
    s.shell = 1.5;
    s.b[0].c[0] = 15.3; s.b[0].c[1] = 21.1; s.b[0].c[2] = FLOOR_Z + 10.2;
    s.b[0].r = 6.0;
    outer = s.b[0];
    outer.r += 0.5 * s.shell;
    check_against_ellipse(&s, &outer, dir, 1.5, "1.5-voxel shell");
}

/* ---- brute force ------------------------------------------------------------------------ */
typedef struct {
    uint32_t n[3];
    double  *s;                    /* the samples, x fastest */
} grid;

static double grid_at(const grid *g, int64_t x, int64_t y, int64_t z)
{
    return g->s[x + (int64_t)g->n[0] * (y + (int64_t)g->n[1] * z)];
}

/* The trilinear interpolant at p, inside [0, n-1]^3. */
static double interp(const grid *g, const double p[3])
{
    int64_t i[3];
    double t[3], c[2][2][2];
    int a, dx, dy, dz;
    for (a = 0; a < 3; a++) {
        double f = floor(p[a]);
        if (f > g->n[a] - 2.0) f = g->n[a] - 2.0;
        if (f < 0.0) f = 0.0;
        i[a] = (int64_t)f;
        t[a] = p[a] - f;
    }
    for (dz = 0; dz < 2; dz++)
        for (dy = 0; dy < 2; dy++)
            for (dx = 0; dx < 2; dx++) c[dz][dy][dx] = grid_at(g, i[0] + dx, i[1] + dy, i[2] + dz);
    for (dz = 0; dz < 2; dz++)
        for (dy = 0; dy < 2; dy++) c[dz][dy][0] = c[dz][dy][0] * (1.0 - t[0]) + c[dz][dy][1] * t[0];
    for (dz = 0; dz < 2; dz++) c[dz][0][0] = c[dz][0][0] * (1.0 - t[1]) + c[dz][1][0] * t[1];
    return c[0][0][0] * (1.0 - t[2]) + c[1][0][0] * t[2];
}

/* The largest interpolant value on the ray from p towards the light, from
 * `skip` voxels on (clear of the floor it starts on) to the volume's edge,
 * in steps of 0.02 voxel. */
static double march_max(const grid *g, const double p[3], const double dir[3], double skip)
{
    double d[3] = {-dir[0], -dir[1], -dir[2]}, best = -INFINITY, s;
    unit(d);
    for (s = skip;; s += 0.02) {
        double q[3] = {p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]}, f;
        int a, outside = 0;
        for (a = 0; a < 3; a++) outside |= q[a] < 0.0 || q[a] > g->n[a] - 1.0;
        if (outside) break;
        f = interp(g, q);
        if (f > best) best = f;
    }
    return best;
}

static void shadows_match_a_brute_force_march(void **state)
{
    const uint32_t n[3] = {48, 40, 26};
    const double dir[3] = {0.7, 0.55, -0.85}, m = 0.75;
    scene s;
    grid g;
    isocast_volume *v;
    isocast_index *x = NULL;
    isocast_renderer *r;
    static uint8_t rgba[4 * W * H];
    static float pos[3 * W * H];
    uint8_t dark, lit;
    uint32_t i, j, k;
    size_t c;
    int failures = 0;
    (void)state;
    /* two balls and a ring with a hole the light passes through, all at
     * least 3 voxels above the floor */
    memset(&s, 0, sizeof s);
    s.nb = 2;
    s.b[0].c[0] = 10.0; s.b[0].c[1] = 12.5; s.b[0].c[2] = FLOOR_Z + 12.0; s.b[0].r = 4.0;
    s.b[1].c[0] = 20.5; s.b[1].c[1] = 9.0; s.b[1].c[2] = FLOOR_Z + 8.5; s.b[1].r = 3.2;
    s.ring_c[0] = 15.0; s.ring_c[1] = 24.0; s.ring_c[2] = FLOOR_Z + 11.0; s.ring_R = 6.0; s.ring_r = 1.8;
    v = tu_volume_f32(n[0], n[1], n[2], scene_field, &s);
    g.n[0] = n[0]; g.n[1] = n[1]; g.n[2] = n[2];
    g.s = (double *)malloc(sizeof(double) * n[0] * n[1] * n[2]);
    assert_non_null(g.s);
    for (k = 0; k < n[2]; k++)
        for (j = 0; j < n[1]; j++)
            for (i = 0; i < n[0]; i++)
                assert_ok(isocast_volume_get_value(v, i, j, k, &g.s[i + n[0] * (j + n[1] * k)]));
    assert_ok(isocast_index_build(&x, v, NULL));
    r = open_view(x, n, dir);
    floor_colours(dir, &dark, &lit);
    for (c = 0; c < NCONFIGS; c++) {
        int px, occluded = 0, open = 0, unsure = 0, leaks = 0, dark_open = 0;
        double first[2] = {0.0, 0.0};
        const config cf = config_at(c);
        render_config(r, &cf, rgba, pos);
        for (px = 0; px < W * H; px++) {
            double p[3], mx;
            int col = rgba[4 * px], bad = 0;
            if (!floor_pixel(rgba, pos, px, p)) continue;
            mx = march_max(&g, p, dir, 2.0);
            /* the fields are distances: beyond +-m voxels the call is clear */
            if (mx > m) { occluded++; if (abs(col - dark) > 1) { leaks++; bad = 1; } }
            else if (mx < -m) { open++; if (abs(col - lit) > 1) { dark_open++; bad = 1; } }
            else unsure++;
            if (bad && leaks + dark_open == 1) { first[0] = p[0]; first[1] = p[1]; }
        }
        print_message("# march, mode %d level %d precision %d: %d occluded (%d lit), %d open (%d not lit), "
                      "%d too close to call\n", cf.mode, cf.level, cf.prec, occluded, leaks, open, dark_open, unsure);
        if (leaks + dark_open) print_message("#   the first wrong one at (%.2f, %.2f)\n", first[0], first[1]);
        failures += leaks + dark_open;
        assert_true(occluded > 300);
        assert_true(open > 1500);
    }
    free(g.s);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
    if (failures) fail_msg("%d floor pixels lit otherwise than the march says (see above)", failures);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ball_shadow_is_the_ellipse),
        cmocka_unit_test(thin_shell_lets_no_light_through),
        cmocka_unit_test(shadows_match_a_brute_force_march),
    };
    return cmocka_run_group_tests_name("shadows", tests, NULL, NULL);
}
