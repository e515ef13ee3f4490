/* test_hybrid.c - the hybrid mode returns the standard mode's hits, bit for bit,
 * for every k, packet size, adaptive setting, block size, projection, view,
 * image size and volume placement.  The reference renderer is set to the
 * standard mode and reads it back (hybrid is the default). */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 64
#define H 48
#define MAXW 64
#define MAXH 48

typedef struct image {
    int      w, h;
    float    depth[MAXW * MAXH];
    uint32_t cell[MAXW * MAXH];
    uint8_t  rgba[MAXW * MAXH * 4];
} image;

/* inside: 1 an eye inside the volume, 2 an eye exactly on block planes */
typedef struct view {
    int    ortho, inside;
    double phi, theta, zoom;
} view;

static void set_vec(isocast_renderer *r, isocast_param p, double x, double y, double z)
{
    isocast_vec3f v;
    v.x = (float)x; v.y = (float)y; v.z = (float)z;
    assert_ok(isocast_renderer_set_vec3(r, p, v));
}

/* World position of index-space point q. */
static double world(const isocast_volume_info *vi, int a, double q)
{
    return (double)(&vi->origin.x)[a] + q * (double)(&vi->spacing.x)[a];
}

static void apply_view(isocast_renderer *r, const isocast_volume_info *vi, const view *v, uint32_t block)
{
    double c[3], ext = 0.0;
    int a;
    for (a = 0; a < 3; a++) {
        c[a] = 0.5 * (vi->dims[a] - 1);
        if (vi->dims[a] - 1.0 > ext) ext = vi->dims[a] - 1.0;
    }
    assert_ok(isocast_renderer_set_orbit(r, (float)v->phi, (float)v->theta, (float)v->zoom));
    if (v->inside) {
        /* an eye inside the volume looking across it: inside a block, or
         * exactly on a block corner (three block planes; the world position
         * is exact in float for the spacings used here) */
        const double deg = 3.14159265358979323846 / 180.0;
        double e[3], t[3];
        for (a = 0; a < 3; a++) {
            e[a] = v->inside == 2 ? (double)(block * (uint32_t)(c[a] / block)) : c[a] * (a == 1 ? 1.2 : 0.8) + 0.31;
        }
        t[0] = e[0] + ext * sin(v->phi * deg) * cos(v->theta * deg);
        t[1] = e[1] + ext * sin(v->phi * deg) * sin(v->theta * deg);
        t[2] = e[2] + ext * cos(v->phi * deg);
        set_vec(r, ISOCAST_PARAM_CAMERA_EYE, world(vi, 0, e[0]), world(vi, 1, e[1]), world(vi, 2, e[2]));
        set_vec(r, ISOCAST_PARAM_CAMERA_TARGET, world(vi, 0, t[0]), world(vi, 1, t[1]), world(vi, 2, t[2]));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY, 70.0f));
    }
    if (v->ortho) {
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC));
        assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)(1.8 * ext / v->zoom)));
    }
}

static void render(isocast_renderer *r, image *img, isocast_frame_stats *st)
{
    int32_t w, h;
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_WIDTH, &w));
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, &h));
    assert_true(w <= MAXW && h <= MAXH);
    img->w = w;
    img->h = h;
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, img->depth, sizeof img->depth));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_CELL, img->cell, sizeof img->cell));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, img->rgba, sizeof img->rgba));
    if (st) assert_ok(isocast_renderer_get_stats(r, st));
}

static void assert_same(const image *a, const image *b, const char *what)
{
    int i, W_ = a->w;
    assert_int_equal(a->w, b->w);
    assert_int_equal(a->h, b->h);
    for (i = 0; i < a->w * a->h; i++)
        if (memcmp(&a->depth[i], &b->depth[i], sizeof(float)) || a->cell[i] != b->cell[i] ||
            memcmp(a->rgba + 4 * i, b->rgba + 4 * i, 4))
            fail_msg("%s: pixel (%d,%d): standard t=%.9g cell %u, hybrid t=%.9g cell %u", what, i % W_, i / W_,
                     (double)a->depth[i], a->cell[i], (double)b->depth[i], b->cell[i]);
}

