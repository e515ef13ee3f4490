/* io_nrrd.c - NRRD files (teem's "nearly raw raster data"): attached .nrrd or
 * detached .nhdr + data file, 3 axes, raw or gzip encoding.
 *
 * Choices worth knowing when reading a file that does not load:
 *  - Field names match exactly as the spec spells them ("byte skip", plus
 *    teem's "byteskip", "lineskip", "datafile").  Unknown fields and
 *    "key:=value" pairs are skipped; a line that is neither is FORMAT.
 *  - A type the NRRD spec defines but a volume cannot hold (int, signed char,
 *    int64, block ...) is UNSUPPORTED; a word that is no NRRD type is FORMAT.
 *  - endian defaults to little when missing (teem writes it, some tools do not).
 *  - Geometry: three "space directions" vectors go through
 *    isocast__layout_orient (axis-aligned: exact world coordinates, an axis
 *    along -world flipped; otherwise the rotation is dropped and flagged).
 *    With "none" for an axis, each axis's spacing is the length of its vector,
 *    else its "spacings" value (nan => 1, sign dropped), else 1, in file order.
 *  - Sizes over the volume limits are FORMAT (a bad file, not a bad argument).
 *  - Text from the header is escaped (\xNN) in messages.
 *  - "byte skip: -1" (raw only) puts the data at the end of the file; for gzip,
 *    byte skip counts decompressed bytes, as teem does.  "line skip" counts lines
 *    of the data file before any byte skip or decompression.
 *  - Sizes are validated (isocast__checked_count) before the data file is opened
 *    or anything is allocated for it.
 */
#include "io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define NRRD_MAX_LINE 65536u   /* longer header lines are treated as garbage */
#define NRRD_MAX_AXES 16       /* teem's NRRD_DIM_MAX: sizes may list this many */

enum { ENC_RAW = 0, ENC_GZIP = 1 };

typedef struct nrrd_header {
    int      has_type, has_dimension, has_sizes, terminated;
    isocast_scalar_type type;
    int      dimension;
    uint64_t sizes[NRRD_MAX_AXES];
    int      num_sizes;
    int      encoding;
    int      big_endian;
    double   spacings[3];   /* NaN: not given */
    double   dir[3][3];     /* dir[a]: axis a's vector */
    double   dir_len[3];    /* 0: not given or "none" */
    double   origin[3];
    int64_t  byte_skip;     /* -1: data at the end of the file */
    uint64_t line_skip;
    char    *data_file;     /* malloc'd; NULL: attached data */
} nrrd_header;

/* Parsing state for messages: "file:line: field: what is wrong". */
typedef struct nrrd_parse {
    nrrd_header  *h;
    const char   *path;
    unsigned long line;
    const char   *field;
} nrrd_parse;

/* The value, escaped, for a message. */
static const char *esc_value(char *buf, const char *v)
{
    return isocast__esc(buf, ISOCAST__ESC_FIELD, v, strlen(v));
}

static isocast_status bad_value(const nrrd_parse *p, const char *value, const char *why)
{
    char esc[ISOCAST__ESC_FIELD];
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: %s: '%s' %s", p->path, p->line, p->field,
                         esc_value(esc, value), why);
}

/* ---- numbers and vectors ------------------------------------------------------ */

static const char *skip_space(const char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    return s;
}

/* A non-negative integer; out-of-range values saturate (they are rejected as
 * absurd sizes later, not as malformed text). */
static int parse_u64(const char **s, uint64_t *v)
{
    char *end;
    unsigned long long x;
    if (**s < '0' || **s > '9') return 0;
    errno = 0;
    x = strtoull(*s, &end, 10);
    *v = errno == ERANGE ? UINT64_MAX : (uint64_t)x;
    *s = end;
    return 1;
}

static int parse_double(const char **s, double *v)
{
    char *end;
    *v = strtod(*s, &end);
    if (end == *s) return 0;
    *s = end;
    return 1;
}

/* "(a,b,c)" with optional blanks; exactly 3 finite components. */
static int parse_vec3(const char **s, double v[3])
{
    const char *p = skip_space(*s);
    int i;
    if (*p++ != '(') return 0;
    for (i = 0; i < 3; i++) {
        p = skip_space(p);
        if (!parse_double(&p, &v[i]) || !isfinite(v[i])) return 0;
        p = skip_space(p);
        if (*p++ != (i < 2 ? ',' : ')')) return 0;
    }
    *s = p;
    return 1;
}

/* ---- fields ---------------------------------------------------------------------- */

