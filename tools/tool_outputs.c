/* tool_outputs.c - temporaries beside their targets, renamed all at once.
 * rename() within one directory replaces the target atomically, so a
 * reader sees either the old file or the complete new one.               */
#include "tool_outputs.h"
#include "tool_options.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* dir/.name.tmpXXXXXX for target dir/name (or name alone). */
static char *temp_template(const char *target)
{
    const char *slash = strrchr(target, '/');
    size_t dir_len = slash ? (size_t)(slash - target + 1) : 0;
    size_t n = strlen(target) + 16;
    char *t = (char *)malloc(n);
    if (!t) return NULL;
    snprintf(t, n, "%.*s.%s.tmpXXXXXX", (int)dir_len, target, target + dir_len);
    return t;
}

const char *tool_outputs_add(tool_outputs *set, const char *target)
{
    tool_output *out;
    struct stat st;
    mode_t mask;
    int fd;
    if (set->n == TOOL_MAX_OUTPUTS) {
        fprintf(stderr, "%s: too many outputs\n", tool_program_name());
        return NULL;
    }
    out = &set->item[set->n];
    out->target = target;
    out->staged = !(stat(target, &st) == 0 && !S_ISREG(st.st_mode));
    if (!out->staged) {
        out->path = NULL;
        set->n++;
        return target;
    }
    out->path = temp_template(target);
    if (!out->path) {
        fprintf(stderr, "%s: out of memory\n", tool_program_name());
        return NULL;
    }
    fd = mkstemp(out->path);
    if (fd < 0) {
        fprintf(stderr, "%s: cannot create a temporary file beside %s: %s\n", tool_program_name(), target,
                strerror(errno));
        free(out->path);
        return NULL;
    }
    /* mkstemp makes 0600; the output gets the mode a new file would have */
    mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || close(fd) != 0) {
        fprintf(stderr, "%s: cannot prepare %s: %s\n", tool_program_name(), out->path, strerror(errno));
        unlink(out->path);
        free(out->path);
        return NULL;
    }
    set->n++;
    return out->path;
}

int tool_outputs_commit(tool_outputs *set)
{
    int i;
    for (i = 0; i < set->n; i++) {
        tool_output *out = &set->item[i];
        if (!out->staged) continue;
        if (rename(out->path, out->target) != 0) {
            fprintf(stderr, "%s: cannot rename %s to %s: %s\n", tool_program_name(), out->path, out->target,
                    strerror(errno));
            tool_outputs_abort(set);
            return 1;
        }
        free(out->path);
        out->path = NULL;
        out->staged = 0;
    }
    set->n = 0;
    return 0;
}

void tool_outputs_abort(tool_outputs *set)
{
    int i;
    for (i = 0; i < set->n; i++) {
        tool_output *out = &set->item[i];
        if (out->staged) unlink(out->path);
        free(out->path);
        out->path = NULL;
        out->staged = 0;
    }
    set->n = 0;
}
