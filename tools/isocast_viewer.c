/* isocast_viewer.c - isocast-viewer, an interactive window on any volume
 * isocast-render takes (the same options, tool_options.c).
 *
 * Interactive by construction: while the view changes, frames render at a
 * fraction of the window (--preview) and a new input cancels the frame in
 * flight; once input stops for --refine-ms the full-resolution frame
 * follows.  Frames render on the library's threads (viewer_frames.c); this
 * thread only handles input and uploads finished frames.  The window uses
 * SDL's software renderer: the image is made on the CPU, and a stretch blit
 * is all that is left to do, so no GPU is needed (headless CI runs it under
 * Xvfb).
 *
 * Exit status: 0 on quit, 1 a library or SDL call failed, 2 bad usage. */
#define SDL_MAIN_HANDLED
#include "tool_options.h"
#include "tool_outputs.h"
#include "tool_png.h"
#include "tool_scene.h"
#include "viewer_camera.h"
#include "viewer_frames.h"
#include "viewer_script.h"

#include <SDL.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PROG "isocast-viewer"
#define failed tool_failed

/* ==== The program's own options ============================================ */
typedef struct viewer_options {
    const char *script, *screenshot;
    int preview, refine_ms, verbose;
} viewer_options;

static viewer_options *vo(options *o) { return (viewer_options *)o->program; }

static const name_value preview_names[] = {{"1", 1}, {"2", 2}, {"4", 4}, {"8", 8}, {NULL, 0}};

static int opt_script(options *o, const char *a) { vo(o)->script = a; return 0; }
static int opt_preview(options *o, const char *a) { return tool_parse_name("--preview", preview_names, a, &vo(o)->preview); }
static int opt_refine(options *o, const char *a) { return tool_parse_int("--refine-ms", a, 0, 10000, &vo(o)->refine_ms); }
static int opt_verbose(options *o, const char *a) { (void)a; vo(o)->verbose = 1; return 0; }

/* A file name with at most one %d (optionally %0Nd) for the shot number. */
static int opt_screenshot(options *o, const char *a)
{
    const char *p = strchr(a, '%');
    if (p) {
        const char *q = p + 1;
        while (*q >= '0' && *q <= '9') q++;
        if (*q != 'd' || q - p > 4 || strchr(q, '%'))
            return tool_usage_error("--screenshot: '%s' may hold one %%d or %%0Nd and no other %%", a);
    }
    vo(o)->screenshot = a;
    return 0;
}

static const option_def viewer_table[] = {
    {NULL, 0, NULL, NULL, NULL, "Viewer"},
    {"preview", 0, "N", opt_preview, preview_names,
     "while the view changes, render at 1/N of the window per axis (default 4)"},
    {"refine-ms", 0, "MS", opt_refine, NULL, "idle time before the full-resolution frame (default 150)"},
    {"screenshot", 0, "PATTERN", opt_screenshot, NULL,
     "where p writes the window (PNG); %d or %03d is the shot number (default isocast-viewer-%03d.png)"},
    {"script", 0, "FILE", opt_script, NULL, "feed scripted input events (see the README and viewer_script.h)"},
    {"verbose", 0, NULL, opt_verbose, NULL, "print every frame, cancellation, title and screenshot on stdout"},
};

static const tool_program viewer_program = {
    PROG, "(--gen NAME | --raw PATH --dims X,Y,Z --type T | --nrrd PATH) [options]\n"
          "Shows the isosurfaces of a 3D scalar volume in a window; --size is the window size.",
    800, 600, viewer_table, sizeof viewer_table / sizeof viewer_table[0],
    "\nMouse: left drag orbits (about the world z axis), right or middle drag pans, the wheel zooms.\n"
    "Keys:  Up/Down       isovalue -/+ 1% of the value range   Page Up/Page Down  -/+ 10%\n"
    "       1 2 3         accuracy fast, balanced, exact       m  render mode standard/hybrid\n"
    "       s             shadows (adds a key light if none)   a  ambient occlusion\n"
    "       t             a second, translucent isosurface     c  a clip plane through the view centre\n"
    "       r             reset the view                        p  screenshot (the full-resolution frame)\n"
    "       q, Escape     quit\n"
    "The title shows the frame time, the isovalue, the accuracy level and the render mode.\n"
    "\nExample:\n"
    "  " PROG " --gen phantom --gen-size 128 --iso 1500 --light 0.4,0.6,-0.7\n"};

