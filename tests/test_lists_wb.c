/* test_lists_wb.c - Phase I is conservative: every block (or, with the
 * adaptive size, every half-size child) that a pixel's ray enters and whose
 * range may hold the isovalue is in its packet's list, or inside a BONO node
 * listed whole (the adaptive size in far views), unless that list is full.  The reference is a brute force over every block of the index, with
 * the slab test of each box, independent of the BONO walk and of the box
 * projection under test (white box). */
#include "testutil.h"
#include "render_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int listed(const isocast__lists *l, size_t pk, isocast__entry e)
{
    uint32_t i, n = l->count[pk];
    for (i = 0; i < n; i++)
        if (l->entries[pk * l->k + i] == e) return 1;
    return 0;
}

/* 1 if a node listed whole in packet pk holds the box [lo, hi). */
static int in_listed_node(const isocast_index *x, const isocast__lists *l, size_t pk, const uint32_t lo[3],
                          const uint32_t hi[3])
{
    uint32_t i, n = l->count[pk], nlo[3], nhi[3];
    for (i = 0; i < n; i++) {
        isocast__entry e = l->entries[pk * l->k + i];
        if (isocast__entry_sub(e) != ISOCAST__SUB_NODE) continue;
        isocast__node_box(x, isocast__entry_node(e), nlo, nhi);
        if (nlo[0] <= lo[0] && nlo[1] <= lo[1] && nlo[2] <= lo[2] && hi[0] <= nhi[0] && hi[1] <= nhi[1] &&
            hi[2] <= nhi[2])
            return 1;
    }
    return 0;
}

static uint64_t nodes_seen;   /* node entries in the lists checked */

/* Checks every pixel of cam against the lists; returns the entries checked. */
static uint64_t check_lists(const isocast_index *x, const isocast__camera *cam, double iso, uint32_t packet,
                            uint32_t k, int half, int nodes, const char *what)
{
    isocast__lists lists;
    isocast__phase1 p1;
    isocast__trace_ctx ctx;
    isocast__counters count;
    uint64_t checked = 0, id;
    uint32_t px, py;
    memset(&lists, 0, sizeof lists);
    memset(&count, 0, sizeof count);
    isocast__trace_ctx_init(&ctx, x, iso, &count);
    assert_ok(isocast__lists_reserve(&lists, cam->width, cam->height, packet, k));
    isocast__phase1_setup(&p1, x, cam, &ctx, &lists, half, nodes);
    isocast__phase1_run(&p1, 0, lists.ph);
    if (!nodes) assert_int_equal(p1.nodes_listed, 0);
    nodes_seen += p1.nodes_listed;
    for (py = 0; py < cam->height; py++)
        for (px = 0; px < cam->width; px++) {
            size_t pk = (size_t)(py / packet) * lists.pw + px / packet;
            double org[3], dir[3];
            isocast__ray ray;
            if (lists.count[pk] == k) continue;                 /* a full list resumes: nothing to hold */
            isocast__camera_ray(cam, px, py, org, dir);
            if (!isocast__ray_setup(&ctx, org, dir, 0.0, INFINITY, &ray)) continue;
            for (id = 0; id < x->num_blocks; id++) {
                uint32_t b[3], lo[3], hi[3];
                double ta, tb;
                int oct;
                b[0] = (uint32_t)(id % x->nb[0]);
                b[1] = (uint32_t)(id / x->nb[0] % x->nb[1]);
                b[2] = (uint32_t)(id / x->nb[0] / x->nb[1]);
                if (!isocast__range_hits(x->block_range[id], ctx.isos.codes[0])) continue;
                isocast__entry_box(x, b, -1, lo, hi);
                if (!isocast__ray_box(&ray, lo, hi, &ta, &tb)) continue;
                if (in_listed_node(x, &lists, pk, lo, hi)) { checked++; continue; }
                if (!half) {
                    if (!listed(&lists, pk, ISOCAST__ENTRY(b, 0)))
                        fail_msg("%s: pixel (%u,%u) enters block (%u,%u,%u) at t %g..%g; its list of %u lacks it",
                                 what, px, py, b[0], b[1], b[2], ta, tb, lists.count[pk]);
                    checked++;
                    continue;
                }
                for (oct = 0; oct < 8; oct++) {
                    const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
                    isocast__entry_box(x, b, oct, lo, hi);
                    if (lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) continue;    /* clipped away */
                    if (!isocast__isoset_nibble_hits(&ctx.isos, x->block_range[id], nib[oct])) continue;
                    if (!isocast__ray_box(&ray, lo, hi, &ta, &tb)) continue;
                    if (!listed(&lists, pk, ISOCAST__ENTRY(b, 1 + oct)))
                        fail_msg("%s: pixel (%u,%u) enters half block (%u,%u,%u)/%d; its list of %u lacks it",
                                 what, px, py, b[0], b[1], b[2], oct, lists.count[pk]);
                    checked++;
                }
            }
        }
    isocast__lists_free(&lists);
    return checked;
}

