/* Smoothing kernels, support 2h, one header each (kernel/<name>.h with
 * kernel_<name>_sigma, _w and _f). The kernel of a run is chosen once:
 * pair loops are instantiated per kernel with SPH_KERNELS and dispatch on
 * the type outside the loop (see sph/rates.c), so no pair tests the type.
 *
 * Adding a kernel: write kernel/<name>.h (_w and _f written once over
 * lanes, see below), include it in SPH_KERNEL_HEADERS below and add
 * X(<name>) to SPH_KERNELS. The config key [kernel] type then accepts it. */
#ifndef SANDSPH_KERNEL_KERNEL_H
#define SANDSPH_KERNEL_KERNEL_H

#include <math.h>

#include "sandsph/core/named.h"

struct sph_kernel {
  int type;        /* enum sph_kernel_type */
  int dim;
  double h;        /* smoothing length */
  double support;  /* 2h */
  double norm;     /* sigma_d / h^d */
};

/* The registry: every kernel, in the order of enum sph_kernel_type. */
#define SPH_KERNELS(X) X(wendland_c2) X(cubic_spline)

enum sph_kernel_type {
#define SPH_KERNEL_ENUM(name) sph_kernel_##name,
  SPH_KERNELS(SPH_KERNEL_ENUM)
#undef SPH_KERNEL_ENUM
  sph_nkernels
};

/* W and F of a kernel are written once over lanes (core/lanes.h): each
 * kernel header is included three times, for KERNEL_L = double (kernel_<name>_w,
 * _f: the scalar loops and set-up code), KERNEL_L = lane8
 * (kernel_<name>_w8, _f8: the vector pair loops, 8 distances at once) and
 * lane4 (_w4, _f4: the avx2 pair loop, 4 at once), lowered to the
 * instruction set of the loop that inlines them. Lane by
 * lane the same operations, so the same bits (tests/unit/test_kernel.c). */
#include "sandsph/core/lanes.h"

#define KERNEL_L double
#define KERNEL_FN(name) name
#include "sandsph/kernel/kernel_headers.h"
#undef KERNEL_L
#undef KERNEL_FN
#define KERNEL_L lane8
#define KERNEL_FN(name) name##8
#include "sandsph/kernel/kernel_headers.h"
#undef KERNEL_L
#undef KERNEL_FN
#define KERNEL_L lane4 /* _w4, _f4: the avx2 pair loop's 4 lanes */
#define KERNEL_FN(name) name##4
#include "sandsph/kernel/kernel_headers.h"
#undef KERNEL_L
#undef KERNEL_FN

/* The names of the kernels, for the config schema (NULL-terminated). */
extern const struct sph_named kernel_names[];

void kernel_init(struct sph_kernel *k, int type, int dim, double h);

/* W(r) and (dW/dr)/r (so grad_a W_ab = F (x_a - x_b); finite at r = 0)
 * of kernel `type`. With a constant `type` (a loop instantiated per
 * kernel) the switch folds away. */
static inline __attribute__((always_inline)) double
kernel_w_of(int type, const struct sph_kernel *k, double r) {
  switch (type) {
#define SPH_KERNEL_W(name) case sph_kernel_##name: return kernel_##name##_w(k, r);
    SPH_KERNELS(SPH_KERNEL_W)
#undef SPH_KERNEL_W
  }
  return 0.0;
}
static inline __attribute__((always_inline)) double
kernel_f_of(int type, const struct sph_kernel *k, double r) {
  switch (type) {
#define SPH_KERNEL_F(name) case sph_kernel_##name: return kernel_##name##_f(k, r);
    SPH_KERNELS(SPH_KERNEL_F)
#undef SPH_KERNEL_F
  }
  return 0.0;
}

static inline __attribute__((always_inline)) lane8
kernel_f8_of(int type, const struct sph_kernel *k, lane8 r) {
  switch (type) {
#define SPH_KERNEL_F8(name) case sph_kernel_##name: return kernel_##name##_f8(k, r);
    SPH_KERNELS(SPH_KERNEL_F8)
#undef SPH_KERNEL_F8
  }
  return (lane8){0};
}
static inline __attribute__((always_inline)) lane8
kernel_w8_of(int type, const struct sph_kernel *k, lane8 r) {
  switch (type) {
#define SPH_KERNEL_W8(name) case sph_kernel_##name: return kernel_##name##_w8(k, r);
    SPH_KERNELS(SPH_KERNEL_W8)
#undef SPH_KERNEL_W8
  }
  return (lane8){0};
}
static inline __attribute__((always_inline)) lane4
kernel_f4_of(int type, const struct sph_kernel *k, lane4 r) {
  switch (type) {
#define SPH_KERNEL_F4(name) case sph_kernel_##name: return kernel_##name##_f4(k, r);
    SPH_KERNELS(SPH_KERNEL_F4)
#undef SPH_KERNEL_F4
  }
  return (lane4){0};
}
static inline __attribute__((always_inline)) lane4
kernel_w4_of(int type, const struct sph_kernel *k, lane4 r) {
  switch (type) {
#define SPH_KERNEL_W4(name) case sph_kernel_##name: return kernel_##name##_w4(k, r);
    SPH_KERNELS(SPH_KERNEL_W4)
#undef SPH_KERNEL_W4
  }
  return (lane4){0};
}
/* The lane-generic forms, for loop sources written over lanes. */
#define kernel_f_lanes(type, k, r) \
  _Generic((r), double: kernel_f_of, lane8: kernel_f8_of, lane4: kernel_f4_of)(type, k, r)
#define kernel_w_lanes(type, k, r) \
  _Generic((r), double: kernel_w_of, lane8: kernel_w8_of, lane4: kernel_w4_of)(type, k, r)

/* A pair loop instantiated per kernel: define KERNEL_DISPATCH_BODY(KT)
 * (the loop, with KT the kernel type as a constant), then
 *     KERNEL_DISPATCH(k->type)
 * runs the instance of the run's kernel. */
#define KERNEL_DISPATCH_CASE(name)                                            \
  case sph_kernel_##name:                                                     \
    KERNEL_DISPATCH_BODY(sph_kernel_##name);                                  \
    break;
#define KERNEL_DISPATCH(type)                                                 \
  switch (type) { SPH_KERNELS(KERNEL_DISPATCH_CASE) }

/* The run's kernel, for set-up code outside the pair loops. */
static inline double kernel_w(const struct sph_kernel *k, double r) {
  return kernel_w_of(k->type, k, r);
}
static inline double kernel_f(const struct sph_kernel *k, double r) {
  return kernel_f_of(k->type, k, r);
}

#endif
