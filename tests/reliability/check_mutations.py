"""Issue 12: mutation test of the input. Seeded (SANDSPH_SEED, default 12),
>= 200 mutants of the shipped config/*.ini scenes plus extreme --set
values on every kind of key (the keys and types come from
`sandsph config-reference`), each checked with `sandsph check` and, when
valid, a short `sandsph run --max-steps 5` (geostatic stage capped at 50
steps), two at a time, under timeouts and a 3 GiB address-space limit.

A mutant fails on
  - a crash (death by a signal) or a hang (timeout; then whether SIGTERM
    still stops it is noted);
  - `check` exiting with anything but 0 or 2 (every input error is 2);
  - an exit 2 with an error line that has no location (FILE:LINE: or
    --set section.key=value:);
  - a run of a valid mutant that ends with exit 2 or with exit 1 for
    another reason than a located numerical blow-up.

Each failure is labelled KNOWN (with the issue 12 defect it reproduces)
or NEW. Fails now on the KNOWN ones (defect 1: interval and wall-speed
hangs; defect 10: no particle-count limit, "zero area" for a huge domain).
"""
import os
import random
import re
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import rellib

exe = sys.argv[1]
SEED = int(os.environ.get("SANDSPH_SEED", "12"))
N_FILE, N_SET, RUN_CAP = 170, 90, 60
CHECK_TIMEOUT, RUN_TIMEOUT = 8, 8
rng = random.Random(SEED)
rep = rellib.Report("mutations")
work = rellib.tmpdir("mut")

# ---- the schema, from the program itself --------------------------------
ref = rellib.sandsph(exe, ["config-reference"], timeout=30).stdout
SCHEMA = {}  # section ("material.NAME" for instances) -> {key: type text}
sec = None
for line in ref.splitlines():
    m = re.match(r"^## \[(\S+)\]", line)
    if m:
        sec = m.group(1)
        SCHEMA[sec] = {}
        continue
    m = re.match(r"^\| `(\w+)` \| ([^|]*) \|([^|]*)\|([^|]*)\|([^|]*)\|", line)
    if m and sec:
        SCHEMA[sec][m.group(1)] = (m.group(2).strip(), m.group(5).strip())

NUM_EXTREMES = ["0", "-0", "-1", "1e-300", "1e-20", "1e-12", "4.9e-324", "1e12", "1e20", "1e300",
                "-1e300", "1e308", "-1e308", "nan", "inf", "-inf", "1e", "0x1p3", "", "1,5", "3..5"]
INT_EXTREMES = ["0", "-1", "2147483647", "2147483648", "9223372036854775807",
                "99999999999999999999", "1e3", "7.5", "-9223372036854775808"]
LIST_EXTREMES = ["1e308 1e308", "nan 0", "0", "-1e308 1e308 0 0", "1e-300 1e-300", "0 0 0 0",
                 "1 2 3 4 5 6 7", "inf 0", "1e300 -1e300 1e300 -1e300"]


def in_range_extreme(typ, rng_text):
    """A value the schema accepts, at the edge of what makes sense."""
    m = re.match(r"^(>=|>) (\S+)$", rng_text)
    integer = typ.startswith("integer")
    if m:
        a = float(m.group(2))
        c = [a + 1, a + 1e9, 9e18] if integer else [a + 1e-300, a + 1e-20, a + 1e-12, 1e12, 1e300, 1e308]
        if m.group(1) == ">=":
            c.append(a)
        v = rng.choice(c)
        return str(int(v)) if integer else repr(v)
    m = re.match(r"^([\[(])(\S+), (\S+)([\])])$", rng_text)
    if m:
        a, b = float(m.group(2)), float(m.group(3))
        c = [a + (b - a) * f for f in (1e-15, 1e-9, 0.5, 1 - 1e-9)]
        if m.group(1) == "[":
            c.append(a)
        if m.group(4) == "]":
            c.append(b)
        v = rng.choice(c)
        return str(int(round(v))) if integer else repr(v)
    return None


