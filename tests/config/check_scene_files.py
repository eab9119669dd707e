#!/usr/bin/python3
"""config/ holds exactly what the scene generator writes (sandsph.scenes,
tools/make_scenes.py): every scene file byte for byte, no .ini that no
family writes; every _quick scene has its _paper twin; the indenter faces
rise at their named angles; --check finds a changed file.

    check_scene_files.py [CONFIG_DIR]
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, os.path.join(ROOT, "tests", "physics"))
import sandsph.read as sr  # noqa: E402
import sandsph.scenes as sc  # noqa: E402
from scenelib import Report  # noqa: E402

cfg = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "config")
tool = os.path.join(ROOT, "tools", "make_scenes.py")
rep = Report("scene-files")

files = sorted(f[:-4] for f in os.listdir(cfg) if f.endswith(".ini"))
rep.check(files == sc.names(), "config/ has the %d generated scenes and no other (%d files)"
          % (len(sc.names()), len(files)))
differ = []
for n in sc.names():
    p = os.path.join(cfg, n + ".ini")
    if not os.path.exists(p):
        continue
    with open(p, "rb") as fh:
        if fh.read() != sc.render(n).encode():
            differ.append(n)
rep.check(not differ, "every file equals the generator's output byte for byte%s"
          % (": differ " + ", ".join(differ) if differ else ""))

r = subprocess.run([sys.executable, tool, "--check", cfg], capture_output=True, text=True)
print(r.stdout.strip())
rep.check(r.returncode == 0, "tools/make_scenes.py --check config/ exits 0")

lonely = [n for n in sc.names() if sc.twin(n) is None and not n.startswith("example_")]
rep.check(lonely == ["backstop_type2_15_heel_quick", "backstop_type2_30_filled_quick"],
          "every scene has its quick/paper twin but the numerical variants (heel, filled) and the "
          "worked examples of docs/building_scenes.md (%s)" % lonely)

# the geometry: each indenter face at its named angle, the paper twin's
# coordinates those of the quick one moved by the change of 3 spacings
worst = 0.0
for n in sc.names():
    if not n.startswith("backstop_"):
        continue
    angle = int(n.split("_")[2])
    c = sr.parse_config(sc.render(n))
    for w in ("wall.face", "wall.face_upper", "wall.face_lower"):
        if w in c:
            x0, y0, x1, y1 = [float(v) for v in c[w]["segment"].split()]
            a = math.degrees(math.atan2(abs(y1 - y0), abs(x1 - x0)))
            worst = max(worst, abs(a - angle))
rep.check(worst < 0.005, "indenter faces at their named angles (worst %.4f deg)" % worst)
shift = []
for n in sc.names():
    if not n.endswith("_quick") or sc.twin(n) is None or not n.startswith("backstop"):
        continue
    q, p = sr.parse_config(sc.render(n)), sr.parse_config(sc.render(sc.twin(n)))
    qv = [float(v) for v in q["region.sand"]["vertices"].split()]
    pv = [float(v) for v in p["region.sand"]["vertices"].split()]
    shift.append(max(abs((a - b) - 3 * (0.0025 - 0.00125)) for a, b in zip(qv, pv)))
rep.check(shift and max(shift) < 2e-6, "backstop paper twins: the sand polygon moved by 3 (quick - paper) "
          "spacings, %d pairs (worst %.1e m)" % (len(shift), max(shift) if shift else -1))

# --check notices a hand edit and a stray file; writing restores them
tmp = tempfile.mkdtemp(prefix="sandsph-scenes-")
try:
    r = subprocess.run([sys.executable, tool, "--out", tmp], capture_output=True, text=True)
    rep.check(r.returncode == 0 and len(os.listdir(tmp)) == len(sc.names()),
                  "tools/make_scenes.py --out DIR writes %d files" % len(os.listdir(tmp)))
    p = os.path.join(tmp, "spoint_quick.ini")
    with open(p, "a") as fh:
        fh.write("; edited by hand\n")
    open(os.path.join(tmp, "stray.ini"), "w").close()
    r = subprocess.run([sys.executable, tool, "--check", tmp], capture_output=True, text=True)
    rep.check(r.returncode == 1 and "spoint_quick: differs" in r.stdout and "stray: not written" in r.stdout,
              "--check reports a hand edit and a stray file: %r" % r.stdout.strip().splitlines()[:2])
    os.remove(os.path.join(tmp, "stray.ini"))
    r = subprocess.run([sys.executable, tool, "--out", tmp, "spoint_quick"], capture_output=True, text=True)
    r2 = subprocess.run([sys.executable, tool, "--check", tmp], capture_output=True, text=True)
    rep.check(r.stdout.startswith(p) and r2.returncode == 0, "writing one scene restores it")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
rep.finish()
