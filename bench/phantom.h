/* phantom.h - a procedural CT-like head phantom (uint16), shared by the
 * effects benchmark (bench/effects_bench.c) and the CT example
 * (examples/ct_scene.c).  Only the public isocast API is used.
 *
 * Layout (z up, the face looks toward -y): air 0; soft tissue about 1000 in
 * an ellipsoidal head with a nose, ears and a neck, lightly noisy; a skull
 * about 2000 between two ellipsoids, with eye sockets, a foramen at its base
 * and a jaw; vertebrae down the neck; a softer folded brain (about 1150)
 * inside the skull, with CSF (about 800) around it.  Every boundary is a
 * smooth ramp about 3 voxels wide, so the trilinear isosurfaces are smooth.
 * Isovalues: skin PHANTOM_ISO_SKIN, bone PHANTOM_ISO_BONE.                   */
#ifndef ISOCAST_BENCH_PHANTOM_H
#define ISOCAST_BENCH_PHANTOM_H

#include <isocast/isocast.h>

#include <stdint.h>

#define PHANTOM_ISO_SKIN 500.0
#define PHANTOM_ISO_BONE 1500.0

/* Fills dst with n^3 samples, x fastest, on one thread per online CPU; a
 * pure function of (n, seed). */
void phantom_fill(uint16_t *dst, uint32_t n, uint64_t seed);

/* An n^3 phantom volume (spacing 1, origin 0).  Errors as
 * isocast_volume_create, and ISOCAST_ERR_OUT_OF_MEMORY.                      */
isocast_status phantom_volume(isocast_volume **out, uint32_t n, uint64_t seed);

#endif