def extreme_for(typ, rng_text=""):
    if isinstance(typ, tuple):
        typ, rng_text = typ
    if rng_text and rng.random() < 0.5:
        v = in_range_extreme(typ, rng_text)
        if v is not None:
            return v
    if typ.startswith("number"):
        return rng.choice(NUM_EXTREMES)
    if typ.startswith("integer"):
        return rng.choice(INT_EXTREMES)
    if typ == "bool":
        return rng.choice(["maybe", "2", "", "TRUE", "yes please"])
    if typ.startswith("one of"):
        return rng.choice(["nonsense", "", "Damped", "0"])
    if "list" in typ or "numbers" in typ:
        return rng.choice(LIST_EXTREMES)
    return rng.choice(["x" * 5000, "a/b c", "", "\u00e9\u00e8", "[x]"])


# ---- the scenes -----------------------------------------------------------
SCENES = sorted(p for p in rellib.glob.glob(os.path.join(rellib.CONFIG, "*.ini")))
KV = re.compile(r"^(\s*)([A-Za-z_][\w]*)(\s*=\s*)(.*?)(\s*(;.*)?)$")


def parse(path):
    lines = open(path).read().split("\n")
    keys, sections, secname = [], [], None
    for i, l in enumerate(lines):
        s = l.strip()
        if s.startswith("["):
            secname = s[1:s.find("]")]
            sections.append((i, secname))
        elif KV.match(l) and not s.startswith((";", "#")):
            keys.append((i, secname))
    return lines, keys, sections


def schema_type(section, key):
    base = section.split(".")[0] if section else ""
    for s in (section, base + ".NAME"):
        if s in SCHEMA and key in SCHEMA[s]:
            return SCHEMA[s][key]
    return ("number", "")


def mutate_number(tok):
    try:
        v = float(tok)
    except ValueError:
        return rng.choice(NUM_EXTREMES)
    op = rng.random()
    if op < 0.5:
        return rng.choice(NUM_EXTREMES)
    return repr(v * rng.choice([0, -1, 1e-9, 1e-3, 0.1, 0.5, 2, 10, 1e3, 1e9]))


def file_mutant(path):
    lines, keys, sections = parse(path)
    lines = list(lines)
    op = rng.choice(["value", "value", "value", "element", "delete", "duplicate", "typo_key",
                     "garbage", "list_len", "swap", "section_typo", "drop_section", "truncate",
                     "add_key"])
    i, secname = rng.choice(keys)
    m = KV.match(lines[i])
    key, val = m.group(2), m.group(4)
    what = "%s [%s] %s" % (op, secname, key)
    if op == "value":
        new = extreme_for(schema_type(secname, key)) if rng.random() < 0.5 else \
            " ".join(mutate_number(t) for t in val.split())
        lines[i] = "%s%s = %s" % (m.group(1), key, new)
        what += " = %r (was %r)" % (new, val)
    elif op == "element":
        toks = val.split()
        j = rng.randrange(len(toks)) if toks else 0
        if toks:
            toks[j] = mutate_number(toks[j])
        lines[i] = "%s%s = %s" % (m.group(1), key, " ".join(toks))
        what += " element %d -> %r" % (j, toks[j] if toks else "")
    elif op == "delete":
        del lines[i]
    elif op == "duplicate":
        lines.insert(i + 1, lines[i])
    elif op == "typo_key":
        k = list(key)
        j = rng.randrange(len(k))
        k[j] = rng.choice("abcdefghijklmnopqrstuvwxyz_")
        lines[i] = lines[i].replace(key, "".join(k), 1)
        what += " -> %s" % "".join(k)
    elif op == "garbage":
        new = rng.choice(["abc", "1 2 3 4 5 6 7 8 9", "true", "[x]", "= =", "\t", "1e400", "--"])
        lines[i] = "%s%s = %s" % (m.group(1), key, new)
        what += " = %r" % new
    elif op == "list_len":
        toks = val.split()
        toks = toks[:-1] if (rng.random() < 0.5 and len(toks) > 1) else toks + [rng.choice(["0", "1e308", "nan"])]
        lines[i] = "%s%s = %s" % (m.group(1), key, " ".join(toks))
        what += " -> %r" % " ".join(toks)
    elif op == "swap":
        j, _ = rng.choice(keys)
        lines[i], lines[j] = lines[j], lines[i]
        what += " <-> line %d" % (j + 1)
    elif op in ("section_typo", "drop_section") and sections:
        j, name = rng.choice(sections)
        if op == "drop_section":
            del lines[j]
        else:
            lines[j] = "[%s]" % (name[:-1] + rng.choice("xyz_") if len(name) > 1 else "q")
        what = "%s [%s]" % (op, name)
    elif op == "truncate":
        j = rng.randrange(1, len(lines))
        lines = lines[:j]
        what = "truncate at line %d" % j
    elif op == "add_key":
        s = rng.choice([s for s in SCHEMA if not s.endswith(".NAME")])
        k = rng.choice(sorted(SCHEMA[s]))
        new = extreme_for(SCHEMA[s][k])
        lines.append("[%s]" % s if s not in [n for _, n in sections] else "")
        if s in [n for _, n in sections]:  # a second section would be a duplicate: use --set style
            lines[-1] = "; (appended)"
            return "\n".join(lines) + "\n", ["--set", "%s.%s=%s" % (s, k, new)], \
                "add_key --set %s.%s=%r" % (s, k, new)
        lines.append("%s = %s" % (k, new))
        what = "add_key [%s] %s = %r" % (s, k, new)
    return "\n".join(lines), [], what


