/* viewer_camera.h - the viewer's orbit camera: a target, a distance and
 * two angles about the world z axis (the --view convention), a zoom that
 * narrows the field of view (or the orthographic height), and pan. */
#ifndef ISOCAST_VIEWER_CAMERA_H
#define ISOCAST_VIEWER_CAMERA_H

#include <isocast/isocast.h>

typedef struct viewer_camera {
    double target[3];
    double dist;              /* eye to target */
    double phi, theta;        /* zenith from +z, azimuth from +x, degrees */
    double fov0, ortho0;      /* field of view / ortho height at zoom 1 */
    double zoom;
    int ortho;
    double home[6];           /* target, dist, phi, theta: for reset */
} viewer_camera;

/* Takes the renderer's current camera (after the options were applied). */
int  viewer_camera_init(viewer_camera *c, isocast_renderer *r);
void viewer_camera_reset(viewer_camera *c);
/* Mouse motion in pixels: orbit, or pan the target in the view plane of a
 * window view_h pixels tall. */
void viewer_camera_orbit(viewer_camera *c, double dx, double dy);
void viewer_camera_pan(viewer_camera *c, double dx, double dy, int view_h);
/* Wheel steps: positive zooms in. */
void viewer_camera_zoom(viewer_camera *c, double steps);
/* The unit frame: forward (eye to target), right and up on screen. */
void viewer_camera_frame(const viewer_camera *c, double forward[3], double right[3], double up[3]);
void viewer_camera_eye(const viewer_camera *c, double eye[3]);
/* Stages the camera on the renderer. */
isocast_status viewer_camera_apply(const viewer_camera *c, isocast_renderer *r);

#endif
