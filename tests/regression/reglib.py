"""Bit-for-bit comparison of two run directories, for the regression
tests (compare_builds.py: two builds; check_push_stage.py: two layouts)."""
import glob
import os

import h5py
import numpy as np

SKIP_ATTRS = {"config", "version", "provenance"}   # text that names the build and the command
LAYOUT_ATTRS = SKIP_ATTRS | {"n_ranks"}           # also differs with the layout, by design


def _datasets(f, by_gid):
    d = {k: f[k][...] for k in f.keys()}
    if by_gid and "gid" in d:
        # ranks write their owned particles in storage order: compare by identity
        order = np.argsort(d["gid"], kind="stable")
        d = {k: v[order] for k, v in d.items()}
    return d


def compare(a, b, by_gid=False, skip_attrs=SKIP_ATTRS):
    """Differences between two run directories (empty: identical): every
    dataset and attribute of every snapshot, and series.csv. by_gid: the
    particles of a snapshot in global-id order (runs on different layouts)."""
    diffs = []
    sa = sorted(os.path.basename(f) for f in glob.glob(os.path.join(a, "snap_*.h5")))
    sb = sorted(os.path.basename(f) for f in glob.glob(os.path.join(b, "snap_*.h5")))
    if sa != sb:
        return ["snapshot lists differ: %s vs %s" % (sa, sb)]
    if not sa:
        return ["no snapshots in %s" % a]
    for s in sa:
        with h5py.File(os.path.join(a, s), "r") as fa, h5py.File(os.path.join(b, s), "r") as fb:
            da, db = _datasets(fa, by_gid), _datasets(fb, by_gid)
            if set(da) != set(db):
                diffs.append("%s: datasets %s vs %s" % (s, sorted(da), sorted(db)))
            for k in sorted(set(da) & set(db)):
                x, y = da[k], db[k]
                if x.shape != y.shape or x.tobytes() != y.tobytes():
                    diffs.append("%s:%s" % (s, k))
            for k in sorted(set(fa.attrs.keys()) | set(fb.attrs.keys())):
                if k in skip_attrs or k not in fa.attrs or k not in fb.attrs:
                    continue
                if np.asarray(fa.attrs[k]).tobytes() != np.asarray(fb.attrs[k]).tobytes():
                    diffs.append("%s:@%s" % (s, k))
    # series.csv: every column both write, as printed (a build may add
    # columns: they are new measures, not changed results)
    ra = open(os.path.join(a, "series.csv")).read().splitlines()
    rb = open(os.path.join(b, "series.csv")).read().splitlines()
    ha, hb = ra[0].split(","), rb[0].split(",") if rb else []
    common = [c for c in ha if c in hb]
    ia, ib = [ha.index(c) for c in common], [hb.index(c) for c in common]
    if len(ra) != len(rb) or len(common) != len(ha):
        diffs.append("series.csv: %d vs %d rows, columns %s vs %s" % (len(ra), len(rb), ha, hb))
    else:
        for n, (la, lb) in enumerate(zip(ra[1:], rb[1:])):
            fa_, fb_ = la.split(","), lb.split(",")
            if [fa_[i] for i in ia] != [fb_[i] for i in ib]:
                diffs.append("series.csv from row %d" % (n + 1))
                break
    return diffs
