/* Cubic B-spline (Monaghan 1992), support 2h. W and F written once over
 * lanes (core/lanes.h): kernel.h includes this file three times, KERNEL_L
 * = double (kernel_cubic_spline_w, _f), lane8 (_w8, _f8) and lane4 (_w4,
 * _f4). */
#ifndef SANDSPH_KERNEL_CUBIC_SPLINE_H
#define SANDSPH_KERNEL_CUBIC_SPLINE_H
static inline double kernel_cubic_spline_sigma(int dim) {
  return dim == 2 ? 10.0 / (7.0 * M_PI) : 1.0 / M_PI;
}
#endif

static inline __attribute__((always_inline)) KERNEL_L
KERNEL_FN(kernel_cubic_spline_w)(const struct sph_kernel *k, KERNEL_L r) {
  const KERNEL_L q = r / k->h;
  const KERNEL_L t = 2.0 - q;
  const KERNEL_L inner = k->norm * (1.0 - 1.5 * q * q * (1.0 - 0.5 * q));
  const KERNEL_L outer = k->norm * 0.25 * t * t * t;
  return lane_select(lane_ge(q, 2.0), (KERNEL_L){0}, lane_select(lane_lt(q, 1.0), inner, outer));
}

static inline __attribute__((always_inline)) KERNEL_L
KERNEL_FN(kernel_cubic_spline_f)(const struct sph_kernel *k, KERNEL_L r) {
  const KERNEL_L q = r / k->h;
  const double ih2 = 1.0 / (k->h * k->h);
  const KERNEL_L t = 2.0 - q;
  const KERNEL_L inner = k->norm * ih2 * (-3.0 + 2.25 * q);
  const KERNEL_L outer = -0.75 * k->norm * ih2 * t * t / q;
  return lane_select(lane_ge(q, 2.0), (KERNEL_L){0}, lane_select(lane_lt(q, 1.0), inner, outer));
}