/* A renderer of w x h pixels in `mode`, read back to be sure. */
static isocast_renderer *renderer_for(isocast_index *x, int32_t mode, int w, int h)
{
    isocast_renderer *r = NULL;
    int32_t got = 0;
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
    assert_ok(isocast_renderer_get_int(r, ISOCAST_PARAM_RENDER_MODE, &got));
    assert_int_equal(got, mode);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, w));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, h));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 2));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS,
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) |
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL)));
    return r;
}

/* Nodes listed whole by the hybrid frames of compare_volume (adaptive on). */
static uint64_t nodes_listed_total;

/* Compares the modes for one volume over the paper's six angles (Far and
 * Close), orthographic views, cameras inside the volume and on block
 * planes, at w x h pixels, cycling through k and the packet sizes with the
 * adaptive block size both off and on; returns the number of hits compared. */
static uint64_t compare_volume(isocast_volume *v, uint32_t block, int full_sweep, int w, int h)
{
    static const int ks[] = {1, 2, 3, 8, 22, 64};
    static const int packets[] = {1, 2, 4};
    static const double phis[] = {15, 45, 75}, thetas[] = {22.5, 45};
    isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    isocast_index *x = NULL;
    isocast_renderer *std_r, *hyb_r;
    image *a = (image *)malloc(sizeof *a), *b = (image *)malloc(sizeof *b);
    view views[32];
    int nv = 0, i, j, combo = 0;
    uint64_t hits = 0;
    char what[200];
    d.block_size = block;
    assert_ok(isocast_volume_get_info(v, &vi));
    assert_ok(isocast_index_build(&x, v, &d));
    for (i = 0; i < 3; i++)
        for (j = 0; j < 2; j++) {
            view far = {0, 0, phis[i], thetas[j], 1.0}, close = {0, 0, phis[i], thetas[j], 4.0};
            views[nv++] = far;
            views[nv++] = close;
        }
    {
        view o1 = {1, 0, 45, 22.5, 1.0}, o2 = {1, 0, 75, 45, 3.0}, o3 = {1, 0, 0, 0, 1.0};
        view in1 = {0, 1, 60, 30, 1.0}, in2 = {0, 1, 100, 200, 1.0}, in3 = {1, 1, 30, 120, 1.0};
        view pl1 = {0, 2, 60, 30, 1.0}, pl2 = {0, 2, 90, 0, 1.0}, pl3 = {1, 2, 120, 250, 1.0};
        views[nv++] = o1; views[nv++] = o2; views[nv++] = o3;
        views[nv++] = in1; views[nv++] = in2; views[nv++] = in3;
        views[nv++] = pl1; views[nv++] = pl2; views[nv++] = pl3;
    }
    std_r = renderer_for(x, ISOCAST_MODE_STANDARD, w, h);
    hyb_r = renderer_for(x, ISOCAST_MODE_HYBRID, w, h);
    for (i = 0; i < nv; i++) {
        isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
        int kk, kmax = full_sweep ? 6 * 3 * 2 : 2;
        apply_view(std_r, &vi, &views[i], block);
        render(std_r, a, &st);
        assert_int_equal(st.render_mode, ISOCAST_MODE_STANDARD);
        hits += st.hits;
        apply_view(hyb_r, &vi, &views[i], block);
        for (kk = 0; kk < kmax; kk++, combo++) {
            isocast_frame_stats hs = ISOCAST_FRAME_STATS_INIT;
            int c = full_sweep ? kk : combo / 2;
            int k = ks[c % 6], pk = packets[(c / 6) % 3];
            int adaptive = full_sweep ? (c / 18) % 2 : kk;     /* every view both ways */
            assert_ok(isocast_renderer_set_int(hyb_r, ISOCAST_PARAM_HYBRID_K, k));
            assert_ok(isocast_renderer_set_int(hyb_r, ISOCAST_PARAM_HYBRID_PACKET, pk));
            assert_ok(isocast_renderer_set_int(hyb_r, ISOCAST_PARAM_HYBRID_ADAPTIVE, adaptive));
            render(hyb_r, b, &hs);
            assert_int_equal(hs.render_mode, ISOCAST_MODE_HYBRID);
            if (!adaptive) assert_int_equal(hs.nodes_listed, 0);
            nodes_listed_total += hs.nodes_listed;
            snprintf(what, sizeof what, "dims %ux%ux%u block %u view %d (phi %g theta %g zoom %g ortho %d inside %d) "
                     "%dx%d k %d packet %d adaptive %d", vi.dims[0], vi.dims[1], vi.dims[2], block, i, views[i].phi,
                     views[i].theta, views[i].zoom, views[i].ortho, views[i].inside, w, h, k, pk, adaptive);
            assert_same(a, b, what);
        }
    }
    isocast_renderer_release(std_r);
    isocast_renderer_release(hyb_r);
    isocast_index_release(x);
    free(a);
    free(b);
    return hits;
}

