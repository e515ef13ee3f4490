/* io_metaimage.c - MetaImage files (ITK's MetaIO): .mha with the data after
 * the header ("ElementDataFile = LOCAL") or .mhd naming a data file.
 *
 * Choices worth knowing when reading a file that does not load:
 *  - The header is "Key = Value" lines up to ElementDataFile, which ends it
 *    (1 MiB at most).  Keys match exactly as MetaIO writes them; keys isocast
 *    does not need are skipped; a line without '=' is FORMAT.
 *  - NDims 3 and ElementNumberOfChannels 1 only (others UNSUPPORTED);
 *    ObjectType, when given, must be Image.  BinaryData = False (ASCII data)
 *    is UNSUPPORTED.
 *  - ElementType: MET_UCHAR, MET_USHORT, MET_SHORT, MET_FLOAT, MET_DOUBLE as
 *    they are; MET_CHAR as i16 and MET_INT, MET_UINT as f64 (exact).  Other
 *    MET_ types are UNSUPPORTED, other words FORMAT.
 *  - Spacing: ElementSpacing, else ElementSize, else 1 (signs dropped).  Origin:
 *    Offset, Position or Origin.  TransformMatrix (or Rotation, Orientation):
 *    consecutive triples are the axis directions; with the spacing they go
 *    through isocast__layout_orient (axis-aligned exact with flips, otherwise
 *    the rotation is dropped and flagged).
 *  - BinaryDataByteOrderMSB (or ElementByteOrderMSB) picks the byte order
 *    (default little).  CompressedData = True: a zlib (or gzip) stream;
 *    CompressedDataSize, when given, must fit in the file.  HeaderSize bytes
 *    of the data file are skipped first (-1: the data ends the file, raw only).
 *  - ElementDataFile: LOCAL, or a file name relative to the header's directory
 *    unless absolute (confined by ISOCAST_LOAD_CONFINE_DATA_FILES); LIST and
 *    file patterns are UNSUPPORTED.
 */
#include "io_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define MHA_MAX_LINE 65536u
#define MHA_MAX_HEADER (1u << 20)

typedef struct mha_header {
    int      ndims, channels;            /* 0: not given */
    int      has_dims, has_type, has_spacing, has_size;
    uint64_t sizes[3];
    int      file_type;
    double   spacing[3], size[3], origin[3], dir[9];
    int      has_dir;
    int      big_endian, compressed;
    int      has_csize;
    uint64_t csize;
    int64_t  header_size;                /* -1: data at the end of the file */
    char    *data_file;                  /* malloc'd; NULL: LOCAL */
} mha_header;

typedef struct mha_parse {
    mha_header   *h;
    const char   *path;
    unsigned long line;
    const char   *key;
} mha_parse;

static isocast_status bad_value(const mha_parse *p, const char *v, const char *why)
{
    char esc[ISOCAST__ESC_FIELD];
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: %s = '%s' %s", p->path, p->line, p->key,
                         isocast__esc(esc, sizeof esc, v, strlen(v)), why);
}

static const char *skip_space(const char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    return s;
}

/* n finite numbers separated by blanks, nothing after them. */
static int parse_doubles(const char *s, double *v, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        char *end;
        s = skip_space(s);
        v[i] = strtod(s, &end);
        if (end == s || !isfinite(v[i])) return 0;
        s = end;
    }
    return *skip_space(s) == '\0';
}

static int parse_int(const char *s, int64_t *v)
{
    char *end;
    long long x;
    s = skip_space(s);
    errno = 0;
    x = strtoll(s, &end, 10);
    if (end == s || *skip_space(end) || errno == ERANGE) return 0;
    *v = (int64_t)x;
    return 1;
}

static int parse_bool(const char *s, int *v)
{
    if (!strcmp(s, "True") || !strcmp(s, "true") || !strcmp(s, "TRUE") || !strcmp(s, "1")) *v = 1;
    else if (!strcmp(s, "False") || !strcmp(s, "false") || !strcmp(s, "FALSE") || !strcmp(s, "0")) *v = 0;
    else return 0;
    return 1;
}

/* ---- keys ---------------------------------------------------------------------- */

static isocast_status k_object_type(mha_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    if (strcmp(v, "Image"))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s:%lu: ObjectType '%s' is not supported (Image is)",
                             p->path, p->line, isocast__esc(esc, sizeof esc, v, strlen(v)));
    return ISOCAST_OK;
}

static isocast_status k_ndims(mha_parse *p, const char *v)
{
    int64_t n;
    if (!parse_int(v, &n) || n < 1 || n > 10) return bad_value(p, v, "is not a dimension count (1..10)");
    if (n != 3)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s:%lu: NDims %d: only 3-dimensional images are supported",
                             p->path, p->line, (int)n);
    p->h->ndims = 3;
    return ISOCAST_OK;
}