/* ==== The scene the keys change ============================================ */
#define AO_DEFAULT 16

typedef struct viewer_scene {
    isocast_isosurface iso[TOOL_MAX_ISOS];
    int n_iso;
    int use_list;                        /* the options asked for the isosurface list */
    isocast_light lights[TOOL_MAX_LIGHTS];
    int n_lights;                        /* 0: the default headlight */
    float clips[4 * TOOL_MAX_CLIPS];
    int n_clips, clip_cap;
    double vmin, vmax;
    int accuracy, mode;
    int shadows, ao, ao_samples, translucent, clip;
    int own_shadows;                     /* some light of the options' casts shadows */
    isocast_light key_light;             /* added by s when the options gave no light */
    float view_clip[4];                  /* set by c */
} viewer_scene;

static int init_scene(viewer_scene *s, const options *o, isocast_renderer *r, const isocast_volume_info *vi)
{
    isocast_vec3f color;
    int32_t v;
    int i;
    memset(s, 0, sizeof *s);
    s->vmin = vi->value_min;
    s->vmax = vi->value_max;
    s->n_iso = tool_scene_isosurfaces(o, r, s->iso);
    s->use_list = o->n_isos > 1 || (o->n_isos == 1 && o->isos[0].opacity < 1.0f);
    if (s->n_iso == 0) {
        if (failed(isocast_renderer_get_double(r, ISOCAST_PARAM_ISOVALUE, &s->iso[0].value), "isovalue") ||
            failed(isocast_renderer_get_vec3(r, ISOCAST_PARAM_SURFACE_COLOR, &color), "surface colour"))
            return 1;
        s->iso[0].color = color;
        s->iso[0].opacity = 1.0f;
        s->n_iso = 1;
    }
    s->n_lights = tool_scene_lights(o, s->lights);
    for (i = 0; i < s->n_lights; i++) s->own_shadows |= s->lights[i].cast_shadows != 0;
    s->shadows = s->own_shadows;
    for (i = 0; i < o->n_clips; i++) memcpy(s->clips + 4 * i, o->clips[i], sizeof o->clips[i]);
    s->n_clips = o->n_clips;
    if (failed(isocast_renderer_get_int(r, ISOCAST_PARAM_CLIP_CAP, &v), "clip cap")) return 1;
    s->clip_cap = v;
    s->ao_samples = o->has_ao && o->ao > 0 ? o->ao : AO_DEFAULT;
    s->ao = o->has_ao && o->ao > 0;
    if (failed(isocast_renderer_get_int(r, ISOCAST_PARAM_ACCURACY, &v), "accuracy")) return 1;
    s->accuracy = v;
    if (failed(isocast_renderer_get_int(r, ISOCAST_PARAM_RENDER_MODE, &v), "mode")) return 1;
    s->mode = v;
    return 0;
}

/* The translucent companion of t: 10% of the range below the first
 * isovalue, which is the outer surface where f >= isovalue is inside. */
static isocast_isosurface companion(const viewer_scene *s)
{
    isocast_isosurface c;
    double v = s->iso[0].value - 0.1 * (s->vmax - s->vmin);
    c.value = v < s->vmin ? s->vmin : v;
    c.color.x = 0.55f; c.color.y = 0.75f; c.color.z = 1.0f;
    c.opacity = 0.3f;
    return c;
}

static int apply_isosurfaces(const viewer_scene *s, isocast_renderer *r)
{
    isocast_isosurface list[TOOL_MAX_ISOS];
    int n = s->n_iso;
    memcpy(list, s->iso, sizeof list);
    if (s->translucent && n < TOOL_MAX_ISOS) list[n++] = companion(s);
    if (n == 1 && !s->use_list)
        /* the single-surface path, as isocast-render takes one --iso */
        return failed(isocast_renderer_set_isosurfaces(r, NULL, 0, sizeof list[0]), "isosurfaces") ||
               failed(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, list[0].value), "isovalue") ||
               failed(isocast_renderer_set_vec3(r, ISOCAST_PARAM_SURFACE_COLOR, list[0].color), "surface colour");
    return failed(isocast_renderer_set_isosurfaces(r, list, (uint32_t)n, sizeof list[0]), "isosurfaces");
}

