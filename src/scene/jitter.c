/* Counter-based lattice jitter: splitmix64 of (seed, gid, draw) gives the
 * draws, so every rank computes the same offset for a particle without a
 * shared random stream (rand() would depend on the order of the calls). */
#include "sandsph/scene/jitter.h"

#include <math.h>

/* splitmix64's finaliser (Steele, Lea & Flood 2014): a bijection that
 * scrambles consecutive counters into independent-looking words */
static uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
  return z ^ (z >> 31);
}

/* draw k of particle gid: a double in [0, 1) from the top 53 bits */
static double draw(int64_t gid, uint64_t seed, unsigned k) {
  uint64_t z = mix64(seed * UINT64_C(0x9e3779b97f4a7c15) + UINT64_C(0x632be59bd9b4e019));
  z = mix64(z ^ ((uint64_t)gid * 2u + k));
  return (double)(z >> 11) * 0x1.0p-53;
}

void lattice_jitter(int64_t gid, uint64_t seed, double amplitude, double *ox, double *oy) {
  if (!(amplitude > 0.0)) {
    *ox = *oy = 0.0;
    return;
  }
  const double r = amplitude * sqrt(draw(gid, seed, 0)); /* uniform over the disc */
  const double t = 2.0 * M_PI * draw(gid, seed, 1);
  *ox = r * cos(t);
  *oy = r * sin(t);
}
