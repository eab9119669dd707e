/* Smoothing kernels, support 2h. Inline: they sit in the innermost loops. */
#ifndef SANDSPH_KERNEL_H
#define SANDSPH_KERNEL_H

#include <math.h>

#include "sandsph/config.h"

struct sph_kernel {
  int type;        /* enum sph_kernel_type */
  int dim;
  double h;        /* smoothing length */
  double support;  /* 2h */
  double norm;     /* sigma_d / h^d */
};

void kernel_init(struct sph_kernel *k, int type, int dim, double h);

/* W(r) */
static inline double kernel_w(const struct sph_kernel *k, double r) {
  const double q = r / k->h;
  if (q >= 2.0) return 0.0;
  if (k->type == sph_kernel_wendland_c2) {
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return k->norm * t2 * t2 * (2.0 * q + 1.0);
  }
  if (q < 1.0) return k->norm * (1.0 - 1.5 * q * q * (1.0 - 0.5 * q));
  const double t = 2.0 - q;
  return k->norm * 0.25 * t * t * t;
}

/* (dW/dr) / r, so grad_a W_ab = kernel_dwdr_over_r * (x_a - x_b). Finite at r = 0. */
static inline double kernel_f(const struct sph_kernel *k, double r) {
  const double q = r / k->h;
  if (q >= 2.0) return 0.0;
  const double ih2 = 1.0 / (k->h * k->h);
  if (k->type == sph_kernel_wendland_c2) {
    const double t = 1.0 - 0.5 * q;
    return -5.0 * k->norm * ih2 * t * t * t;
  }
  if (q < 1.0) return k->norm * ih2 * (-3.0 + 2.25 * q);
  if (q <= 0.0) return 0.0;
  const double t = 2.0 - q;
  return -0.75 * k->norm * ih2 * t * t / q;
}

#endif
