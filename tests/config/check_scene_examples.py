#!/usr/bin/python3
"""docs/building_scenes.md (issue 27 item 6) stays true:

- every scene file it names (`config/NAME.ini`) exists and is written by
  the scene generator (python/sandsph/scenes.py), and there is at least one;
- every config key it names as `[section] key` or `[section.NAME] key`
  exists in the config reference (docs/config.md, generated from the
  schema), and so does every `key = value` line of its INI snippets
  under the section they follow;
- every such scene passes `sandsph check` and runs 20 steps (the
  geostatic stage cut to 10 steps) on 1 rank: exit 0, at least one
  snapshot. Two runs at a time.

    check_scene_examples.py SANDSPH_EXE
"""
import concurrent.futures as cf
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
sys.path.insert(0, os.path.join(ROOT, "tests", "physics"))
import isolated  # noqa: E402  tests/: a private Open MPI session directory per launch
import sandsph.scenes as sc  # noqa: E402
from scenelib import Report  # noqa: E402

exe = os.path.abspath(sys.argv[1])
rep = Report("scene-examples")
doc = open(os.path.join(ROOT, "docs", "building_scenes.md"), encoding="utf-8").read()

# the reference: section (without .NAME) -> its keys
ref = {}
sec = None
for line in open(os.path.join(ROOT, "docs", "config.md"), encoding="utf-8"):
    m = re.match(r"## \[(\w+)(?:\.NAME)?\]", line)
    if m:
        sec = ref.setdefault(m.group(1), set())
    m = re.match(r"\| `(\w+)` \|", line)
    if m and sec is not None:
        sec.add(m.group(1))

named = sorted(set(re.findall(r"`\[(\w+)(?:\.\w+)?\] (\w+)", doc)))
# the INI snippets: ```ini blocks, each key under the section it follows
snippet = []
for block in re.findall(r"```ini\n(.*?)```", doc, re.S):
    s = None
    for line in block.splitlines():
        line = line.split(";")[0].strip()
        m = re.match(r"\[(\w+)(?:\.\w+)?\]$", line)
        if m:
            s = m.group(1)
        elif "=" in line and s:
            snippet.append((s, line.split("=")[0].strip()))
keys = sorted(set(named) | set(snippet))
unknown = ["[%s] %s" % k for k in keys if k[1] not in ref.get(k[0], ())]
rep.check(len(named) >= 30 and not unknown,
          "%d keys named in the text and %d in its INI snippets, all in docs/config.md%s"
          % (len(named), len(set(snippet)), ": unknown " + ", ".join(unknown) if unknown else ""))

files = sorted(set(re.findall(r"config/(\w+)\.ini", doc)))
missing = [f for f in files if f not in sc.names()
           or not os.path.exists(os.path.join(ROOT, "config", f + ".ini"))]
rep.check(files and not missing, "%d scene files named, each in config/ and written by "
          "sandsph.scenes%s" % (len(files), ": not " + ", ".join(missing) if missing else ""))

env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1", OMPI_MCA_ess_singleton_isolated="1", OMPI_MCA_pml="ob1",
           OMPI_MCA_btl="self", OMPI_MCA_sharedfp="^sm")
tmp = tempfile.mkdtemp(prefix="sandsph-examples-")
LIMIT = ["--max-steps", "20", "--set", "geostatic.max_steps=10", "--set", "geostatic.min_steps=1",
         "--set", "geostatic.settle_steps=10"]


def one(name):
    scene = os.path.join(ROOT, "config", name + ".ini")
    t0 = time.time()
    c = isolated.run([exe, "check", scene], env=env, stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT, text=True)
    out = os.path.join(tmp, name)
    r = isolated.run([exe, "run", scene, "--output", out, "--force", "--quiet"] + LIMIT, env=env,
                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return name, c, r, len(glob.glob(os.path.join(out, "snap_*.h5"))), time.time() - t0


present = [f for f in files if f not in missing]
with cf.ThreadPoolExecutor(max_workers=2) as pool:
    for name, c, r, nsnap, dt in pool.map(one, present):
        ok = c.returncode == 0 and r.returncode == 0 and nsnap >= 1
        rep.check(ok, "config/%s.ini: check exit %d, 20 steps exit %d, %d snapshots (%.1f s)"
                  % (name, c.returncode, r.returncode, nsnap, dt))
        if not ok:
            print(c.stdout[-2000:], r.stdout[-2000:])
shutil.rmtree(tmp, ignore_errors=True)
rep.finish()
