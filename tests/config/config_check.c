/* config_check FILE [--set section.key=value ...] [--output DIR] [--resolved]
 * Loads FILE like `sandsph run` does and exits 2 if it is rejected, 0 if it
 * is accepted (--resolved: then print the resolved configuration). Used by
 * run_bad_inputs.py until the program itself can be driven. Writes no files. */
#include "sandsph/config/config.h"
#include "sandsph/run/run.h"
#include "sandsph/core/error.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv) {
  sandsph_register_plugins(); /* the wall shapes' keys */
  const char *path = NULL;
  int resolved = 0, nset = 0;
  char **sets = calloc((size_t)argc, sizeof *sets);
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
      sets[nset++] = argv[++i];
    } else if (strcmp(argv[i], "--output") == 0 && i + 1 < argc) {
      i++; /* accepted for the same command line as sandsph; unused */
    } else if (strcmp(argv[i], "--resolved") == 0) {
      resolved = 1;
    } else if (!path && argv[i][0] != '-') {
      path = argv[i];
    } else {
      fprintf(stderr, "usage: %s FILE [--set section.key=value ...] [--resolved]\n",
              argv[0]);
      return sph_exit_bad_input;
    }
  }
  if (!path) {
    fprintf(stderr, "usage: %s FILE [--set section.key=value ...] [--resolved]\n",
            argv[0]);
    return sph_exit_bad_input;
  }
  struct sph_config *cfg = sph_malloc(sizeof *cfg);
  int rc = config_load(cfg, path, nset, sets, stderr);
  if (rc == 0 && resolved) config_write_resolved(cfg, stdout);
  free(cfg);
  free(sets);
  return rc ? sph_exit_bad_input : sph_exit_ok;
}
