/* settings.c - a renderer's settings: the defaults, validation and storage of
 * every ISOCAST_PARAM_*, the lights, isosurfaces and clip planes.  No locks,
 * no threads: renderer.c locks around these calls.
 *
 * One table row per parameter: {id, type, check, offset, min, max, name}.
 * The getters, the setters and isocast_param_info read the same rows, so a
 * parameter is added in one place.  ACCURACY is the one parameter without
 * storage of its own: it names a (method, steps) pair (intersect.c). */
#include "render_internal.h"

#include <string.h>

enum { T_INT = ISOCAST_PARAM_TYPE_INT, T_FLOAT = ISOCAST_PARAM_TYPE_FLOAT, T_VEC3 = ISOCAST_PARAM_TYPE_VEC3 };

/* How a value is checked against [min, max]. */
enum {
    C_RANGE,        /* min <= v <= max */
    C_ENUM,         /* min <= v <= max, message "unknown" */
    C_ONE_OF,       /* v in the row's values (min and max are the smallest and largest) */
    C_MASK,         /* no bits outside max */
    C_ANY,          /* every int32 */
    C_POSITIVE,     /* finite, v > min (and v < max if max is finite) */
    C_FINITE,       /* finite, v >= min */
    C_COLOR,        /* every component in [0, 1] */
    C_VECTOR        /* every component finite */
};

#define NO_FIELD ((uint16_t)0xffff)
#define F(field) ((uint16_t)offsetof(isocast__settings, field))

typedef struct param_def {
    int32_t     id;
    uint8_t     type, check;
    uint16_t    offset;
    double      min, max;
    const char *name;
    const int32_t *values;  /* C_ONE_OF: the count, then the values */
    const char *allowed;    /* C_ONE_OF: the values, for the message */
} param_def;

static const int32_t tile_sizes[] = {3, 0, 8, 16}, packets[] = {3, 1, 2, 4};

