"""The result summary of an installed sandsph (issue 25): `meson install`
puts tools/summary.py and the sandsph Python package into
<prefix>/share/sandsph/{tools,python}, and the installed binary finds them
relative to itself, never in the source tree.

    check_installed_summary.py BUILD_DIR SANDSPH_EXE

I. `meson install --destdir TMP`, then TMP/usr/local/bin/sandsph analyze RUN
   (no PYTHONPATH, no SANDSPH_TOOLS_DIR, started in /) prints the summary,
   and the installed tools import the installed package (sandsph.__file__
   seen from the installed tools/ is under share/sandsph/python).
N. With the installed share/sandsph moved away the installed binary says
   "no summary: ... not found" naming the installed path, and does not
   fall back to the source tree (before issue 25 it printed the summary
   from the configure-time source path).
"""
import os
import shutil
import subprocess
import sys
import tempfile

import exits  # tests/: the exit codes, a crash told apart
import isolated  # tests/: a private Open MPI session directory per launch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "physics"))
import scenelib  # noqa: E402

build, exe = sys.argv[1], sys.argv[2]
rep = scenelib.Report("installed-summary")
SRC = scenelib.ROOT
tmp = tempfile.mkdtemp(prefix="sandsph-install-")
try:
    r = isolated.run(["meson", "install", "-C", build, "--destdir", tmp, "--no-rebuild", "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    inst = [os.path.join(d, f) for d, _, fs in os.walk(tmp) for f in fs if f == "sandsph"]
    rep.check(r.returncode == 0 and len(inst) == 1, "meson install --destdir: %s (%s)"
              % (exits.expect_exit(r.returncode, 0, r.stdout)[1], inst))
    if not inst:
        print(r.stdout)
        rep.finish()
    binary = inst[0]
    share = os.path.join(os.path.dirname(os.path.dirname(binary)), "share", "sandsph")
    pkg = os.path.join(share, "python", "sandsph", "__init__.py")
    rep.check(os.path.isfile(os.path.join(share, "tools", "summary.py")) and os.path.isfile(pkg),
              "summary.py and the sandsph package installed under %s" % share)
    run = scenelib.run(exe, os.path.join(SRC, "config", "stable_wedge_quick.ini"),
                       sets=["geostatic.max_steps=400"], max_steps=200,
                       out=os.path.join(tmp, "run"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SANDSPH_TOOLS_DIR")}
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    a = isolated.run([binary, "analyze", run], cwd="/", env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    ok, how = exits.expect_exit(a.returncode, 0, a.stdout)
    rep.check(ok and "stable_wedge_quick" in a.stdout and "slope alpha" in a.stdout,
              "the installed binary prints the summary (%s): %r" % (how, a.stdout[:80]))
    # which package the installed tools import: the one beside them
    probe = isolated.run(["/usr/bin/python3", "-c", "import sys; sys.path.insert(0, %r); "
                            "import _find_package, sandsph; print(sandsph.__file__)"
                            % os.path.join(share, "tools")], cwd="/", env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    got = probe.stdout.strip()
    rep.check(got == pkg and not got.startswith(SRC + os.sep),
              "the installed tools import the installed package: %s" % got)
    moved = share + ".moved"
    shutil.move(share, moved)
    a = isolated.run([binary, "analyze", run], cwd="/", env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    rep.check("no summary" in a.stdout and share in a.stdout.replace("/bin/../", "/")
              and "slope alpha" not in a.stdout,
              "without its share/sandsph the installed binary says so and does not use the "
              "source tree: %r" % a.stdout.strip()[:160])
finally:
    shutil.rmtree(tmp, ignore_errors=True)
rep.finish()
