/* intersect_impl.h - the cell solver, written once for REAL = double and float.
 * Included by intersect.c with REAL and FN(name) defined; not a public header. */

static REAL FN(trilerp)(const REAL c[8], REAL u, REAL v, REAL w)
{
    REAL x00 = ((REAL)1 - u) * c[0] + u * c[1];
    REAL x10 = ((REAL)1 - u) * c[2] + u * c[3];
    REAL x01 = ((REAL)1 - u) * c[4] + u * c[5];
    REAL x11 = ((REAL)1 - u) * c[6] + u * c[7];
    REAL y0 = ((REAL)1 - v) * x00 + v * x10;
    REAL y1 = ((REAL)1 - v) * x01 + v * x11;
    return ((REAL)1 - w) * y0 + w * y1;
}

/* Coefficients of g(s) = k[0] + k[1] s + k[2] s^2 + k[3] s^3 along a + s b. */
static void FN(cubic_along)(const REAL g[8], const REAL a[3], const REAL b[3], REAL k[4])
{
    REAL p[4], q[4], r[3], d[3];
    int i;
    /* Along x: e_jk(s) = p_jk + q_jk s for the four x-edges (j,k). */
    for (i = 0; i < 4; i++) {
        p[i] = ((REAL)1 - a[0]) * g[2 * i] + a[0] * g[2 * i + 1];
        q[i] = b[0] * (g[2 * i + 1] - g[2 * i]);
    }
    /* Along y: P_k(s) = (A + B s) + (a_y + b_y s)(C + D s). */
    {
        REAL A0 = p[0], B0 = q[0], C0 = p[1] - p[0], D0 = q[1] - q[0];
        REAL A1 = p[2], B1 = q[2], C1 = p[3] - p[2], D1 = q[3] - q[2];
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

static REAL FN(horner)(const REAL k[4], REAL s) { return ((k[3] * s + k[2]) * s + k[1]) * s + k[0]; }

/* Roots of g'(s) = k1 + 2 k2 s + 3 k3 s^2 strictly inside (0,1), sorted.  The
 * stable quadratic form needs no division by k3: a tiny k3 only produces a
 * far-away root, which is dropped, and an extra split point never hurts. */
static int FN(extrema)(const REAL k[4], REAL out[2])
{
    REAL A = (REAL)3 * k[3], B = (REAL)2 * k[2], C = k[1];
    REAL disc = B * B - (REAL)4 * A * C, q, r1, r2, sq;
    int n = 0;
    if (disc < (REAL)0) return 0;
    sq = (REAL)sqrt((double)disc);
    q = (REAL)-0.5 * (B + (B >= (REAL)0 ? sq : -sq));
    if (q == (REAL)0) return 0;             /* B == 0 and A*C == 0 */
    r1 = C / q;
    r2 = A != (REAL)0 ? q / A : (REAL)2;
    if (r1 > (REAL)0 && r1 < (REAL)1) out[n++] = r1;
    if (r2 > (REAL)0 && r2 < (REAL)1) out[n++] = r2;
    if (n == 2 && out[0] > out[1]) { REAL t = out[0]; out[0] = out[1]; out[1] = t; }
    return n;
}

static int FN(differs)(REAL g, int ref_inside) { return (g >= (REAL)0) != (ref_inside != 0); }

/* Regula falsi on [sa, sb] (g(sa) in the reference class, g(sb) not).
 * illinois: halve a stale end's weight (Marmitt refinement and the exact
 * level); otherwise plain regula falsi (Neubauer).  steps <= 0 iterates until
 * the bracket is a few ulps wide and returns its far end (the first point of
 * the other class); otherwise the final secant estimate from the true ends. */
static REAL FN(refine)(const REAL k[4], REAL sa, REAL ga, REAL sb, REAL gb, int ref_inside, int steps,
                       int illinois, uint32_t *evals, double *bracket)
{
    const REAL eps = (REAL)(sizeof(REAL) == 4 ? 1.1920929e-07 : 2.2204460492503131e-16);
    REAL wa = ga, wb = gb, s;
    int side = 0, i, limit = steps > 0 ? steps : (sizeof(REAL) == 4 ? 100 : 200);
    for (i = 0; i < limit; i++) {
        REAL gs;
        if (steps <= 0 && !(sb - sa > (REAL)4 * eps * (sb > (REAL)1 ? sb : (REAL)1))) break;
        s = wa != wb ? sa - wa * (sb - sa) / (wb - wa) : (REAL)0.5 * (sa + sb);
        if (!(s > sa && s < sb)) s = (REAL)0.5 * (sa + sb);
        gs = FN(horner)(k, s);
        (*evals)++;
        if (gs == (REAL)0) { *bracket = 0.0; return s; }
        if (FN(differs)(gs, ref_inside)) {
            sb = s; gb = wb = gs;
            if (illinois && side == 1) wa *= (REAL)0.5;
            side = 1;
        } else {
            sa = s; ga = wa = gs;
            if (illinois && side == -1) wb *= (REAL)0.5;
            side = -1;
        }
    }
    *bracket = (double)(sb - sa) + 4.0 * (double)eps;
    if (ga == (REAL)0) return sa;
    if (steps <= 0) return sb;
    s = ga != gb ? sa - ga * (sb - sa) / (gb - ga) : (REAL)0.5 * (sa + sb);
    return (s >= sa && s <= sb) ? s : sb;
}

static int FN(solve)(const REAL g[8], const REAL a[3], const REAL e[3], int ref_inside,
                     const isocast__solver *sv, isocast__cell_hit *hit)
{
    REAL b[3], k[4], ex[2], s0, g0, s1, g1, gexit;
    int n, i;
    hit->evals = 1;
    hit->bracket = 1.0;
    g0 = FN(trilerp)(g, a[0], a[1], a[2]);
    if (FN(differs)(g0, ref_inside)) { hit->s = 0.0; hit->touch = 0; hit->bracket = 0.0; return 1; }  /* entered in the other class */
    gexit = FN(trilerp)(g, e[0], e[1], e[2]);
    hit->evals++;
    if (sv->method == ISOCAST_INTERSECT_LINEAR) {
        /* one secant between the entry and exit values: no cubic at all */
        if (!FN(differs)(gexit, ref_inside)) return 0;
        hit->s = (double)(g0 / (g0 - gexit));
        if (!(hit->s >= 0.0 && hit->s <= 1.0)) hit->s = 1.0;
        hit->touch = 0;
        return 1;
    }
    for (i = 0; i < 3; i++) b[i] = e[i] - a[i];
    FN(cubic_along)(g, a, b, k);
    if (sv->method == ISOCAST_INTERSECT_NEUBAUER) {
        /* a sign change between the ends is required: two roots in one cell are missed */
        if (!FN(differs)(gexit, ref_inside)) return 0;
        hit->s = (double)FN(refine)(k, (REAL)0, g0, (REAL)1, gexit, ref_inside, sv->steps > 0 ? sv->steps : 1,
                                    0, &hit->evals, &hit->bracket);
        hit->touch = 0;
        return 1;
    }
    n = FN(extrema)(k, ex);
    s0 = (REAL)0;
    for (i = 0; i <= n; i++) {
        s1 = i < n ? ex[i] : (REAL)1;
        if (i < n) { g1 = FN(horner)(k, s1); hit->evals++; }
        else g1 = gexit;
        if (FN(differs)(g1, ref_inside)) {
            hit->s = (double)FN(refine)(k, s0, g0, s1, g1, ref_inside, sv->steps, 1, &hit->evals, &hit->bracket);
            hit->touch = i < n && g1 == (REAL)0;
            return 1;
        }
        s0 = s1;
        g0 = g1;
    }
    return 0;
}
