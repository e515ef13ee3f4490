/* camera.c - perspective and orthographic cameras, the orbit views, and primary rays. */
#include "isocast_internal.h"

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (!(n > 0.0) || !isfinite(n)) return 0;
    v[0] /= n; v[1] /= n; v[2] /= n;
    return 1;
}

isocast_status isocast__camera_setup(isocast__camera *cam, int projection, const double eye[3],
                                     const double target[3], const double up[3], double fovy_deg,
                                     double ortho_height, uint32_t width, uint32_t height)
{
    double f[3], u[3], r[3], aspect;
    int a;
    for (a = 0; a < 3; a++) {
        if (!isfinite(eye[a]) || !isfinite(target[a]) || !isfinite(up[a]))
            return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "camera vectors must be finite");
        f[a] = target[a] - eye[a];
        u[a] = up[a];
    }
    if (!normalize3(f))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "camera eye and target coincide");
    cross3(f, u, r);
    if (!normalize3(r))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "camera up is parallel to the view direction");
    cross3(r, f, u);
    aspect = (double)width / (double)height;
    cam->projection = projection;
    for (a = 0; a < 3; a++) {
        cam->eye[a] = eye[a];
        cam->fwd[a] = f[a];
        cam->right[a] = r[a];
        cam->up[a] = u[a];
    }
    if (projection == ISOCAST_PROJECTION_ORTHOGRAPHIC) {
        cam->half_h = 0.5 * ortho_height;
    } else {
        cam->half_h = tan(0.5 * fovy_deg * 3.14159265358979323846 / 180.0);
    }
    cam->half_w = cam->half_h * aspect;
    cam->width = width;
    cam->height = height;
    /* a field of view or ortho height so small that the image plane's
     * extent underflows (5e-324) would divide by zero in the projection */
    if (!(cam->half_h >= 1e-200 && cam->half_w >= 1e-200))
        return isocast__fail(ISOCAST_ERR_INVALID_ARGUMENT, "the camera's field of view or ortho height is too small");
    return ISOCAST_OK;
}

void isocast__orbit(const isocast_volume *v, double phi_deg, double theta_deg, double zoom, double eye[3],
                    double target[3], double up[3], double *fovy_deg)
{
    const double deg = 3.14159265358979323846 / 180.0;
    double c[3], r2 = 0.0, dist, ph = phi_deg * deg, th = theta_deg * deg;
    int a;
    for (a = 0; a < 3; a++) {
        double ext = (double)(v->dims[a] > 1 ? v->dims[a] - 1 : 1) * v->spacing[a];
        c[a] = v->origin[a] + 0.5 * (double)(v->dims[a] - 1) * v->spacing[a];
        r2 += 0.25 * ext * ext;
    }
    /* Far: the bounding sphere fits the 30 degree field of view. */
    dist = sqrt(r2) / sin(0.5 * 30.0 * deg);
    eye[0] = c[0] + dist * sin(ph) * cos(th);
    eye[1] = c[1] + dist * sin(ph) * sin(th);
    eye[2] = c[2] + dist * cos(ph);
    for (a = 0; a < 3; a++) target[a] = c[a];
    up[0] = 0.0; up[1] = 0.0; up[2] = 1.0;
    if (fabs(sin(ph)) < 1e-6) { up[1] = 1.0; up[2] = 0.0; }
    *fovy_deg = zoom == 1.0 ? 30.0 : 2.0 * atan(tan(0.5 * 30.0 * deg) / zoom) / deg;
}

void isocast__camera_ray(const isocast__camera *cam, double px, double py, double org[3], double dir[3])
{
    double sx = (2.0 * (px + 0.5) / (double)cam->width - 1.0) * cam->half_w;
    double sy = (1.0 - 2.0 * (py + 0.5) / (double)cam->height) * cam->half_h;
    int a;
    if (cam->projection == ISOCAST_PROJECTION_ORTHOGRAPHIC) {
        for (a = 0; a < 3; a++) {
            org[a] = cam->eye[a] + sx * cam->right[a] + sy * cam->up[a];
            dir[a] = cam->fwd[a];
        }
        return;
    }
    for (a = 0; a < 3; a++) {
        org[a] = cam->eye[a];
        dir[a] = cam->fwd[a] + sx * cam->right[a] + sy * cam->up[a];
    }
    normalize3(dir);
}
