/* Every kernel header, included twice by kernel.h (scalar and 8 lanes):
 * no include guard here. */
#include "sandsph/kernel/cubic_spline.h"
#include "sandsph/kernel/wendland_c2.h"
