/* isocast_render.c - isocast-render, the command-line front end of libisocast:
 * load or generate a volume, build its index, render one or more frames and
 * write the image, the depth and the statistics.  `isocast-render --help`
 * lists the options.
 *
 * Shape: an option table (name, argument, parse function, help) drives both
 * the parser and --help; name tables map words to enum values, so a new
 * render mode or generator is one line.  Then load_volume(),
 * setup_renderer(), run() and report_text() / report_json().  Only the
 * public API (isocast/isocast.h) is used.
 *
 * Exit status: 0 success (and --help), 1 a library call failed, 2 bad usage. */
#include <isocast/isocast.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PROG "isocast-render"
#define EXIT_USAGE 2

/* ==== Word <-> enum tables (NULL-terminated) ============================== */
typedef struct name_value { const char *name; int value; } name_value;

static const name_value type_names[] = {
    {"u8", ISOCAST_SCALAR_U8}, {"u16", ISOCAST_SCALAR_U16}, {"i16", ISOCAST_SCALAR_I16},
    {"f32", ISOCAST_SCALAR_F32}, {"f64", ISOCAST_SCALAR_F64}, {NULL, 0}};
static const name_value endian_names[] = {
    {"little", ISOCAST_ENDIAN_LITTLE}, {"big", ISOCAST_ENDIAN_BIG}, {NULL, 0}};
static const name_value gen_names[] = {
    {"ml", ISOCAST_GEN_MARSCHNER_LOBB}, {"sphere", ISOCAST_GEN_SPHERE},
    {"torus", ISOCAST_GEN_TORUS}, {"nested", ISOCAST_GEN_NESTED_SPHERES},
    {"turbulence", ISOCAST_GEN_TURBULENCE}, {"phantom", ISOCAST_GEN_HEAD_PHANTOM}, {NULL, 0}};
static const name_value normal_names[] = {
    {"central", ISOCAST_NORMAL_CENTRAL}, {"forward", ISOCAST_NORMAL_FORWARD},
    {"analytic", ISOCAST_NORMAL_ANALYTIC}, {"interp-cd", ISOCAST_NORMAL_INTERP_CD}, {NULL, 0}};
static const name_value accuracy_names[] = {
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
static const name_value mode_names[] = {
    {"standard", ISOCAST_MODE_STANDARD}, {"hybrid", ISOCAST_MODE_HYBRID}, {NULL, 0}};
/* The paper's two view distances, as orbit zoom factors. */
static const name_value distance_names[] = {{"far", 1}, {"close", 4}, {NULL, 0}};
static const name_value block_names[] = {{"4", 4}, {"8", 8}, {NULL, 0}};
static const name_value tile_names[] = {{"8", 8}, {"16", 16}, {NULL, 0}};

static const char *name_of(const name_value *t, int value)
{
    for (; t->name; t++)
        if (t->value == value) return t->name;
    return "?";
}

/* ==== Options ================================================================ */
enum input_kind { IN_NONE, IN_RAW, IN_NRRD, IN_GEN, IN_FILE };

typedef struct options {
    enum input_kind input;
    const char *path;                       /* --raw / --nrrd / --input */
    int allow_any_data_file;                /* --allow-any-data-file */
    int gen;                                /* --gen: isocast_generator */
    uint32_t dims[3];  int has_dims;
    uint32_t gen_size;                      /* --gen-size: cube edge, 0 unset */
    int type;                               /* --type (raw), 0 unset */
    int gen_type;                           /* --gen-type, 0 => natural */
    int endian;        int has_endian;
    uint64_t offset;   int has_offset;
    float spacing[3];  int has_spacing;
    uint64_t seed;     int has_seed;
    double gen_params[4]; int has_gen_params;

    double iso;        int has_iso;
    int width, height, threads, block, tile, normal, mode;
    int k, packet, adaptive, has_adaptive, accuracy, method, steps, has_steps, precision;
    int schedule, has_schedule, curve, has_curve;

    float phi, theta;  int has_view;
    float zoom;        int has_zoom;        /* --zoom, or the far|close word */
    int zoom_from_word;
    float eye[3], target[3], up[3];
    int has_eye, has_target, has_up;
    float fov;         int has_fov;
    float ortho;       int has_ortho;

    const char *output, *depth_png, *depth_raw;
    int repeat, json;
} options;

static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, PROG ": ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see " PROG " --help)\n");
    return -1;
}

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
    fprintf(stderr, PROG ": %s: unknown value '%s'; use one of:", opt, s);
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

