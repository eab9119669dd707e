/* config_reference [OUT]: writes the Markdown reference of the config schema
 * (docs/config.md) to OUT, or to stdout. */
#include "sandsph/config/config.h"
#include "sandsph/run/run.h"

#include <stdio.h>

int main(int argc, char **argv) {
  sandsph_register_plugins(); /* the wall shapes' keys */
  FILE *out = stdout;
  if (argc > 1 && !(out = fopen(argv[1], "w"))) {
    perror(argv[1]);
    return 1;
  }
  config_write_reference(out);
  int bad = ferror(out);
  if (out != stdout) bad |= fclose(out) != 0;
  return bad ? 1 : 0;
}
