/* test_query_wb.c - isocast_index_intersect: the renderer's own pixel rays,
 * rebuilt with the camera code (white box), queried through the public call,
 * give the frame's DEPTH and CELL bit for bit, in both render modes, at every
 * level and precision; any-hit agrees on which rays hit; queries from two
 * threads at once give the same answers; bad arguments fail cleanly. */
#include "testutil.h"
#include "isocast_internal.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#define W 72
#define H 56

typedef struct scene {
    isocast_volume *v;
    isocast_index *x;
    isocast_ray rays[W * H];
} scene;

static void scene_open(scene *s, isocast_generator g, float phi, float theta, float zoom)
{
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast__camera cam;
    double eye[3], target[3], up[3], fovy;
    int px, py;
    gd.generator = g;
    gd.dims[0] = 41; gd.dims[1] = 37; gd.dims[2] = 45;
    gd.seed = 4;
    assert_ok(isocast_volume_generate(&s->v, &gd));
    assert_ok(isocast_index_build(&s->x, s->v, NULL));
    isocast__orbit(s->v, phi, theta, zoom, eye, target, up, &fovy);
    assert_ok(isocast__camera_setup(&cam, ISOCAST_PROJECTION_PERSPECTIVE, eye, target, up, fovy, 1.0, W, H));
    for (py = 0; py < H; py++)
        for (px = 0; px < W; px++) {
            isocast_ray *r = &s->rays[py * W + px];
            isocast__camera_ray(&cam, px, py, r->org, r->dir);
            r->tnear = 0.0;
            r->tfar = INFINITY;
        }
}

static void scene_close(scene *s)
{
    isocast_index_release(s->x);
    isocast_volume_release(s->v);
}

static void render(const scene *s, int mode, int level, int prec, float phi, float theta, float zoom, float *depth,
                   uint32_t *cell)
{
    isocast_renderer *r = NULL;
    int32_t got;
    assert_ok(isocast_renderer_create(&r, s->x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_ACCURACY, level));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_PRECISION, prec));
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_RENDER_MODE, &got));
    assert_int_equal(got, mode);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS,
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL)));
    assert_ok(isocast_renderer_set_orbit(r, phi, theta, zoom));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, sizeof(float) * W * H));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_CELL, cell, sizeof(uint32_t) * W * H));
    isocast_renderer_release(r);
}

static void queries_equal_frames(void **state)
{
    static const isocast_generator gens[2] = {ISOCAST_GEN_TURBULENCE, ISOCAST_GEN_MARSCHNER_LOBB};
    static const float views[2][3] = {{60, 30, 1}, {20, 200, 2.5f}};
    float *depth = (float *)malloc(sizeof(float) * W * H);
    uint32_t *cell = (uint32_t *)malloc(sizeof(uint32_t) * W * H);
    isocast_ray_hit *hits = (isocast_ray_hit *)malloc(sizeof *hits * W * H);
    scene *s = (scene *)malloc(sizeof *s);
    int g, v, mode, level, prec, i, compared = 0;
    (void)state;
    for (g = 0; g < 2; g++)
        for (v = 0; v < 2; v++) {
            scene_open(s, gens[g], views[v][0], views[v][1], views[v][2]);
            for (level = ISOCAST_ACCURACY_FAST; level <= ISOCAST_ACCURACY_EXACT; level++)
                for (prec = ISOCAST_PRECISION_FLOAT; prec <= ISOCAST_PRECISION_DOUBLE; prec++) {
                    isocast_query_desc d = ISOCAST_QUERY_DESC_INIT;
                    d.isovalue = s->v->suggested_iso;
                    d.accuracy = level;
                    d.precision = prec;
                    assert_ok(isocast_index_intersect(s->x, &d, s->rays, hits, W * H));
                    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
                        render(s, mode, level, prec, views[v][0], views[v][1], views[v][2], depth, cell);
                        for (i = 0; i < W * H; i++) {
                            float t = (float)hits[i].t;
                            uint32_t c = hits[i].cell == UINT64_MAX ? UINT32_MAX : (uint32_t)hits[i].cell;
                            if (memcmp(&t, &depth[i], sizeof t) || c != cell[i])
                                fail_msg("gen %d view %d level %d prec %d mode %d pixel %d: query t %.9g cell %u, frame %.9g %u",
                                         g, v, level, prec, mode, i, (double)t, c, (double)depth[i], cell[i]);
                            if (hits[i].t < INFINITY) {
                                float n2 = hits[i].normal[0] * hits[i].normal[0] + hits[i].normal[1] * hits[i].normal[1] +
                                           hits[i].normal[2] * hits[i].normal[2];
                                assert_true(fabsf(n2 - 1.0f) < 1e-4f);
                                assert_true(hits[i].error >= 0.0 && isfinite(hits[i].error));
                                if (level == ISOCAST_ACCURACY_EXACT) assert_true(hits[i].error < 1e-5);
                                compared++;
                            }
                        }
                    }
                }
            scene_close(s);
        }
    assert_true(compared > 10000);
    free(depth); free(cell); free(hits); free(s);
}

/* Any-hit answers whether a ray hits; a tfar short of the exact first hit
 * (in double, by more than its error bound and the rounding of the field
 * there) leaves no hit; any-hit and NO_NORMALS leave the normals zero. */