static isocast_status k_dim_size(mha_parse *p, const char *v)
{
    const char *s = v;
    int a;
    for (a = 0; a < 3; a++) {
        char *end;
        unsigned long long x;
        s = skip_space(s);
        if (*s < '0' || *s > '9') return bad_value(p, v, "needs 3 positive integers");
        errno = 0;
        x = strtoull(s, &end, 10);
        p->h->sizes[a] = errno == ERANGE ? UINT64_MAX : (uint64_t)x;
        s = end;
        if (*s && *s != ' ' && *s != '\t') return bad_value(p, v, "needs 3 positive integers");
    }
    if (*skip_space(s)) return bad_value(p, v, "needs exactly 3 integers (NDims 3)");
    p->h->has_dims = 1;
    return ISOCAST_OK;
}

static const struct { const char *name; int type; } met_types[] = {
    {"MET_UCHAR", ISOCAST_SCALAR_U8}, {"MET_CHAR", ISOCAST__FILE_I8},
    {"MET_USHORT", ISOCAST_SCALAR_U16}, {"MET_SHORT", ISOCAST_SCALAR_I16},
    {"MET_UINT", ISOCAST__FILE_U32}, {"MET_INT", ISOCAST__FILE_I32},
    {"MET_FLOAT", ISOCAST_SCALAR_F32}, {"MET_DOUBLE", ISOCAST_SCALAR_F64},
};

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

static isocast_status k_element_type(mha_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    size_t i;
    for (i = 0; i < COUNT_OF(met_types); i++)
        if (!strcmp(v, met_types[i].name)) {
            p->h->file_type = met_types[i].type;
            p->h->has_type = 1;
            return ISOCAST_OK;
        }
    if (!strncmp(v, "MET_", 4))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: ElementType %s is not supported (MET_UCHAR, MET_CHAR, MET_USHORT, "
                             "MET_SHORT, MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE are)",
                             p->path, p->line, isocast__esc(esc, sizeof esc, v, strlen(v)));
    return bad_value(p, v, "is not a MetaImage element type");
}

static isocast_status vec3_nonzero(mha_parse *p, const char *v, double out[3])
{
    int a;
    if (!parse_doubles(v, out, 3)) return bad_value(p, v, "needs 3 finite numbers");
    for (a = 0; a < 3; a++) {
        if (out[a] == 0.0) return bad_value(p, v, "must not be 0");
        out[a] = fabs(out[a]);
    }
    return ISOCAST_OK;
}

static isocast_status k_spacing(mha_parse *p, const char *v)
{
    p->h->has_spacing = 1;
    return vec3_nonzero(p, v, p->h->spacing);
}

static isocast_status k_size(mha_parse *p, const char *v)
{
    p->h->has_size = 1;
    return vec3_nonzero(p, v, p->h->size);
}

static isocast_status k_origin(mha_parse *p, const char *v)
{
    return parse_doubles(v, p->h->origin, 3) ? ISOCAST_OK : bad_value(p, v, "needs 3 finite numbers");
}

static isocast_status k_matrix(mha_parse *p, const char *v)
{
    int a;
    if (!parse_doubles(v, p->h->dir, 9)) return bad_value(p, v, "needs 9 finite numbers");
    for (a = 0; a < 3; a++) {
        const double *d = p->h->dir + 3 * a;
        if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) return bad_value(p, v, "has a zero axis");
    }
    p->h->has_dir = 1;
    return ISOCAST_OK;
}

static isocast_status k_binary(mha_parse *p, const char *v)
{
    int b;
    if (!parse_bool(v, &b)) return bad_value(p, v, "is neither True nor False");
    if (!b)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s:%lu: BinaryData = False (ASCII data) is not supported",
                             p->path, p->line);
    return ISOCAST_OK;
}

static isocast_status k_msb(mha_parse *p, const char *v)
{
    return parse_bool(v, &p->h->big_endian) ? ISOCAST_OK : bad_value(p, v, "is neither True nor False");
}

static isocast_status k_compressed(mha_parse *p, const char *v)
{
    return parse_bool(v, &p->h->compressed) ? ISOCAST_OK : bad_value(p, v, "is neither True nor False");
}

static isocast_status k_csize(mha_parse *p, const char *v)
{
    int64_t n;
    if (!parse_int(v, &n) || n < 0) return bad_value(p, v, "is not a byte count");
    p->h->csize = (uint64_t)n;
    p->h->has_csize = 1;
    return ISOCAST_OK;
}

