#!/usr/bin/python3
"""tools/make_movie.py on a small real run: the stable wedge pushed 4 mm
with a snapshot every 1 mm (5 snapshots, a few seconds on one rank). The
MP4 (ffmpeg) has one frame per snapshot, every frame the same size, H.264;
the GIF (Pillow, no ffmpeg needed) too; an unknown field and a bad
extension fail with exit 2 and a message. Without ffmpeg (or with
SANDSPH_FFMPEG=none) the MP4 checks cannot run: the rest still runs, and
the test exits 77 (meson's SKIP) with the reason unless a check failed.
ffmpeg is in scripts/install-deps, and ffprobe comes with it: with ffmpeg
present the MP4 checks run and a missing ffprobe fails.

Usage: check_movie.py SANDSPH_EXE CONFIG_DIR TOOLS_DIR OUTDIR
"""
import glob
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "physics"))
import isolated  # noqa: E402  tests/: a private Open MPI session directory per launch
from scenelib import Report  # noqa: E402
import sandsph.plots.movie as pm  # noqa: E402

exe, cfg, tools, out = sys.argv[1:5]
rep = Report("movie")
shutil.rmtree(out, ignore_errors=True)
run = os.path.join(out, "run")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1", OMPI_MCA_ess_singleton_isolated="1", OMPI_MCA_pml="ob1",
           OMPI_MCA_btl="self", OMPI_MCA_sharedfp="^sm")
r = isolated.run([exe, "run", os.path.join(cfg, "stable_wedge_quick.ini"), "--output", run, "--force",
                  "--quiet", "--set", "run.shortening=0.004", "--set", "output.snapshot_shortening=0.001",
                  "--set", "geostatic.max_steps=200", "--set", "geostatic.min_steps=1"],
                 env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
snaps = sorted(glob.glob(os.path.join(run, "snap_*.h5")))
rep.check(r.returncode == 0 and len(snaps) >= 4, "small run: exit %d, %d snapshots" % (r.returncode, len(snaps)))
if r.returncode != 0:
    print(r.stdout)
    rep.finish()

penv = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND")}
tool = os.path.join(tools, "make_movie.py")


def movie(*args):
    return subprocess.run([sys.executable, tool, run] + list(args), env=penv, capture_output=True,
                          text=True)


frames = os.path.join(out, "frames")
no_mp4 = None if pm.ffmpeg() else ("ffmpeg is not installed (or SANDSPH_FFMPEG=none): the MP4 "
                                   "checks did not run (apt-get install ffmpeg, or scripts/install-deps)")
if no_mp4:
    print("movie: SKIP: " + no_mp4)
else:
    mp4 = os.path.join(out, "movie.mp4")
    r = movie("--out", mp4, "--fields", "markers,eps_p", "--keep-frames", frames, "--dpi", "60")
    print(r.stdout.strip(), r.stderr.strip())
    with open(mp4, "rb") as fh:
        head = fh.read(12)
    rep.check(r.returncode == 0 and head[4:8] == b"ftyp" and "(%d frames)" % len(snaps) in r.stdout,
              "MP4 written, one frame per snapshot (%d)" % len(snaps))
    sizes = pm.frame_sizes(sorted(glob.glob(os.path.join(frames, "frame_*.png"))))
    rep.check(len(sizes) == 1, "every PNG frame the same size: %s" % sorted(sizes))
    pr = pm.probe(mp4)
    rep.check(pr is not None and pr[0] == len(snaps), "ffprobe counts %s frames in the MP4"
              % (pr[0] if pr else "(no ffprobe, or unreadable output: fails, it ships with ffmpeg)"))
    r = movie("--out", os.path.join(out, "default-check.mp4"), "--every", "2", "--dpi", "40")
    rep.check(r.returncode == 0 and "(%d frames)" % len(snaps[::2]) in r.stdout,
              "--every 2 uses every second snapshot: %s" % r.stdout.strip())

gif = os.path.join(out, "movie.gif")
r = movie("--out", gif, "--fields", "markers,eps_p,vy", "--dpi", "40", "--to", "0.0025")
head, n_gif = b"", 0
if os.path.exists(gif):
    with open(gif, "rb") as fh:
        head = fh.read(6)
    from PIL import Image  # Pillow: what writes the GIF (python3-matplotlib depends on it)
    with Image.open(gif) as im:
        n_gif = getattr(im, "n_frames", 1)
n_to = sum(1 for s in pm.sr.list_snapshots(run) if s.shortening <= 0.0025 + 1e-9)
rep.check(r.returncode == 0 and head in (b"GIF89a", b"GIF87a") and "(%d frames)" % n_to in r.stdout
          and n_gif == n_to, "GIF written without ffmpeg's help, --to 2.5 mm: %s; Pillow reads %d "
          "frames (want %d)" % (r.stdout.strip(), n_gif, n_to))
r = movie("--out", os.path.join(out, "x.mp4"), "--fields", "markers,nonsense")
rep.check(r.returncode == 2 and "unknown field" in r.stderr, "an unknown field: exit 2, %r" % r.stderr.strip())
r = subprocess.run([sys.executable, tool, run, "--out", os.path.join(out, "x.mp4")],
                   env=dict(penv, SANDSPH_FFMPEG="none"), capture_output=True, text=True)
rep.check(r.returncode == 2 and "needs ffmpeg" in r.stderr and "apt-get install ffmpeg" in r.stderr,
          "an MP4 without ffmpeg: exit 2, %r" % r.stderr.strip())
r = movie("--out", os.path.join(out, "x.avi"))
rep.check(r.returncode == 2 and ".mp4 or .gif" in r.stderr, "a .avi: exit 2, %r" % r.stderr.strip())
if rep.failed == 0:
    shutil.rmtree(out, ignore_errors=True)
if no_mp4 and rep.failed == 0:  # what could run passed; the MP4 part was not tested
    print("%d passed, %d failed; SKIP: %s" % (rep.passed, rep.failed, no_mp4))
    sys.exit(77)
rep.finish()
