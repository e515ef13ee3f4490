/* phantom.c - ISOCAST_GEN_HEAD_PHANTOM: a procedural CT-like head.
 *
 * Layout (z up, the face looks toward -y): air 0; soft tissue about 1000 in
 * an ellipsoidal head with a nose, ears and a neck, lightly noisy; a skull
 * about 2000 between two ellipsoids, with eye sockets, a foramen at its base
 * and a jaw; vertebrae down the neck; a softer folded brain (about 1150)
 * inside the skull, with CSF (about 800) around it.  Every structure is a
 * signed distance in normalised coordinates ([-1,1] per axis); a distance
 * becomes a membership through a smooth ramp about 3 voxels wide, so the
 * trilinear isosurfaces are smooth, and the materials are blended in order:
 * air, soft tissue, CSF in the skull cavity, brain, bone.  Noise is seeded
 * value noise.  Isovalues: skin 500, bone 1500.                             */
#include "isocast_internal.h"

/* ---- noise ------------------------------------------------------------------ */
static uint32_t hash4(int32_t x, int32_t y, int32_t z, uint32_t s)
{
    uint32_t h = (uint32_t)x * 0x8DA6B343u ^ (uint32_t)y * 0xD8163841u ^ (uint32_t)z * 0xCB1AB31Fu ^ s * 0x9E3779B9u;
    h ^= h >> 16; h *= 0x7FEB352Du; h ^= h >> 15; h *= 0x846CA68Bu; h ^= h >> 16;
    return h;
}

static double fade(double t) { return t * t * (3.0 - 2.0 * t); }

/* Smooth value noise in [-1, 1] with unit lattice spacing. */
static double vnoise(double x, double y, double z, uint32_t s)
{
    double fx = floor(x), fy = floor(y), fz = floor(z), u = fade(x - fx), v = fade(y - fy), w = fade(z - fz);
    int32_t ix = (int32_t)fx, iy = (int32_t)fy, iz = (int32_t)fz;
    double c[8];
    int i;
    for (i = 0; i < 8; i++)
        c[i] = (double)(hash4(ix + (i & 1), iy + ((i >> 1) & 1), iz + (i >> 2), s) >> 8) * (2.0 / 16777216.0) - 1.0;
    c[0] += u * (c[1] - c[0]); c[2] += u * (c[3] - c[2]); c[4] += u * (c[5] - c[4]); c[6] += u * (c[7] - c[6]);
    c[0] += v * (c[2] - c[0]); c[4] += v * (c[6] - c[4]);
    return c[0] + w * (c[4] - c[0]);
}

static double fbm(const double p[3], double freq, uint32_t s)
{
    return 0.65 * vnoise(p[0] * freq, p[1] * freq, p[2] * freq, s) +
           0.35 * vnoise(p[0] * 2.1 * freq + 17.0, p[1] * 2.1 * freq, p[2] * 2.1 * freq, s + 1u);
}

/* ---- distances ---------------------------------------------------------------- */
/* Ellipsoid centre c, radii r: Quilez's approximation, exact on the surface. */
static double d_ellipsoid(const double p[3], double cx, double cy, double cz, double rx, double ry, double rz)
{
    double q[3] = {(p[0] - cx) / rx, (p[1] - cy) / ry, (p[2] - cz) / rz};
    double k0 = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    double k1 = sqrt(q[0] * q[0] / (rx * rx) + q[1] * q[1] / (ry * ry) + q[2] * q[2] / (rz * rz));
    if (!(k1 > 0.0)) return -fmin(rx, fmin(ry, rz));
    return k0 * (k0 - 1.0) / k1;
}

/* Vertical capped cylinder: axis (cx, cy), radius rad, z in [z0, z1]. */
static double d_cylinder(const double p[3], double cx, double cy, double rad, double z0, double z1)
{
    double dr = hypot(p[0] - cx, p[1] - cy) - rad, dz = fabs(p[2] - 0.5 * (z0 + z1)) - 0.5 * (z1 - z0);
    double ox = fmax(dr, 0.0), oz = fmax(dz, 0.0);
    return fmin(fmax(dr, dz), 0.0) + sqrt(ox * ox + oz * oz);
}

static double d_sphere(const double p[3], double cx, double cy, double cz, double rad)
{
    double x = p[0] - cx, y = p[1] - cy, z = p[2] - cz;
    return sqrt(x * x + y * y + z * z) - rad;
}

/* Polynomial smooth minimum (blend radius k). */
static double smin(double a, double b, double k)
{
    double h = 0.5 + 0.5 * (b - a) / k;
    h = h < 0.0 ? 0.0 : (h > 1.0 ? 1.0 : h);
    return b + (a - b) * h - k * h * (1.0 - h);
}

