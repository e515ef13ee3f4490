/* minimal.c - the smallest complete isocast program: generate a volume, build
 * its index, render one frame and save it as a PNG.
 *
 *     isocast-minimal [out.png]        (default: minimal.png)
 *
 * Every call returns an isocast_status; on failure the detail is in the
 * calling thread's isocast_last_error_message().                             */
#include <isocast/isocast.h>

#include <stdio.h>

/* Prints the failure of `what` and returns non-zero, so calls chain with ||. */
static int failed(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 0;
    fprintf(stderr, "isocast-minimal: %s: %s: %s\n", what, isocast_status_name(st),
            isocast_last_error_message());
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "minimal.png";
    isocast_generator_desc gen = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *volume = NULL;
    isocast_index *index = NULL;
    isocast_renderer *r = NULL;
    int rc = 1;

    /* The classic 64^3 Marschner-Lobb test signal; its suggested isovalue
     * (0.5) becomes the renderer's default, so no ISOVALUE is set below.   */
    gen.generator = ISOCAST_GEN_MARSCHNER_LOBB;
    gen.dims[0] = gen.dims[1] = gen.dims[2] = 64;

    if (failed(isocast_volume_generate(&volume, &gen), "generate") ||
        failed(isocast_index_build(&index, volume, NULL), "index") ||   /* NULL: defaults */
        failed(isocast_renderer_create(&r, index), "renderer") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 512), "width") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 512), "height") ||
        failed(isocast_renderer_set_orbit(r, 60.0f, 30.0f, 1.0f), "camera") ||
        failed(isocast_renderer_render_sync(r, NULL, NULL), "render") ||
        failed(isocast_renderer_write_png(r, path), path))
        goto done;
    printf("wrote %s\n", path);
    rc = 0;

done:
    /* Children retain their parents, so the order does not matter, and
     * release(NULL) is a no-op, so this is safe after any failure.         */
    isocast_renderer_release(r);
    isocast_index_release(index);
    isocast_volume_release(volume);
    return rc;
}