def set_mutant(path):
    lines, keys, sections = parse(path)
    names = [n for _, n in sections]
    cands = []
    for s, ks in SCHEMA.items():
        if s.endswith(".NAME"):
            inst = [n for n in names if n.startswith(s[:-5] + ".")]
            cands += [(n, k, t) for n in inst for k, t in ks.items()]
        else:
            cands += [(s, k, t) for k, t in ks.items()]
    s, k, t = rng.choice(cands)
    v = extreme_for(t)
    return open(path).read(), ["--set", "%s.%s=%s" % (s, k, v)], "--set %s.%s=%r" % (s, k, v)


MUTANTS = []
for n in range(N_FILE + N_SET):
    scene = rng.choice(SCENES)
    text, extra, what = file_mutant(scene) if n < N_FILE else set_mutant(scene)
    path = os.path.join(work, "m%03d_%s" % (n, os.path.basename(scene)))
    with open(path, "w") as f:
        f.write(text)
    MUTANTS.append((n, path, extra, "%s: %s" % (os.path.basename(scene), what)))

# ---- known defects of issue 12 -------------------------------------------
TINY = r"'(1e-300|4\.9e-324|1e-20|1e-12|-?0?\.?0*1e-\d\d+|[0-9.e-]*e-(1[3-9]|[2-9]\d|\d{3}))'"


def known(what, fail):
    w = what
    if re.search(r"(snapshot_time|snapshot_shortening|every_time)\S* (= |=)?.*(1e-300|4\.9e-324|1e-20|1e-12|e-1[3-9]|e-[2-9]\d|e-\d{3})", w) \
            and ("hang" in fail or "SIGTERM" in fail):
        return "defect 1 (an interval that cannot advance the cadence: endless loop)"
    if re.search(r"velocity", w) and ("hang" in fail):
        return "defect 1 (a wall speed that cannot be stepped: endless loop)"
    if "out of memory" in fail or "allocating" in fail:
        return "defect 10 (no particle-count estimate before allocating)"
    if "spacing" in what and ("cells" in fail or "check exit 1" in fail):
        return "defect 10 (no particle/cell-count limit: the cell count overflows)"
    if "zero area" in fail:
        return "defect 10 (a huge domain reported as a zero-area polygon)"
    if "hang" in fail:
        return "defect 1 (a cadence or motion that cannot advance)"
    return None