static int apply_lights(const viewer_scene *s, isocast_renderer *r)
{
    isocast_light l[TOOL_MAX_LIGHTS];
    int n = s->n_lights, i, any = 0;
    memcpy(l, s->lights, sizeof l);
    /* s: the options' shadow lights as given, or else every light but the headlight */
    for (i = 0; i < n; i++)
        if (l[i].type != ISOCAST_LIGHT_HEADLIGHT) {
            if (!s->shadows) l[i].cast_shadows = 0;
            else if (!s->own_shadows) l[i].cast_shadows = 1;
            any = 1;
        }
    if (s->shadows && !any) {
        /* no light of the options' can cast shadows: a key light and a dim headlight */
        memset(l, 0, 2 * sizeof l[0]);
        l[0] = s->key_light;
        l[1].type = ISOCAST_LIGHT_HEADLIGHT;
        l[1].color.x = l[1].color.y = l[1].color.z = 0.35f;
        n = 2;
    }
    return failed(isocast_renderer_set_lights(r, l, (uint32_t)n, sizeof l[0]), "lights");
}

static int apply_clipping(const viewer_scene *s, isocast_renderer *r)
{
    float planes[4 * TOOL_MAX_CLIPS];
    int n = s->n_clips;
    memcpy(planes, s->clips, sizeof planes);
    if (s->clip && n < TOOL_MAX_CLIPS) memcpy(planes + 4 * n++, s->view_clip, sizeof s->view_clip);
    return failed(isocast_renderer_set_clip_planes(r, planes, (uint32_t)n), "clip planes") ||
           failed(isocast_renderer_set_int(r, ISOCAST_PARAM_CLIP_CAP, s->clip ? 1 : s->clip_cap), "clip cap");
}

static int apply_scene(const viewer_scene *s, isocast_renderer *r)
{
    return apply_isosurfaces(s, r) || apply_lights(s, r) || apply_clipping(s, r) ||
           failed(isocast_renderer_set_int(r, ISOCAST_PARAM_AO_SAMPLES, s->ao ? s->ao_samples : 0), "AO") ||
           failed(isocast_renderer_set_int(r, ISOCAST_PARAM_ACCURACY, s->accuracy), "accuracy") ||
           failed(isocast_renderer_set_int(r, ISOCAST_PARAM_RENDER_MODE, s->mode), "mode");
}

/* ==== The window ================================================================ */
typedef struct viewer {
    const options *opt;
    const viewer_options *vopt;
    SDL_Window *window;
    SDL_Renderer *sdl;
    SDL_Texture *texture;
    uint32_t tex_w, tex_h;
    isocast_renderer *renderer;
    viewer_frames frames;
    viewer_camera camera;
    viewer_scene scene;
    viewer_script script;
    int has_script;
    uint64_t generation;        /* bumped by every change of the view or scene */
    viewer_frame shown;         /* the frame on screen */
    int has_shown;
    double last_input_ms;
    int orbiting, panning;
    int shots_pending, shots_taken;
    char title[256];
    int quit, failed;
} viewer;

static void window_size(viewer *v, int *w, int *h)
{
    if (SDL_GetRendererOutputSize(v->sdl, w, h) != 0 || *w < 1 || *h < 1) *w = *h = 1;
}

static void changed(viewer *v)
{
    v->generation++;
    v->last_input_ms = tool_now_ms();
    if (v->frames.in_flight && v->frames.current.generation != v->generation) {
        if (v->vopt->verbose && !v->frames.cancel_sent)
            printf("cancel %llu\n", (unsigned long long)v->frames.current.id);
        viewer_frames_cancel(&v->frames);
    }
}

