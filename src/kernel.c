#include "sandsph/kernel.h"

#include "sandsph/error.h"

void kernel_init(struct sph_kernel *k, int type, int dim, double h) {
  k->type = type;
  k->dim = dim;
  k->h = h;
  k->support = 2.0 * h;
  double sigma = 0.0;
  if (type == sph_kernel_wendland_c2) {
    sigma = dim == 2 ? 7.0 / (4.0 * M_PI) : 21.0 / (16.0 * M_PI);
  } else if (type == sph_kernel_cubic_spline) {
    sigma = dim == 2 ? 10.0 / (7.0 * M_PI) : 1.0 / M_PI;
  } else {
    sph_error("unknown kernel type %d", type);
  }
  k->norm = sigma / pow(h, dim);
}