def classify_check(r, path):
    if r.timed_out:
        return "check hangs (SIGTERM %s)" % ("stops it" if r.term_ok else "ignored")
    if r.returncode < 0:
        return "check crashes (signal %d)" % -r.returncode
    if r.returncode not in (0, 2):
        err = [l for l in r.stderr.splitlines() if "error" in l] or [rellib.tail(r.stderr.strip(), 200)]
        return "check exit %d (an input error must be 2): %s" % (r.returncode, err[0][:200])
    if r.returncode == 2:
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        bad = [l for l in lines if not (rellib.LOCATED.match(l) or l.startswith("try 'sandsph"))]
        if not lines:
            return "exit 2 without a message"
        if bad:
            return "exit 2 with an unlocated line: %r" % bad[0][:200]
    return None


def classify_run(r):
    if r.timed_out:
        return "run hangs (SIGTERM %s)" % ("stops it" if r.term_ok else "ignored")
    if r.returncode < 0:
        return "run crashes (signal %d)" % -r.returncode
    if r.returncode == 2:
        return "check passed but run refused: %s" % rellib.tail(r.stderr.strip(), 200)
    if r.returncode == 1 and "numerical blow-up" not in r.text:
        err = [l for l in r.text.splitlines() if "error" in l]
        return "run exit 1: %s" % (err[0][:200] if err else rellib.tail(r.text.strip(), 200))
    if r.returncode not in (0, 1):
        return "run exit %d" % r.returncode
    return None


RUN_SETS = rellib.sets("geostatic.max_steps=50", "geostatic.min_steps=0", "geostatic.settle_steps=20",
                       "checkpoint.every_wall=0")
runs_left = [RUN_CAP]


def one(m):
    n, path, extra, what = m
    c = rellib.sandsph(exe, ["check", path] + extra, timeout=CHECK_TIMEOUT, term_grace=2)
    fail = classify_check(c, path)
    ran = None
    if fail is None and c.returncode == 0 and runs_left[0] > 0:
        runs_left[0] -= 1
        out = os.path.join(work, "o%03d" % n)
        r = rellib.sandsph(exe, ["run", path, "--output", out, "--force", "--quiet", "--max-steps", "5"]
                           + extra + RUN_SETS, timeout=RUN_TIMEOUT, term_grace=2)
        ran = r.returncode
        fail = classify_run(r)
        rellib.shutil.rmtree(out, ignore_errors=True)
    return n, what, c.returncode, ran, fail, c.stderr


t0 = time.time()
with ThreadPoolExecutor(2) as pool:
    results = list(pool.map(one, MUTANTS))
stats = {"valid": 0, "refused": 0, "ran": 0}
failures = []
for n, what, crc, ran, fail, err in results:
    stats["valid" if crc == 0 else "refused"] += crc in (0, 2)
    stats["ran"] += ran is not None
    if fail:
        k = known(what, fail)
        failures.append((n, what, fail, k))
        print("mutations: FAIL [%s] m%03d %s -> %s" % ("KNOWN: issue 12 " + k if k else "NEW", n, what[:150],
                                                     fail[:220]))
rep.check(len(MUTANTS) >= 200, "%d mutants (%d of the files, %d extreme --set), seed %d"
          % (len(MUTANTS), N_FILE, N_SET, SEED))
rep.check(not failures, "every mutant: no crash, no hang, exit 2 only with located messages, runs end "
          "(%d valid, %d refused, %d short runs; %d failed: %d known, %d new)"
          % (stats["valid"], stats["refused"], stats["ran"], len(failures),
             sum(1 for f in failures if f[3]), sum(1 for f in failures if not f[3])))
elapsed = time.time() - t0
# 45-60 s alone on 2 cores; 123 s was seen beside a full test suite and a
# long run: the bound is for a runaway mutant, not a benchmark
rep.check(elapsed < 300, "the mutation test took %.0f s (< 300 s; 45-60 s alone on 2 cores)" % elapsed)
rep.finish()
