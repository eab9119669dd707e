"""[output] compress = LEVEL: the snapshot datasets are gzip-filtered at that
level, hold the same bits as an uncompressed run, and the file is smaller.

The flat elastic layer (tests/physics/elastic_layer.ini, 918 particles),
10 relaxation and 10 push steps, a snapshot after each stage:
  compress = 0 on 1 rank: the reference (no dataset filtered);
  compress = 6 on 1 rank: every dataset compression 'gzip', opts 6, every
      dataset bit-identical to the reference, every file smaller;
  compress = 1 on 2 ranks: gzip level 1 (HDF5 writes filtered datasets
      collectively, another code path) and the same bits again (a 1x1 and
      a 2-rank run are bit-identical, tests/physics/check_determinism.py).

Usage: check_compress.py SANDSPH_EXE
"""
import os
import shutil
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "physics"))
import scenelib  # noqa: E402

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "elastic_layer.ini")
rep = scenelib.Report("compress")
FAST = ["geostatic.max_steps=10", "geostatic.min_steps=1", "run.max_steps=10"]  # bits, not physics


def datasets(path):
    """{name: (array, compression, compression_opts)} of a snapshot."""
    with h5py.File(path, "r") as f:
        return {k: (f[k][...], f[k].compression, f[k].compression_opts) for k in f.keys()}


ref = scenelib.run(exe, scene, FAST + ["output.compress=0"])
dirs = [ref]
ref_snaps = scenelib.snapshots(ref)
rep.check(len(ref_snaps) == 2, "compress = 0: %d snapshots (want 2)" % len(ref_snaps))
plain = [datasets(p) for p in ref_snaps]
rep.check(all(c is None for d in plain for _, c, _ in d.values()),
          "compress = 0: no dataset is filtered")

for level, ranks in ((6, 1), (1, 2)):
    d = scenelib.run(exe, scene, FAST + ["output.compress=%d" % level], ranks=ranks)
    dirs.append(d)
    snaps = scenelib.snapshots(d)
    rep.check([os.path.basename(p) for p in snaps] == [os.path.basename(p) for p in ref_snaps],
              "compress = %d, %d rank(s): the same snapshot files %s" % (level, ranks, [os.path.basename(p) for p in snaps]))
    for p, ref_p, ds in zip(snaps, ref_snaps, plain):
        got = datasets(p)
        name = os.path.basename(p)
        unfiltered = [k for k, (_, c, o) in got.items() if (c, o) != ("gzip", level)]
        rep.check(got.keys() == ds.keys() and not unfiltered,
                  "compress = %d, %d rank(s), %s: all %d datasets gzip level %d%s" % (
                      level, ranks, name, len(got), level,
                      "" if not unfiltered else " (not: %s)" % ", ".join(unfiltered)))
        # order by gid: 2 ranks write the particles in another order
        o_got, o_ref = np.argsort(got["gid"][0]), np.argsort(ds["gid"][0])
        differ = [k for k in ds if k not in got or not np.array_equal(
            got[k][0][o_got], ds[k][0][o_ref]) or got[k][0].dtype != ds[k][0].dtype]
        rep.check(not differ, "compress = %d, %d rank(s), %s: every dataset bit-identical to compress = 0%s"
                  % (level, ranks, name, "" if not differ else " (differ: %s)" % ", ".join(differ)))
        size, ref_size = os.path.getsize(p), os.path.getsize(ref_p)
        rep.check(size < ref_size, "compress = %d, %d rank(s), %s: %d bytes < %d uncompressed (%.0f%%)"
                  % (level, ranks, name, size, ref_size, 100.0 * size / ref_size))
if rep.failed == 0:
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
rep.finish()