static void any_hit_and_ranges(void **state)
{
    scene *s = (scene *)malloc(sizeof *s);
    isocast_ray_hit *first = (isocast_ray_hit *)malloc(sizeof *first * W * H);
    isocast_ray_hit *any = (isocast_ray_hit *)malloc(sizeof *any * W * H);
    isocast_query_desc d = ISOCAST_QUERY_DESC_INIT;
    int i, hits = 0;
    (void)state;
    scene_open(s, ISOCAST_GEN_TURBULENCE, 60, 30, 1);
    d.isovalue = s->v->suggested_iso;
    d.accuracy = ISOCAST_ACCURACY_EXACT;
    d.precision = ISOCAST_PRECISION_DOUBLE;
    assert_ok(isocast_index_intersect(s->x, &d, s->rays, first, W * H));
    d.flags = ISOCAST_QUERY_ANY_HIT;
    assert_ok(isocast_index_intersect(s->x, &d, s->rays, any, W * H));
    for (i = 0; i < W * H; i++) {
        assert_int_equal(first[i].t < INFINITY, any[i].t < INFINITY);
        assert_true(any[i].normal[0] == 0.0f && any[i].normal[1] == 0.0f && any[i].normal[2] == 0.0f);
        hits += first[i].t < INFINITY;
        if (first[i].t < INFINITY) {
            s->rays[i].tfar = first[i].t - 2.0 * first[i].error - 1e-9 * first[i].t;   /* short of the first hit */
            s->rays[i].tnear = 0.0;
        }
    }
    assert_true(hits > W * H / 10);
    d.flags = ISOCAST_QUERY_NO_NORMALS;
    assert_ok(isocast_index_intersect(s->x, &d, s->rays, any, W * H));
    for (i = 0; i < W * H; i++)
        if (first[i].t < INFINITY && any[i].t < INFINITY)
            fail_msg("ray %d: first hit %.17g (error %g), a hit at %.17g before tfar %.17g", i, first[i].t,
                     first[i].error, any[i].t, s->rays[i].tfar);
    scene_close(s);
    free(first); free(any); free(s);
}

typedef struct job { const scene *s; isocast_ray_hit *hits; isocast_status st; } job;

static void *query_job(void *p)
{
    job *j = (job *)p;
    isocast_query_desc d = ISOCAST_QUERY_DESC_INIT;
    int k;
    d.isovalue = j->s->v->suggested_iso;
    for (k = 0; k < 4 && j->st == ISOCAST_OK; k++) j->st = isocast_index_intersect(j->s->x, &d, j->s->rays, j->hits, W * H);
    return NULL;
}

/* Two threads query one index at once (TSan runs this suite). */
static void concurrent_queries(void **state)
{
    scene *s = (scene *)malloc(sizeof *s);
    job a, b;
    pthread_t ta, tb;
    (void)state;
    scene_open(s, ISOCAST_GEN_MARSCHNER_LOBB, 45, 120, 1.5f);
    a.s = b.s = s;
    a.hits = (isocast_ray_hit *)malloc(sizeof *a.hits * W * H);
    b.hits = (isocast_ray_hit *)malloc(sizeof *b.hits * W * H);
    a.st = b.st = ISOCAST_OK;
    assert_int_equal(pthread_create(&ta, NULL, query_job, &a), 0);
    assert_int_equal(pthread_create(&tb, NULL, query_job, &b), 0);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    assert_ok(a.st);
    assert_ok(b.st);
    assert_memory_equal(a.hits, b.hits, sizeof *a.hits * W * H);
    free(a.hits); free(b.hits);
    scene_close(s);
    free(s);
}

static void bad_arguments(void **state)
{
    scene *s = (scene *)malloc(sizeof *s);
    isocast_query_desc d = ISOCAST_QUERY_DESC_INIT;
    isocast_ray_hit h;
    isocast_ray odd = {{1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}, 0.0, INFINITY};
    (void)state;
    scene_open(s, ISOCAST_GEN_SPHERE, 60, 30, 1);
    d.isovalue = 0.0;
    assert_int_equal(isocast_index_intersect(NULL, &d, s->rays, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_index_intersect(s->x, NULL, s->rays, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_index_intersect(s->x, &d, NULL, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_ok(isocast_index_intersect(s->x, &d, NULL, NULL, 0));
    d.accuracy = 9;
    assert_int_equal(isocast_index_intersect(s->x, &d, s->rays, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    d.accuracy = 0;
    d.isovalue = NAN;
    assert_int_equal(isocast_index_intersect(s->x, &d, s->rays, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    d.isovalue = 0.0;
    d.flags = 1u << 7;
    assert_int_equal(isocast_index_intersect(s->x, &d, s->rays, &h, 1), ISOCAST_ERR_INVALID_ARGUMENT);
    d.flags = 0;
    d.size = 8;
    assert_int_equal(isocast_index_intersect(s->x, &d, s->rays, &h, 1), ISOCAST_ERR_ABI_MISMATCH);
    d.size = sizeof d;
    assert_ok(isocast_index_intersect(s->x, &d, &odd, &h, 1));       /* a zero direction: no hit */
    assert_true(h.t == INFINITY && h.cell == UINT64_MAX);
    odd.dir[0] = NAN;
    assert_ok(isocast_index_intersect(s->x, &d, &odd, &h, 1));
    assert_true(h.t == INFINITY);
    scene_close(s);
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(queries_equal_frames),
        cmocka_unit_test(any_hit_and_ranges),
        cmocka_unit_test(concurrent_queries),
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests_name("query_wb", tests, NULL, NULL);
}