static const param_def params[] = {
    {ISOCAST_PARAM_ISOVALUE,          T_FLOAT, C_FINITE,   F(iso), -INFINITY, INFINITY, "isovalue", NULL, NULL},
    {ISOCAST_PARAM_IMAGE_WIDTH,       T_INT,   C_RANGE,    F(width), 1, ISOCAST__MAX_IMAGE, "image size", NULL, NULL},
    {ISOCAST_PARAM_IMAGE_HEIGHT,      T_INT,   C_RANGE,    F(height), 1, ISOCAST__MAX_IMAGE, "image size", NULL, NULL},
    {ISOCAST_PARAM_NUM_THREADS,       T_INT,   C_RANGE,    F(num_threads), 0, ISOCAST__MAX_THREADS, "num_threads", NULL, NULL},
    {ISOCAST_PARAM_RENDER_MODE,       T_INT,   C_ENUM,     F(mode), ISOCAST_MODE_STANDARD, ISOCAST_MODE_HYBRID, "render mode", NULL, NULL},
    {ISOCAST_PARAM_CHANNELS,          T_INT,   C_MASK,     F(channels), 0, ISOCAST__ALL_CHANNELS, "channel mask", NULL, NULL},
    {ISOCAST_PARAM_TILE_SIZE,         T_INT,   C_ONE_OF,   F(tile), 0, 16, "tile size", tile_sizes, "0, 8 or 16"},
    {ISOCAST_PARAM_HYBRID_K,          T_INT,   C_RANGE,    F(k), 1, 1024, "k", NULL, NULL},
    {ISOCAST_PARAM_HYBRID_PACKET,     T_INT,   C_ONE_OF,   F(packet), 1, 4, "packet", packets, "1, 2 or 4"},
    {ISOCAST_PARAM_HYBRID_ADAPTIVE,   T_INT,   C_RANGE,    F(adaptive), 0, 1, "adaptive", NULL, NULL},
    {ISOCAST_PARAM_TILE_CURVE,        T_INT,   C_ENUM,     F(curve), ISOCAST_CURVE_MORTON, ISOCAST_CURVE_HILBERT, "curve", NULL, NULL},
    {ISOCAST_PARAM_SCHEDULE,          T_INT,   C_ENUM,     F(schedule), ISOCAST_SCHEDULE_GROUPS, ISOCAST_SCHEDULE_DYNAMIC, "schedule", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_EYE,        T_VEC3,  C_VECTOR,   F(eye), -INFINITY, INFINITY, "camera eye", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_TARGET,     T_VEC3,  C_VECTOR,   F(target), -INFINITY, INFINITY, "camera target", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_UP,         T_VEC3,  C_VECTOR,   F(up), -INFINITY, INFINITY, "camera up", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_FOVY,       T_FLOAT, C_POSITIVE, F(fovy), 0, 180, "field of view", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_PROJECTION, T_INT,   C_ENUM,     F(projection), ISOCAST_PROJECTION_PERSPECTIVE, ISOCAST_PROJECTION_ORTHOGRAPHIC, "projection", NULL, NULL},
    {ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, T_FLOAT, C_POSITIVE, F(ortho_height), 0, INFINITY, "ortho height", NULL, NULL},
    {ISOCAST_PARAM_NORMAL_METHOD,     T_INT,   C_ENUM,     F(normal_method), ISOCAST_NORMAL_CENTRAL, ISOCAST_NORMAL_INTERP_CD, "normal method", NULL, NULL},
    {ISOCAST_PARAM_SURFACE_COLOR,     T_VEC3,  C_COLOR,    F(surface), 0, 1, "surface colour", NULL, NULL},
    {ISOCAST_PARAM_BACKGROUND_COLOR,  T_VEC3,  C_COLOR,    F(background), 0, 1, "background colour", NULL, NULL},
    {ISOCAST_PARAM_AMBIENT,           T_FLOAT, C_RANGE,    F(ambient), 0, 1, "ambient", NULL, NULL},
    {ISOCAST_PARAM_ACCURACY,          T_INT,   C_ENUM,     NO_FIELD, ISOCAST_ACCURACY_FAST, ISOCAST_ACCURACY_EXACT, "accuracy level", NULL, NULL},
    {ISOCAST_PARAM_INTERSECT_METHOD,  T_INT,   C_ENUM,     F(method), ISOCAST_INTERSECT_LINEAR, ISOCAST_INTERSECT_MARMITT, "intersection method", NULL, NULL},
    {ISOCAST_PARAM_INTERSECT_STEPS,   T_INT,   C_RANGE,    F(steps), 0, 64, "steps", NULL, NULL},
    {ISOCAST_PARAM_PRECISION,         T_INT,   C_ENUM,     F(precision), ISOCAST_PRECISION_FLOAT, ISOCAST_PRECISION_DOUBLE, "precision", NULL, NULL},
    {ISOCAST_PARAM_SPECULAR,          T_FLOAT, C_RANGE,    F(specular), 0, 16, "specular", NULL, NULL},
    {ISOCAST_PARAM_SHININESS,         T_FLOAT, C_RANGE,    F(shininess), 1, 4096, "shininess", NULL, NULL},
    {ISOCAST_PARAM_AO_SAMPLES,        T_INT,   C_RANGE,    F(ao_samples), 0, 256, "AO samples", NULL, NULL},
    {ISOCAST_PARAM_AO_RADIUS,         T_FLOAT, C_POSITIVE, F(ao_radius), 0, INFINITY, "AO radius", NULL, NULL},
    {ISOCAST_PARAM_AO_SEED,           T_INT,   C_ANY,      F(ao_seed), INT32_MIN, INT32_MAX, "AO seed", NULL, NULL},
    {ISOCAST_PARAM_MAX_LAYERS,        T_INT,   C_RANGE,    F(max_layers), 1, 16, "max layers", NULL, NULL},
    {ISOCAST_PARAM_CLIP_BOX,          T_INT,   C_RANGE,    F(clip_box), 0, 1, "clip box", NULL, NULL},
    {ISOCAST_PARAM_CLIP_BOX_MIN,      T_VEC3,  C_VECTOR,   F(box_lo), -INFINITY, INFINITY, "clip box min", NULL, NULL},
    {ISOCAST_PARAM_CLIP_BOX_MAX,      T_VEC3,  C_VECTOR,   F(box_hi), -INFINITY, INFINITY, "clip box max", NULL, NULL},
    {ISOCAST_PARAM_CLIP_CAP,          T_INT,   C_RANGE,    F(clip_cap), 0, 1, "clip cap", NULL, NULL},
    {ISOCAST_PARAM_FOG_START,         T_FLOAT, C_FINITE,   F(fog_start), 0, INFINITY, "fog distance", NULL, NULL},
    {ISOCAST_PARAM_FOG_END,           T_FLOAT, C_FINITE,   F(fog_end), 0, INFINITY, "fog distance", NULL, NULL},
    {ISOCAST_PARAM_FOG_COLOR,         T_VEC3,  C_COLOR,    F(fog_color), 0, 1, "fog colour", NULL, NULL},
    {ISOCAST_PARAM_BACKGROUND_BOTTOM, T_VEC3,  C_COLOR,    F(bg_bottom), 0, 1, "background bottom colour", NULL, NULL},
    {ISOCAST_PARAM_BACKGROUND_GRADIENT, T_INT, C_RANGE,    F(gradient), 0, 1, "background gradient", NULL, NULL},
};

