/* viewer_script.h - scripted input for isocast-viewer (--script FILE): lines
 * of "TIME ACTION [ARGS]" become synthetic SDL events pushed into SDL's own
 * queue, so they take the same path as a person's mouse and keys.
 *
 *   TIME            milliseconds on the script clock, non-decreasing; the
 *                   clock stops while "idle" or "busy" waits
 *   key NAME        a key press and release (SDL key names: Up, PageUp, a, 1, Escape)
 *   down BUTTON X Y / up BUTTON X Y   BUTTON left, middle or right
 *   motion X Y      the mouse moves to X,Y (relative motion from the last position)
 *   wheel STEPS     positive: away from the user (zoom in)
 *   idle            wait until the full-resolution frame of the current
 *                   view is on screen and every screenshot is written
 *   busy            wait until a full-resolution frame is rendering
 *   quit            ends the viewer
 * '#' starts a comment; blank lines are skipped.                           */
#ifndef ISOCAST_VIEWER_SCRIPT_H
#define ISOCAST_VIEWER_SCRIPT_H

enum script_action { SA_KEY, SA_DOWN, SA_UP, SA_MOTION, SA_WHEEL, SA_IDLE, SA_BUSY, SA_QUIT };

typedef struct script_step {
    double time;
    enum script_action action;
    int key;                   /* SDL_Keycode */
    int button, x, y, steps;
} script_step;

typedef struct viewer_script {
    script_step *steps;
    int n, next;
    double base_time, base_wall;   /* script time base_time was at wall time base_wall */
    int mouse_x, mouse_y, buttons; /* what the script's mouse holds */
} viewer_script;

/* Reads the script; on an error prints "FILE:LINE: why" and returns -1. */
int viewer_script_load(viewer_script *s, const char *path);
void viewer_script_free(viewer_script *s);
/* Pushes the events that are due at wall time now_ms.  idle and busy tell
 * the viewer's state for the wait actions.  Returns the milliseconds until
 * the next step is due (0: waiting on the viewer; -1: the script is over). */
int viewer_script_step(viewer_script *s, double now_ms, int idle, int busy);

#endif
