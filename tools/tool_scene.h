/* tool_scene.h - from parsed options to a volume and a configured renderer,
 * shared by isocast-render and isocast-viewer. */
#ifndef ISOCAST_TOOL_SCENE_H
#define ISOCAST_TOOL_SCENE_H

#include "tool_options.h"

/* Wall-clock milliseconds (monotonic). */
double tool_now_ms(void);
/* Prints a failed library call ("PROG: what: STATUS: message") and returns
 * non-zero, so calls chain with ||; returns 0 for ISOCAST_OK. */
int tool_failed(isocast_status st, const char *what);

isocast_status tool_load_volume(const options *o, isocast_volume **out);

/* The --iso list as the library's isosurfaces (unset colours: the renderer's
 * surface colour); returns the count, 0 when the options give none. */
int tool_scene_isosurfaces(const options *o, isocast_renderer *r, isocast_isosurface out[TOOL_MAX_ISOS]);
/* The --light/--point-light list, then the headlight unless it is off;
 * returns the count, 0 when the options leave the default headlight. */
int tool_scene_lights(const options *o, isocast_light out[TOOL_MAX_LIGHTS]);

/* Image, threads, method, scene and camera from the options, plus the given
 * channel mask.  Returns 0, or 1 after printing which option failed. */
int tool_setup_renderer(const options *o, isocast_renderer *r, int32_t channels);

#endif
