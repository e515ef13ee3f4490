/* tool_scene.c - loads or generates the volume and applies the options to a
 * renderer: image, method, scene (isosurfaces, lights, effects, clipping,
 * background) and camera.  Only the public API is used.                   */
#include "tool_scene.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

double tool_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int tool_failed(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 0;
    fprintf(stderr, "%s: %s: %s: %s\n", tool_program_name(), what, isocast_status_name(st),
            isocast_last_error_message());
    return 1;
}
#define failed tool_failed

isocast_status tool_load_volume(const options *o, isocast_volume **out)
{
    if (o->input == IN_RAW) {
        isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
        d.path = o->path;
        memcpy(d.dims, o->dims, sizeof d.dims);
        d.type = (isocast_scalar_type)o->type;
        d.endian = o->has_endian ? (isocast_endian)o->endian : ISOCAST_ENDIAN_NATIVE;
        d.header_offset = o->offset;
        if (o->has_spacing) {
            d.spacing.x = o->spacing[0]; d.spacing.y = o->spacing[1]; d.spacing.z = o->spacing[2];
        }
        return isocast_volume_load_raw(out, &d);
    }
    if (o->input == IN_NRRD || o->input == IN_FILE) {
        /* Files may come from anywhere: data files stay next to their header
         * unless told otherwise. */
        isocast_load_desc d = ISOCAST_LOAD_DESC_INIT;
        d.format = o->input == IN_NRRD ? ISOCAST_FORMAT_NRRD : ISOCAST_FORMAT_AUTO;
        d.flags = o->allow_any_data_file ? 0u : (uint32_t)ISOCAST_LOAD_CONFINE_DATA_FILES;
        return isocast_volume_load(out, o->path, &d);
    }
    {
        isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
        int a;
        d.generator = (isocast_generator)o->gen;
        for (a = 0; a < 3; a++) d.dims[a] = o->gen_size ? o->gen_size : o->dims[a]; /* 0 => 64 */
        d.type = (isocast_scalar_type)o->gen_type;
        d.seed = o->seed;
        memcpy(d.params, o->gen_params, sizeof d.params);
        d.num_threads = (uint32_t)o->threads;
        return isocast_volume_generate(out, &d);
    }
}

static isocast_vec3f vec3(const float v[3])
{
    isocast_vec3f r;
    r.x = v[0]; r.y = v[1]; r.z = v[2];
    return r;
}

int tool_scene_isosurfaces(const options *o, isocast_renderer *r, isocast_isosurface out[TOOL_MAX_ISOS])
{
    isocast_vec3f dflt = {0.9f, 0.85f, 0.75f};
    int i;
    isocast_renderer_get_vec3(r, ISOCAST_PARAM_SURFACE_COLOR, &dflt);
    for (i = 0; i < o->n_isos; i++) {
        out[i].value = o->isos[i].value;
        out[i].color = o->isos[i].has_color ? vec3(o->isos[i].color) : dflt;
        out[i].opacity = o->isos[i].opacity;
    }
    return o->n_isos;
}

int tool_scene_lights(const options *o, isocast_light out[TOOL_MAX_LIGHTS])
{
    int i, n = 0;
    if (o->n_lights == 0 && !o->has_headlight) return 0;
    for (i = 0; i < o->n_lights; i++, n++) {
        out[n].type = o->lights[i].type;
        out[n].vector = vec3(o->lights[i].vector);
        out[n].color = vec3(o->lights[i].color);
        out[n].cast_shadows = (uint32_t)o->lights[i].shadows;
    }
    if (o->headlight) {
        memset(&out[n], 0, sizeof out[n]);
        out[n].type = ISOCAST_LIGHT_HEADLIGHT;
        out[n].color = vec3(o->headlight_color);
        n++;
    }
    return n;
}

/* One --iso with no opacity keeps the short single-surface path (ISOVALUE and
 * SURFACE_COLOR); several, or a translucent one, go through the list. */
static int setup_isosurfaces(const options *o, isocast_renderer *r)
{
    isocast_isosurface s[TOOL_MAX_ISOS];
    int n;
    if (o->n_isos == 0) return 0;
    if (o->n_isos == 1 && o->isos[0].opacity == 1.0f) {
        return failed(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, o->isos[0].value), "--iso") ||
               (o->isos[0].has_color &&
                failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_SURFACE_COLOR, vec3(o->isos[0].color)), "--iso"));
    }
    n = tool_scene_isosurfaces(o, r, s);
    return failed(isocast_renderer_set_isosurfaces(r, s, (uint32_t)n, sizeof s[0]), "--iso");
}

static int setup_clipping(const options *o, isocast_renderer *r)
{
    float planes[4 * TOOL_MAX_CLIPS];
    int i;
    if (o->n_clips + o->has_clip_box == 0) return 0;
    for (i = 0; i < o->n_clips; i++) memcpy(planes + 4 * i, o->clips[i], sizeof o->clips[i]);
    if (o->n_clips && failed(isocast_renderer_set_clip_planes(r, planes, (uint32_t)o->n_clips), "--clip")) return 1;
    if (o->has_clip_box &&
        (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CLIP_BOX_MIN, vec3(o->clip_box)), "--clip-box") ||
         failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CLIP_BOX_MAX, vec3(o->clip_box + 3)), "--clip-box") ||
         failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_BOX, 1), "--clip-box")))
        return 1;
    /* the library's default is capped; the command line asks for it */
    return failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, o->capped_count > 0), "--clip");
}