static const struct { const char *name; isocast_scalar_type type; } nrrd_types[] = {
    {"uchar", ISOCAST_SCALAR_U8}, {"unsigned char", ISOCAST_SCALAR_U8},
    {"uint8", ISOCAST_SCALAR_U8}, {"uint8_t", ISOCAST_SCALAR_U8},
    {"ushort", ISOCAST_SCALAR_U16}, {"unsigned short", ISOCAST_SCALAR_U16},
    {"unsigned short int", ISOCAST_SCALAR_U16}, {"uint16", ISOCAST_SCALAR_U16},
    {"uint16_t", ISOCAST_SCALAR_U16},
    {"short", ISOCAST_SCALAR_I16}, {"short int", ISOCAST_SCALAR_I16},
    {"signed short", ISOCAST_SCALAR_I16}, {"signed short int", ISOCAST_SCALAR_I16},
    {"int16", ISOCAST_SCALAR_I16}, {"int16_t", ISOCAST_SCALAR_I16},
    {"float", ISOCAST_SCALAR_F32}, {"double", ISOCAST_SCALAR_F64},
};

/* Types of the NRRD spec that a volume cannot hold: UNSUPPORTED, not FORMAT. */
static const char *const other_nrrd_types[] = {
    "signed char", "int8", "int8_t", "int", "signed int", "int32", "int32_t", "uint",
    "unsigned int", "uint32", "uint32_t", "longlong", "long long", "long long int",
    "signed long long", "signed long long int", "int64", "int64_t", "ulonglong",
    "unsigned long long", "unsigned long long int", "uint64", "uint64_t", "block",
};

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

static isocast_status f_type(nrrd_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    size_t i;
    for (i = 0; i < COUNT_OF(nrrd_types); i++)
        if (!strcmp(v, nrrd_types[i].name)) {
            p->h->type = nrrd_types[i].type;
            p->h->has_type = 1;
            return ISOCAST_OK;
        }
    for (i = 0; i < COUNT_OF(other_nrrd_types); i++)
        if (!strcmp(v, other_nrrd_types[i]))
            return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                                 "%s:%lu: type '%s' is not supported (uchar, ushort, short, float, double are)",
                                 p->path, p->line, esc_value(esc, v));
    return bad_value(p, v, "is not a NRRD type");
}

static isocast_status f_dimension(nrrd_parse *p, const char *v)
{
    const char *s = v;
    uint64_t d;
    if (!parse_u64(&s, &d) || *skip_space(s) || d == 0 || d > NRRD_MAX_AXES)
        return bad_value(p, v, "is not a dimension (1..16)");
    if (d != 3)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: dimension %u: only 3-dimensional volumes are supported", p->path,
                             p->line, (unsigned)d);
    p->h->dimension = (int)d;
    p->h->has_dimension = 1;
    return ISOCAST_OK;
}

/* Counted against dimension once the whole header is in (fields may come in any order). */
static isocast_status f_sizes(nrrd_parse *p, const char *v)
{
    const char *s = skip_space(v);
    int n = 0;
    while (*s) {
        if (n == NRRD_MAX_AXES) return bad_value(p, v, "has more than 16 values");
        if (!parse_u64(&s, &p->h->sizes[n]) || (*s && *s != ' ' && *s != '\t'))
            return bad_value(p, v, "are not positive integers");
        if (p->h->sizes[n] == 0) return bad_value(p, v, "must all be >= 1");
        n++;
        s = skip_space(s);
    }
    if (n == 0) return bad_value(p, v, "is empty");
    p->h->num_sizes = n;
    p->h->has_sizes = 1;
    return ISOCAST_OK;
}

static isocast_status f_encoding(nrrd_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    if (!strcmp(v, "raw")) p->h->encoding = ENC_RAW;
    else if (!strcmp(v, "gzip") || !strcmp(v, "gz")) p->h->encoding = ENC_GZIP;
    else
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: encoding '%s' is not supported (raw and gzip are)", p->path,
                             p->line, esc_value(esc, v));
    return ISOCAST_OK;
}

static isocast_status f_endian(nrrd_parse *p, const char *v)
{
    if (!strcmp(v, "little")) p->h->big_endian = 0;
    else if (!strcmp(v, "big")) p->h->big_endian = 1;
    else return bad_value(p, v, "is neither little nor big");
    return ISOCAST_OK;
}