/* ---- One parse function per option ----------------------------------------------- */
typedef int (*parse_fn)(options *o, const char *arg);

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
static int opt_iso(options *o, const char *a)
{
    o->has_iso = 1;
    if (parse_double(a, &o->iso) != 0) return usage_error("--iso: '%s' is not a finite number", a);
    return 0;
}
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
static int opt_output(options *o, const char *a)  { o->output = a; return 0; }
static int opt_depth_png(options *o, const char *a) { o->depth_png = a; return 0; }
static int opt_depth_raw(options *o, const char *a) { o->depth_raw = a; return 0; }
static int opt_repeat(options *o, const char *a)  { return parse_int_opt("--repeat", a, 1, 100000, &o->repeat); }
static int opt_json(options *o, const char *a)    { (void)a; o->json = 1; return 0; }

/* The table behind the parser and --help.  A row with name NULL is a heading;
 * arg NULL marks a flag; choices (if set) are listed in the help.           */
typedef struct option_def {
    const char *name;
    char short_name;
    const char *arg;
    parse_fn parse;
    const name_value *choices;
    const char *help;
} option_def;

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
    {"iso", 0, "VALUE", opt_iso, NULL, "isovalue (default: the volume's suggested one)"},
    {"size", 0, "WxH", opt_size, NULL, "image size (default 1024x1024)"},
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
    {"precision", 0, "NAME", opt_precision, precision_names, "cell solve precision (default float)"},
    {NULL, 0, NULL, NULL, NULL, "View (default: --view 60,30,far)"},
    {"view", 0, "PHI,THETA[,D]", opt_view, NULL,
     "paper view: zenith PHI, azimuth THETA (degrees); D far (zoom 1) or close (zoom 4)"},
    {"zoom", 0, "Z", opt_zoom, NULL, "zoom of the --view orbit (1 frames the volume)"},
    {"eye", 0, "X,Y,Z", opt_eye, NULL, "explicit camera position (world)"},
    {"target", 0, "X,Y,Z", opt_target, NULL, "explicit look-at point (default: volume centre)"},
    {"up", 0, "X,Y,Z", opt_up, NULL, "camera up vector (default 0,0,1)"},
    {"fov", 0, "DEG", opt_fov, NULL, "vertical field of view (overrides the view's)"},
    {"ortho", 0, "HEIGHT", opt_ortho, NULL, "orthographic projection, HEIGHT world units tall"},
    {NULL, 0, NULL, NULL, NULL, "Output"},
    {"output", 'o', "PNG", opt_output, NULL, "colour image (default isocast.png)"},
    {"depth-png", 0, "PNG", opt_depth_png, NULL, "depth as 16-bit grey: near bright, no hit 0"},
    {"depth-raw", 0, "PATH", opt_depth_raw, NULL,
     "depth as raw native float32, W*H, row 0 at the top, +inf: no hit"},
    {"repeat", 0, "N", opt_repeat, NULL, "render N frames: median time, stats of the last"},
    {"json", 0, NULL, opt_json, NULL, "print timings and statistics as one JSON object"},
    {"help", 'h', NULL, NULL, NULL, "print this help and exit"},
    {"version", 0, NULL, NULL, NULL, "print the library version and exit"},
};
#define NUM_OPTIONS (sizeof option_table / sizeof option_table[0])

static void print_help(void)
{
    size_t i;
    printf("Usage: " PROG " (--input PATH | --gen NAME | --raw PATH --dims X,Y,Z --type T | --nrrd PATH) [options]\n"
           "Renders the isosurface of a 3D scalar volume with libisocast %s.\n"
           "Options take their value as the next word or after '='.\n",
           isocast_version_string());
    for (i = 0; i < NUM_OPTIONS; i++) {
        const option_def *d = &option_table[i];
        char left[64];
        if (!d->name) {
            printf("\n%s:\n", d->help);
            continue;
        }
        if (d->short_name) snprintf(left, sizeof left, "-%c, --%s", d->short_name, d->name);
        else snprintf(left, sizeof left, "    --%s", d->name);
        if (d->arg) snprintf(left + strlen(left), sizeof left - strlen(left), " %s", d->arg);
        printf("  %-26s %s", left, d->help);
        if (d->choices) {
            const name_value *c;
            printf(": ");
            for (c = d->choices; c->name; c++) printf("%s%s", c->name, c[1].name ? "|" : "");
        }
        printf("\n");
    }
    printf("\nExamples:\n"
           "  " PROG " --gen ml --gen-size 128 -o ml.png\n"
           "  " PROG " --raw head.raw --dims 256,256,113 --type u16 --endian big --iso 1200\n"
           "  " PROG " --nrrd foot.nrrd --view 45,120,close --json --repeat 10\n"
           "  " PROG " --input mni152.nii.gz --iso 40 --view 70,20 --zoom 1.6\n");
}

