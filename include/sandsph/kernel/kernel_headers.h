/* Every kernel header, included three times by kernel.h (scalar, 8 and 4 lanes):
 * no include guard here. */
#include "sandsph/kernel/cubic_spline.h"
#include "sandsph/kernel/wendland_c2.h"