static isocast_status f_spacings(nrrd_parse *p, const char *v)
{
    const char *s = v;
    int a;
    for (a = 0; a < 3; a++) {
        double x;
        s = skip_space(s);
        if (!parse_double(&s, &x) || isinf(x) || x == 0.0)
            return bad_value(p, v, "needs 3 nonzero finite numbers (or nan)");
        p->h->spacings[a] = isnan(x) ? 1.0 : fabs(x);
    }
    if (*skip_space(s)) return bad_value(p, v, "needs exactly 3 numbers");
    return ISOCAST_OK;
}

static isocast_status f_space_directions(nrrd_parse *p, const char *v)
{
    const char *s = v;
    int a;
    for (a = 0; a < 3; a++) {
        double d[3];
        s = skip_space(s);
        if (!strncmp(s, "none", 4)) {
            s += 4;
            p->h->dir_len[a] = 0.0;
            continue;
        }
        if (!parse_vec3(&s, d))
            return bad_value(p, v, "needs 3 vectors \"(x,y,z)\" or \"none\"");
        memcpy(p->h->dir[a], d, sizeof d);
        p->h->dir_len[a] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(p->h->dir_len[a] > 0.0) || !isfinite(p->h->dir_len[a]))
            return bad_value(p, v, "has a zero-length vector");
    }
    if (*skip_space(s)) return bad_value(p, v, "needs exactly 3 vectors");
    return ISOCAST_OK;
}

static isocast_status f_space_origin(nrrd_parse *p, const char *v)
{
    const char *s = v;
    if (!parse_vec3(&s, p->h->origin) || *skip_space(s))
        return bad_value(p, v, "is not a vector \"(x,y,z)\"");
    return ISOCAST_OK;
}

static isocast_status f_byte_skip(nrrd_parse *p, const char *v)
{
    const char *s = v;
    uint64_t x;
    if (!strcmp(v, "-1")) {
        p->h->byte_skip = -1;
        return ISOCAST_OK;
    }
    if (!parse_u64(&s, &x) || *skip_space(s) || x > INT64_MAX)
        return bad_value(p, v, "is not -1 or a byte count");
    p->h->byte_skip = (int64_t)x;
    return ISOCAST_OK;
}

static isocast_status f_line_skip(nrrd_parse *p, const char *v)
{
    const char *s = v;
    if (!parse_u64(&s, &p->h->line_skip) || *skip_space(s))
        return bad_value(p, v, "is not a line count");
    return ISOCAST_OK;
}

static isocast_status f_data_file(nrrd_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    size_t n = strlen(v);
    /* "LIST" and "format min max step" name many files, one per slice. */
    if (!strncmp(v, "LIST", 4) && (v[4] == '\0' || v[4] == ' ' || v[4] == '\t'))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s:%lu: data file LIST is not supported",
                             p->path, p->line);
    if (strchr(v, '%') && strpbrk(v, " \t"))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: data file '%s': multiple data files are not supported",
                             p->path, p->line, esc_value(esc, v));
    if (n == 0) return bad_value(p, v, "is empty");
    free(p->h->data_file);
    p->h->data_file = (char *)malloc(n + 1);
    if (!p->h->data_file) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "data file name");
    memcpy(p->h->data_file, v, n + 1);
    return ISOCAST_OK;
}

typedef isocast_status (*field_fn)(nrrd_parse *p, const char *value);

static const struct { const char *name; field_fn fn; } nrrd_fields[] = {
    {"type", f_type}, {"dimension", f_dimension}, {"sizes", f_sizes},
    {"encoding", f_encoding}, {"endian", f_endian}, {"spacings", f_spacings},
    {"space directions", f_space_directions}, {"space origin", f_space_origin},
    {"byte skip", f_byte_skip}, {"byteskip", f_byte_skip},
    {"line skip", f_line_skip}, {"lineskip", f_line_skip},
    {"data file", f_data_file}, {"datafile", f_data_file},
};

/* "field: value" is a field, "key:=value" a key/value pair (whichever
 * separator comes first), anything else a malformed line. */
static isocast_status parse_line(nrrd_parse *p, char *line)
{
    char *kv = strstr(line, ":="), *sep = strstr(line, ": "), *value, *end;
    char esc[ISOCAST__ESC_FIELD];
    size_t i;
    if (kv && (!sep || kv < sep)) return ISOCAST_OK;
    if (!sep) {
        size_t n = strlen(line);
        if (n == 0 || line[n - 1] != ':')
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: '%s' is not a \"field: value\" line",
                                 p->path, p->line, esc_value(esc, line));
        sep = line + n - 1;   /* "field:" with an empty value */
        *sep = '\0';
        value = sep;
    } else {
        *sep = '\0';
        value = sep + 2;
    }
    value = (char *)skip_space(value);
    for (end = value + strlen(value); end > value && (end[-1] == ' ' || end[-1] == '\t'); end--) {}
    *end = '\0';
    for (i = 0; i < COUNT_OF(nrrd_fields); i++)
        if (!strcmp(line, nrrd_fields[i].name)) {
            p->field = nrrd_fields[i].name;
            return nrrd_fields[i].fn(p, value);
        }
    return ISOCAST_OK;   /* a field isocast does not need (content, kinds, ...) */
}