/* Returns 0 to run, 1 when --help/--version was handled, -1 on a usage error. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->width = o->height = 1024;
    o->output = "isocast.png";
    o->repeat = 1;
    for (i = 1; i < argc; i++) {
        const char *word = argv[i], *value = NULL, *eq = NULL;
        const option_def *d = NULL;
        size_t k, len;
        if (word[0] == '-' && word[1] == '-' && word[2]) {
            eq = strchr(word + 2, '=');
            len = eq ? (size_t)(eq - word - 2) : strlen(word + 2);
            for (k = 0; k < NUM_OPTIONS && !d; k++)
                if (option_table[k].name && strlen(option_table[k].name) == len &&
                    strncmp(option_table[k].name, word + 2, len) == 0)
                    d = &option_table[k];
        } else if (word[0] == '-' && word[1] && !word[2]) {
            for (k = 0; k < NUM_OPTIONS && !d; k++)
                if (option_table[k].short_name == word[1]) d = &option_table[k];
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
        if (strcmp(d->name, "help") == 0) { print_help(); return 1; }
        if (strcmp(d->name, "version") == 0) { printf("%s\n", isocast_version_string()); return 1; }
        if (d->parse(o, value) != 0) return -1;
    }
    return 0;
}

/* Rules that concern several options at once. */
static int check_options(const options *o)
{
    int explicit_camera = o->has_eye || o->has_target;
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
    return 0;
}

/* ==== Running ============================================================ */
static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Prints a failed library call and returns non-zero, so calls chain with ||. */
static int failed(isocast_status st, const char *what)
{
    if (st == ISOCAST_OK) return 0;
    fprintf(stderr, PROG ": %s: %s: %s\n", what, isocast_status_name(st), isocast_last_error_message());
    return 1;
}

/* Everything run() produces, for the reports. */
typedef struct result {
    isocast_volume *volume;
    isocast_index *index;
    isocast_renderer *renderer;
    isocast_volume_info vinfo;
    isocast_index_info iinfo;
    isocast_frame_stats stats;               /* of the last frame */
    double load_ms, build_ms, iso;
    double *frame_ms;                        /* time_total_ms of every frame */
    double median_ms, min_ms, max_ms;
} result;

static isocast_status load_volume(const options *o, isocast_volume **out)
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

static int setup_renderer(const options *o, isocast_renderer *r)
{
    int32_t channels = ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR);
    /* Depth only when it is written: the renderer skips channels not asked for. */
    if (o->depth_png || o->depth_raw) channels |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH);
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
        (o->has_iso && failed(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, o->iso), "--iso")))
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

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int write_depth_raw(isocast_renderer *r, const char *path, uint32_t w, uint32_t h)
{
    size_t n = (size_t)w * h;
    float *depth = (float *)malloc(n * sizeof *depth);
    FILE *f;
    int bad;
    if (!depth) {
        fprintf(stderr, PROG ": out of memory for the depth channel\n");
        return 1;
    }
    if (failed(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, n * sizeof *depth),
               "--depth-raw")) {
        free(depth);
        return 1;
    }
    f = fopen(path, "wb");
    bad = !f || fwrite(depth, sizeof *depth, n, f) != n;
    if (f && fclose(f) != 0) bad = 1;
    if (bad) fprintf(stderr, PROG ": cannot write %s: %s\n", path, strerror(errno));
    free(depth);
    return bad;
}

