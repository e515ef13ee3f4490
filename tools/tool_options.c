/* tool_options.c - the options isocast-render and isocast-viewer share:
 * input, rendering, scene and view.  An option table (name, argument, parse
 * function, help) drives both the parser and --help; name tables map words
 * to enum values, so a new render mode or generator is one line.  Each
 * program passes a table of its own options, searched after these.        */
#include "tool_options.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The running program's name, for messages (set by tool_parse_args). */
static const char *prog_name = "isocast";

const char *tool_program_name(void) { return prog_name; }

/* ==== Word <-> enum tables (NULL-terminated) ============================== */

const name_value type_names[] = {
    {"u8", ISOCAST_SCALAR_U8}, {"u16", ISOCAST_SCALAR_U16}, {"i16", ISOCAST_SCALAR_I16},
    {"f32", ISOCAST_SCALAR_F32}, {"f64", ISOCAST_SCALAR_F64}, {NULL, 0}};
static const name_value endian_names[] = {
    {"little", ISOCAST_ENDIAN_LITTLE}, {"big", ISOCAST_ENDIAN_BIG}, {NULL, 0}};
const name_value gen_names[] = {
    {"ml", ISOCAST_GEN_MARSCHNER_LOBB}, {"sphere", ISOCAST_GEN_SPHERE},
    {"torus", ISOCAST_GEN_TORUS}, {"nested", ISOCAST_GEN_NESTED_SPHERES},
    {"turbulence", ISOCAST_GEN_TURBULENCE}, {"phantom", ISOCAST_GEN_HEAD_PHANTOM}, {NULL, 0}};
static const name_value normal_names[] = {
    {"central", ISOCAST_NORMAL_CENTRAL}, {"forward", ISOCAST_NORMAL_FORWARD},
    {"analytic", ISOCAST_NORMAL_ANALYTIC}, {"interp-cd", ISOCAST_NORMAL_INTERP_CD}, {NULL, 0}};
const name_value accuracy_names[] = {
    {"fast", ISOCAST_ACCURACY_FAST}, {"balanced", ISOCAST_ACCURACY_BALANCED},
    {"exact", ISOCAST_ACCURACY_EXACT}, {NULL, 0}};
static const name_value method_names[] = {
    {"linear", ISOCAST_INTERSECT_LINEAR}, {"neubauer", ISOCAST_INTERSECT_NEUBAUER},
    {"marmitt", ISOCAST_INTERSECT_MARMITT}, {NULL, 0}};
static const name_value precision_names[] = {
    {"float", ISOCAST_PRECISION_FLOAT}, {"double", ISOCAST_PRECISION_DOUBLE}, {NULL, 0}};
static const name_value schedule_names[] = {
    {"groups", ISOCAST_SCHEDULE_GROUPS}, {"static", ISOCAST_SCHEDULE_STATIC},
    {"dynamic", ISOCAST_SCHEDULE_DYNAMIC}, {NULL, 0}};
static const name_value curve_names[] = {
    {"morton", ISOCAST_CURVE_MORTON}, {"hilbert", ISOCAST_CURVE_HILBERT}, {NULL, 0}};
static const name_value packet_names[] = {{"1", 1}, {"2", 2}, {"4", 4}, {NULL, 0}};
/* Render modes: a new mode of the library is one line here. */
const name_value mode_names[] = {
    {"standard", ISOCAST_MODE_STANDARD}, {"hybrid", ISOCAST_MODE_HYBRID}, {NULL, 0}};
/* The paper's two view distances, as orbit zoom factors. */
static const name_value distance_names[] = {{"far", 1}, {"close", 4}, {NULL, 0}};
static const name_value block_names[] = {{"4", 4}, {"8", 8}, {NULL, 0}};
static const name_value tile_names[] = {{"8", 8}, {"16", 16}, {NULL, 0}};

const char *name_of(const name_value *t, int value)
{
    for (; t->name; t++)
        if (t->value == value) return t->name;
    return "?";
}

/* ==== Options ================================================================ */
int tool_usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", prog_name);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see %s --help)\n", prog_name);
    return -1;
}
#define usage_error tool_usage_error

