/* io_common.c - what every loader needs around its format: opening only
 * regular files, confining data files to the header's directory, checking
 * sizes against the file, and escaping file text for messages. */
#include "io_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#ifndef O_CLOEXEC
#  define O_CLOEXEC 0
#endif
#ifndef O_NOFOLLOW
#  define O_NOFOLLOW 0
#endif

const char *isocast__esc(char *buf, size_t size, const char *s, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    size_t i, o = 0, total = 0, room;
    if (size < 8) {
        if (size) buf[0] = '\0';
        return buf;
    }
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        total += c == '\\' ? 2 : (c >= 0x20 && c < 0x7f) ? 1 : 4;
    }
    room = total < size ? size : size - 3;    /* a cut keeps room for "..." */
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        size_t need = c == '\\' ? 2 : (c >= 0x20 && c < 0x7f) ? 1 : 4;
        if (o + need + 1 > room) {            /* and for the NUL */
            memcpy(buf + o, "...", 3);
            o += 3;
            break;
        }
        if (c == '\\') { buf[o++] = '\\'; buf[o++] = '\\'; }
        else if (need == 1) buf[o++] = (char)c;
        else {
            buf[o++] = '\\'; buf[o++] = 'x';
            buf[o++] = hex[c >> 4]; buf[o++] = hex[c & 15];
        }
    }
    buf[o] = '\0';
    return buf;
}

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer
 * before fstat could refuse it.  extra: O_NOFOLLOW for a resolved path. */
static isocast_status open_regular_flags(const char *path, const char *what, int extra, FILE **out)
{
    char esc[ISOCAST__ESC_PATH];
    struct stat sb;
    int fd, fl;
    *out = NULL;
    fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | extra);
    if (fd < 0)
        return isocast__fail(ISOCAST_ERR_IO, "cannot open %s%s: %s", what,
                             isocast__esc(esc, sizeof esc, path, strlen(path)), strerror(errno));
    if (fstat(fd, &sb) != 0) {
        int e = errno;
        close(fd);
        return isocast__fail(ISOCAST_ERR_IO, "cannot stat %s%s: %s", what,
                             isocast__esc(esc, sizeof esc, path, strlen(path)), strerror(e));
    }
    if (!S_ISREG(sb.st_mode)) {
        close(fd);
        return isocast__fail(ISOCAST_ERR_IO, "%s%s is %s: only regular files are read", what,
                             isocast__esc(esc, sizeof esc, path, strlen(path)), file_kind(sb.st_mode));
    }
    fl = fcntl(fd, F_GETFL);
    if (fl == -1 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) == -1 || !(*out = fdopen(fd, "rb"))) {
        int e = errno;
        close(fd);
        return isocast__fail(ISOCAST_ERR_IO, "cannot open %s%s: %s", what,
                             isocast__esc(esc, sizeof esc, path, strlen(path)), strerror(e));
    }
    return ISOCAST_OK;
}

isocast_status isocast__open_regular(const char *path, const char *what, FILE **out)
{
    return open_regular_flags(path, what, 0, out);
}

static int has_dotdot(const char *name)
{
    const char *p = name;
    while (*p) {
        size_t n = strcspn(p, "/");
        if (n == 2 && p[0] == '.' && p[1] == '.') return 1;
        p += n;
        while (*p == '/') p++;
    }
    return 0;
}

/* The refusal of a name under ISOCAST_LOAD_CONFINE_DATA_FILES. */
static isocast_status refuse(const char *name, const char *why)
{
    char esc[ISOCAST__ESC_PATH];
    return isocast__fail(ISOCAST_ERR_IO,
                         "data file '%s' %s (ISOCAST_LOAD_CONFINE_DATA_FILES keeps data files in the "
                         "header's directory)", isocast__esc(esc, sizeof esc, name, strlen(name)), why);
}

/* Resolves dir and file and checks that file lies below dir; *resolved gets
 * the malloc'd real path of file. */
static isocast_status confine(const char *dir, const char *file, const char *name, char **resolved)
{
    char *rdir = realpath(dir, NULL), *rfile;
    char esc[ISOCAST__ESC_PATH];
    size_t n;
    int inside;
    *resolved = NULL;
    if (!rdir)
        return isocast__fail(ISOCAST_ERR_IO, "cannot resolve the header's directory %s: %s",
                             isocast__esc(esc, sizeof esc, dir, strlen(dir)), strerror(errno));
    rfile = realpath(file, NULL);
    if (!rfile) {
        int e = errno;
        free(rdir);
        return isocast__fail(ISOCAST_ERR_IO, "cannot open the data file %s: %s",
                             isocast__esc(esc, sizeof esc, file, strlen(file)), strerror(e));
    }
    n = strlen(rdir);
    inside = strncmp(rfile, rdir, n) == 0 && (rfile[n] == '/' || (n == 1 && rdir[0] == '/'));
    free(rdir);
    if (!inside) {
        free(rfile);
        return refuse(name, "leads out of the header's directory through a symbolic link");
    }
    *resolved = rfile;
    return ISOCAST_OK;
}