static int run(const options *o, result *res)
{
    isocast_index_desc idesc = ISOCAST_INDEX_DESC_INIT;
    double t0, *sorted;
    int i;

    t0 = now_ms();
    if (failed(load_volume(o, &res->volume), o->path ? o->path : "--gen")) return 1;
    res->load_ms = now_ms() - t0;
    res->vinfo.size = sizeof res->vinfo;
    if (failed(isocast_volume_get_info(res->volume, &res->vinfo), "volume info")) return 1;
    if (res->vinfo.flags & ISOCAST_VOLUME_ORIENTATION_DROPPED)
        fprintf(stderr, PROG ": note: %s is not axis-aligned: its rotation was dropped (samples in file "
                "order)\n", o->path);

    idesc.block_size = (uint32_t)o->block;
    idesc.num_threads = (uint32_t)o->threads;
    t0 = now_ms();
    if (failed(isocast_index_build(&res->index, res->volume, &idesc), "index")) return 1;
    res->build_ms = now_ms() - t0;
    res->iinfo.size = sizeof res->iinfo;
    if (failed(isocast_index_get_info(res->index, &res->iinfo), "index info")) return 1;

    if (failed(isocast_renderer_create(&res->renderer, res->index), "renderer") ||
        setup_renderer(o, res->renderer) ||
        failed(isocast_renderer_get_double(res->renderer, ISOCAST_PARAM_ISOVALUE, &res->iso), "isovalue"))
        return 1;

    res->frame_ms = (double *)malloc(2 * (size_t)o->repeat * sizeof(double));
    if (!res->frame_ms) {
        fprintf(stderr, PROG ": out of memory\n");
        return 1;
    }
    for (i = 0; i < o->repeat; i++) {
        res->stats.size = sizeof res->stats;
        if (failed(isocast_renderer_render_sync(res->renderer, NULL, NULL), "render") ||
            failed(isocast_renderer_get_stats(res->renderer, &res->stats), "stats"))
            return 1;
        res->frame_ms[i] = res->stats.time_total_ms;
    }
    sorted = res->frame_ms + o->repeat;      /* the second half of the buffer */
    memcpy(sorted, res->frame_ms, (size_t)o->repeat * sizeof *sorted);
    qsort(sorted, (size_t)o->repeat, sizeof *sorted, cmp_double);
    res->min_ms = sorted[0];
    res->max_ms = sorted[o->repeat - 1];
    res->median_ms = 0.5 * (sorted[(o->repeat - 1) / 2] + sorted[o->repeat / 2]);

    if (failed(isocast_renderer_write_png(res->renderer, o->output), o->output)) return 1;
    if (o->depth_png && failed(isocast_renderer_write_depth_png(res->renderer, o->depth_png), o->depth_png))
        return 1;
    if (o->depth_raw && write_depth_raw(res->renderer, o->depth_raw, res->stats.width, res->stats.height))
        return 1;
    return 0;
}

/* ==== Reports ============================================================ */
/* Every statistics field once: both reports walk these tables, so a field
 * appended to the library's struct is one line here.                        */
typedef struct stat_field { const char *name; size_t offset; char kind; } stat_field;
#define FS_U32(f) {#f, offsetof(isocast_frame_stats, f), 'w'}
#define FS_U64(f) {#f, offsetof(isocast_frame_stats, f), 'u'}
#define FS_MS(f)  {#f, offsetof(isocast_frame_stats, f), 'd'}
static const stat_field frame_fields[] = {
    FS_U64(frame_id), FS_U32(width), FS_U32(height), FS_U32(num_threads), FS_U32(render_mode),
    FS_U64(rays_cast), FS_U64(traversal_steps), FS_U64(cells_tested), FS_U64(hits), FS_U64(misses),
    FS_U64(bono_nodes_visited), FS_U64(blocks_projected), FS_U64(lists_empty), FS_U64(lists_partial),
    FS_U64(lists_full), FS_U64(miss_after_partial), FS_U64(miss_after_full), FS_U64(resumed),
    FS_MS(time_phase1_ms), FS_MS(time_schedule_ms), FS_MS(time_phase2_ms), FS_MS(time_total_ms), FS_U64(evaluations)};
#define TS_U64(f) {#f, offsetof(isocast_thread_stats, f), 'u'}
#define TS_MS(f)  {#f, offsetof(isocast_thread_stats, f), 'd'}
static const stat_field thread_fields[] = {
    TS_U64(rays_cast), TS_U64(traversal_steps), TS_U64(cells_tested), TS_U64(hits),
    TS_U64(blocks_projected), TS_U64(tasks), TS_MS(time_phase1_ms), TS_MS(time_phase2_ms)};
#define NUM_FIELDS(t) (sizeof t / sizeof t[0])

/* Prints one field's value; returns the characters written. */
static int print_field(const void *base, const stat_field *f)
{
    const char *p = (const char *)base + f->offset;
    uint32_t w;
    uint64_t u;
    double d;
    switch (f->kind) {
    case 'w': memcpy(&w, p, sizeof w); return printf("%u", (unsigned)w);
    case 'u': memcpy(&u, p, sizeof u); return printf("%llu", (unsigned long long)u);
    default:  memcpy(&d, p, sizeof d); return printf("%.3f", d);
    }
}