/* ---- Strict number parsing: the whole word must be the number ---------------- */
static int parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (!*s || *s == ' ' || *s == '\t') return -1;   /* strtod would skip spaces */
    errno = 0;
    v = strtod(s, &end);
    if (*end || errno == ERANGE || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static int parse_float(const char *s, float *out)
{
    double v;
    if (parse_double(s, &v) != 0 || fabs(v) > 3.0e38) return -1;
    *out = (float)v;
    return 0;
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    if (!*s || *s == ' ' || *s == '\t') return -1;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*end || errno == ERANGE || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse_u64(const char *s, uint64_t *out)
{
    char *end;
    unsigned long long v;
    if (*s < '0' || *s > '9') return -1;   /* strtoull silently negates "-1" */
    errno = 0;
    v = strtoull(s, &end, 10);
    if (*end || errno == ERANGE) return -1;
    *out = (uint64_t)v;
    return 0;
}

static int parse_int_opt(const char *opt, const char *s, long lo, long hi, int *out)
{
    long v;
    if (parse_long(s, lo, hi, &v) != 0)
        return usage_error("%s: '%s' is not an integer in %ld..%ld", opt, s, lo, hi);
    *out = (int)v;
    return 0;
}

static int parse_name(const char *opt, const name_value *t, const char *s, int *out)
{
    const name_value *p;
    for (p = t; p->name; p++)
        if (strcmp(p->name, s) == 0) {
            *out = p->value;
            return 0;
        }
    fprintf(stderr, "%s: %s: unknown value '%s'; use one of:", prog_name, opt, s);
    for (p = t; p->name; p++) fprintf(stderr, " %s", p->name);
    fprintf(stderr, "\n");
    return -1;
}

/* Splits a copy of s at sep into at most max parts; returns the count, or -1
 * if there are more parts or s is too long. */
static int split(const char *s, char sep, char *buf, size_t buf_size, char **parts, int max)
{
    int n = 0;
    char *p;
    if (strlen(s) >= buf_size) return -1;
    strcpy(buf, s);
    for (p = buf;; p++) {
        if (n == max) return -1;
        parts[n++] = p;
        p = strchr(p, sep);
        if (!p) return n;
        *p = '\0';
    }
}

static int parse_vec3(const char *opt, const char *s, float out[3])
{
    char buf[256], *part[3];
    int i;
    if (split(s, ',', buf, sizeof buf, part, 3) != 3) goto bad;
    for (i = 0; i < 3; i++)
        if (parse_float(part[i], &out[i]) != 0) goto bad;
    return 0;
bad:
    return usage_error("%s: '%s' is not three numbers X,Y,Z", opt, s);
}

static int parse_dims3(const char *opt, const char *s, uint32_t out[3])
{
    char buf[256], *part[3];
    long v;
    int i;
    if (split(s, ',', buf, sizeof buf, part, 3) != 3) goto bad;
    for (i = 0; i < 3; i++) {
        if (parse_long(part[i], 1, 65535, &v) != 0) goto bad;
        out[i] = (uint32_t)v;
    }
    return 0;
bad:
    return usage_error("%s: '%s' is not three sizes X,Y,Z in 1..65535", opt, s);
}


static int set_input(options *o, enum input_kind kind, const char *opt)
{
    if (o->input != IN_NONE && o->input != kind)
        return usage_error("%s: give only one of --input, --raw, --nrrd and --gen", opt);
    o->input = kind;
    return 0;
}

static int opt_raw(options *o, const char *a)  { o->path = a; return set_input(o, IN_RAW, "--raw"); }
static int opt_nrrd(options *o, const char *a) { o->path = a; return set_input(o, IN_NRRD, "--nrrd"); }
static int opt_input(options *o, const char *a) { o->path = a; return set_input(o, IN_FILE, "--input"); }
static int opt_any_data_file(options *o, const char *a) { (void)a; o->allow_any_data_file = 1; return 0; }
static int opt_gen(options *o, const char *a)
{
    if (set_input(o, IN_GEN, "--gen") != 0) return -1;
    return parse_name("--gen", gen_names, a, &o->gen);
}
static int opt_dims(options *o, const char *a) { o->has_dims = 1; return parse_dims3("--dims", a, o->dims); }
static int opt_type(options *o, const char *a) { return parse_name("--type", type_names, a, &o->type); }
static int opt_endian(options *o, const char *a)
{
    o->has_endian = 1;
    return parse_name("--endian", endian_names, a, &o->endian);
}
static int opt_offset(options *o, const char *a)
{
    o->has_offset = 1;
    if (parse_u64(a, &o->offset) != 0) return usage_error("--offset: '%s' is not a byte count", a);
    return 0;
}
static int opt_spacing(options *o, const char *a)
{
    o->has_spacing = 1;
    if (parse_vec3("--spacing", a, o->spacing) != 0) return -1;
    if (!(o->spacing[0] > 0 && o->spacing[1] > 0 && o->spacing[2] > 0))
        return usage_error("--spacing: every component must be positive");
    return 0;
}
static int opt_gen_size(options *o, const char *a)
{
    int n = 0;
    if (parse_int_opt("--gen-size", a, 1, 65535, &n) != 0) return -1;
    o->gen_size = (uint32_t)n;
    return 0;
}
static int opt_seed(options *o, const char *a)
{
    o->has_seed = 1;
    if (parse_u64(a, &o->seed) != 0) return usage_error("--seed: '%s' is not an unsigned integer", a);
    return 0;
}
static int opt_gen_params(options *o, const char *a)
{
    char buf[256], *part[4];
    int n = split(a, ',', buf, sizeof buf, part, 4), i;
    o->has_gen_params = 1;
    memset(o->gen_params, 0, sizeof o->gen_params);
    for (i = 0; i < n; i++)
        if (parse_double(part[i], &o->gen_params[i]) != 0) n = -1;
    if (n < 1) return usage_error("--gen-params: '%s' is not 1 to 4 numbers P0[,P1,...]", a);
    return 0;
}
static int opt_gen_type(options *o, const char *a) { return parse_name("--gen-type", type_names, a, &o->gen_type); }

/* ---- The scene: colours, isosurfaces, lights, effects, clipping ------------------- */
static int parse_hex_digit(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* A colour: R,G,B with each component in lo..hi, or #rrggbb (each 0..1). */
static int parse_color(const char *s, float lo, float hi, float out[3])
{
    char buf[256], *part[3];
    int i;
    if (s[0] == '#') {
        if (strlen(s) != 7) return -1;
        for (i = 0; i < 3; i++) {
            int h = parse_hex_digit(s[1 + 2 * i]), l = parse_hex_digit(s[2 + 2 * i]);
            if (h < 0 || l < 0) return -1;
            out[i] = (float)(16 * h + l) / 255.0f;
        }
        return 0;
    }
    if (split(s, ',', buf, sizeof buf, part, 3) != 3) return -1;
    for (i = 0; i < 3; i++)
        if (parse_float(part[i], &out[i]) != 0 || !(out[i] >= lo && out[i] <= hi)) return -1;
    return 0;
}

static int color_error(const char *opt, const char *s, const char *range)
{
    return usage_error("%s: '%s' is not a colour R,G,B (each %s) or #rrggbb", opt, s, range);
}

/* V[:COLOUR[:OPACITY]], repeatable; an empty COLOUR keeps the default. */
static int opt_iso(options *o, const char *a)
{
    char buf[256], *part[3];
    int n = split(a, ':', buf, sizeof buf, part, 3);
    tool_iso *s;
    if (n < 1) return usage_error("--iso: '%s' is not VALUE[:COLOUR[:OPACITY]]", a);
    if (o->n_isos == TOOL_MAX_ISOS) return usage_error("--iso: at most %d isosurfaces", TOOL_MAX_ISOS);
    s = &o->isos[o->n_isos];
    memset(s, 0, sizeof *s);
    s->opacity = 1.0f;
    if (parse_double(part[0], &s->value) != 0)
        return usage_error("--iso: '%s' is not a finite number", part[0]);
    if (n >= 2 && part[1][0]) {
        if (parse_color(part[1], 0.0f, 1.0f, s->color) != 0) return color_error("--iso", part[1], "in 0..1");
        s->has_color = 1;
    }
    if (n == 3) {
        if (parse_float(part[2], &s->opacity) != 0 || !(s->opacity > 0.0f && s->opacity <= 1.0f))
            return usage_error("--iso: opacity '%s' is not in (0, 1]", part[2]);
        s->has_opacity = 1;
    }
    o->n_isos++;
    return 0;
}

/* X,Y,Z[:shadows][:COLOUR] for --light (direction of travel) and
 * --point-light (world position). */
static int add_light(options *o, const char *opt, isocast_light_type type, const char *a)
{
    char buf[256], *part[3];
    int n = split(a, ':', buf, sizeof buf, part, 3), i;
    tool_light *l;
    if (n < 1) return usage_error("%s: '%s' is not X,Y,Z[:shadows][:COLOUR]", opt, a);
    if (o->n_lights == TOOL_MAX_LIGHTS) return usage_error("%s: at most %d lights", opt, TOOL_MAX_LIGHTS);
    l = &o->lights[o->n_lights];
    memset(l, 0, sizeof *l);
    l->type = type;
    l->color[0] = l->color[1] = l->color[2] = 1.0f;
    if (parse_vec3(opt, part[0], l->vector) != 0) return -1;
    if (type == ISOCAST_LIGHT_DIRECTIONAL && l->vector[0] == 0.0f && l->vector[1] == 0.0f && l->vector[2] == 0.0f)
        return usage_error("%s: the direction 0,0,0 has no direction", opt);
    for (i = 1; i < n; i++) {
        if (strcmp(part[i], "shadows") == 0) l->shadows = 1;
        else if (parse_color(part[i], 0.0f, 1000.0f, l->color) != 0)
            return usage_error("%s: '%s' is neither 'shadows' nor an intensity R,G,B (each >= 0) or #rrggbb",
                               opt, part[i]);
    }
    o->n_lights++;
    return 0;
}
static int opt_light(options *o, const char *a)       { return add_light(o, "--light", ISOCAST_LIGHT_DIRECTIONAL, a); }
static int opt_point_light(options *o, const char *a) { return add_light(o, "--point-light", ISOCAST_LIGHT_POINT, a); }
static int opt_headlight(options *o, const char *a)
{
    o->has_headlight = 1;
    o->headlight = 1;
    o->headlight_color[0] = o->headlight_color[1] = o->headlight_color[2] = 1.0f;
    if (strcmp(a, "off") == 0) o->headlight = 0;
    else if (strcmp(a, "on") != 0 && parse_color(a, 0.0f, 1000.0f, o->headlight_color) != 0)
        return usage_error("--headlight: '%s' is not on, off or an intensity R,G,B (each >= 0) or #rrggbb", a);
    return 0;
}

static int parse_float_in(const char *opt, const char *s, double lo, double hi, int open_lo, float *out)
{
    if (parse_float(s, out) != 0 || (open_lo ? !(*out > lo) : !(*out >= lo)) || !(*out <= hi))
        return usage_error("%s: '%s' is not a number in %s%g, %g]", opt, s, open_lo ? "(" : "[", lo, hi);
    return 0;
}
static int opt_ao(options *o, const char *a)        { o->has_ao = 1; return parse_int_opt("--ao", a, 0, 256, &o->ao); }
static int opt_ao_radius(options *o, const char *a) { o->has_ao_radius = 1; return parse_float_in("--ao-radius", a, 0.0, 3.0e38, 1, &o->ao_radius); }
static int opt_ao_seed(options *o, const char *a)   { o->has_ao_seed = 1; return parse_int_opt("--ao-seed", a, 0, 2147483647L, &o->ao_seed); }
static int opt_specular(options *o, const char *a)  { o->has_specular = 1; return parse_float_in("--specular", a, 0.0, 16.0, 0, &o->specular); }
static int opt_shininess(options *o, const char *a) { o->has_shininess = 1; return parse_float_in("--shininess", a, 1.0, 4096.0, 0, &o->shininess); }
static int opt_ambient(options *o, const char *a)   { o->has_ambient = 1; return parse_float_in("--ambient", a, 0.0, 1.0, 0, &o->ambient); }
static int opt_max_layers(options *o, const char *a) { return parse_int_opt("--max-layers", a, 1, 16, &o->max_layers); }

/* The suffix of --clip and --clip-box: nothing, or ":capped". */
static int parse_capped(options *o, const char *opt, int n, char **part)
{
    if (n == 2) {
        if (strcmp(part[1], "capped") != 0) return usage_error("%s: unknown suffix ':%s' (use :capped)", opt, part[1]);
        o->capped_count++;
    }
    return 0;
}

static int opt_clip(options *o, const char *a)
{
    char buf[256], buf4[256], *part[2] = {NULL, NULL}, *num[4];
    float *c;
    int n = split(a, ':', buf, sizeof buf, part, 2), i;
    if (o->n_clips == TOOL_MAX_CLIPS) return usage_error("--clip: at most %d clip planes", TOOL_MAX_CLIPS);
    c = o->clips[o->n_clips];
    if (n < 1 || split(part[0], ',', buf4, sizeof buf4, num, 4) != 4) goto bad;
    for (i = 0; i < 4; i++)
        if (parse_float(num[i], &c[i]) != 0) goto bad;
    if (c[0] == 0.0f && c[1] == 0.0f && c[2] == 0.0f) return usage_error("--clip: the normal 0,0,0 has no direction");
    if (parse_capped(o, "--clip", n, part) != 0) return -1;
    o->n_clips++;
    return 0;
bad:
    return usage_error("--clip: '%s' is not NX,NY,NZ,D[:capped]", a);
}

static int opt_clip_box(options *o, const char *a)
{
    char buf[256], buf6[256], *part[2] = {NULL, NULL}, *num[6];
    int n = split(a, ':', buf, sizeof buf, part, 2), i;
    if (o->has_clip_box) return usage_error("--clip-box: give it once");
    if (n < 1 || split(part[0], ',', buf6, sizeof buf6, num, 6) != 6) goto bad;
    for (i = 0; i < 6; i++)
        if (parse_float(num[i], &o->clip_box[i]) != 0) goto bad;
    for (i = 0; i < 3; i++)
        if (!(o->clip_box[i] < o->clip_box[3 + i]))
            return usage_error("--clip-box: the minimum corner must be below the maximum on every axis");
    if (parse_capped(o, "--clip-box", n, part) != 0) return -1;
    o->has_clip_box = 1;
    return 0;
bad:
    return usage_error("--clip-box: '%s' is not X0,Y0,Z0,X1,Y1,Z1[:capped]", a);
}

/* START,END[,COLOUR]: the colour is the rest, R,G,B or #rrggbb. */
static int opt_fog(options *o, const char *a)
{
    char buf[256], *part[5];
    int n = split(a, ',', buf, sizeof buf, part, 5);
    if ((n != 2 && n != 3 && n != 5) || parse_float(part[0], &o->fog[0]) != 0 ||
        parse_float(part[1], &o->fog[1]) != 0)
        return usage_error("--fog: '%s' is not START,END[,COLOUR]", a);
    if (!(o->fog[0] >= 0.0f && o->fog[1] > o->fog[0]))
        return usage_error("--fog: need 0 <= START < END (world distances from the eye)");
    o->has_fog = 1;
    if (n > 2) {
        const char *rest = a + (part[2] - buf);
        if (parse_color(rest, 0.0f, 1.0f, o->fog_color) != 0) return color_error("--fog", rest, "in 0..1");
        o->has_fog_color = 1;
    }
    return 0;
}

/* COLOUR[:BOTTOM]: with BOTTOM an opaque gradient from COLOUR at the top. */
static int opt_background(options *o, const char *a)
{
    char buf[256], *part[2];
    int n = split(a, ':', buf, sizeof buf, part, 2);
    if (n < 1) return usage_error("--background: '%s' is not COLOUR[:BOTTOM]", a);
    if (parse_color(part[0], 0.0f, 1.0f, o->background) != 0) return color_error("--background", part[0], "in 0..1");
    o->has_background = 1;
    o->has_gradient = n == 2;
    if (n == 2 && parse_color(part[1], 0.0f, 1.0f, o->background_bottom) != 0)
        return color_error("--background", part[1], "in 0..1");
    return 0;
}

/* ---- View and image --------------------------------------------------------------- */
static int opt_view(options *o, const char *a)
{
    char buf[256], *part[3];
    int n = split(a, ',', buf, sizeof buf, part, 3), zoom;
    if (n < 2 || parse_float(part[0], &o->phi) != 0 || parse_float(part[1], &o->theta) != 0)
        return usage_error("--view: '%s' is not PHI,THETA[,far|close]", a);
    o->has_view = 1;
    o->zoom_from_word = 0;
    if (n == 3) {
        if (parse_name("--view", distance_names, part[2], &zoom) != 0) return -1;
        o->zoom = (float)zoom;
        o->zoom_from_word = 1;
    }
    return 0;
}
static int opt_zoom(options *o, const char *a)
{
    o->has_zoom = 1;
    if (parse_float(a, &o->zoom) != 0 || !(o->zoom > 0))
        return usage_error("--zoom: '%s' is not a positive number", a);
    return 0;
}
static int opt_eye(options *o, const char *a)    { o->has_eye = 1; return parse_vec3("--eye", a, o->eye); }
static int opt_target(options *o, const char *a) { o->has_target = 1; return parse_vec3("--target", a, o->target); }
static int opt_up(options *o, const char *a)     { o->has_up = 1; return parse_vec3("--up", a, o->up); }
static int opt_fov(options *o, const char *a)
{
    o->has_fov = 1;
    if (parse_float(a, &o->fov) != 0 || !(o->fov > 0 && o->fov < 180))
        return usage_error("--fov: '%s' is not an angle in (0, 180) degrees", a);
    return 0;
}
static int opt_ortho(options *o, const char *a)
{
    o->has_ortho = 1;
    if (parse_float(a, &o->ortho) != 0 || !(o->ortho > 0))
        return usage_error("--ortho: '%s' is not a positive height", a);
    return 0;
}
static int opt_size(options *o, const char *a)
{
    char buf[64], *part[2];
    long w, h;
    if (split(a, 'x', buf, sizeof buf, part, 2) != 2 || parse_long(part[0], 1, 16384, &w) != 0 ||
        parse_long(part[1], 1, 16384, &h) != 0)
        return usage_error("--size: '%s' is not an image size WxH (1..16384 each); "
                           "the volume size is --gen-size N or --dims X,Y,Z", a);
    o->width = (int)w;
    o->height = (int)h;
    return 0;
}
static int opt_width(options *o, const char *a)   { return parse_int_opt("--width", a, 1, 16384, &o->width); }
static int opt_height(options *o, const char *a)  { return parse_int_opt("--height", a, 1, 16384, &o->height); }
static int opt_threads(options *o, const char *a) { return parse_int_opt("--threads", a, 0, 256, &o->threads); }
static int opt_block(options *o, const char *a)   { return parse_name("--block", block_names, a, &o->block); }
static int opt_tile(options *o, const char *a)    { return parse_name("--tile", tile_names, a, &o->tile); }
static int opt_normal(options *o, const char *a)  { return parse_name("--normal", normal_names, a, &o->normal); }
static int opt_mode(options *o, const char *a)    { return parse_name("--mode", mode_names, a, &o->mode); }
static int opt_k(options *o, const char *a)       { return parse_int_opt("--k", a, 1, 1024, &o->k); }
static int opt_packet(options *o, const char *a)  { return parse_name("--packet", packet_names, a, &o->packet); }
static int opt_adaptive(options *o, const char *a) { o->has_adaptive = 1; return parse_int_opt("--adaptive", a, 0, 1, &o->adaptive); }
static int opt_accuracy(options *o, const char *a) { return parse_name("--accuracy", accuracy_names, a, &o->accuracy); }
static int opt_method(options *o, const char *a)  { return parse_name("--method", method_names, a, &o->method); }
static int opt_steps(options *o, const char *a)   { o->has_steps = 1; return parse_int_opt("--steps", a, 0, 64, &o->steps); }
static int opt_precision(options *o, const char *a) { return parse_name("--precision", precision_names, a, &o->precision); }
static int opt_schedule(options *o, const char *a) { o->has_schedule = 1; return parse_name("--schedule", schedule_names, a, &o->schedule); }
static int opt_curve(options *o, const char *a)   { o->has_curve = 1; return parse_name("--curve", curve_names, a, &o->curve); }

int tool_parse_int(const char *opt, const char *s, long lo, long hi, int *out)
{
    return parse_int_opt(opt, s, lo, hi, out);
}

int tool_parse_name(const char *opt, const name_value *t, const char *s, int *out)
{
    return parse_name(opt, t, s, out);
}

/* ==== The shared table ======================================================= */
static const option_def option_table[] = {
    {NULL, 0, NULL, NULL, NULL, "Input (exactly one of --input, --raw, --nrrd, --gen)"},
    {"input", 'i', "PATH", opt_input, NULL, "NRRD, NIfTI-1 or MetaImage file, told apart by its content"},
    {"allow-any-data-file", 0, NULL, opt_any_data_file, NULL,
     "let a header name data files outside its directory (--input, --nrrd)"},
    {"raw", 0, "PATH", opt_raw, NULL, "headerless samples, x fastest (needs --dims, --type)"},
    {"dims", 0, "X,Y,Z", opt_dims, NULL, "samples per axis (--raw; or the --gen volume)"},
    {"type", 0, "TYPE", opt_type, type_names, "sample type of --raw"},
    {"endian", 0, "ORDER", opt_endian, endian_names, "byte order of --raw (default: native)"},
    {"offset", 0, "BYTES", opt_offset, NULL, "bytes to skip at the start of --raw"},
    {"spacing", 0, "X,Y,Z", opt_spacing, NULL, "world units per voxel of --raw (default 1,1,1)"},
    {"nrrd", 0, "PATH", opt_nrrd, NULL, "NRRD file (.nrrd, or .nhdr + data file)"},
    {"gen", 0, "NAME", opt_gen, gen_names, "built-in procedural volume"},
    {"gen-size", 0, "N", opt_gen_size, NULL, "--gen volume of N^3 samples (default 64)"},
    {"gen-type", 0, "TYPE", opt_gen_type, type_names, "--gen sample type (default: natural)"},
    {"seed", 0, "S", opt_seed, NULL, "--gen seed (turbulence, phantom)"},
    {"gen-params", 0, "P0[,P1..]", opt_gen_params, NULL, "--gen parameters, 0 = default (see README)"},
    {NULL, 0, NULL, NULL, NULL, "Rendering"},
    {"size", 0, "WxH", opt_size, NULL, "image size"},
    {"width", 0, "W", opt_width, NULL, "image width"},
    {"height", 0, "H", opt_height, NULL, "image height"},
    {"threads", 0, "N", opt_threads, NULL, "threads for generation, index and frames (0: all CPUs)"},
    {"block", 0, "B", opt_block, block_names, "index block edge in cells (default 4)"},
    {"tile", 0, "T", opt_tile, tile_names, "tile edge in pixels (default: the mode's)"},
    {"normal", 0, "METHOD", opt_normal, normal_names, "surface normals (default central)"},
    {"mode", 0, "MODE", opt_mode, mode_names, "render mode (default: the library's)"},
    {"k", 0, "K", opt_k, NULL, "hybrid: blocks per packet list (default 16)"},
    {"packet", 0, "P", opt_packet, packet_names, "hybrid: packet edge in pixels (default 2)"},
    {"adaptive", 0, "0|1", opt_adaptive, NULL, "hybrid: adaptive block size (default 1)"},
    {"schedule", 0, "NAME", opt_schedule, schedule_names, "hybrid Phase II work sharing (default groups)"},
    {"curve", 0, "NAME", opt_curve, curve_names, "hybrid tile order (default morton)"},
    {"accuracy", 0, "LEVEL", opt_accuracy, accuracy_names, "intersection accuracy level (default balanced)"},
    {"method", 0, "NAME", opt_method, method_names, "intersection method (experts; after --accuracy)"},
    {"steps", 0, "N", opt_steps, NULL, "refinement steps of --method (0: to a few ulps)"},
    {"precision", 0, "NAME", opt_precision, precision_names, "cell solve precision (default double)"},
    {NULL, 0, NULL, NULL, NULL, "Scene (each effect is off unless given)"},
    {"iso", 0, "V[:COLOUR[:OPACITY]]", opt_iso, NULL,
     "an isosurface; repeat for several (at most 8, drawn together; default: the volume's suggested "
     "isovalue). COLOUR default: the surface colour 0.9,0.85,0.75; OPACITY in (0, 1], default 1"},
    {"light", 0, "X,Y,Z[:shadows][:COLOUR]", opt_light, NULL,
     "a directional light travelling along X,Y,Z (repeatable); :shadows casts hard shadows; "
     "COLOUR is its intensity (default 1,1,1)"},
    {"point-light", 0, "X,Y,Z[:shadows][:COLOUR]", opt_point_light, NULL, "a point light at world X,Y,Z (repeatable)"},
    {"headlight", 0, "on|off|COLOUR", opt_headlight, NULL,
     "the light from the eye, kept beside --light unless off (default on, intensity 1,1,1)"},
    {"ambient", 0, "A", opt_ambient, NULL, "ambient term in [0, 1] (default 0.1)"},
    {"specular", 0, "S", opt_specular, NULL, "Blinn-Phong highlight strength in [0, 16] (default 0: off)"},
    {"shininess", 0, "E", opt_shininess, NULL, "highlight exponent in [1, 4096] (default 32)"},
    {"ao", 0, "N", opt_ao, NULL, "ambient occlusion: N rays per hit, 0..256 (default 0: off)"},
    {"ao-radius", 0, "R", opt_ao_radius, NULL, "world length of the AO rays (default 8 voxels)"},
    {"ao-seed", 0, "S", opt_ao_seed, NULL, "seed of the AO ray pattern (default 0)"},
    {"max-layers", 0, "N", opt_max_layers, NULL, "translucent layers composited per pixel, 1..16 (default 4)"},
    {"clip", 0, "NX,NY,NZ,D[:capped]", opt_clip, NULL,
     "clip plane keeping n.p + D >= 0 (repeatable, at most 6); :capped shows the cut faces "
     "(the library caps all cuts or none: give :capped on every --clip and --clip-box or on none)"},
    {"clip-box", 0, "X0,Y0,Z0,X1,Y1,Z1[:capped]", opt_clip_box, NULL, "keep only the world box MIN..MAX"},
    {"fog", 0, "START,END[,COLOUR]", opt_fog, NULL,
     "depth cueing from START to END (world distances from the eye) towards COLOUR (default 0,0,0)"},
    {"background", 0, "COLOUR[:BOTTOM]", opt_background, NULL,
     "background colour (misses keep alpha 0); with BOTTOM an opaque gradient from COLOUR at the top"},
    {NULL, 0, NULL, NULL, NULL, "View (default: --view 60,30,far)"},
    {"view", 0, "PHI,THETA[,D]", opt_view, NULL,
     "paper view: zenith PHI, azimuth THETA (degrees); D far (zoom 1) or close (zoom 4)"},
    {"zoom", 0, "Z", opt_zoom, NULL, "zoom of the --view orbit (1 frames the volume)"},
    {"eye", 0, "X,Y,Z", opt_eye, NULL, "explicit camera position (world)"},
    {"target", 0, "X,Y,Z", opt_target, NULL, "explicit look-at point (default: volume centre)"},
    {"up", 0, "X,Y,Z", opt_up, NULL, "camera up vector (default 0,0,1)"},
    {"fov", 0, "DEG", opt_fov, NULL, "vertical field of view (overrides the view's)"},
    {"ortho", 0, "HEIGHT", opt_ortho, NULL, "orthographic projection, HEIGHT world units tall"},
};
#define NUM_OPTIONS (sizeof option_table / sizeof option_table[0])

/* Printed by every program last. */
static const option_def general_table[] = {
    {NULL, 0, NULL, NULL, NULL, "General"},
    {"help", 'h', NULL, NULL, NULL, "print this help and exit"},
    {"version", 0, NULL, NULL, NULL, "print the library version and exit"},
};
#define NUM_GENERAL (sizeof general_table / sizeof general_table[0])

/* Help text wrapped at about 100 columns, continued under the first line. */
static void print_wrapped(const char *text, int col, int indent)
{
    while (*text) {
        const char *end = text, *brk = NULL;
        while (*end && (col + (end - text) < 100 || !brk)) {
            if (*end == ' ') brk = end;
            end++;
        }
        if (!*end) brk = end;
        printf("%.*s", (int)(brk - text), text);
        text = *brk ? brk + 1 : brk;
        if (*text) printf("\n%*s", indent, "");
        col = indent;
    }
}

static void print_rows(const tool_program *prog, const option_def *t, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const option_def *d = &t[i];
        char left[64], help[512];
        size_t len;
        if (!d->name) {
            printf("\n%s:\n", d->help);
            continue;
        }
        if (d->short_name) snprintf(left, sizeof left, "-%c, --%s", d->short_name, d->name);
        else snprintf(left, sizeof left, "    --%s", d->name);
        if (d->arg) snprintf(left + strlen(left), sizeof left - strlen(left), " %s", d->arg);
        /* long left columns get a line of their own */
        if (strlen(left) > 26) printf("  %s\n  %-26s ", left, "");
        else printf("  %-26s ", left);
        if (d->parse == opt_size)
            snprintf(help, sizeof help, "image size (default %dx%d)", prog->default_width, prog->default_height);
        else
            snprintf(help, sizeof help, "%s", d->help);
        if (d->choices) {
            const name_value *c;
            len = strlen(help);
            snprintf(help + len, sizeof help - len, ": ");
            for (c = d->choices; c->name; c++) {
                len = strlen(help);
                snprintf(help + len, sizeof help - len, "%s%s", c->name, c[1].name ? "|" : "");
            }
        }
        print_wrapped(help, 29, 29);
        printf("\n");
    }
}

static void print_help(const tool_program *prog)
{
    printf("Usage: %s %s\n"
           "libisocast %s.  Options take their value as the next word or after '='.\n",
           prog->name, prog->usage, isocast_version_string());
    print_rows(prog, option_table, NUM_OPTIONS);
    print_rows(prog, prog->options, prog->num_options);
    print_rows(prog, general_table, NUM_GENERAL);
    printf("\nColours are R,G,B with components in 0..1 (light intensities may exceed 1) or #rrggbb.\n");
    if (prog->epilogue) printf("%s", prog->epilogue);
}

static const option_def *find_long(const option_def *t, size_t n, const char *name, size_t len)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (t[k].name && strlen(t[k].name) == len && strncmp(t[k].name, name, len) == 0) return &t[k];
    return NULL;
}

static const option_def *find_short(const option_def *t, size_t n, char c)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (t[k].name && t[k].short_name == c) return &t[k];
    return NULL;
}