static isocast_volume *generate(isocast_generator g, uint32_t nx, uint32_t ny, uint32_t nz)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = g;
    d.dims[0] = nx; d.dims[1] = ny; d.dims[2] = nz;
    d.seed = 7;
    assert_ok(isocast_volume_generate(&v, &d));
    return v;
}

static void every_generator_matches(void **state)
{
    static const isocast_generator gens[] = {ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_SPHERE, ISOCAST_GEN_TORUS,
                                             ISOCAST_GEN_NESTED_SPHERES, ISOCAST_GEN_TURBULENCE,
                                             ISOCAST_GEN_HEAD_PHANTOM};
    size_t g;
    uint32_t block;
    (void)state;
    for (g = 0; g < sizeof gens / sizeof gens[0]; g++)
        for (block = 4; block <= 8; block += 4) {
            isocast_volume *v = generate(gens[g], 37, 61, 19);
            assert_true(compare_volume(v, block, 0, W, H) > 0);
            isocast_volume_release(v);
        }
}

/* The samples of v placed at a non-zero origin with anisotropic spacing. */
static isocast_volume *placed(const isocast_volume *v, const float spacing[3], const float origin[3])
{
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *out = NULL;
    float *f;
    uint32_t x, y, z;
    size_t i = 0;
    assert_ok(isocast_volume_get_info(v, &vi));
    f = (float *)malloc((size_t)vi.dims[0] * vi.dims[1] * vi.dims[2] * sizeof *f);
    for (z = 0; z < vi.dims[2]; z++)
        for (y = 0; y < vi.dims[1]; y++)
            for (x = 0; x < vi.dims[0]; x++) {
                double s;
                assert_ok(isocast_volume_get_value(v, x, y, z, &s));
                f[i++] = (float)s;
            }
    memcpy(d.dims, vi.dims, sizeof d.dims);
    d.type = ISOCAST_SCALAR_F32;
    d.spacing.x = spacing[0]; d.spacing.y = spacing[1]; d.spacing.z = spacing[2];
    d.origin.x = origin[0]; d.origin.y = origin[1]; d.origin.z = origin[2];
    d.data = f;
    d.data_size = i * sizeof *f;
    assert_ok(isocast_volume_create(&out, &d));         /* copies */
    free(f);
    return out;
}

/* Anisotropic spacing, a non-zero origin and odd image sizes (63x47: partial
 * tiles and packets at the right and bottom edges). */
static void placement_and_odd_sizes_match(void **state)
{
    static const float spacing[3] = {0.75f, 1.25f, 2.5f}, origin[3] = {-12.5f, 3.25f, 40.0f};
    static const isocast_generator gens[] = {ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_TURBULENCE};
    size_t g;
    uint32_t block;
    (void)state;
    for (g = 0; g < 2; g++) {
        isocast_volume *v = generate(gens[g], 33, 29, 21), *p = placed(v, spacing, origin);
        for (block = 4; block <= 8; block += 4) {
            assert_true(compare_volume(p, block, 0, 63, 47) > 0);
            assert_true(compare_volume(v, block, 0, 63, 47) > 0);
        }
        isocast_volume_release(p);
        isocast_volume_release(v);
    }
}

/* Far views of a volume whose blocks project smaller than a packet: Phase I
 * lists whole BONO nodes (adaptive), and the hits stay the standard mode's. */
static void listed_nodes_match(void **state)
{
    static const isocast_generator gens[] = {ISOCAST_GEN_TURBULENCE, ISOCAST_GEN_MARSCHNER_LOBB};
    size_t g;
    uint32_t block;
    (void)state;
    for (g = 0; g < 2; g++)
        for (block = 4; block <= 8; block += 4) {
            isocast_volume *v = generate(gens[g], 160, 144, 128);
            nodes_listed_total = 0;
            assert_true(compare_volume(v, block, 0, 40, 30) > 0);
            assert_true(nodes_listed_total > 0);
            isocast_volume_release(v);
        }
}