static const param_def *find(isocast_param p)
{
    size_t i;
    for (i = 0; i < sizeof params / sizeof params[0]; i++)
        if (params[i].id == (int32_t)p) return &params[i];
    return NULL;
}

static const char *type_name(int type)
{
    return type == T_INT ? "int" : type == T_FLOAT ? "float" : "vec3";
}

/* The row of p if it has the given type; else the UNSUPPORTED error in *st. */
static const param_def *lookup(isocast_param p, int type, isocast_status *st)
{
    const param_def *d = find(p);
    *st = ISOCAST_OK;
    if (!d || d->type != type) {
        *st = isocast__fail(ISOCAST_ERR_UNSUPPORTED, "parameter %d is unknown or not of type %s", (int)p,
                            type_name(type));
        return NULL;
    }
    return d;
}

static int32_t *int_field(isocast__settings *s, const param_def *d)
{
    return (int32_t *)(void *)((char *)s + d->offset);
}

static double *double_field(isocast__settings *s, const param_def *d)
{
    return (double *)(void *)((char *)s + d->offset);
}

static isocast_status check_int(const param_def *d, int32_t v)
{
    switch (d->check) {
    case C_ENUM:
        if (v >= d->min && v <= d->max) return ISOCAST_OK;
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %d is unknown", d->name, v);
    case C_ONE_OF:
        {
            int32_t i;
            for (i = 1; i <= d->values[0]; i++)
                if (v == d->values[i]) return ISOCAST_OK;
        }
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %d: use %s", d->name, v, d->allowed);
    case C_MASK:
        if (!((uint32_t)v & ~(uint32_t)d->max)) return ISOCAST_OK;
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s 0x%x has unknown bits", d->name, (unsigned)v);
    case C_ANY:
        return ISOCAST_OK;
    default:
        if (v >= d->min && v <= d->max) return ISOCAST_OK;
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %d: use %.0f..%.0f", d->name, v, d->min, d->max);
    }
}

static isocast_status check_double(const param_def *d, double v)
{
    switch (d->check) {
    case C_POSITIVE:
        if (v > d->min && (isfinite(d->max) ? v < d->max : isfinite(v))) return ISOCAST_OK;
        if (isfinite(d->max))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %g: use (%g, %g)", d->name, v, d->min, d->max);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %g must be positive and finite", d->name, v);
    case C_FINITE:
        if (isfinite(v) && v >= d->min) return ISOCAST_OK;
        if (isfinite(d->min))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %g must be finite and >= %g", d->name, v, d->min);
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s must be finite", d->name);
    default:
        if (v >= d->min && v <= d->max) return ISOCAST_OK;
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s %g: use %g..%g", d->name, v, d->min, d->max);
    }
}

isocast_status isocast__settings_set_int(isocast__settings *s, isocast_param p, int32_t value)
{
    isocast_status st;
    const param_def *d = lookup(p, T_INT, &st);
    if (!d || (st = check_int(d, value)) != ISOCAST_OK) return st;
    if (d->offset == NO_FIELD) {                        /* ACCURACY */
        isocast__solver sv;
        isocast__solver_for_level(&sv, value);
        s->method = sv.method;
        s->steps = sv.steps;
    } else {
        *int_field(s, d) = value;
    }
    return ISOCAST_OK;
}

isocast_status isocast__settings_get_int(const isocast__settings *s, isocast_param p, int32_t *out)
{
    isocast_status st;
    const param_def *d = lookup(p, T_INT, &st);
    if (!d) return st;
    *out = d->offset == NO_FIELD ? isocast__level_of_solver(s->method, s->steps)
                                 : *int_field((isocast__settings *)s, d);
    return ISOCAST_OK;
}

isocast_status isocast__settings_set_double(isocast__settings *s, isocast_param p, double value)
{
    isocast_status st;
    const param_def *d = lookup(p, T_FLOAT, &st);
    if (!d || (st = check_double(d, value)) != ISOCAST_OK) return st;
    *double_field(s, d) = value;
    return ISOCAST_OK;
}