/* A JSON number, or null for NaN/Inf (JSON has neither). */
static void json_num(double v)
{
    if (isfinite(v)) printf("%.17g", v);
    else printf("null");
}

static void json_str(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') printf("\\%c", c);
        else if (c < 0x20) printf("\\u%04x", c);
        else putchar(c);
    }
    putchar('"');
}

static void json_fields(const void *base, const stat_field *fields, size_t n)
{
    size_t i;
    printf("{");
    for (i = 0; i < n; i++) {
        printf("%s\"%s\": ", i ? ", " : "", fields[i].name);
        print_field(base, &fields[i]);
    }
    printf("}");
}

static void input_name(const options *o, char *buf, size_t size)
{
    if (o->input == IN_GEN) snprintf(buf, size, "%s", name_of(gen_names, o->gen));
    else snprintf(buf, size, "%s", o->path);
}

static int report_json(const options *o, const result *res)
{
    const isocast_volume_info *v = &res->vinfo;
    const isocast_index_info *x = &res->iinfo;
    char name[1024];
    uint32_t t;
    int i;
    input_name(o, name, sizeof name);
    printf("{\"isocast_version\": ");
    json_str(isocast_version_string());
    printf(",\n \"input\": {\"kind\": \"%s\", \"name\": ",
           o->input == IN_GEN ? "generator" : o->input == IN_RAW ? "raw"
           : v->format == ISOCAST_FORMAT_NIFTI ? "nifti" : v->format == ISOCAST_FORMAT_METAIMAGE ? "metaimage"
           : "nrrd");
    json_str(name);
    printf(", \"flags\": %u", (unsigned)v->flags);
    printf("},\n \"volume\": {\"dims\": [%u, %u, %u], \"type\": \"%s\", \"spacing\": [",
           (unsigned)v->dims[0], (unsigned)v->dims[1], (unsigned)v->dims[2], name_of(type_names, (int)v->type));
    json_num(v->spacing.x); printf(", "); json_num(v->spacing.y); printf(", "); json_num(v->spacing.z);
    printf("], \"origin\": [");
    json_num(v->origin.x); printf(", "); json_num(v->origin.y); printf(", "); json_num(v->origin.z);
    printf("], \"value_min\": "); json_num(v->value_min);
    printf(", \"value_max\": "); json_num(v->value_max);
    printf(", \"suggested_isovalue\": "); json_num(v->suggested_isovalue);
    printf(", \"sample_bytes\": %llu, \"borrowed\": %u, \"nonfinite_count\": %u},\n",
           (unsigned long long)v->sample_bytes, (unsigned)v->borrowed, (unsigned)v->nonfinite_count);
    printf(" \"index\": {\"block_size\": %u, \"blocks\": [%u, %u, %u], \"num_blocks\": %llu, "
           "\"num_bono_nodes\": %llu, \"bono_depth\": %u, \"index_bytes\": %llu, \"sample_bytes\": %llu, "
           "\"build_ms\": %.3f},\n",
           (unsigned)x->block_size, (unsigned)x->blocks[0], (unsigned)x->blocks[1], (unsigned)x->blocks[2],
           (unsigned long long)x->num_blocks, (unsigned long long)x->num_bono_nodes, (unsigned)x->bono_depth,
           (unsigned long long)x->index_bytes, (unsigned long long)x->sample_bytes, x->build_ms);
    printf(" \"render\": {\"width\": %u, \"height\": %u, \"isovalue\": ", (unsigned)res->stats.width,
           (unsigned)res->stats.height);
    json_num(res->iso);
    printf(", \"mode\": \"%s\", \"threads\": %u, \"repeat\": %d},\n",
           name_of(mode_names, (int)res->stats.render_mode), (unsigned)res->stats.num_threads, o->repeat);
    printf(" \"times\": {\"load_ms\": %.3f, \"index_build_ms\": %.3f, \"frame_median_ms\": %.3f, "
           "\"frame_min_ms\": %.3f, \"frame_max_ms\": %.3f, \"frame_ms\": [",
           res->load_ms, res->build_ms, res->median_ms, res->min_ms, res->max_ms);
    for (i = 0; i < o->repeat; i++) printf("%s%.3f", i ? ", " : "", res->frame_ms[i]);
    printf("]},\n \"stats\": ");
    json_fields(&res->stats, frame_fields, NUM_FIELDS(frame_fields));
    printf(",\n \"threads\": [");
    for (t = 0; t < res->stats.num_threads; t++) {
        isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
        if (failed(isocast_renderer_get_thread_stats(res->renderer, t, &ts), "thread stats")) return 1;
        printf("%s\n  ", t ? "," : "");
        json_fields(&ts, thread_fields, NUM_FIELDS(thread_fields));
    }
    printf("],\n \"outputs\": {\"color\": ");
    json_str(o->output);
    printf(", \"depth_png\": ");
    if (o->depth_png) json_str(o->depth_png); else printf("null");
    printf(", \"depth_raw\": ");
    if (o->depth_raw) json_str(o->depth_raw); else printf("null");
    printf("}}\n");
    return 0;
}