/* Every k x packet x adaptive combination on one field, both block sizes. */
static void full_sweep_matches(void **state)
{
    uint32_t block;
    (void)state;
    for (block = 4; block <= 8; block += 4) {
        isocast_volume *v = generate(ISOCAST_GEN_MARSCHNER_LOBB, 41, 41, 41);
        assert_true(compare_volume(v, block, 1, W, H) > 0);
        isocast_volume_release(v);
    }
}

/* Lists bound the work: small k resumes, large k does not; empty lists cast nothing. */
static void statistics_are_consistent(void **state)
{
    isocast_volume *v = generate(ISOCAST_GEN_TURBULENCE, 48, 48, 48);
    isocast_index *x = NULL;
    isocast_renderer *r;
    isocast_frame_stats s1 = ISOCAST_FRAME_STATS_INIT, s64 = ISOCAST_FRAME_STATS_INIT;
    image *img = (image *)malloc(sizeof *img);
    (void)state;
    assert_ok(isocast_index_build(&x, v, NULL));
    r = renderer_for(x, ISOCAST_MODE_HYBRID, W, H);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_K, 1));
    render(r, img, &s1);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_K, 64));
    render(r, img, &s64);
    assert_int_equal(s1.lists_empty + s1.lists_partial + s1.lists_full, (W / 2) * (H / 2));
    assert_true(s1.lists_full > 0);
    assert_true(s1.resumed > 0);
    assert_true(s64.resumed < s1.resumed);
    assert_int_equal(s1.hits, s64.hits);
    assert_int_equal(s1.hits + s1.misses, s1.rays_cast);
    assert_int_equal(s1.misses, s1.miss_after_partial + s1.miss_after_full);
    assert_true(s1.rays_cast <= (uint64_t)(W * H) - 4 * s1.lists_empty);
    assert_true(s1.bono_nodes_visited > 0 && s1.blocks_projected > 0);
    free(img);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* The image is bit-for-bit the same for any thread count and Phase II schedule. */
static void thread_count_does_not_change_the_image(void **state)
{
    static const int threads[] = {1, 2, 3, 7};
    isocast_volume *v = generate(ISOCAST_GEN_TURBULENCE, 40, 44, 36);
    isocast_index *x = NULL;
    isocast_renderer *r;
    image *ref = (image *)malloc(sizeof *ref), *img = (image *)malloc(sizeof *img);
    int mode, t, sched;
    (void)state;
    assert_ok(isocast_index_build(&x, v, NULL));
    r = renderer_for(x, ISOCAST_MODE_STANDARD, W, H);
    assert_ok(isocast_renderer_set_orbit(r, 45.0f, 22.5f, 1.0f));
    for (mode = ISOCAST_MODE_STANDARD; mode <= ISOCAST_MODE_HYBRID; mode++) {
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, mode));
        assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1));
        render(r, ref, NULL);
        for (sched = ISOCAST_SCHEDULE_GROUPS; sched <= ISOCAST_SCHEDULE_DYNAMIC; sched++)
            for (t = 0; t < 4; t++) {
                isocast_frame_stats st = ISOCAST_FRAME_STATS_INIT;
                isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
                uint64_t rays = 0;
                uint32_t i;
                assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_SCHEDULE, sched));
                assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, threads[t]));
                render(r, img, &st);
                assert_same(ref, img, "thread count");
                assert_int_equal(st.num_threads, threads[t]);
                for (i = 0; i < st.num_threads; i++) {
                    assert_ok(isocast_renderer_get_thread_stats(r, i, &ts));
                    rays += ts.rays_cast;
                }
                assert_int_equal(rays, st.rays_cast);
            }
    }
    free(ref);
    free(img);
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_generator_matches),
        cmocka_unit_test(placement_and_odd_sizes_match),
        cmocka_unit_test(full_sweep_matches),
        cmocka_unit_test(listed_nodes_match),
        cmocka_unit_test(statistics_are_consistent),
        cmocka_unit_test(thread_count_does_not_change_the_image),
    };
    return cmocka_run_group_tests_name("hybrid", tests, NULL, NULL);
}