isocast_status isocast__settings_get_double(const isocast__settings *s, isocast_param p, double *out)
{
    isocast_status st;
    const param_def *d = lookup(p, T_FLOAT, &st);
    if (!d) return st;
    *out = *double_field((isocast__settings *)s, d);
    return ISOCAST_OK;
}

isocast_status isocast__settings_set_vec3(isocast__settings *s, isocast_param p, const double v[3])
{
    isocast_status st;
    const param_def *d;
    int a;
    for (a = 0; a < 3; a++)
        if (!isfinite(v[a])) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "vector must be finite");
    if (!(d = lookup(p, T_VEC3, &st))) return st;
    if (d->check == C_COLOR)
        for (a = 0; a < 3; a++)
            if (!(v[a] >= 0.0 && v[a] <= 1.0))
                return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%s: components must be in 0..1", d->name);
    memcpy(double_field(s, d), v, 3 * sizeof *v);
    return ISOCAST_OK;
}

isocast_status isocast__settings_get_vec3(const isocast__settings *s, isocast_param p, double out[3])
{
    isocast_status st;
    const param_def *d = lookup(p, T_VEC3, &st);
    if (!d) return st;
    memcpy(out, double_field((isocast__settings *)s, d), 3 * sizeof *out);
    return ISOCAST_OK;
}

isocast_status isocast_param_info(isocast_param param, isocast_param_type *type, double *min, double *max)
{
    const param_def *d = find(param);
    if (!type) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "type is NULL");
    *type = (isocast_param_type)0;
    if (min) *min = 0.0;
    if (max) *max = 0.0;
    if (!d) return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "parameter %d is unknown", (int)param);
    *type = (isocast_param_type)d->type;
    if (min) *min = d->check == C_MASK ? 0.0 : d->min;
    if (max) *max = d->max;
    return ISOCAST_OK;
}

/* ---- defaults ---------------------------------------------------------------------- */

void isocast__settings_init(isocast__settings *s, const isocast_index *x)
{
    const isocast_volume *v = x->volume;
    memset(s, 0, sizeof *s);
    if (v->suggested_iso == v->suggested_iso) s->iso = v->suggested_iso;
    else if (v->vmin == v->vmin) s->iso = 0.5 * (v->vmin + v->vmax);
    s->width = s->height = 512;
    s->mode = ISOCAST_MODE_HYBRID;       /* measured faster everywhere: docs/performance.md */
    s->channels = ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH);
    s->k = 16;
    s->packet = 2;
    s->adaptive = 1;
    s->curve = ISOCAST_CURVE_MORTON;
    s->ortho_height = 1.0;
    s->normal_method = ISOCAST_NORMAL_CENTRAL;
    (void)isocast__settings_set_int(s, ISOCAST_PARAM_ACCURACY, ISOCAST_ACCURACY_BALANCED);
    /* double: on x86-64 scalar code it solves in fewer instructions than float
     * (no conversions or range checks; docs/accuracy.md) and to ~1e-14 voxel */
    s->precision = ISOCAST_PRECISION_DOUBLE;
    s->clip_cap = 1;
    s->shininess = 32.0;
    s->ao_radius = 8.0 * v->spacing[0];
    s->max_layers = 4;
    s->surface[0] = 0.9; s->surface[1] = 0.85; s->surface[2] = 0.75;
    s->ambient = 0.1;
    isocast__settings_set_orbit(s, v, 60.0, 30.0, 1.0);
}

isocast_status isocast__settings_set_orbit(isocast__settings *s, const isocast_volume *v, double phi_deg,
                                           double theta_deg, double zoom)
{
    if (!isfinite(phi_deg) || !isfinite(theta_deg) || !(zoom > 0.0) || !isfinite(zoom))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "orbit angles must be finite and zoom positive");
    isocast__orbit(v, phi_deg, theta_deg, zoom, s->eye, s->target, s->up, &s->fovy);
    s->projection = ISOCAST_PROJECTION_PERSPECTIVE;
    return ISOCAST_OK;
}

/* ---- the scene ------------------------------------------------------------------------ */

static int unit_color(isocast_vec3f c)
{
    return c.x >= 0.0f && c.x <= 1.0f && c.y >= 0.0f && c.y <= 1.0f && c.z >= 0.0f && c.z <= 1.0f;
}

/* Element i of a caller's array of element_size-byte structs. */
static const void *element(const void *base, size_t element_size, uint32_t i)
{
    return (const char *)base + (size_t)i * element_size;
}