static void update_title(viewer *v)
{
    char t[256];
    const viewer_scene *s = &v->scene;
    int w, h;
    window_size(v, &w, &h);
    snprintf(t, sizeof t, PROG " - %.1f ms - iso %.5g - %s - %s - %dx%d%s%s%s%s%s%s",
             v->has_shown ? v->shown.ms : 0.0, s->iso[0].value, name_of(accuracy_names, s->accuracy),
             name_of(mode_names, s->mode), w, h,
             v->has_shown && v->shown.scale > 1 ? " (preview)" : "", s->shadows ? " +shadows" : "",
             s->ao ? " +ao" : "", s->translucent ? " +translucent" : "", s->clip ? " +clip" : "", "");
    if (strcmp(t, v->title) == 0) return;
    snprintf(v->title, sizeof v->title, "%s", t);
    SDL_SetWindowTitle(v->window, t);
    if (v->vopt->verbose) printf("title %s\n", t);
}

/* ---- keys ---------------------------------------------------------------------- */
static void step_isovalue(viewer *v, double fraction)
{
    viewer_scene *s = &v->scene;
    double x = s->iso[0].value + fraction * (s->vmax - s->vmin);
    s->iso[0].value = x < s->vmin ? s->vmin : x > s->vmax ? s->vmax : x;
}

static void toggle_shadows(viewer *v)
{
    viewer_scene *s = &v->scene;
    double f[3], r[3], u[3], d[3];
    int a;
    s->shadows = !s->shadows;
    if (!s->shadows) return;
    /* a key light from above left of the eye, fixed in the world from now on */
    viewer_camera_frame(&v->camera, f, r, u);
    for (a = 0; a < 3; a++) d[a] = f[a] - 0.8 * u[a] + 0.5 * r[a];
    memset(&s->key_light, 0, sizeof s->key_light);
    s->key_light.type = ISOCAST_LIGHT_DIRECTIONAL;
    s->key_light.vector.x = (float)d[0]; s->key_light.vector.y = (float)d[1]; s->key_light.vector.z = (float)d[2];
    s->key_light.color.x = s->key_light.color.y = s->key_light.color.z = 0.85f;
    s->key_light.cast_shadows = 1;
}

static void toggle_clip(viewer *v)
{
    viewer_scene *s = &v->scene;
    double f[3], r[3], u[3];
    if (!s->clip && s->n_clips == TOOL_MAX_CLIPS) {
        fprintf(stderr, PROG ": c: the options use all %d clip planes\n", TOOL_MAX_CLIPS);
        return;
    }
    s->clip = !s->clip;
    /* keep what lies beyond the view centre: the near half is cut away */
    viewer_camera_frame(&v->camera, f, r, u);
    s->view_clip[0] = (float)f[0]; s->view_clip[1] = (float)f[1]; s->view_clip[2] = (float)f[2];
    s->view_clip[3] = (float)-(f[0] * v->camera.target[0] + f[1] * v->camera.target[1] + f[2] * v->camera.target[2]);
}

static void on_key(viewer *v, SDL_Keycode key)
{
    viewer_scene *s = &v->scene;
    switch (key) {
    case SDLK_UP: step_isovalue(v, 0.01); break;
    case SDLK_DOWN: step_isovalue(v, -0.01); break;
    case SDLK_PAGEUP: step_isovalue(v, 0.1); break;
    case SDLK_PAGEDOWN: step_isovalue(v, -0.1); break;
    case SDLK_1: case SDLK_KP_1: s->accuracy = ISOCAST_ACCURACY_FAST; break;
    case SDLK_2: case SDLK_KP_2: s->accuracy = ISOCAST_ACCURACY_BALANCED; break;
    case SDLK_3: case SDLK_KP_3: s->accuracy = ISOCAST_ACCURACY_EXACT; break;
    case SDLK_m: s->mode = s->mode == ISOCAST_MODE_HYBRID ? ISOCAST_MODE_STANDARD : ISOCAST_MODE_HYBRID; break;
    case SDLK_s: toggle_shadows(v); break;
    case SDLK_a: s->ao = !s->ao; break;
    case SDLK_t: s->translucent = !s->translucent; break;
    case SDLK_c: toggle_clip(v); break;
    case SDLK_r: viewer_camera_reset(&v->camera); break;
    case SDLK_p: v->shots_pending++; return;
    case SDLK_q: case SDLK_ESCAPE: v->quit = 1; return;
    default: return;
    }
    if (apply_scene(s, v->renderer)) v->failed = 1;
    changed(v);
}