/* ---- the header -------------------------------------------------------------------- */

/* Reads one line without its "\n" or "\r\n" into buf (NRRD_MAX_LINE + 1 bytes).
 * *got is 0 at the end of the file. */
static isocast_status read_line(FILE *fp, nrrd_parse *p, char *buf, int *got)
{
    size_t n = 0;
    int c;
    *got = 0;
    while ((c = getc(fp)) != EOF && c != '\n') {
        if (n == NRRD_MAX_LINE)
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: header line longer than 64 KiB",
                                 p->path, p->line + 1);
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error in the header: %s", p->path,
                             strerror(errno));
    if (c == EOF && n == 0) return ISOCAST_OK;
    if (n && buf[n - 1] == '\r') n--;
    buf[n] = '\0';
    p->line++;
    *got = 1;
    return ISOCAST_OK;
}

static int is_magic(const char *line)
{
    return strlen(line) == 8 && !strncmp(line, "NRRD000", 7) && line[7] >= '1' && line[7] <= '5';
}

/* Reads the magic and the fields up to the blank line (or the end of the
 * file, which only a detached header may do); fp is left at the data. */
static isocast_status read_header(FILE *fp, nrrd_parse *p, char *buf)
{
    isocast_status st;
    int got;
    if ((st = read_line(fp, p, buf, &got)) != ISOCAST_OK) return st;
    if (!got || !is_magic(buf))
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: not a NRRD file (no NRRD0001..NRRD0005 magic)",
                             p->path);
    for (;;) {
        if ((st = read_line(fp, p, buf, &got)) != ISOCAST_OK) return st;
        if (!got) return ISOCAST_OK;
        if (buf[0] == '\0') {
            p->h->terminated = 1;
            return ISOCAST_OK;
        }
        if (buf[0] == '#') continue;
        if ((st = parse_line(p, buf)) != ISOCAST_OK) return st;
    }
}

static isocast_status missing(const char *path, const char *field)
{
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the header has no '%s' field", path, field);
}

/* Spacing and origin: three direction vectors are a full orientation;
 * otherwise lengths or spacings per axis, in file order. */
static void header_geometry(const nrrd_header *h, isocast__sample_layout *lay)
{
    int a, r;
    if (h->dir_len[0] > 0.0 && h->dir_len[1] > 0.0 && h->dir_len[2] > 0.0) {
        double m[3][3];
        for (a = 0; a < 3; a++)
            for (r = 0; r < 3; r++) m[r][a] = h->dir[a][r];
        isocast__layout_orient(lay, m, h->origin);
        return;
    }
    for (a = 0; a < 3; a++) {
        lay->spacing[a] = h->dir_len[a] > 0.0 ? h->dir_len[a]
                        : isnan(h->spacings[a]) ? 1.0 : h->spacings[a];
        lay->origin[a] = h->origin[a];
        for (r = 0; r < 3; r++)
            if (h->dir_len[a] > 0.0 && r != a && fabs(h->dir[a][r]) > 1e-4 * h->dir_len[a])
                lay->flags |= ISOCAST_VOLUME_ORIENTATION_DROPPED;
    }
}

/* Cross-field checks and the sample layout, before any data is touched. */
static isocast_status header_layout(const nrrd_header *h, const char *path, isocast__sample_layout *lay)
{
    isocast_status st;
    memset(lay, 0, sizeof *lay);
    if (!h->has_type) return missing(path, "type");
    if (!h->has_dimension) return missing(path, "dimension");
    if (!h->has_sizes) return missing(path, "sizes");
    if (h->num_sizes != h->dimension)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: sizes has %d values but dimension is %d", path,
                             h->num_sizes, h->dimension);
    if ((st = isocast__file_dims(path, h->sizes, h->type, lay->dims)) != ISOCAST_OK) return st;
    lay->type = h->type;
    lay->big_endian = h->big_endian;
    lay->format = ISOCAST_FORMAT_NRRD;
    header_geometry(h, lay);
    if (h->byte_skip < 0 && h->encoding != ENC_RAW)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: byte skip -1 needs raw encoding", path);
    if (!h->data_file && !h->terminated)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: no blank line ends the header: no data", path);
    return ISOCAST_OK;
}