static int setup_scene(const options *o, isocast_renderer *r)
{
    isocast_light lights[TOOL_MAX_LIGHTS];
    int n_lights = tool_scene_lights(o, lights);
    if (setup_isosurfaces(o, r) ||
        (n_lights && failed(isocast_renderer_set_lights(r, lights, (uint32_t)n_lights, sizeof lights[0]), "--light")) ||
        (o->has_ambient && failed(isocast_renderer_set_float(r, ISOCAST_PARAM_AMBIENT, o->ambient), "--ambient")) ||
        (o->has_specular && failed(isocast_renderer_set_float(r, ISOCAST_PARAM_SPECULAR, o->specular), "--specular")) ||
        (o->has_shininess && failed(isocast_renderer_set_float(r, ISOCAST_PARAM_SHININESS, o->shininess), "--shininess")) ||
        (o->has_ao && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, o->ao), "--ao")) ||
        (o->has_ao_radius && failed(isocast_renderer_set_float(r, ISOCAST_PARAM_AO_RADIUS, o->ao_radius), "--ao-radius")) ||
        (o->has_ao_seed && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SEED, o->ao_seed), "--ao-seed")) ||
        (o->max_layers && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_MAX_LAYERS, o->max_layers), "--max-layers")) ||
        setup_clipping(o, r))
        return 1;
    if (o->has_fog &&
        (failed(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_START, o->fog[0]), "--fog") ||
         failed(isocast_renderer_set_float(r, ISOCAST_PARAM_FOG_END, o->fog[1]), "--fog") ||
         (o->has_fog_color && failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_FOG_COLOR, vec3(o->fog_color)), "--fog"))))
        return 1;
    if (o->has_background &&
        (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_COLOR, vec3(o->background)), "--background") ||
         (o->has_gradient &&
          (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_BACKGROUND_BOTTOM, vec3(o->background_bottom)), "--background") ||
           failed(isocast_renderer_set_int(r, ISOCAST_PARAM_BACKGROUND_GRADIENT, 1), "--background")))))
        return 1;
    return 0;
}

int tool_setup_renderer(const options *o, isocast_renderer *r, int32_t channels)
{
    if (failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, o->width), "--width") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, o->height), "--height") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, o->threads), "--threads") ||
        failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS, channels), "channels") ||
        (o->mode && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, o->mode), "--mode")) ||
        (o->tile && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_TILE_SIZE, o->tile), "--tile")) ||
        (o->normal && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_NORMAL_METHOD, o->normal), "--normal")) ||
        (o->k && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_K, o->k), "--k")) ||
        (o->packet && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_PACKET, o->packet), "--packet")) ||
        (o->has_adaptive && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_HYBRID_ADAPTIVE, o->adaptive), "--adaptive")) ||
        (o->has_schedule && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_SCHEDULE, o->schedule), "--schedule")) ||
        (o->has_curve && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_TILE_CURVE, o->curve), "--curve")) ||
        (o->accuracy && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_ACCURACY, o->accuracy), "--accuracy")) ||
        (o->method && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_INTERSECT_METHOD, o->method), "--method")) ||
        (o->has_steps && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_INTERSECT_STEPS, o->steps), "--steps")) ||
        (o->precision && failed(isocast_renderer_set_int(r, ISOCAST_PARAM_PRECISION, o->precision), "--precision")) ||
        setup_scene(o, r))
        return 1;

    /* The renderer starts at the orbit view (60, 30, zoom 1), with the target
     * at the volume centre and up = +z; explicit options override parts.    */
    if (o->has_view || o->has_zoom) {
        float phi = o->has_view ? o->phi : 60.0f, theta = o->has_view ? o->theta : 30.0f;
        float zoom = (o->has_zoom || o->zoom_from_word) ? o->zoom : 1.0f;
        if (failed(isocast_renderer_set_orbit(r, phi, theta, zoom), "--view")) return 1;
    }
    if (o->has_eye) {
        isocast_vec3f v = {o->eye[0], o->eye[1], o->eye[2]};
        if (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, v), "--eye")) return 1;
    }
    if (o->has_target) {
        isocast_vec3f v = {o->target[0], o->target[1], o->target[2]};
        if (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, v), "--target")) return 1;
    }
    if (o->has_up) {
        isocast_vec3f v = {o->up[0], o->up[1], o->up[2]};
        if (failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, v), "--up")) return 1;
    }
    if (o->has_fov && failed(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY, o->fov), "--fov"))
        return 1;
    if (o->has_ortho &&
        (failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC),
                "--ortho") ||
         failed(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, o->ortho), "--ortho")))
        return 1;
    return 0;
}