/* ---- mouse ---------------------------------------------------------------------- */
static void camera_changed(viewer *v)
{
    if (failed(viewer_camera_apply(&v->camera, v->renderer), "camera")) v->failed = 1;
    changed(v);
}

static void on_event(viewer *v, const SDL_Event *ev)
{
    int w, h;
    switch (ev->type) {
    case SDL_QUIT: v->quit = 1; break;
    case SDL_KEYDOWN: on_key(v, ev->key.keysym.sym); break;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
        if (ev->button.button == SDL_BUTTON_LEFT) v->orbiting = ev->type == SDL_MOUSEBUTTONDOWN;
        else if (ev->button.button == SDL_BUTTON_RIGHT || ev->button.button == SDL_BUTTON_MIDDLE)
            v->panning = ev->type == SDL_MOUSEBUTTONDOWN;
        break;
    case SDL_MOUSEMOTION:
        if (v->orbiting) viewer_camera_orbit(&v->camera, ev->motion.xrel, ev->motion.yrel);
        else if (v->panning) {
            window_size(v, &w, &h);
            viewer_camera_pan(&v->camera, ev->motion.xrel, ev->motion.yrel, h);
        } else break;
        camera_changed(v);
        break;
    case SDL_MOUSEWHEEL:
        viewer_camera_zoom(&v->camera, ev->wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -ev->wheel.y : ev->wheel.y);
        camera_changed(v);
        break;
    case SDL_WINDOWEVENT:
        if (ev->window.event == SDL_WINDOWEVENT_SIZE_CHANGED) changed(v);
        break;
    default: break;
    }
}

/* ---- frames ---------------------------------------------------------------------- */
static void upload(const uint8_t *rgba, const viewer_frame *f, void *user)
{
    viewer *v = (viewer *)user;
    if (!v->texture || v->tex_w != f->width || v->tex_h != f->height) {
        if (v->texture) SDL_DestroyTexture(v->texture);
        v->texture = SDL_CreateTexture(v->sdl, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING,
                                       (int)f->width, (int)f->height);
        v->tex_w = f->width;
        v->tex_h = f->height;
        if (!v->texture) return;
        /* the library's alpha is coverage; the window shows the colour */
        SDL_SetTextureBlendMode(v->texture, SDL_BLENDMODE_NONE);
    }
    SDL_UpdateTexture(v->texture, NULL, rgba, (int)f->width * 4);
}

static const char *status_word(isocast_status st)
{
    return st == ISOCAST_OK ? "done" : st == ISOCAST_ERR_CANCELLED ? "cancelled" : isocast_status_name(st);
}

static void frame_done(viewer *v)
{
    viewer_frame f = viewer_frames_finish(&v->frames);
    if (v->vopt->verbose)
        printf("frame %llu %ux%u scale %d %s %.2f ms\n", (unsigned long long)f.id, (unsigned)f.width,
               (unsigned)f.height, f.scale, status_word(f.status), f.ms);
    if (f.status == ISOCAST_OK) {
        viewer_frames_take(&v->frames, upload, v);
        v->shown = f;
        v->has_shown = 1;
    } else if (f.status != ISOCAST_ERR_CANCELLED) {
        fprintf(stderr, PROG ": frame: %s: %s\n", isocast_status_name(f.status), isocast_last_error_message());
        v->failed = 1;
    }
}

/* The full-resolution frame of the current view is on screen. */
static int up_to_date(const viewer *v)
{
    return v->has_shown && v->shown.generation == v->generation && v->shown.scale == 1 && !v->frames.in_flight;
}

/* Starts the next frame if one is due: a preview while input is recent,
 * the full resolution once it has stopped. */
