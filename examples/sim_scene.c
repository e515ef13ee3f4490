/* sim_scene.c - the scene API on a simulation-like field: the turbulent
 * mixing layer (ISOCAST_GEN_TURBULENCE) at its default isovalue, shaded with
 * 32 ambient-occlusion rays per hit and a Blinn-Phong highlight, lit by a
 * key light and a dim headlight, over a background gradient.  The features
 * are 2.5 times the generator's default size (params[1] = 0.4).
 *
 *     isocast-sim-scene [out.png [SIZE]]     (default sim_scene.png, 768)
 *
 * SIZE is the square image edge; the volume has SIZE/3 samples per axis
 * (32..256), so a small SIZE makes a quick smoke test.                       */
#include <isocast/isocast.h>

#include <stdio.h>
#include <stdlib.h>

static int failed(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 0;
    fprintf(stderr, "isocast-sim-scene: %s: %s: %s\n", what, isocast_status_name(st),
            isocast_last_error_message());
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "sim_scene.png";
    long size = argc > 2 ? strtol(argv[2], NULL, 10) : 768;
    isocast_generator_desc gen = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *volume = NULL;
    isocast_index *index = NULL;
    isocast_renderer *r = NULL;
    uint32_t n;
    int rc = 1;

    /* A key light from the upper left (no shadows: the occlusion carries the
     * depth) and a dim headlight filling in what it misses. */
    const isocast_light lights[2] = {
        {ISOCAST_LIGHT_DIRECTIONAL, {0.55f, 0.35f, -0.76f}, {1.05f, 1.00f, 0.92f}, 0},
        {ISOCAST_LIGHT_HEADLIGHT, {0.0f, 0.0f, 0.0f}, {0.45f, 0.47f, 0.52f}, 0},
    };

    if (size < 16 || size > 4096) {
        fprintf(stderr, "usage: isocast-sim-scene [out.png [SIZE 16..4096]]\n");
        return 2;
    }
    n = (uint32_t)(size / 3 < 32 ? 32 : (size / 3 > 256 ? 256 : size / 3));
    gen.generator = ISOCAST_GEN_TURBULENCE;
    gen.dims[0] = gen.dims[1] = gen.dims[2] = n;
    gen.params[1] = 0.4;      /* features 2.5x the default size: shapes the AO can show */

    if (failed(isocast_volume_generate(&volume, &gen), "generate") ||
        failed(isocast_index_build(&index, volume, NULL), "index") ||
        failed(isocast_renderer_create(&r, index), "renderer") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)size), "width") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)size), "height") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, ISOCAST_MODE_HYBRID), "mode") ||
        failed(isocast_renderer_set_orbit(r, 62.0f, 35.0f, 1.0f), "camera") ||
        failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_SURFACE_COLOR,
                                         (isocast_vec3f){0.98f, 0.66f, 0.38f}), "colour") ||
        failed(isocast_renderer_set_lights(r, lights, 2, sizeof lights[0]), "lights") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, 32), "AO samples") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_AO_RADIUS, 0.04f * (float)n), "AO radius") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, 0.45f), "specular") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_SHININESS, 40.0f), "shininess") ||
        failed(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, 0.25f), "ambient") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1), "gradient") ||
        failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_COLOR,
                                         (isocast_vec3f){0.30f, 0.36f, 0.46f}), "background") ||
        failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_BOTTOM,
                                         (isocast_vec3f){0.06f, 0.07f, 0.10f}), "background bottom") ||
        failed(isocast_renderer_render_sync(r, NULL, NULL), "render") ||
        failed(isocast_renderer_write_png(r, path), path))
        goto done;
    printf("wrote %s (%ldx%ld, turbulence %u^3)\n", path, size, size, n);
    rc = 0;

done:
    isocast_renderer_release(r);
    isocast_index_release(index);
    isocast_volume_release(volume);
    return rc;
}