isocast_status isocast__settings_set_lights(isocast__settings *s, const isocast_light *lights, uint32_t count,
                                            size_t element_size)
{
    isocast__light l[ISOCAST__MAX_LIGHTS];
    uint32_t i;
    if (count > ISOCAST__MAX_LIGHTS)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u lights: at most %d", count, ISOCAST__MAX_LIGHTS);
    if (count && (!lights || element_size < sizeof(isocast_light)))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "lights NULL or element_size %zu < %zu", element_size,
                             sizeof(isocast_light));
    memset(l, 0, sizeof l);
    for (i = 0; i < count; i++) {
        isocast_light copy;
        const isocast_light *in = &copy;
        double v[3], len;
        memcpy(&copy, element(lights, element_size, i), sizeof copy);    /* any element size and alignment */
        v[0] = in->vector.x; v[1] = in->vector.y; v[2] = in->vector.z;
        len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        int a;
        if (in->type < ISOCAST_LIGHT_HEADLIGHT || in->type > ISOCAST_LIGHT_POINT)
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: unknown type %d", i, (int)in->type);
        if (!isfinite(len) || (in->type == ISOCAST_LIGHT_DIRECTIONAL && !(len > 0.0)))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: bad vector", i);
        if (!(in->color.x >= 0.0f && in->color.y >= 0.0f && in->color.z >= 0.0f) ||
            !isfinite(in->color.x + in->color.y + in->color.z))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "light %u: colour must be finite and >= 0", i);
        l[i].type = in->type;
        for (a = 0; a < 3; a++) l[i].vec[a] = in->type == ISOCAST_LIGHT_DIRECTIONAL ? v[a] / len : v[a];
        l[i].color[0] = in->color.x; l[i].color[1] = in->color.y; l[i].color[2] = in->color.z;
        l[i].shadows = in->cast_shadows != 0;
    }
    memcpy(s->lights, l, sizeof l);
    s->nlights = (int32_t)count;
    return ISOCAST_OK;
}

isocast_status isocast__settings_set_isosurfaces(isocast__settings *s, const isocast_isosurface *surfaces,
                                                 uint32_t count, size_t element_size)
{
    isocast__surface sf[ISOCAST__MAX_ISOS];
    uint32_t i;
    if (count > ISOCAST__MAX_ISOS)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u isosurfaces: at most %d", count, ISOCAST__MAX_ISOS);
    if (count && (!surfaces || element_size < sizeof(isocast_isosurface)))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "surfaces NULL or element_size %zu < %zu", element_size,
                             sizeof(isocast_isosurface));
    memset(sf, 0, sizeof sf);
    for (i = 0; i < count; i++) {
        isocast_isosurface copy;
        const isocast_isosurface *in = &copy;
        memcpy(&copy, element(surfaces, element_size, i), sizeof copy);    /* any element size and alignment */
        if (!isfinite(in->value))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: value must be finite", i);
        if (!unit_color(in->color))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: colour must be in 0..1", i);
        if (!(in->opacity > 0.0f && in->opacity <= 1.0f))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "isosurface %u: opacity must be in (0, 1]", i);
        sf[i].value = in->value;
        sf[i].color[0] = in->color.x; sf[i].color[1] = in->color.y; sf[i].color[2] = in->color.z;
        sf[i].opacity = in->opacity;
    }
    memcpy(s->surf, sf, sizeof sf);
    s->nsurf = (int32_t)count;
    if (count) s->iso = sf[0].value;
    return ISOCAST_OK;
}

isocast_status isocast__settings_set_clip_planes(isocast__settings *s, const float *planes, uint32_t count)
{
    double c[ISOCAST__MAX_CLIP][4];
    uint32_t i;
    if (count > ISOCAST__MAX_CLIP)
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "%u clip planes: at most %d", count, ISOCAST__MAX_CLIP);
    if (count && !planes) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "planes is NULL");
    memset(c, 0, sizeof c);
    for (i = 0; i < count; i++) {
        int a;
        for (a = 0; a < 4; a++) {
            c[i][a] = planes[4 * i + a];
            if (!isfinite(c[i][a])) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "clip plane %u is not finite", i);
        }
        if (!(sqrt(c[i][0] * c[i][0] + c[i][1] * c[i][1] + c[i][2] * c[i][2]) > 0.0))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "clip plane %u has no normal", i);
    }
    memcpy(s->clip, c, sizeof c);
    s->nclip = (int32_t)count;
    return ISOCAST_OK;
}
