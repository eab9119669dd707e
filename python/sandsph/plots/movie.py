"""A movie of a run: its colour layers, plastic strain (or any fields of
tools/plot_run.py) over the shortening, one frame per snapshot, as MP4
(H.264 through ffmpeg, Debian's `ffmpeg` package) or GIF (Pillow, which
matplotlib brings, or ffmpeg). Every frame has the same view (the soil of
all the snapshots, in cm) and, per field, the same colour scale (robust
percentiles over all the frames' soil away from the walls), so that the
frames compare. The command line front end is tools/make_movie.py.

    import sandsph.plots.movie as pm
    pm.make_movie("runs/wedge", "runs/wedge/figures/movie.mp4", ["markers", "eps_p"])
"""
import os
import shutil
import subprocess
import tempfile

import matplotlib.pyplot as plt

from .. import read as sr
from . import fields as pf


class MovieError(RuntimeError):
    pass


def ffmpeg():
    """The ffmpeg executable, or None: $SANDSPH_FFMPEG when set ('none':
    behave as without ffmpeg), else ffmpeg on the PATH."""
    v = os.environ.get("SANDSPH_FFMPEG")
    if v:
        return None if v == "none" else v
    return shutil.which("ffmpeg")


def _frames(snaps, every, first, last):
    chosen = [s for s in snaps if (first is None or (s.shortening or 0) >= first - 1e-9)
              and (last is None or (s.shortening or 0) <= last + 1e-9)]
    return chosen[::max(1, every)]


