/* tool_outputs.h - all-or-nothing output files.  Each output is written to a
 * temporary file beside its target; only when every output has been written
 * are they renamed onto their targets, and on any failure the temporaries
 * are removed, so a failed run leaves existing targets as they were.
 * Targets that exist and are not regular files (/dev/stdout, a FIFO) cannot
 * be renamed over: they are written in place.                              */
#ifndef ISOCAST_TOOL_OUTPUTS_H
#define ISOCAST_TOOL_OUTPUTS_H

#define TOOL_MAX_OUTPUTS 16

typedef struct tool_output {
    const char *target;
    char *path;            /* where to write now */
    int staged;            /* 1: path is a temporary to rename onto target */
} tool_output;

typedef struct tool_outputs {
    tool_output item[TOOL_MAX_OUTPUTS];
    int n;
} tool_outputs;

/* Reserves an output; returns the path to write it to, or NULL after
 * printing why (e.g. the target's directory does not exist). */
const char *tool_outputs_add(tool_outputs *set, const char *target);
/* Renames every temporary onto its target; 0, or 1 after printing why. */
int tool_outputs_commit(tool_outputs *set);
/* Removes the temporaries that are left; always safe to call, and frees. */
void tool_outputs_abort(tool_outputs *set);

#endif
