/* turbulence_impl.h - one TURBULENCE row, 4 samples at a time.  Included by
 * turbulence.c once per instruction set, with TURB_FN(name) (the suffixed
 * name), TURB_TARGET (the function attribute), TURB_FLOOR(v) and
 * TURB_MASK(m) (the lanes of a mask as 4 bits) defined.
 *
 * Lane l of a group holds sample x + l and does the scalar definition's
 * double operations on it, in the same order; the per-sample early exits
 * become a mask of the lanes still undecided, and a group stops when none
 * is.  Lanes past the end of the row are computed and dropped.            */

#define TURB_INL static inline TURB_TARGET __attribute__((always_inline))

/* m ? a : b, lane by lane. */
TURB_INL turb_vd TURB_FN(sel)(turb_vm m, turb_vd a, turb_vd b)
{
    return (turb_vd)(((turb_vm)a & m) | ((turb_vm)b & ~m));
}

TURB_INL turb_vd TURB_FN(fade)(turb_vd t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
TURB_INL turb_vd TURB_FN(lerp)(turb_vd a, turb_vd b, turb_vd t) { return a + t * (b - a); }
TURB_INL turb_vd TURB_FN(bias)(turb_vd t) { return TURB_BIAS * t + (1.0 - TURB_BIAS) * t * t * t; }

/* Axis a of a lattice point from its coordinate v. */
TURB_INL void TURB_FN(axis)(turb_lat *L, int a, turb_vd v)
{
    turb_vd fl = TURB_FLOOR(v), t = v - fl, t1 = t - 1.0;
    L->f[a] = fl;
    L->term[TURB_TERM(a, 0, 0)] = t;
    L->term[TURB_TERM(a, 0, 1)] = -t;
    L->term[TURB_TERM(a, 1, 0)] = t1;
    L->term[TURB_TERM(a, 1, 1)] = -t1;
    L->u[a] = TURB_FN(fade)(t);
}

/* The noise terms of a cell's corners (integer-valued doubles) at each
 * shift: corner c = i + 2j + 4k hashes hash32(((ix + i) HX) ^ (((iy + j) HY)
 * ^ seed) ^ ((iz + k) HZ)) (wrapping 32-bit products), and 4 bits of that
 * pick its gradient. */
TURB_INL void TURB_FN(cell_terms)(const isocast__turb *T, const double cell[3], uint32_t seed, int nshift,
                                  const unsigned *shifts, uint16_t off[TURB_MAX_SHIFTS][8][2])
{
    const turb_vu ci = {0, 1, 0, 1, 0, 1, 0, 1}, cj = {0, 0, 1, 1, 0, 0, 1, 1}, ck = {0, 0, 0, 0, 1, 1, 1, 1};
    uint32_t ix = (uint32_t)(int32_t)cell[0], iy = (uint32_t)(int32_t)cell[1], iz = (uint32_t)(int32_t)cell[2];
    turb_vu h = ((ix + ci) * HX) ^ (((iy + cj) * HY) ^ seed) ^ ((iz + ck) * HZ);
    int s, c;
    h ^= h >> 16; h *= 0x7feb352du;
    h ^= h >> 15; h *= 0x846ca68bu;
    h ^= h >> 16;
    for (s = 0; s < nshift; s++) {
        turb_vu k = (h >> shifts[s]) & 15u;
        for (c = 0; c < 8; c++) memcpy(off[s][c], T->pair[k[c]][c], sizeof off[s][c]);
    }
}

/* Puts the cell of lane l into slot k. */
TURB_INL void TURB_FN(cache_put)(const isocast__turb *T, turb_cache *C, int k, const turb_lat *L, int l,
                                 uint32_t seed, int nshift, const unsigned *shifts)
{
    turb_slot *S = &C->slot[k];
    S->cell[0] = L->f[0][l];
    S->cell[1] = L->f[1][l];
    S->cell[2] = L->f[2][l];
    TURB_FN(cell_terms)(T, S->cell, seed, nshift, shifts, S->off);
}

/* Lanes whose cell is cache slot k, as 4 bits. */
TURB_INL int TURB_FN(in_slot)(const turb_cache *C, int k, const turb_lat *L)
{
    const double *c = C->slot[k].cell;
    return TURB_MASK((L->f[0] == c[0]) & (L->f[1] == c[1]) & (L->f[2] == c[2]));
}

/* The term at byte offset o of L->term. */
#define TURB_AT(o) (*(const turb_vd *)(const void *)((const char *)L->term + (o)))

/* The clamped noise of lattice L, as the scalar definition: the corner
 * noises lerped along x, then y, then z.  Corner c's noise is the sum of the
 * terms at off[0][c], or at off[j][c] in the lanes of mask[j] (j = 1, 2;
 * nslot cells in all). */
TURB_INL turb_vd TURB_FN(eval)(uint16_t (*const off[TURB_SLOTS])[2], int nslot, const turb_vm mask[TURB_SLOTS],
                               const turb_lat *L)
{
    const turb_vd u = L->u[0], v = L->u[1], w = L->u[2];
    turb_vd n[8];
    int c, j;
    for (c = 0; c < 8; c++) {
        n[c] = TURB_AT(off[0][c][0]) + TURB_AT(off[0][c][1]);
        for (j = 1; j < nslot; j++)
            n[c] = TURB_FN(sel)(mask[j], TURB_AT(off[j][c][0]) + TURB_AT(off[j][c][1]), n[c]);
    }
    return TURB_CLAMP1(
        TURB_FN(lerp)(TURB_FN(lerp)(TURB_FN(lerp)(n[0], n[1], u), TURB_FN(lerp)(n[2], n[3], u), v),
                      TURB_FN(lerp)(TURB_FN(lerp)(n[4], n[5], u), TURB_FN(lerp)(n[6], n[7], u), v), w));
}
#undef TURB_AT

/* The noise of lattice L at nshift hash shifts for the lanes in `care`
 * (4 bits; the other lanes get some value).  The lanes are mostly in the
 * last cell met; at a cell boundary inside the group, in two or three
 * cached cells (new cells replace those that no lane is in); four cells in
 * one group are done lane by lane.                                         */
TURB_INL void TURB_FN(noise)(const isocast__turb *T, turb_cache *C, uint32_t seed, const turb_lat *L, int care,
                             int nshift, const unsigned *shifts, turb_vd out[])
{
    uint16_t (*off[TURB_SLOTS])[2];
    turb_vm mask[TURB_SLOTS];
    int in[TURB_SLOTS], order[TURB_SLOTS] = {0, 0, 0}, k = C->newest, covered, n = 0, j, s, l;
    in[k] = TURB_FN(in_slot)(C, k, L) & care;
    if (in[k] == care) {
        for (s = 0; s < nshift; s++) {
            off[0] = C->slot[k].off[s];
            out[s] = TURB_FN(eval)(off, 1, NULL, L);
        }
        return;
    }
    covered = in[k];
    for (j = 0; j < TURB_SLOTS; j++)
        if (j != k) { in[j] = TURB_FN(in_slot)(C, j, L) & care; covered |= in[j]; }
    while (covered != care) {
        /* the first lane left out brings its cell, into a slot no lane is in */
        int lane = __builtin_ctz((unsigned)(care & ~covered)), free = -1;
        for (j = 0; j < TURB_SLOTS && free < 0; j++)
            if (in[j] == 0) free = j;
        if (free < 0) break;
        TURB_FN(cache_put)(T, C, free, L, lane, seed, nshift, shifts);
        in[free] = TURB_FN(in_slot)(C, free, L) & care;
        covered |= in[free];
    }
    if (covered == care) {
        for (j = 0; j < TURB_SLOTS; j++)
            if (in[j]) order[n++] = j;
        C->newest = order[0];
        for (j = 0; j < n; j++) {
            mask[j] = turb_lane_mask[in[order[j]]];
            if (in[order[j]] >> 3 & 1) C->newest = order[j];     /* the last lane's cell */
        }
        for (s = 0; s < nshift; s++) {
            for (j = 0; j < n; j++) off[j] = C->slot[order[j]].off[s];
            /* constant counts, so that eval unrolls */
            out[s] = n == 1   ? TURB_FN(eval)(off, 1, mask, L)
                     : n == 2 ? TURB_FN(eval)(off, 2, mask, L) : TURB_FN(eval)(off, 3, mask, L);
        }
        return;
    }
    /* four cells in one group: each lane in its own cell */
    {
        uint16_t lane_off[4][TURB_MAX_SHIFTS][8][2];
        turb_vd r[4][TURB_MAX_SHIFTS];
        for (l = 0; l < 4; l++) {
            double cell[3] = {L->f[0][l], L->f[1][l], L->f[2][l]};
            TURB_FN(cell_terms)(T, cell, seed, nshift, shifts, lane_off[l]);
            for (s = 0; s < nshift; s++) {
                off[0] = lane_off[l][s];
                r[l][s] = TURB_FN(eval)(off, 1, NULL, L);
            }
        }
        for (s = 0; s < nshift; s++) out[s] = (turb_vd){r[0][s][0], r[1][s][1], r[2][s][2], r[3][s][3]};
    }
}

TURB_TARGET static void TURB_FN(turb_row)(const isocast__turb *T, uint32_t y, uint32_t z, double *out)
{
    const double scale = T->step, inv_w = T->inv_w, wf = T->warp_freq, zfac = T->zfac;
    const double amp = T->amp_total, S = TURB_SHARP;
    const uint32_t nx = T->n[0];
    double zn = T->n[2] > 1 ? (double)z / (double)(T->n[2] - 1) : 0.5;
    double py = (double)y * scale, pz = (double)z * scale;
    double t = (zn - 0.5) * inv_w;
    double t_slack = TURB_WARP * zfac * inv_w;       /* |displacement| <= TURB_WARP */
    turb_cache warp_cache, cache[ISOCAST__TURB_MAX_OCTAVES];
    turb_lat W, L;
    uint32_t x;
    int o, a;

    /* Far from the layer no noise can reach the [0, 1] band. */
    if (0.5 + S * (layer_bias(t - t_slack) - amp) > 1.0 || 0.5 + S * (layer_bias(t + t_slack) + amp) < 0.0) {
        double c = t > 0.0 ? 1.0 : 0.0;
        for (x = 0; x < nx; x++) out[x] = c;
        return;
    }
    cache_clear(&warp_cache);
    for (o = 0; o < T->octaves; o++) cache_clear(&cache[o]);
    /* The warp lattice's y and z are the row's: set once. */
    {
        const double w[3] = {0.0, py * wf + T->offs[0][1], pz * wf + T->offs[0][2]};
        for (a = 1; a <= 2; a++) {
            double fl = (double)ifloor(w[a]), tt = w[a] - fl, t1 = tt - 1.0, u = fade(tt);
            W.f[a] = (turb_vd){fl, fl, fl, fl};
            W.term[TURB_TERM(a, 0, 0)] = (turb_vd){tt, tt, tt, tt};
            W.term[TURB_TERM(a, 0, 1)] = -W.term[TURB_TERM(a, 0, 0)];
            W.term[TURB_TERM(a, 1, 0)] = (turb_vd){t1, t1, t1, t1};
            W.term[TURB_TERM(a, 1, 1)] = -W.term[TURB_TERM(a, 1, 0)];
            W.u[a] = (turb_vd){u, u, u, u};
        }
    }
    for (x = 0; x < nx; x += 4) {
        const turb_vd lanes = {0.0, 1.0, 2.0, 3.0};
        turb_vd vx = (double)x + lanes, px = vx * scale, nw[3], qx, qy, qz, dz, val, nv;
        int care = nx - x >= 4 ? 15 : (1 << (nx - x)) - 1, act;
        double rest;
        TURB_FN(axis)(&W, 0, px * wf + T->offs[0][0]);
        /* the warp: three noises on one lattice (different hash bits) */
        TURB_FN(noise)(T, &warp_cache, T->seeds[0], &W, care, 3, warp_shifts, nw);
        qx = px + TURB_WARP * nw[0];
        qy = py + TURB_WARP * nw[1];
        dz = TURB_WARP * nw[2];
        qz = pz + dz;
        val = 0.5 + S * TURB_FN(bias)(t + dz * zfac * inv_w);
        rest = S * amp;
        act = care;
        for (o = 0; o < T->octaves; o++) {
            double f = T->ofreq[o];
            act &= ~TURB_MASK((val - rest > 1.0) | (val + rest < 0.0));   /* the clamp decides */
            if (!act) break;
            TURB_FN(axis)(&L, 0, qx * f + T->offs[1 + o][0]);
            TURB_FN(axis)(&L, 1, qy * f + T->offs[1 + o][1]);
            TURB_FN(axis)(&L, 2, qz * f + T->offs[1 + o][2]);
            TURB_FN(noise)(T, &cache[o], T->seeds[1 + o], &L, act, 1, octave_shift, &nv);
            val = TURB_FN(sel)(turb_lane_mask[act], val + S * T->oamp[o] * nv, val);
            rest -= S * T->oamp[o];
        }
        val = TURB_FN(sel)(val < 0.0, (turb_vd){0.0, 0.0, 0.0, 0.0}, val);
        val = TURB_FN(sel)(val > 1.0, (turb_vd){1.0, 1.0, 1.0, 1.0}, val);
        if (care == 15) memcpy(out + x, &val, sizeof val);
        else for (a = 0; care >> a & 1; a++) out[x + (uint32_t)a] = val[a];
    }
}

#undef TURB_INL
