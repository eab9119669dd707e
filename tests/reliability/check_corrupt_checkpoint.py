"""Issue 12, defect 7: a damaged newest checkpoint must never be used.

A run keeps two push-stage checkpoints (steps 1300 and 1400). In a copy,
the newest (1400) is damaged one way; `--restart DIR` must say that it
skips ckpt_0000001400.h5 and why (one line, no HDF5 error stack), restart
from ckpt_0000001300.h5 and end bit-identical to the uninterrupted run.
The two lines follow the one error policy (core/error.h): the reason an
error line "sandsph: error: --restart: ..." naming the file, the skip a
warning "sandsph: warning: --restart: skipping ..." (the run goes on).

Damage: one bit flipped in the value of a soil particle (a low mantissa
bit and an exponent bit) in x[0], v[0], sig[1], rho, eps_p; one bit in
gid, kind, material of a soil particle; the file cut to half; garbage in
the object header of the gid dataset; and, rewritten with intact
checksums, an id held by two particles and columns one value longer or
shorter than the particle count.

Fails now: flips are used silently (exit 0, another final state) or end
in a "numerical blow-up" that blames the physics; truncation falls back
with only an HDF5-DIAG line; the damaged gid header is refused after a
long HDF5 stack without trying ckpt 1300 (checkpoint_read does not check
H5Dopen2("gid")). Until issue 25 the repeated id and the longer column
were used silently (exit 0, another final state or the same one).
"""
import os
import sys

import h5py
import numpy as np

import rellib

exe = sys.argv[1]
rep = rellib.Report("corrupt-checkpoint")
ARGS = ["--max-steps", "200"] + rellib.sets("checkpoint.every_steps=100", "output.snapshot_time=0.002")
NEW, OLD = "ckpt_0000001400.h5", "ckpt_0000001300.h5"

ref = rellib.tmpdir("ref")
r = rellib.sandsph(exe, ["run", rellib.QUICK, "--output", ref, "--force"] + ARGS)
names = [os.path.basename(c) for c in rellib.checkpoints(ref)]
if r.returncode != 0 or names[-2:] != [OLD, NEW]:
    print(r.text)
    sys.exit("reference run failed or has checkpoints %s" % names)

with h5py.File(os.path.join(ref, "checkpoints", NEW), "r") as f:
    kind = f["kind"][...]
    soil = int(np.flatnonzero(kind == 0)[len(np.flatnonzero(kind == 0)) // 2])
    # contiguous datasets have an offset; checksummed (chunked) ones keep
    # their first chunk at its own offset (the scene fits in one chunk)
    layout = {k: (f[k].id.get_offset() if f[k].id.get_offset() is not None
                  else f[k].id.get_chunk_info(0).byte_offset, f[k].dtype.itemsize)
              for k in f.keys()}
    gid_header = h5py.h5o.get_info(f["gid"].id).addr
size = os.path.getsize(os.path.join(ref, "checkpoints", NEW))


def flip(path, dataset, byte, bit):
    off, item = layout[dataset]
    with open(path, "r+b") as fh:
        fh.seek(off + soil * item + byte)
        b = fh.read(1)[0]
        fh.seek(off + soil * item + byte)
        fh.write(bytes([b ^ (1 << bit)]))


def truncate(path):
    os.truncate(path, size // 2)


def header(path):
    with open(path, "r+b") as fh:
        fh.seek(gid_header + 6)
        fh.write(b"\xa5" * 24)


def rewrite(path, dataset, change):
    """Replaces a dataset by change(values), checksummed as sandsph writes
    it: damage that every per-column checksum passes."""
    with h5py.File(path, "r+") as f:
        v = change(f[dataset][...])
        del f[dataset]
        f.create_dataset(dataset, data=v, chunks=True, fletcher32=True)


def repeat_id(v):
    v[soil] = v[soil + 1]  # two particles, one identity
    return v


CASES = []
for ds in ("x[0]", "v[0]", "sig[1]", "rho", "eps_p"):
    CASES.append(("%s mantissa bit" % ds, lambda p, ds=ds: flip(p, ds, 1, 3)))
CASES.append(("x[0] exponent bit", lambda p: flip(p, "x[0]", 7, 2)))
CASES.append(("gid bit", lambda p: flip(p, "gid", 0, 4)))
CASES.append(("kind bit", lambda p: flip(p, "kind", 0, 1)))
CASES.append(("material bit", lambda p: flip(p, "material", 0, 2)))
CASES.append(("cut to half", truncate))
CASES.append(("gid object header", header))
# (what, damage, the reason the skip must give; None: any)
CASES = [(w, d, None) for w, d in CASES]
CASES.append(("a repeated id (checksums intact)", lambda p: rewrite(p, "gid", repeat_id),
              "is held by two particles"))
CASES.append(("rho one value longer than gid (checksums intact)",
              lambda p: rewrite(p, "rho", lambda v: np.append(v, v[-1])), "dataset rho holds"))
CASES.append(("marker one value shorter (checksums intact)",
              lambda p: rewrite(p, "marker", lambda v: v[:-1]), "dataset marker holds"))

for what, damage, reason in CASES:
    d = rellib.copy_run(ref, "corrupt")
    damage(os.path.join(d, "checkpoints", NEW))
    r = rellib.sandsph(exe, ["run", rellib.QUICK, "--restart", d] + ARGS, timeout=60)
    text = r.text
    # the skip, on stderr (stdout and stderr are read apart, so no order)
    lines = (r.stderr or "").splitlines()
    said = [l for l in lines if NEW in l and l.startswith("sandsph: warning: --restart: skipping")]
    used_old = "restarted from" in text and OLD in [w.strip(":,") .split("/")[-1] for w in
                                                   text[text.find("restarted from"):].split()[:3]]
    diff = rellib.compare_runs(ref, d) if r.returncode == 0 else ["exit %d" % r.returncode]
    stack = sum(1 for l in text.splitlines() if "HDF5-DIAG" in l or l.lstrip().startswith("#0"))
    why = any(l.startswith("sandsph: error: --restart") and NEW in l
              and (reason is None or reason in l) for l in lines)
    ok = r.returncode == 0 and bool(said) and why and used_old and not diff and stack == 0
    rep.check(ok, "%s in %s: %s%s; %s; %s; HDF5 stack lines %d" % (
        what, NEW, "the skip is reported: " + said[0][:140] if said else "NOT reported",
        "" if why else " WITHOUT the reason line 'sandsph: error: --restart...%s'" % (reason or ""),
        "restarted from %s" % OLD if used_old else "did NOT fall back to %s" % OLD,
        "identical to the uninterrupted run" if not diff else "result: " + "; ".join(diff[:2])[:200],
        stack))
    if not ok:
        print(rellib.tail(text, 800))
rep.finish()
