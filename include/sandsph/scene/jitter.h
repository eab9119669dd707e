/* Lattice jitter of the soil particles ([particles] jitter, jitter_seed):
 * each particle's offset is a hash of its global id and the seed, so a
 * jittered scene does not depend on the rank count or the build order of
 * the ranks, and replicas differ only by the seed. */
#ifndef SANDSPH_SCENE_JITTER_H
#define SANDSPH_SCENE_JITTER_H

#include <stdint.h>

/* The offset (m) of particle gid: uniform in the disc of radius
 * amplitude (so |offset| <= amplitude); (0, 0) when amplitude is 0. */
void lattice_jitter(int64_t gid, uint64_t seed, double amplitude, double *ox, double *oy);

#endif