def draw_frames(run_dir, fields, frame_dir, every=1, dpi=100, palette=2, first=None, last=None,
                width=None):
    """One PNG per chosen snapshot (frame_00000.png, ...) in frame_dir, all
    of one size; returns their paths."""
    snaps = sr.list_snapshots(run_dir)
    chosen = _frames(snaps, every, first, last)
    if not chosen:
        raise MovieError("%s: no snapshots to draw" % run_dir)
    loaded = [sr.load_snapshot(s.path) for s in chosen]
    spacing = pf.particle_spacing(loaded[0])
    lo, hi = pf.view_limits(loaded, spacing)
    norms = {}
    for f in fields:
        _, _, kind = pf.field_values(loaded[0], f)
        if kind not in ("marker", "category"):
            norms[f] = pf.field_norm([pf.scale_values(s, f, spacing) for s in loaded], kind)
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    w = width or (10.0 if aspect > 1.0 / 6.0 else 14.0)
    aw = 0.80                 # the axes' width, a fraction of the page
    panel_h = w * aw * aspect
    gap = 0.5                 # inches between panels (the panel's name)
    H = len(fields) * (panel_h + gap) + 0.55 + 0.45
    name = (loaded[0].get("config") or {}).get("run", {}).get("name") or \
        os.path.basename(os.path.abspath(run_dir))
    paths = []
    for k, snap in enumerate(loaded):
        fig = plt.figure(figsize=(w, H))
        y = H - 0.55          # top of the next panel's name, in inches
        for f in fields:
            bottom = (y - gap + 0.2 - panel_h) / H
            ax = fig.add_axes([0.07, bottom, aw, panel_h / H])
            coll = pf.draw_axis(fig, ax, snap, f, spacing, palette, lo=lo, hi=hi,
                                colorbar=False, title=False, norm=norms.get(f), labels=False)
            ax.set_ylabel("y (cm)", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.text(0.0, 1.02, pf.title_of(f).capitalize(), transform=ax.transAxes, fontsize=9,
                    va="bottom")
            if f in norms and coll is not None:
                cax = fig.add_axes([0.07 + aw + 0.015, bottom, 0.012, panel_h / H])
                cb = fig.colorbar(coll, cax=cax, orientation="vertical",
                                  extend="both" if pf.FIELDS.get(f) and pf.FIELDS[f].kind == "diverging"
                                  else "max")
                cb.set_label(pf.field_values(snap, f)[1], fontsize=7)
                cb.ax.tick_params(labelsize=6)
            y -= panel_h + gap
        ax.set_xlabel("x (cm)", fontsize=8)
        a = snap["attrs"]
        fig.suptitle("%s: %.1f cm of %s (t = %.2f s)"
                     % (name, 100 * a.get("shortening", 0.0), pf.experiment_word(snap),
                        a.get("time", 0.0)),
                     y=1 - 0.15 / H, fontsize=10)
        p = os.path.join(frame_dir, "frame_%05d.png" % k)
        fig.savefig(p, dpi=dpi)   # no tight bbox: every frame the same size
        plt.close(fig)
        paths.append(p)
    return paths


def encode(frames, out, fps=6):
    """frames (PNG paths, one size) -> out (.mp4 through ffmpeg, .gif
    through Pillow or ffmpeg)."""
    ext = os.path.splitext(out)[1].lower()
    ff = ffmpeg()
    d = os.path.dirname(frames[0])
    pattern = os.path.join(d, "frame_%05d.png")
    if ext == ".mp4":
        if ff is None:
            raise MovieError("an MP4 needs ffmpeg (Debian: apt-get install ffmpeg; "
                             "scripts/install-deps installs it); or write a .gif")
        cmd = [ff, "-y", "-loglevel", "error", "-framerate", str(fps), "-i", pattern,
               "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white", "-c:v", "libx264",
               "-pix_fmt", "yuv420p", "-movflags", "+faststart", out]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise MovieError("ffmpeg failed (%d): %s" % (r.returncode, r.stderr.strip()[-500:]))
        return out
    if ext != ".gif":
        raise MovieError("%s: the movie must be .mp4 or .gif" % out)
    try:
        from PIL import Image
    except ImportError:
        Image = None
    if Image is not None:
        imgs = [Image.open(p).convert("RGB") for p in frames]
        pal = [im.convert("P", palette=Image.ADAPTIVE, colors=255) for im in imgs]
        pal[0].save(out, save_all=True, append_images=pal[1:], duration=int(1000 / fps), loop=0)
        return out
    if ff is None:
        raise MovieError("a GIF needs Pillow (python3-pil) or ffmpeg")
    r = subprocess.run([ff, "-y", "-loglevel", "error", "-framerate", str(fps), "-i", pattern,
                        "-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise MovieError("ffmpeg failed (%d): %s" % (r.returncode, r.stderr.strip()[-500:]))
    return out


def make_movie(run_dir, out, fields=("markers", "eps_p"), fps=6, every=1, dpi=100, palette=2,
               first=None, last=None, keep_frames=None):
    """Draws the frames and encodes them; returns (out, number of frames).
    keep_frames: a directory to leave the PNG frames in (default: a
    temporary one, removed)."""
    fields = list(fields)
    for f in fields:
        if f not in pf.FIELDS:
            raise MovieError("unknown field %r (one of %s)" % (f, ", ".join(pf.FIELDS)))
    frame_dir = keep_frames or tempfile.mkdtemp(prefix="sandsph-movie-")
    os.makedirs(frame_dir, exist_ok=True)
    try:
        frames = draw_frames(run_dir, fields, frame_dir, every, dpi, palette, first, last)
        d = os.path.dirname(os.path.abspath(out))
        os.makedirs(d, exist_ok=True)
        encode(frames, out, fps)
        return out, len(frames)
    finally:
        if keep_frames is None:
            shutil.rmtree(frame_dir, ignore_errors=True)


def probe(path):
    """(frames, width, height) of a movie by ffprobe (MP4/GIF), or None
    without ffprobe."""
    fp = shutil.which("ffprobe")
    if fp is None:
        return None
    r = subprocess.run([fp, "-v", "error", "-count_frames", "-select_streams", "v:0",
                        "-show_entries", "stream=nb_read_frames,width,height",
                        "-of", "default=noprint_wrappers=1", path], capture_output=True, text=True)
    kv = dict(line.split("=", 1) for line in r.stdout.split() if "=" in line)
    try:
        return int(kv["nb_read_frames"]), int(kv["width"]), int(kv["height"])
    except (KeyError, ValueError):
        return None


def frame_sizes(paths):
    """The distinct (width, height) of PNG files (from their headers)."""
    out = set()
    for p in paths:
        with open(p, "rb") as fh:
            head = fh.read(24)
        out.add((int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")))
    return out