int tool_parse_args(const tool_program *prog, int argc, char **argv, options *o)
{
    void *program = o->program;
    int i;
    prog_name = prog->name;
    memset(o, 0, sizeof *o);
    o->program = program;
    o->width = prog->default_width;
    o->height = prog->default_height;
    o->headlight = 1;
    o->headlight_color[0] = o->headlight_color[1] = o->headlight_color[2] = 1.0f;
    for (i = 1; i < argc; i++) {
        const char *word = argv[i], *value = NULL, *eq = NULL;
        const option_def *d = NULL;
        if (word[0] == '-' && word[1] == '-' && word[2]) {
            size_t len;
            eq = strchr(word + 2, '=');
            len = eq ? (size_t)(eq - word - 2) : strlen(word + 2);
            d = find_long(option_table, NUM_OPTIONS, word + 2, len);
            if (!d) d = find_long(prog->options, prog->num_options, word + 2, len);
            if (!d) d = find_long(general_table, NUM_GENERAL, word + 2, len);
        } else if (word[0] == '-' && word[1] && !word[2]) {
            d = find_short(option_table, NUM_OPTIONS, word[1]);
            if (!d) d = find_short(prog->options, prog->num_options, word[1]);
            if (!d) d = find_short(general_table, NUM_GENERAL, word[1]);
        } else {
            return usage_error("unexpected argument '%s'", word);
        }
        if (!d) return usage_error("unknown option '%s'", word);
        if (d->arg) {
            if (eq) value = eq + 1;
            else if (i + 1 < argc) value = argv[++i];
            else return usage_error("%s needs a value (%s)", word, d->arg);
        } else if (eq) {
            return usage_error("--%s takes no value", d->name);
        }
        if (strcmp(d->name, "help") == 0) { print_help(prog); return 1; }
        if (strcmp(d->name, "version") == 0) { printf("%s\n", isocast_version_string()); return 1; }
        if (d->parse(o, value) != 0) return -1;
    }
    return 0;
}

