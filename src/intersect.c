/* intersect.c - the first crossing of a ray with the trilinear isosurface in one cell.
 *
 * Along the segment a -> e the interpolant is a cubic g(s) on s in [0,1].
 * We never divide by its leading coefficients (they are often exactly zero:
 * axis-parallel rays, fields separable along an axis such as Marschner-Lobb).
 * Instead the roots of g' split [0,1] into monotone pieces (Marmitt et al.
 * 2004), the first piece whose ends differ in class brackets the hit, and
 * regula falsi refines it.  The end values come from the face-consistent
 * lerp form, so two cells agree bit for bit on their shared face.           */
#include "isocast_internal.h"

/* Coefficients of g(s) = k[0] + k[1] s + k[2] s^2 + k[3] s^3. */
static void cubic_along(const double g[8], const double a[3], const double b[3], double k[4])
{
    double p[4], q[4], r[3], d[3];
    int i;
    /* Along x: e_jk(s) = p_jk + q_jk s for the four x-edges (j,k). */
    for (i = 0; i < 4; i++) {
        p[i] = (1.0 - a[0]) * g[2 * i] + a[0] * g[2 * i + 1];
        q[i] = b[0] * (g[2 * i + 1] - g[2 * i]);
    }
    /* Along y: P_k(s) = (A + B s) + (a_y + b_y s)(C + D s), k = 0 (p[0],p[1]) and 1 (p[2],p[3]). */
    {
        double A0 = p[0], B0 = q[0], C0 = p[1] - p[0], D0 = q[1] - q[0];
        double A1 = p[2], B1 = q[2], C1 = p[3] - p[2], D1 = q[3] - q[2];
        r[0] = A0 + a[1] * C0;
        r[1] = B0 + a[1] * D0 + b[1] * C0;
        r[2] = b[1] * D0;
        d[0] = (A1 + a[1] * C1) - r[0];
        d[1] = (B1 + a[1] * D1 + b[1] * C1) - r[1];
        d[2] = b[1] * D1 - r[2];
    }
    /* Along z: G(s) = P_0(s) + (a_z + b_z s)(P_1(s) - P_0(s)). */
    k[0] = r[0] + a[2] * d[0];
    k[1] = r[1] + a[2] * d[1] + b[2] * d[0];
    k[2] = r[2] + a[2] * d[2] + b[2] * d[1];
    k[3] = b[2] * d[2];
}

static double horner(const double k[4], double s) { return ((k[3] * s + k[2]) * s + k[1]) * s + k[0]; }

/* Roots of g'(s) = k1 + 2 k2 s + 3 k3 s^2 strictly inside (0,1), sorted; returns the count.
 * The stable quadratic form needs no division by k3: a tiny k3 only produces a
 * far-away root, which is dropped, and an extra split point never hurts. */
static int extrema(const double k[4], double out[2])
{
    double A = 3.0 * k[3], B = 2.0 * k[2], C = k[1];
    double disc = B * B - 4.0 * A * C, q, r1, r2;
    int n = 0;
    if (disc < 0.0) return 0;
    q = -0.5 * (B + (B >= 0.0 ? sqrt(disc) : -sqrt(disc)));
    if (q == 0.0) return 0;             /* B == 0 and A*C == 0: g' constant or g' = A s^2 */
    r1 = C / q;
    r2 = A != 0.0 ? q / A : INFINITY;
    if (r1 > 0.0 && r1 < 1.0) out[n++] = r1;
    if (r2 > 0.0 && r2 < 1.0 && r2 == r2) out[n++] = r2;
    if (n == 2 && out[0] > out[1]) { double t = out[0]; out[0] = out[1]; out[1] = t; }
    return n;
}

static int differs(double g, int ref_inside) { return (g >= 0.0) != (ref_inside != 0); }

/* Illinois regula falsi on [sa, sb] (g(sa) in the reference class, g(sb) not):
 * `steps` steps, or until the bracket is a few ulps wide when steps <= 0.
 * Halving the weight of a stale end keeps regula falsi from stalling; the
 * final estimate uses the true end values. */
static double refine(const double k[4], double sa, double ga, double sb, double gb, int ref_inside,
                     int steps)
{
    double wa = ga, wb = gb, s;
    int side = 0, i, limit = steps > 0 ? steps : 200;
    for (i = 0; i < limit; i++) {
        double gs;
        if (steps <= 0 && !(sb - sa > 4.0 * 2.2204460492503131e-16 * (sb > 1.0 ? sb : 1.0))) break;
        s = wa != wb ? sa - wa * (sb - sa) / (wb - wa) : 0.5 * (sa + sb);
        if (!(s > sa && s < sb)) s = 0.5 * (sa + sb);
        gs = horner(k, s);
        if (gs == 0.0) return s;
        if (differs(gs, ref_inside)) {
            sb = s; gb = wb = gs;
            if (side == 1) wa *= 0.5;
            side = 1;
        } else {
            sa = s; ga = wa = gs;
            if (side == -1) wb *= 0.5;
            side = -1;
        }
    }
    if (ga == 0.0) return sa;                  /* the class changes right after sa */
    if (steps <= 0) return sb;                 /* the first point of the other class */
    s = ga != gb ? sa - ga * (sb - sa) / (gb - ga) : 0.5 * (sa + sb);
    return (s >= sa && s <= sb) ? s : sb;
}

int isocast__intersect_cell(const double g[8], const double a[3], const double e[3],
                            int ref_inside, int steps, isocast__cell_hit *hit)
{
    double b[3], k[4], ex[2], s0, g0, s1, g1, gexit;
    int n, i;
    g0 = isocast__trilerp(g, a[0], a[1], a[2]);
    if (differs(g0, ref_inside)) { hit->s = 0.0; hit->touch = 0; return 1; }  /* entered in the other class */
    gexit = isocast__trilerp(g, e[0], e[1], e[2]);
    for (i = 0; i < 3; i++) b[i] = e[i] - a[i];
    cubic_along(g, a, b, k);
    n = extrema(k, ex);
    s0 = 0.0;
    for (i = 0; i <= n; i++) {
        s1 = i < n ? ex[i] : 1.0;
        g1 = i < n ? horner(k, s1) : gexit;
        if (differs(g1, ref_inside)) {
            hit->s = refine(k, s0, g0, s1, g1, ref_inside, steps);
            hit->touch = i < n && g1 == 0.0;
            return 1;
        }
        s0 = s1;
        g0 = g1;
    }
    return 0;
}

void isocast__trilinear_gradient(const double c[8], double u, double v, double w, double grad[3])
{
    double y0, y1, z0, z1;
    /* d/du: differences along x, lerped in y then z. */
    y0 = (1.0 - v) * (c[1] - c[0]) + v * (c[3] - c[2]);
    y1 = (1.0 - v) * (c[5] - c[4]) + v * (c[7] - c[6]);
    grad[0] = (1.0 - w) * y0 + w * y1;
    z0 = (1.0 - u) * (c[2] - c[0]) + u * (c[3] - c[1]);
    z1 = (1.0 - u) * (c[6] - c[4]) + u * (c[7] - c[5]);
    grad[1] = (1.0 - w) * z0 + w * z1;
    y0 = (1.0 - u) * c[0] + u * c[1];
    y1 = (1.0 - u) * c[2] + u * c[3];
    z0 = (1.0 - u) * c[4] + u * c[5];
    z1 = (1.0 - u) * c[6] + u * c[7];
    grad[2] = ((1.0 - v) * z0 + v * z1) - ((1.0 - v) * y0 + v * y1);
}