static isocast_status k_header_size(mha_parse *p, const char *v)
{
    int64_t n;
    if (!parse_int(v, &n) || n < -1) return bad_value(p, v, "is not -1 or a byte count");
    p->h->header_size = n;
    return ISOCAST_OK;
}

static isocast_status k_channels(mha_parse *p, const char *v)
{
    int64_t n;
    if (!parse_int(v, &n) || n < 1) return bad_value(p, v, "is not a channel count");
    if (n != 1)
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: ElementNumberOfChannels %lld: only 1 channel is supported", p->path,
                             p->line, (long long)n);
    return ISOCAST_OK;
}

static isocast_status k_data_file(mha_parse *p, const char *v)
{
    char esc[ISOCAST__ESC_FIELD];
    size_t n = strlen(v);
    if (n == 0) return bad_value(p, v, "is empty");
    if (!strcmp(v, "LOCAL")) return ISOCAST_OK;
    if (!strncmp(v, "LIST", 4) && (v[4] == '\0' || v[4] == ' ' || v[4] == '\t'))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED, "%s:%lu: ElementDataFile = LIST is not supported", p->path,
                             p->line);
    if (strchr(v, '%') && strpbrk(v, " \t"))
        return isocast__fail(ISOCAST_ERR_UNSUPPORTED,
                             "%s:%lu: ElementDataFile '%s': a file pattern is not supported", p->path, p->line,
                             isocast__esc(esc, sizeof esc, v, n));
    p->h->data_file = (char *)malloc(n + 1);
    if (!p->h->data_file) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "data file name");
    memcpy(p->h->data_file, v, n + 1);
    return ISOCAST_OK;
}

typedef isocast_status (*key_fn)(mha_parse *p, const char *value);

static const struct { const char *name; key_fn fn; } mha_keys[] = {
    {"ObjectType", k_object_type}, {"NDims", k_ndims}, {"DimSize", k_dim_size},
    {"ElementType", k_element_type}, {"ElementSpacing", k_spacing}, {"ElementSize", k_size},
    {"Offset", k_origin}, {"Position", k_origin}, {"Origin", k_origin},
    {"TransformMatrix", k_matrix}, {"Rotation", k_matrix}, {"Orientation", k_matrix},
    {"BinaryData", k_binary}, {"BinaryDataByteOrderMSB", k_msb}, {"ElementByteOrderMSB", k_msb},
    {"CompressedData", k_compressed}, {"CompressedDataSize", k_csize}, {"HeaderSize", k_header_size},
    {"ElementNumberOfChannels", k_channels}, {"ElementDataFile", k_data_file},
};

/* ---- the header ------------------------------------------------------------------ */

/* One line without "\n" / "\r\n"; *got 0 at the end of the file. */
static isocast_status read_line(FILE *fp, mha_parse *p, char *buf, size_t *total, int *got)
{
    size_t n = 0;
    int c;
    *got = 0;
    while ((c = getc(fp)) != EOF && c != '\n') {
        if (n == MHA_MAX_LINE)
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: header line longer than 64 KiB", p->path,
                                 p->line + 1);
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(fp))
        return isocast__fail(ISOCAST_ERR_IO, "%s: read error in the header: %s", p->path, strerror(errno));
    if (c == EOF && n == 0) return ISOCAST_OK;
    *total += n + 1;
    if (*total > MHA_MAX_HEADER)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: over 1 MiB of header without ElementDataFile", p->path);
    if (n && buf[n - 1] == '\r') n--;
    buf[n] = '\0';
    p->line++;
    *got = 1;
    return ISOCAST_OK;
}

/* "Key = Value"; *last is set by ElementDataFile. */
static isocast_status parse_line(mha_parse *p, char *line, int *last)
{
    char *eq = strchr(line, '='), *key, *value, *end;
    char esc[ISOCAST__ESC_FIELD];
    size_t i;
    if (!eq)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s:%lu: '%s' is not a \"Key = Value\" line", p->path, p->line,
                             isocast__esc(esc, sizeof esc, line, strlen(line)));
    *eq = '\0';
    key = (char *)skip_space(line);
    for (end = eq; end > key && (end[-1] == ' ' || end[-1] == '\t'); end--) {}
    *end = '\0';
    value = (char *)skip_space(eq + 1);
    for (end = value + strlen(value); end > value && (end[-1] == ' ' || end[-1] == '\t'); end--) {}
    *end = '\0';
    for (i = 0; i < COUNT_OF(mha_keys); i++)
        if (!strcmp(key, mha_keys[i].name)) {
            p->key = mha_keys[i].name;
            *last = mha_keys[i].fn == k_data_file;
            return mha_keys[i].fn(p, value);
        }
    return ISOCAST_OK;
}

