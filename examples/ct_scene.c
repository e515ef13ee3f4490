/* ct_scene.c - the scene API on a CT-like volume: translucent skin over
 * opaque bone, one shadow-casting directional light plus a dim headlight, a
 * clip plane cutting the head open with capped cut faces, and a background
 * gradient.  The volume is the library's procedural head
 * phantom (ISOCAST_GEN_HEAD_PHANTOM).
 *
 *     isocast-ct-scene [out.png [SIZE]]     (default ct_scene.png, 768)
 *
 * SIZE is the square image edge; the phantom has SIZE/3 samples per axis
 * (32..256), so a small SIZE makes a quick smoke test.                       */
#include <isocast/isocast.h>

#include <stdio.h>
#include <stdlib.h>

static int failed(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 0;
    fprintf(stderr, "isocast-ct-scene: %s: %s: %s\n", what, isocast_status_name(st),
            isocast_last_error_message());
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "ct_scene.png";
    long size = argc > 2 ? strtol(argv[2], NULL, 10) : 768;
    uint32_t n;
    isocast_generator_desc gen = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *volume = NULL;
    isocast_index *index = NULL;
    isocast_renderer *r = NULL;
    float c, planes[4];
    int rc = 1;

    /* Skin at 500 (soft tissue against air), bone at 1500. */
    const isocast_isosurface surfaces[2] = {
        {500.0, {0.98f, 0.70f, 0.58f}, 0.35f},
        {1500.0, {0.97f, 0.95f, 0.88f}, 1.0f},
    };
    /* A warm key light from above, front left, casting shadows; a dim
     * headlight so the shadowed side keeps some shape. */
    const isocast_light lights[2] = {
        {ISOCAST_LIGHT_DIRECTIONAL, {0.40f, 0.60f, -0.69f}, {0.95f, 0.92f, 0.85f}, 1},
        {ISOCAST_LIGHT_HEADLIGHT, {0.0f, 0.0f, 0.0f}, {0.30f, 0.32f, 0.36f}, 0},
    };

    if (size < 16 || size > 4096) {
        fprintf(stderr, "usage: isocast-ct-scene [out.png [SIZE 16..4096]]\n");
        return 2;
    }
    n = (uint32_t)(size / 3 < 32 ? 32 : (size / 3 > 256 ? 256 : size / 3));
    /* Cut the top of the head open, tilted toward the viewer: the plane
     * through u0 with normal nu in the phantom's [-1,1] coordinates u keeps
     * nu.(u - u0) >= 0; in world coordinates p = (u + 1) c, c = (n - 1) / 2,
     * that is nu.p + d >= 0 with d = -(nu.u0 + nu.(1,1,1)) c. */
    {
        const float nu[3] = {0.25f, 0.40f, -0.88f}, u0[3] = {0.0f, 0.0f, 0.52f};
        c = 0.5f * (float)(n - 1);
        planes[0] = nu[0]; planes[1] = nu[1]; planes[2] = nu[2];
        planes[3] = -(nu[0] * (u0[0] + 1.0f) + nu[1] * (u0[1] + 1.0f) + nu[2] * (u0[2] + 1.0f)) * c;
    }

    gen.generator = ISOCAST_GEN_HEAD_PHANTOM;
    gen.dims[0] = gen.dims[1] = gen.dims[2] = n;
    gen.seed = 1;
    if (failed(isocast_volume_generate(&volume, &gen), "phantom") ||
        failed(isocast_index_build(&index, volume, NULL), "index") ||
        failed(isocast_renderer_create(&r, index), "renderer") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)size), "width") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)size), "height") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_HYBRID), "mode") ||
        failed(isocast_renderer_set_orbit(r, 72.0f, -110.0f, 1.45f), "camera") ||
        failed(isocast_renderer_set_isosurfaces(r, surfaces, 2, sizeof surfaces[0]), "isosurfaces") ||
        failed(isocast_renderer_set_lights(r, lights, 2, sizeof lights[0]), "lights") ||
        failed(isocast_renderer_set_clip_planes(r, planes, 1), "clip plane") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, 1), "caps") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.25f), "specular") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, 0.15f), "ambient") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1), "gradient") ||
        failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_COLOR,
                                         (isocast_vec3f){0.20f, 0.23f, 0.30f}), "background") ||
        failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_BOTTOM,
                                         (isocast_vec3f){0.02f, 0.02f, 0.04f}), "background bottom") ||
        failed(isocast_renderer_render_sync(r, NULL, NULL), "render") ||
        failed(isocast_renderer_write_png(r, path), path))
        goto done;
    printf("wrote %s (%ldx%ld, phantom %u^3)\n", path, size, size, n);
    rc = 0;

done:
    isocast_renderer_release(r);
    isocast_index_release(index);
    isocast_volume_release(volume);
    return rc;
}