static isocast_status parse_header(FILE *fp, const char *path, nrrd_header *h, isocast__sample_layout *lay)
{
    nrrd_parse p;
    isocast_status st;
    char *buf;
    int a;
    memset(h, 0, sizeof *h);   /* first: the caller frees h->data_file on every path */
    for (a = 0; a < 3; a++) h->spacings[a] = NAN;
    buf = (char *)malloc(NRRD_MAX_LINE + 1);
    if (!buf) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "header line buffer");
    p.h = h;
    p.path = path;
    p.line = 0;
    p.field = "";
    st = read_header(fp, &p, buf);
    free(buf);
    if (st != ISOCAST_OK) return st;
    return header_layout(h, path, lay);
}

/* ---- the data -------------------------------------------------------------------- */

static isocast_status skip_lines(FILE *fp, const char *name, uint64_t lines)
{
    uint64_t done = 0;
    int c;
    while (done < lines && (c = getc(fp)) != EOF)
        if (c == '\n') done++;
    if (done < lines)
        return isocast__fail(ferror(fp) ? ISOCAST_ERR_IO : ISOCAST_ERR_FORMAT,
                             "%s: line skip %llu but the file ends after %llu lines", name,
                             (unsigned long long)lines, (unsigned long long)done);
    return ISOCAST_OK;
}

/* Raw data: checks that the file holds the samples after the skips, then seeks there. */
static isocast_status seek_raw(FILE *fp, const char *name, const nrrd_header *h, uint64_t bytes)
{
    uint64_t size, start;
    off_t here = ftello(fp);
    isocast_status st = isocast__file_size(fp, name, &size);
    if (st != ISOCAST_OK) return st;
    if (here < 0) return isocast__fail(ISOCAST_ERR_IO, "%s: %s", name, strerror(errno));
    if (h->byte_skip < 0)
        start = size >= bytes ? size - bytes : 0;
    else
        start = (uint64_t)here + (uint64_t)h->byte_skip;
    if (start > size || size - start < bytes)
        return isocast__fail(ISOCAST_ERR_FORMAT,
                             "%s: %llu bytes of data from offset %llu, but the header needs %llu", name,
                             (unsigned long long)(start > size ? 0 : size - start),
                             (unsigned long long)start, (unsigned long long)bytes);
    if (fseeko(fp, (off_t)start, SEEK_SET) != 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot seek to %llu: %s", name,
                             (unsigned long long)start, strerror(errno));
    return ISOCAST_OK;
}

static isocast_status read_data(isocast_volume **out, FILE *fp, const char *name, const nrrd_header *h,
                                const isocast__sample_layout *lay)
{
    uint64_t bytes = (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] *
                     isocast_scalar_size(lay->type);
    isocast_status st = skip_lines(fp, name, h->line_skip);
    if (st != ISOCAST_OK) return st;
    if (h->encoding == ENC_GZIP)
        return isocast__read_samples_z(out, fp, name, ISOCAST__Z_GZIP, (uint64_t)h->byte_skip, lay);
    if ((st = seek_raw(fp, name, h, bytes)) != ISOCAST_OK) return st;
    return isocast__read_samples(out, fp, name, lay);
}

isocast_status isocast__load_nrrd(isocast_volume **out, FILE *fp, const char *path,
                                  const isocast__load_opts *opts)
{
    nrrd_header h;
    isocast__sample_layout lay;
    isocast_status st;
    char *data_name = NULL, esc[ISOCAST__ESC_PATH];
    FILE *data = NULL;

    *out = NULL;
    st = parse_header(fp, path, &h, &lay);
    if (st == ISOCAST_OK && h.data_file) {
        st = isocast__open_data_file(path, h.data_file, opts, &data, &data_name);
        if (st == ISOCAST_OK) isocast__esc(esc, sizeof esc, data_name, strlen(data_name));
    }
    if (st == ISOCAST_OK) st = read_data(out, data ? data : fp, data ? esc : path, &h, &lay);
    if (data) fclose(data);
    free(data_name);
    free(h.data_file);
    return st;
}

isocast_status isocast_volume_load_nrrd(isocast_volume **out, const char *path)
{
    isocast__load_opts opts = {0};
    isocast_status st;
    FILE *fp;

    if (!out) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!path) return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "path is NULL");
    if ((st = isocast__open_regular(path, "", &fp)) != ISOCAST_OK) return st;
    st = isocast__load_nrrd(out, fp, path, &opts);
    fclose(fp);
    return st;
}