static isocast_volume *generate(isocast_generator g, uint32_t nx, uint32_t ny, uint32_t nz)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = g;
    d.dims[0] = nx; d.dims[1] = ny; d.dims[2] = nz;
    d.seed = 3;
    assert_ok(isocast_volume_generate(&v, &d));
    return v;
}

static void phase1_is_conservative(void **state)
{
    static const isocast_generator gens[] = {ISOCAST_GEN_TURBULENCE, ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_TORUS};
    static const double views[][3] = {{60, 30, 1}, {15, 200, 4}, {90, 0, 1}, {120, 300, 2.5}};
    static const uint32_t ks[] = {4, 16, 1024}, packets[] = {1, 2, 4};
    uint64_t checked = 0;
    size_t g, v;
    uint32_t block;
    int combo = 0;
    (void)state;
    for (g = 0; g < 3; g++)
        for (block = 4; block <= 8; block += 4) {
            isocast_volume *vol = generate(gens[g], 37, 45, 29);
            isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
            isocast_index *x = NULL;
            d.block_size = block;
            assert_ok(isocast_index_build(&x, vol, &d));
            for (v = 0; v < 4; v++, combo++) {
                isocast__camera cam;
                double eye[3], target[3], up[3], fovy;
                char what[160];
                int ortho = v == 2, half;
                isocast__orbit(vol, views[v][0], views[v][1], views[v][2], eye, target, up, &fovy);
                assert_ok(isocast__camera_setup(&cam, ortho ? ISOCAST_PROJECTION_ORTHOGRAPHIC
                                                            : ISOCAST_PROJECTION_PERSPECTIVE,
                                                eye, target, up, fovy, 60.0, 61, 43));
                for (half = 0; half <= 3; half++) {
                    uint32_t k = ks[combo % 3], packet = packets[(combo / 3 + half) % 3];
                    snprintf(what, sizeof what, "generator %d block %u view %zu half %d nodes %d k %u packet %u",
                             (int)gens[g], block, v, half & 1, half >> 1, k, packet);
                    checked += check_lists(x, &cam, x->volume->suggested_iso, packet, k, half & 1, half >> 1, what);
                }
            }
            isocast_index_release(x);
            isocast_volume_release(vol);
        }
    print_message("%llu listed entries checked, %llu whole nodes listed\n", (unsigned long long)checked,
                  (unsigned long long)nodes_seen);
    assert_true(checked > 10000);
    assert_true(nodes_seen > 0);
}

/* The packet lists are bounded before anything is allocated: a 16384^2 image
 * with 1-pixel packets and k = 1024 would take 2 TiB; the plan lowers k so
 * the lists fit in ISOCAST__MAX_LIST_BYTES, and leaves a small frame alone. */
static void list_memory_is_bounded(void **state)
{
    isocast_volume *vol = generate(ISOCAST_GEN_SPHERE, 17, 17, 17);
    isocast_index *x = NULL;
    isocast__settings s;
    isocast__plan p;
    uint64_t packets;
    (void)state;
    assert_ok(isocast_index_build(&x, vol, NULL));
    isocast__settings_init(&s, x);
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_HYBRID));
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_IMAGE_WIDTH, 16384));
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_IMAGE_HEIGHT, 16384));
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_HYBRID_PACKET, 1));
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_HYBRID_K, 1024));
    assert_ok(isocast__plan_frame(&p, &s, x));
    packets = 16384ull * 16384ull;
    assert_true(p.k >= 1 && p.k < 1024);
    assert_true(packets * (p.k * sizeof(isocast__entry) + sizeof(uint16_t)) <= ISOCAST__MAX_LIST_BYTES);
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_HYBRID_PACKET, 4));
    assert_ok(isocast__settings_set_int(&s, ISOCAST_PARAM_HYBRID_K, 16));
    assert_ok(isocast__plan_frame(&p, &s, x));
    assert_int_equal(p.k, 16);
    isocast_index_release(x);
    isocast_volume_release(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(phase1_is_conservative),
        cmocka_unit_test(list_memory_is_bounded),
    };
    return cmocka_run_group_tests_name("lists_wb", tests, NULL, NULL);
}
