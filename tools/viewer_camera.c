/* viewer_camera.c - orbit, pan and zoom, turned into the renderer's
 * CAMERA_* parameters.  The eye sits at target + dist * (sin phi cos theta,
 * sin phi sin theta, cos phi), up is +z (phi is kept off the poles). */
#include "viewer_camera.h"

#include <math.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)
#define ORBIT_DEG_PER_PIXEL 0.4
#define ZOOM_PER_STEP 1.1

static void normalize(double v[3])
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (len > 0.0) { v[0] /= len; v[1] /= len; v[2] /= len; }
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double clamp_phi(double phi) { return phi < 1.0 ? 1.0 : phi > 179.0 ? 179.0 : phi; }

int viewer_camera_init(viewer_camera *c, isocast_renderer *r)
{
    isocast_vec3f eye, target;
    float fov, ortho_h;
    int32_t projection;
    double d[3];
    if (isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_EYE, &eye) != ISOCAST_OK ||
        isocast_renderer_get_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, &target) != ISOCAST_OK ||
        isocast_renderer_get_float(r, ISOCAST_PARAM_CAMERA_FOVY, &fov) != ISOCAST_OK ||
        isocast_renderer_get_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, &ortho_h) != ISOCAST_OK ||
        isocast_renderer_get_int(r, ISOCAST_PARAM_CAMERA_PROJECTION, &projection) != ISOCAST_OK)
        return 1;
    memset(c, 0, sizeof *c);
    c->target[0] = target.x; c->target[1] = target.y; c->target[2] = target.z;
    d[0] = eye.x - target.x; d[1] = eye.y - target.y; d[2] = eye.z - target.z;
    c->dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(c->dist > 0.0)) c->dist = 1.0;
    c->phi = clamp_phi(acos(d[2] / c->dist) / DEG);
    c->theta = atan2(d[1], d[0]) / DEG;
    c->fov0 = fov;
    c->ortho0 = ortho_h;
    c->ortho = projection == ISOCAST_PROJECTION_ORTHOGRAPHIC;
    c->zoom = 1.0;
    memcpy(c->home, c->target, sizeof c->target);
    c->home[3] = c->dist; c->home[4] = c->phi; c->home[5] = c->theta;
    return 0;
}

void viewer_camera_reset(viewer_camera *c)
{
    memcpy(c->target, c->home, sizeof c->target);
    c->dist = c->home[3]; c->phi = c->home[4]; c->theta = c->home[5];
    c->zoom = 1.0;
}

/* Dragging right turns the scene right: the eye moves the other way. */
void viewer_camera_orbit(viewer_camera *c, double dx, double dy)
{
    c->theta = fmod(c->theta - ORBIT_DEG_PER_PIXEL * dx, 360.0);
    c->phi = clamp_phi(c->phi - ORBIT_DEG_PER_PIXEL * dy);
}

void viewer_camera_eye(const viewer_camera *c, double eye[3])
{
    double ph = c->phi * DEG, th = c->theta * DEG;
    eye[0] = c->target[0] + c->dist * sin(ph) * cos(th);
    eye[1] = c->target[1] + c->dist * sin(ph) * sin(th);
    eye[2] = c->target[2] + c->dist * cos(ph);
}

void viewer_camera_frame(const viewer_camera *c, double forward[3], double right[3], double up[3])
{
    static const double z[3] = {0.0, 0.0, 1.0};
    double eye[3];
    int a;
    viewer_camera_eye(c, eye);
    for (a = 0; a < 3; a++) forward[a] = c->target[a] - eye[a];
    normalize(forward);
    cross(forward, z, right);
    normalize(right);
    cross(right, forward, up);
}

static double view_height(const viewer_camera *c)
{
    if (c->ortho) return c->ortho0 / c->zoom;
    return 2.0 * c->dist * tan(0.5 * c->fov0 * DEG) / c->zoom;
}

/* The point under the mouse follows it. */
void viewer_camera_pan(viewer_camera *c, double dx, double dy, int view_h)
{
    double f[3], r[3], u[3], s = view_height(c) / (view_h > 0 ? view_h : 1);
    int a;
    viewer_camera_frame(c, f, r, u);
    for (a = 0; a < 3; a++) c->target[a] += s * (-dx * r[a] + dy * u[a]);
}

void viewer_camera_zoom(viewer_camera *c, double steps)
{
    c->zoom *= pow(ZOOM_PER_STEP, steps);
    if (c->zoom < 0.05) c->zoom = 0.05;
    if (c->zoom > 200.0) c->zoom = 200.0;
}

isocast_status viewer_camera_apply(const viewer_camera *c, isocast_renderer *r)
{
    double f[3], rt[3], u[3], eye[3];
    isocast_vec3f e, t, up;
    isocast_status st;
    viewer_camera_eye(c, eye);
    viewer_camera_frame(c, f, rt, u);
    e.x = (float)eye[0]; e.y = (float)eye[1]; e.z = (float)eye[2];
    t.x = (float)c->target[0]; t.y = (float)c->target[1]; t.z = (float)c->target[2];
    up.x = (float)u[0]; up.y = (float)u[1]; up.z = (float)u[2];
    if ((st = isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, e)) != ISOCAST_OK ||
        (st = isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, t)) != ISOCAST_OK ||
        (st = isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up)) != ISOCAST_OK)
        return st;
    if (c->ortho) return isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)view_height(c));
    return isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY,
                                      (float)(2.0 * atan(tan(0.5 * c->fov0 * DEG) / c->zoom) / DEG));
}