isocast_status isocast__open_data_file(const char *hdr_path, const char *name,
                                       const isocast__load_opts *opts, FILE **fp, char **full)
{
    const char *slash = strrchr(hdr_path, '/');
    size_t dir = name[0] == '/' || !slash ? 0 : (size_t)(slash - hdr_path) + 1;
    size_t n = strlen(name);
    isocast_status st;
    *fp = NULL;
    *full = NULL;
    if (opts->flags & ISOCAST_LOAD_CONFINE_DATA_FILES) {
        if (name[0] == '/') return refuse(name, "is an absolute path");
        if (has_dotdot(name)) return refuse(name, "has a '..' component");
    }
    *full = (char *)malloc(dir + n + 1);
    if (!*full) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "data file name");
    memcpy(*full, hdr_path, dir);
    memcpy(*full + dir, name, n + 1);
    if (opts->flags & ISOCAST_LOAD_CONFINE_DATA_FILES) {
        char *hdir = (char *)malloc(dir + 2), *resolved;
        if (!hdir) return isocast__fail(ISOCAST_ERR_OUT_OF_MEMORY, "header directory name");
        if (dir) { memcpy(hdir, hdr_path, dir); hdir[dir] = '\0'; }
        else strcpy(hdir, ".");
        st = confine(hdir, *full, name, &resolved);
        free(hdir);
        if (st != ISOCAST_OK) return st;
        /* Open what was checked, refusing a link swapped in since. */
        st = open_regular_flags(resolved, "the data file ", O_NOFOLLOW, fp);
        free(resolved);
        return st;
    }
    return isocast__open_regular(*full, "the data file ", fp);
}

isocast_status isocast__file_size(FILE *fp, const char *name, uint64_t *size)
{
    off_t here = ftello(fp), end = -1;
    if (here < 0 || fseeko(fp, 0, SEEK_END) != 0 || (end = ftello(fp)) < 0 ||
        fseeko(fp, here, SEEK_SET) != 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot determine the file size: %s", name,
                             strerror(errno));
    *size = (uint64_t)end;
    return ISOCAST_OK;
}

isocast_status isocast__seek_data(FILE *fp, const char *name, uint64_t offset, uint64_t bytes,
                                  const char *what)
{
    uint64_t size, need;
    isocast_status st = isocast__file_size(fp, name, &size);
    if (st != ISOCAST_OK) return st;
    need = offset > UINT64_MAX - bytes ? UINT64_MAX : offset + bytes;
    if (size < need)
        return isocast__fail(ISOCAST_ERR_FORMAT, "%s is %llu bytes, needs %llu (%s %llu + %llu bytes of samples)",
                             name, (unsigned long long)size, (unsigned long long)need, what,
                             (unsigned long long)offset, (unsigned long long)bytes);
    if (offset > (uint64_t)INT64_MAX || fseeko(fp, (off_t)offset, SEEK_SET) != 0)
        return isocast__fail(ISOCAST_ERR_IO, "%s: cannot seek to %llu: %s", name,
                             (unsigned long long)offset, strerror(errno));
    return ISOCAST_OK;
}

isocast_status isocast__file_dims(const char *name, const uint64_t sizes[3],
                                  isocast_scalar_type type, uint32_t dims[3])
{
    isocast_status st;
    int a;
    for (a = 0; a < 3; a++) {
        if (sizes[a] < 1 || sizes[a] > 65535)
            return isocast__fail(ISOCAST_ERR_FORMAT,
                                 "%s: sizes %llu %llu %llu: each axis needs 1..65535 samples", name,
                                 (unsigned long long)sizes[0], (unsigned long long)sizes[1],
                                 (unsigned long long)sizes[2]);
        dims[a] = (uint32_t)sizes[a];
    }
    if (isocast__checked_count(dims, type, &st)) return ISOCAST_OK;
    if (st != ISOCAST_ERR_INVALID_ARGUMENT) return st;
    return isocast__fail(ISOCAST_ERR_FORMAT, "%s: %ux%ux%u samples exceed the limit of 2^40", name,
                         dims[0], dims[1], dims[2]);
}
