/* Wendland C2 kernel (support 2h): W = sigma/h^d (1 - q/2)^4 (2q + 1).
 * W and F written once over lanes (core/lanes.h): kernel.h includes this
 * file three times, KERNEL_L = double (kernel_wendland_c2_w, _f), lane8
 * (_w8, _f8) and lane4 (_w4, _f4). */
#ifndef SANDSPH_KERNEL_WENDLAND_C2_H
#define SANDSPH_KERNEL_WENDLAND_C2_H
static inline double kernel_wendland_c2_sigma(int dim) {
  return dim == 2 ? 7.0 / (4.0 * M_PI) : 21.0 / (16.0 * M_PI);
}
#endif

static inline __attribute__((always_inline)) KERNEL_L
KERNEL_FN(kernel_wendland_c2_w)(const struct sph_kernel *k, KERNEL_L r) {
  const KERNEL_L q = r / k->h;
  const KERNEL_L t = 1.0 - 0.5 * q;
  const KERNEL_L t2 = t * t;
  return lane_select(lane_ge(q, 2.0), (KERNEL_L){0}, k->norm * t2 * t2 * (2.0 * q + 1.0));
}

static inline __attribute__((always_inline)) KERNEL_L
KERNEL_FN(kernel_wendland_c2_f)(const struct sph_kernel *k, KERNEL_L r) {
  const KERNEL_L q = r / k->h;
  const double ih2 = 1.0 / (k->h * k->h);
  const KERNEL_L t = 1.0 - 0.5 * q;
  return lane_select(lane_ge(q, 2.0), (KERNEL_L){0}, -5.0 * k->norm * ih2 * t * t * t);
}