/* Membership of the solid d <= 0 through a ramp of width w. */
static double inside(double d, double w)
{
    double t = 0.5 - d / w;
    if (t <= 0.0) return 0.0;
    if (t >= 1.0) return 1.0;
    return fade(t);
}

static double lerp(double a, double b, double t) { return a + (b - a) * t; }

/* ---- the head ------------------------------------------------------------------ */
static double d_skin(const double p[3])
{
    double d = d_ellipsoid(p, 0.0, 0.0, 0.15, 0.60, 0.72, 0.78);
    d = smin(d, d_cylinder(p, 0.0, 0.08, 0.30, -0.92, -0.10), 0.12);             /* neck */
    d = smin(d, d_ellipsoid(p, 0.0, -0.70, 0.05, 0.075, 0.12, 0.16), 0.05);     /* nose */
    d = smin(d, d_ellipsoid(p, 0.595, 0.04, 0.10, 0.05, 0.11, 0.17), 0.03);     /* ears */
    d = smin(d, d_ellipsoid(p, -0.595, 0.04, 0.10, 0.05, 0.11, 0.17), 0.03);
    return d;
}

/* The inner surface of the skull: the cavity holding CSF and brain. */
static double d_cavity(const double p[3]) { return d_ellipsoid(p, 0.0, 0.03, 0.22, 0.48, 0.59, 0.62); }

static double d_bone(const double p[3])
{
    double shell = fmax(d_ellipsoid(p, 0.0, 0.02, 0.20, 0.54, 0.655, 0.69), -d_cavity(p)), d, ring, jaw;
    /* eye sockets, the nasal opening and the foramen magnum */
    shell = fmax(shell, -d_sphere(p, 0.21, -0.60, 0.12, 0.135));
    shell = fmax(shell, -d_sphere(p, -0.21, -0.60, 0.12, 0.135));
    shell = fmax(shell, -d_ellipsoid(p, 0.0, -0.64, -0.06, 0.06, 0.12, 0.10));
    shell = fmax(shell, -d_cylinder(p, 0.0, 0.12, 0.10, -1.0, -0.30));
    /* the cranium ends above the face and the neck: a tilted cut, low at the back */
    shell = fmax(shell, -0.30 - 0.25 * p[1] - p[2]);
    /* the jaw: the front half of an elliptic ring, rising toward the ears */
    ring = (hypot(p[0] / 0.38, (p[1] + 0.02) / 0.46) - 1.0) * 0.42;
    jaw = fmax(hypot(ring, p[2] + 0.40 - 0.55 * fmax(0.0, p[1] + 0.30)) - 0.04, p[1] - 0.10);
    d = fmin(shell, jaw);
    /* vertebrae down the neck */
    {
        int k;
        for (k = 0; k < 4; k++) {
            double zc = -0.55 - 0.10 * k;
            d = fmin(d, d_cylinder(p, 0.0, 0.12, 0.085, zc - 0.034, zc + 0.034));
            d = fmin(d, d_cylinder(p, 0.0, 0.23, 0.025, zc - 0.02, zc + 0.02));   /* spinous process */
        }
    }
    return d;
}

static double d_brain(const double p[3], uint32_t s)
{
    double d = d_ellipsoid(p, 0.0, 0.05, 0.25, 0.445, 0.55, 0.575);
    d += 0.018 * fbm(p, 9.0, s + 7u);                             /* folds */
    return fmax(d, 0.012 - fabs(p[0]) - fmax(0.0, -(p[2] - 0.05)) * 0.5);  /* midline fissure, upper part */
}

double isocast__phantom_sample(const double p[3], double w, uint32_t s)
{
    double ds = d_skin(p), v, m;
    if (ds > w) return 0.0;                                      /* air, and nothing inside */
    v = lerp(0.0, 1000.0 + 60.0 * fbm(p, 7.0, s), inside(ds, w));
    if ((m = inside(d_cavity(p), w)) > 0.0) {
        v = lerp(v, 800.0 + 20.0 * vnoise(p[0] * 11.0, p[1] * 11.0, p[2] * 11.0, s + 3u), m);
        if ((m = inside(d_brain(p, s), w)) > 0.0) v = lerp(v, 1150.0 + 90.0 * fbm(p, 13.0, s + 5u), m);
    }
    if ((m = inside(d_bone(p), w)) > 0.0) v = lerp(v, 2000.0 + 120.0 * fbm(p, 10.0, s + 9u), m);
    return v;
}