static isocast_status read_header(FILE *fp, mha_parse *p, char *buf)
{
    size_t total = 0;
    for (;;) {
        int got, last = 0;
        isocast_status st = read_line(fp, p, buf, &total, &got);
        if (st != ISOCAST_OK) return st;
        if (!got) return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the header has no ElementDataFile", p->path);
        if (*skip_space(buf) == '\0') continue;
        if ((st = parse_line(p, buf, &last)) != ISOCAST_OK || last) return st;
    }
}

static isocast_status missing(const char *path, const char *key)
{
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: the header has no %s", path, key);
}

static isocast_status header_layout(const mha_header *h, const char *path, isocast__sample_layout *lay)
{
    double m[3][3];
    int a, r;
    isocast_status st;
    memset(lay, 0, sizeof *lay);
    if (!h->ndims) return missing(path, "NDims");
    if (!h->has_dims) return missing(path, "DimSize");
    if (!h->has_type) return missing(path, "ElementType");
    isocast__layout_types(lay, h->file_type, 0, 1.0, 0.0);
    if ((st = isocast__file_dims(path, h->sizes, lay->type, lay->dims)) != ISOCAST_OK) return st;
    lay->big_endian = h->big_endian;
    lay->format = ISOCAST_FORMAT_METAIMAGE;
    for (a = 0; a < 3; a++) {
        double sp = h->has_spacing ? h->spacing[a] : h->has_size ? h->size[a] : 1.0;
        for (r = 0; r < 3; r++)
            m[r][a] = sp * (h->has_dir ? h->dir[3 * a + r] / sqrt(h->dir[3 * a] * h->dir[3 * a] +
                                                                 h->dir[3 * a + 1] * h->dir[3 * a + 1] +
                                                                 h->dir[3 * a + 2] * h->dir[3 * a + 2])
                                       : (r == a ? 1.0 : 0.0));
    }
    isocast__layout_orient(lay, m, h->origin);
    if (h->header_size < 0 && h->compressed)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s: HeaderSize -1 needs uncompressed data", path);
    return ISOCAST_OK;
}

/* ---- the data ------------------------------------------------------------------------ */

static isocast_status read_data(isocast_volume **out, FILE *fp, const char *name, const mha_header *h,
                                const isocast__sample_layout *lay)
{
    uint64_t bytes = (uint64_t)lay->dims[0] * lay->dims[1] * lay->dims[2] *
                     isocast__file_type_size(lay->file_type), size, start;
    off_t here = ftello(fp);
    isocast_status st;
    if (here < 0) return isocast__fail(ISOCAST_ERR_IO, "%s: %s", name, strerror(errno));
    if ((st = isocast__file_size(fp, name, &size)) != ISOCAST_OK) return st;
    if (h->header_size < 0) {
        if (size < bytes)
            return isocast__fail(ISOCAST_ERR_FORMAT, "%s is %llu bytes, needs %llu bytes of samples (HeaderSize -1)",
                                 name, (unsigned long long)size, (unsigned long long)bytes);
        start = size - bytes;
    } else
        start = (uint64_t)here + (uint64_t)h->header_size;
    if (!h->compressed) {
        if ((st = isocast__seek_data(fp, name, start, bytes, "data offset")) != ISOCAST_OK) return st;
        return isocast__read_samples(out, fp, name, lay);
    }
    if (h->has_csize && (start > size || size - start < h->csize))
        return isocast__fail(ISOCAST_ERR_FORMAT,
                             "%s: CompressedDataSize %llu but %llu bytes follow the header", name,
                             (unsigned long long)h->csize,
                             (unsigned long long)(start > size ? 0 : size - start));
    if ((st = isocast__seek_data(fp, name, start, 0, "data offset")) != ISOCAST_OK) return st;
    return isocast__read_samples_z(out, fp, name, ISOCAST__Z_ZLIB_OR_GZIP, 0, lay);
}

isocast_status isocast__load_metaimage(isocast_volume **out, FILE *fp, const char *path,
                                       const isocast__load_opts *opts)
{
    mha_header h;
    mha_parse p;
    isocast__sample_layout lay;
    isocast_status st;
    char *buf, *data_name = NULL, esc[ISOCAST__ESC_PATH];
    FILE *data = NULL;

    *out = NULL;
    memset(&h, 0, sizeof h);
    buf = (char *)malloc(MHA_MAX_LINE + 1);
    if (!buf) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "header line buffer");
    p.h = &h;
    p.path = path;
    p.line = 0;
    p.key = "";
    st = read_header(fp, &p, buf);
    free(buf);
    if (st == ISOCAST_OK) st = header_layout(&h, path, &lay);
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