/* name=value pairs after a label, wrapped at about 100 columns. */
static void text_fields(const char *label, const void *base, const stat_field *fields, size_t n)
{
    size_t i;
    int col = printf("%-8s", label);
    for (i = 0; i < n; i++) {
        if (col > 8 && col + (int)strlen(fields[i].name) + 12 > 100) {
            printf("\n");
            col = printf("%-8s", "");
        }
        col += printf(" %s=", fields[i].name);
        col += print_field(base, &fields[i]);
    }
    printf("\n");
}

static int report_text(const options *o, const result *res)
{
    const isocast_volume_info *v = &res->vinfo;
    const isocast_index_info *x = &res->iinfo;
    char name[1024];
    uint32_t t;
    input_name(o, name, sizeof name);
    printf("volume   %s: %ux%ux%u %s, spacing %g,%g,%g, values %g..%g, %s in %.1f ms\n", name,
           (unsigned)v->dims[0], (unsigned)v->dims[1], (unsigned)v->dims[2], name_of(type_names, (int)v->type),
           v->spacing.x, v->spacing.y, v->spacing.z, v->value_min, v->value_max,
           o->input == IN_GEN ? "generated" : "loaded", res->load_ms);
    printf("index    block %u, %ux%ux%u = %llu blocks, %llu BONO nodes (depth %u), "
           "%.2f MiB index + %.2f MiB samples, built in %.1f ms\n",
           (unsigned)x->block_size, (unsigned)x->blocks[0], (unsigned)x->blocks[1], (unsigned)x->blocks[2],
           (unsigned long long)x->num_blocks, (unsigned long long)x->num_bono_nodes, (unsigned)x->bono_depth,
           (double)x->index_bytes / 1048576.0, (double)x->sample_bytes / 1048576.0, res->build_ms);
    printf("frame    %ux%u, %s, %u threads, iso %g: %.2f ms", (unsigned)res->stats.width,
           (unsigned)res->stats.height, name_of(mode_names, (int)res->stats.render_mode),
           (unsigned)res->stats.num_threads, res->iso, res->median_ms);
    if (o->repeat > 1)
        printf(" (median of %d, min %.2f, max %.2f)", o->repeat, res->min_ms, res->max_ms);
    printf("\n");
    text_fields("stats", &res->stats, frame_fields, NUM_FIELDS(frame_fields));
    for (t = 0; t < res->stats.num_threads; t++) {
        isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
        char label[32];
        if (failed(isocast_renderer_get_thread_stats(res->renderer, t, &ts), "thread stats")) return 1;
        snprintf(label, sizeof label, "thread%u", (unsigned)t);
        text_fields(label, &ts, thread_fields, NUM_FIELDS(thread_fields));
    }
    printf("wrote    %s%s%s%s%s\n", o->output, o->depth_png ? ", " : "", o->depth_png ? o->depth_png : "",
           o->depth_raw ? ", " : "", o->depth_raw ? o->depth_raw : "");
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    result res;
    int rc = parse_args(argc, argv, &o);
    if (rc != 0) return rc > 0 ? 0 : EXIT_USAGE;
    if (check_options(&o) != 0) return EXIT_USAGE;

    memset(&res, 0, sizeof res);
    rc = run(&o, &res);
    if (rc == 0) rc = o.json ? report_json(&o, &res) : report_text(&o, &res);

    /* Children retain their parents: any release order is safe. */
    isocast_renderer_release(res.renderer);
    isocast_index_release(res.index);
    isocast_volume_release(res.volume);
    free(res.frame_ms);
    return rc ? 1 : 0;
}
