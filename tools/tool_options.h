/* tool_options.h - the command line shared by isocast-render and
 * isocast-viewer: the input, rendering, scene and view options, their parser
 * and --help.  Each program adds a table of its own options (outputs,
 * reports, viewer settings) and keeps their values behind options.program.  */
#ifndef ISOCAST_TOOL_OPTIONS_H
#define ISOCAST_TOOL_OPTIONS_H

#include <isocast/isocast.h>

#include <stddef.h>
#include <stdint.h>

#define EXIT_USAGE 2

/* The library's limits on one scene (isocast.h). */
#define TOOL_MAX_ISOS   8
#define TOOL_MAX_LIGHTS 8
#define TOOL_MAX_CLIPS  6

/* ==== Word <-> enum tables (NULL-terminated) ============================== */
typedef struct name_value { const char *name; int value; } name_value;

extern const name_value type_names[], gen_names[], mode_names[], accuracy_names[];
const char *name_of(const name_value *t, int value);

/* ==== Options ================================================================ */
enum input_kind { IN_NONE, IN_RAW, IN_NRRD, IN_GEN, IN_FILE };

typedef struct tool_iso {
    double value;
    float  color[3];       /* valid when has_color */
    float  opacity;        /* (0, 1], 1 unless given */
    int    has_color, has_opacity;
} tool_iso;

typedef struct tool_light {
    isocast_light_type type;  /* DIRECTIONAL or POINT */
    float vector[3];          /* direction of travel, or world position */
    float color[3];           /* intensity, >= 0 */
    int   shadows;
} tool_light;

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

    int width, height, threads, block, tile, normal, mode;
    int k, packet, adaptive, has_adaptive, accuracy, method, steps, has_steps, precision;
    int schedule, has_schedule, curve, has_curve;

    /* the scene: --iso (repeatable), lights, effects, clipping, background */
    tool_iso isos[TOOL_MAX_ISOS];       int n_isos;
    tool_light lights[TOOL_MAX_LIGHTS]; int n_lights;
    int headlight;     int has_headlight;   /* 0 off, 1 on; colour below */
    float headlight_color[3];
    int ao;            int has_ao;
    float ao_radius;   int has_ao_radius;
    int ao_seed;       int has_ao_seed;
    float specular;    int has_specular;
    float shininess;   int has_shininess;
    float ambient;     int has_ambient;
    int max_layers;                         /* 0 unset */
    float clips[TOOL_MAX_CLIPS][4];     int n_clips;
    float clip_box[6]; int has_clip_box;
    int capped_count;                       /* --clip / --clip-box given :capped */
    float fog[2], fog_color[3]; int has_fog, has_fog_color;
    float background[3], background_bottom[3]; int has_background, has_gradient;

    float phi, theta;  int has_view;
    float zoom;        int has_zoom;        /* --zoom, or the far|close word */
    int zoom_from_word;
    float eye[3], target[3], up[3];
    int has_eye, has_target, has_up;
    float fov;         int has_fov;
    float ortho;       int has_ortho;

    void *program;                          /* the program's own option values */
} options;

/* ---- Option tables: a row with name NULL is a heading; arg NULL marks a flag;
 * choices (if set) are listed in the help.                                  */
typedef int (*parse_fn)(options *o, const char *arg);

typedef struct option_def {
    const char *name;
    char short_name;
    const char *arg;
    parse_fn parse;
    const name_value *choices;
    const char *help;
} option_def;

/* One program: its name, usage line, default image size, own options and
 * the text printed after the option list. */
typedef struct tool_program {
    const char *name;
    const char *usage;
    int default_width, default_height;
    const option_def *options;
    size_t num_options;
    const char *epilogue;
} tool_program;

/* The running program's name (set by tool_parse_args). */
const char *tool_program_name(void);
/* Prints "NAME: message" and the --help hint on stderr; returns -1. */
int tool_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* Strict parsers for programs' own options; on error they print a usage
 * message naming opt and return -1. */
int tool_parse_int(const char *opt, const char *s, long lo, long hi, int *out);
int tool_parse_name(const char *opt, const name_value *t, const char *s, int *out);

/* Returns 0 to run, 1 when --help/--version was handled, -1 on a usage error.
 * o->program must be set by the caller and is kept. */
int tool_parse_args(const tool_program *prog, int argc, char **argv, options *o);
/* Rules that concern several of the shared options at once; -1 on an error. */
int tool_check_options(const options *o);

#endif
