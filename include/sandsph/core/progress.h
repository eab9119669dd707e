/* One progress line per interval on rank 0: step, time, shortening,
 * particle-steps per second and an estimate of the time left. */
#ifndef SANDSPH_PROGRESS_H
#define SANDSPH_PROGRESS_H

struct sph_progress {
  double interval;      /* s of wall-clock between lines; 0 = never */
  double t_start, t_last;
  long steps_last;
  long steps_start;
  double particles;     /* global particle count (soil + walls) */
  double fraction_start; /* fraction_done at the first report (a restart starts late) */
};

double progress_clock(void);
void progress_start(struct sph_progress *pr, double interval, double particles, long step);
/* fraction_done in [0, 1] for the ETA (negative: unknown). */
void progress_report(struct sph_progress *pr, const char *stage, long step, double time,
                     double shortening, double dt, double fraction_done, int force);

#endif