static void schedule(viewer *v)
{
    int w, h, scale;
    double quiet = tool_now_ms() - v->last_input_ms;
    isocast_status st;
    if (v->frames.in_flight || up_to_date(v)) return;
    scale = quiet < v->vopt->refine_ms ? v->vopt->preview : 1;
    /* the preview of this view is on screen: wait for the refinement */
    if (scale > 1 && v->has_shown && v->shown.generation == v->generation) return;
    window_size(v, &w, &h);
    w = (w + scale - 1) / scale;
    h = (h + scale - 1) / scale;
    st = viewer_frames_start(&v->frames, (uint32_t)w, (uint32_t)h, scale, v->generation);
    if (failed(st, "render")) v->failed = 1;
}

static void draw(viewer *v)
{
    SDL_SetRenderDrawColor(v->sdl, 0, 0, 0, 255);
    SDL_RenderClear(v->sdl);
    if (v->texture) SDL_RenderCopy(v->sdl, v->texture, NULL, NULL);
}

/* The file name of shot n from the pattern (its one %d or %0Nd, if any;
 * opt_screenshot checked the form). */
static void shot_name(const char *pattern, int n, char *out, size_t size)
{
    const char *p = strchr(pattern, '%'), *q;
    char num[32];
    int width = 0;
    if (!p) { snprintf(out, size, "%s", pattern); return; }
    for (q = p + 1; *q >= '0' && *q <= '9'; q++) width = 10 * width + (*q - '0');
    snprintf(num, sizeof num, p[1] == '0' ? "%0*d" : "%*d", width, n);
    snprintf(out, size, "%.*s%s%s", (int)(p - pattern), pattern, num, q + 1);
}

/* The window as drawn, through a temporary beside the target.  A failure
 * is reported and the viewer goes on. */
static int screenshot(viewer *v)
{
    char path[1024];
    tool_outputs set;
    const char *tmp;
    uint8_t *rgb;
    int w, h, bad;
    window_size(v, &w, &h);
    shot_name(v->vopt->screenshot, ++v->shots_taken, path, sizeof path);
    rgb = (uint8_t *)malloc((size_t)w * h * 3);
    memset(&set, 0, sizeof set);
    if (!rgb || !(tmp = tool_outputs_add(&set, path))) {
        free(rgb);
        return 1;
    }
    bad = SDL_RenderReadPixels(v->sdl, NULL, SDL_PIXELFORMAT_RGB24, rgb, w * 3) != 0;
    if (bad) fprintf(stderr, PROG ": screenshot: %s\n", SDL_GetError());
    bad = bad || tool_write_png(tmp, (uint32_t)w, (uint32_t)h, 3, rgb);
    free(rgb);
    if (bad) tool_outputs_abort(&set);
    else bad = tool_outputs_commit(&set);
    if (!bad) printf("screenshot %s %dx%d\n", path, w, h);
    fflush(stdout);
    return bad;
}

/* ---- the loop -------------------------------------------------------------------- */
static int wait_ms(viewer *v)
{
    double quiet = tool_now_ms() - v->last_input_ms;
    int t = 100, s;
    if (!v->frames.in_flight && !up_to_date(v) && quiet < v->vopt->refine_ms)
        t = (int)(v->vopt->refine_ms - quiet) + 1;
    if (v->has_script) {
        s = viewer_script_step(&v->script, tool_now_ms(), up_to_date(v) && v->shots_pending == 0,
                               v->frames.in_flight && v->frames.current.scale == 1 && !v->frames.cancel_sent);
        if (s >= 0 && s < t) t = s == 0 ? 2 : s;
    }
    return t;
}

static void loop(viewer *v)
{
    while (!v->quit && !v->failed) {
        SDL_Event ev;
        int redraw = 0;
        if (SDL_WaitEventTimeout(&ev, wait_ms(v))) {
            do {
                if (ev.type != v->frames.done_event) {
                    on_event(v, &ev);
                    if (ev.type == SDL_WINDOWEVENT) redraw = 1;
                }
            } while (!v->quit && SDL_PollEvent(&ev));
        }
        if (viewer_frames_ready(&v->frames)) {
            frame_done(v);
            redraw = 1;
        }
        schedule(v);
        if (redraw) {
            draw(v);
            if (v->shots_pending && up_to_date(v))
                for (; v->shots_pending; v->shots_pending--) screenshot(v);
            SDL_RenderPresent(v->sdl);
            update_title(v);
            fflush(stdout);
        } else if (v->shots_pending && up_to_date(v)) {
            draw(v);
            for (; v->shots_pending; v->shots_pending--) screenshot(v);
            SDL_RenderPresent(v->sdl);
        }
    }
}