/* Rules that concern several options at once. */
int tool_check_options(const options *o)
{
    int explicit_camera = o->has_eye || o->has_target;
    int cuts = o->n_clips + o->has_clip_box;
    if (o->input == IN_NONE) return usage_error("no input: give --input, --gen, --raw or --nrrd");
    if (o->input == IN_RAW && (!o->has_dims || !o->type))
        return usage_error("--raw needs --dims X,Y,Z and --type");
    if (o->input != IN_RAW && (o->type || o->has_endian || o->has_offset || o->has_spacing))
        return usage_error("--type, --endian, --offset and --spacing apply to --raw only");
    if (o->input != IN_GEN && (o->gen_size || o->gen_type || o->has_seed || o->has_gen_params))
        return usage_error("--gen-size, --gen-type, --seed and --gen-params apply to --gen only");
    if ((o->input == IN_NRRD || o->input == IN_FILE) && o->has_dims)
        return usage_error("--dims does not apply to --input and --nrrd (the header has them)");
    if (o->allow_any_data_file && o->input != IN_NRRD && o->input != IN_FILE)
        return usage_error("--allow-any-data-file applies to --input and --nrrd only");
    if (o->gen_size && o->has_dims) return usage_error("give --gen-size or --dims, not both");
    if (explicit_camera && (o->has_view || o->has_zoom))
        return usage_error("--eye/--target and --view/--zoom are exclusive");
    if (o->has_zoom && o->zoom_from_word)
        return usage_error("--zoom and the far|close word of --view are exclusive");
    if (!o->headlight && o->n_lights == 0)
        return usage_error("--headlight off: give a --light or --point-light (the scene needs a light)");
    if (o->n_lights + o->headlight > TOOL_MAX_LIGHTS)
        return usage_error("--light/--point-light: at most %d lights with the headlight (--headlight off frees one)",
                           TOOL_MAX_LIGHTS);
    if (o->capped_count != 0 && o->capped_count != cuts)
        return usage_error("--clip/--clip-box: the library caps all cuts or none: give :capped on every one or on none");
    return 0;
}
