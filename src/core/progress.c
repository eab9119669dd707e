#include "sandsph/core/progress.h"

#include <stdio.h>
#include <time.h>

#include "sandsph/core/error.h"

double progress_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void progress_start(struct sph_progress *pr, double interval, double particles, long step) {
  pr->interval = interval;
  pr->t_start = pr->t_last = progress_clock();
  pr->steps_last = pr->steps_start = step;
  pr->particles = particles;
  pr->fraction_start = -1.0;
}

static void format_duration(char *buf, size_t n, double s) {
  if (s < 0) snprintf(buf, n, "?");
  else if (s < 120) snprintf(buf, n, "%.0fs", s);
  else if (s < 7200) snprintf(buf, n, "%.1fmin", s / 60);
  else snprintf(buf, n, "%.1fh", s / 3600);
}

void progress_report(struct sph_progress *pr, const char *stage, long step, double time,
                     double shortening, double dt, double fraction_done, int force) {
  double now = progress_clock();
  /* the ETA extrapolates the progress made since the start of this run,
   * which a restarted run begins part of the way through */
  if (pr->fraction_start < 0.0 && fraction_done >= 0.0) pr->fraction_start = fraction_done;
  if (!force && (pr->interval <= 0 || now - pr->t_last < pr->interval)) return;
  double rate = (step - pr->steps_last) * pr->particles / (now - pr->t_last + 1e-12);
  double eta = -1;
  const double f0 = pr->fraction_start > 0.0 ? pr->fraction_start : 0.0;
  if (fraction_done > f0 && fraction_done <= 1)
    eta = (now - pr->t_start) * (1.0 - fraction_done) / (fraction_done - f0);
  char eta_s[32];
  format_duration(eta_s, sizeof eta_s, eta);
  sph_message("%-9s step %8ld  t = %.5g s  shortening = %.4g cm  dt = %.3g s  "
              "%.3g particle-steps/s  ETA %s", stage, step, time, 100 * shortening, dt,
              rate, eta_s);
  pr->t_last = now;
  pr->steps_last = step;
}