/* ==== Setup ====================================================================== */
static int open_window(viewer *v)
{
    /* By default SDL would put the software renderer's window surface on a
     * GL texture (Mesa's swrast under Xvfb); the X server's own image path
     * is all a CPU-made frame needs. */
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        fprintf(stderr, PROG ": SDL: %s\n", SDL_GetError());
        return 1;
    }
    v->window = SDL_CreateWindow(PROG, SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, v->opt->width,
                                 v->opt->height, SDL_WINDOW_RESIZABLE);
    if (v->window) v->sdl = SDL_CreateRenderer(v->window, -1, SDL_RENDERER_SOFTWARE);
    if (!v->window || !v->sdl) {
        fprintf(stderr, PROG ": SDL: %s\n", SDL_GetError());
        return 1;
    }
    return 0;
}

static int load(viewer *v, isocast_volume **vol, isocast_index **index)
{
    isocast_index_desc idesc = ISOCAST_INDEX_DESC_INIT;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    const options *o = v->opt;
    idesc.block_size = (uint32_t)o->block;
    idesc.num_threads = (uint32_t)o->threads;
    return failed(tool_load_volume(o, vol), o->path ? o->path : "--gen") ||
           failed(isocast_volume_get_info(*vol, &info), "volume info") ||
           failed(isocast_index_build(index, *vol, &idesc), "index") ||
           failed(isocast_renderer_create(&v->renderer, *index), "renderer") ||
           tool_setup_renderer(o, v->renderer, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR)) ||
           init_scene(&v->scene, o, v->renderer, &info) || apply_scene(&v->scene, v->renderer) ||
           failed(viewer_camera_init(&v->camera, v->renderer) ? ISOCAST_ERR_INTERNAL : ISOCAST_OK, "camera") ||
           failed(viewer_camera_apply(&v->camera, v->renderer), "camera");
}

int main(int argc, char **argv)
{
    viewer_options p;
    options o;
    viewer v;
    isocast_volume *vol = NULL;
    isocast_index *index = NULL;
    int rc;
    SDL_SetMainReady();
    memset(&p, 0, sizeof p);
    p.screenshot = "isocast-viewer-%03d.png";
    p.preview = 4;
    p.refine_ms = 150;
    o.program = &p;
    rc = tool_parse_args(&viewer_program, argc, argv, &o);
    if (rc != 0) return rc > 0 ? 0 : EXIT_USAGE;
    if (tool_check_options(&o) != 0) return EXIT_USAGE;

    memset(&v, 0, sizeof v);
    v.opt = &o;
    v.vopt = &p;
    if (p.script) {
        if (viewer_script_load(&v.script, p.script) != 0) return EXIT_USAGE;
        v.has_script = 1;
    }
    rc = load(&v, &vol, &index) || open_window(&v) || viewer_frames_init(&v.frames, v.renderer);
    if (rc == 0) {
        v.last_input_ms = tool_now_ms() - p.refine_ms;   /* the first frame: full resolution */
        update_title(&v);
        loop(&v);
        rc = v.failed;
    }
    /* The renderer's threads called SDL_PushEvent: they end before SDL does. */
    viewer_frames_destroy(&v.frames);
    isocast_renderer_release(v.renderer);
    isocast_index_release(index);
    isocast_volume_release(vol);
    if (v.texture) SDL_DestroyTexture(v.texture);
    if (v.sdl) SDL_DestroyRenderer(v.sdl);
    if (v.window) SDL_DestroyWindow(v.window);
    SDL_Quit();
    viewer_script_free(&v.script);
    return rc ? 1 : 0;
}
