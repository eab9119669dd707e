"""Reading the results of a sandsph run: snapshots, the time series, the
run directory (docs/output.md).

Only numpy and h5py (Debian's python3-numpy / python3-h5py) are needed:

    import sandsph.read as sr
    series = sr.load_series("runs/wedge")           # numpy structured array
    snaps = sr.list_snapshots("runs/wedge")         # [Snapshot(...), ...]
    s = sr.load_snapshot(snaps[-1].path)            # dict of numpy arrays
    s["position"][:, 0], s["attrs"]["shortening"], s["config"]["particles"]["spacing"]
"""

import csv
import configparser
import glob
import os
import xml.etree.ElementTree as ET
from collections import namedtuple

import numpy as np

FORMAT = "sandsph-snapshot-1"

SERIES_COLUMNS = ("step", "stage", "time", "shortening", "dt", "kinetic",
                  "w_internal", "w_gravity", "v_rms", "v_max", "a_rms", "mass",
                  "area", "n_soil", "n_wall", "elastic", "kinetic_ratio", "inertial")
_INT_COLUMNS = {"step", "stage", "n_soil", "n_wall"}

# One snapshot of a run: push time (s), shortening (m, None when only the
# file name is known), file path, number of particles.
Snapshot = namedtuple("Snapshot", "time shortening path n")


def load_series(run_dir):
    """series.csv as a numpy structured array (one record per row; empty
    when the run wrote only the header). Columns: the file's header,
    SERIES_COLUMNS for this version (runs written before the quasi-static
    measures lack the last three), then F_x.NAME, F_y.NAME, M.NAME of
    every wall (the soil's force and torque on it, docs/output.md)."""
    path = os.path.join(run_dir, "series.csv") if os.path.isdir(run_dir) else run_dir
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file (no header)")
    header = [h.strip() for h in rows[0]]
    dtype = [(h, np.int64 if h in _INT_COLUMNS else np.float64) for h in header]
    body = [r for r in rows[1:] if r]
    # a killed run may leave a truncated last line: keep complete rows only
    body = [r for r in body if len(r) == len(header)]
    out = np.zeros(len(body), dtype=dtype)
    if body:
        table = np.array(body, dtype=float)
        for j, (name, t) in enumerate(dtype):
            out[name] = np.rint(table[:, j]) if t is np.int64 else table[:, j]
    return out


def list_snapshots(run_dir):
    """Snapshots of a run in time order, from snapshots.xdmf when present,
    else from the snap_*.h5 files (reading their attributes)."""
    xdmf = os.path.join(run_dir, "snapshots.xdmf")
    snaps = []
    if os.path.exists(xdmf):
        root = ET.parse(xdmf).getroot()
        for grid in root.iter("Grid"):
            if grid.get("GridType") != "Uniform":
                continue
            t = grid.find("Time")
            topo = grid.find("Topology")
            item = grid.find("Geometry/DataItem")
            fname = item.text.strip().split(":")[0]
            snaps.append(Snapshot(float(t.get("Value")) if t is not None else float("nan"),
                                  None, os.path.join(run_dir, fname),
                                  int(topo.get("NumberOfElements"))))
        # shortening is not in the index: read it from the files (cheap)
        snaps = [s._replace(shortening=_attr(s.path, "shortening")) for s in snaps]
    else:
        import h5py
        for path in sorted(glob.glob(os.path.join(run_dir, "snap_[0-9]*.h5"))):
            with h5py.File(path, "r") as f:
                snaps.append(Snapshot(float(f.attrs["time"]), float(f.attrs["shortening"]),
                                      path, int(f.attrs["n_particles"])))
    return snaps


def _attr(path, name):
    import h5py
    try:
        with h5py.File(path, "r") as f:
            return float(f.attrs[name])
    except (OSError, KeyError):
        return float("nan")


def _decode(v):
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, np.generic):
        return v.item()
    return v


def parse_config(text):
    """The resolved INI text (the snapshot's 'config' attribute or
    config.ini) as {section: {key: value string}}."""
    cp = configparser.ConfigParser(interpolation=None, strict=False,
                                   inline_comment_prefixes=("#", ";"))
    cp.optionxform = str
    try:
        cp.read_string(text)
    except configparser.Error:
        return {}
    return {s: dict(cp.items(s)) for s in cp.sections()}


def load_snapshot(path):
    """A snapshot as a dict: every dataset as a numpy array under its name,
    'attrs' (time, shortening, step, stage, n_particles, version, format, ...
    with strings decoded), 'units' {dataset: unit} and 'config' (the parsed
    resolved INI)."""
    import h5py
    out = {}
    with h5py.File(path, "r") as f:
        attrs = {k: _decode(v) for k, v in f.attrs.items()}
        fmt = attrs.get("format")
        if fmt != FORMAT:
            raise ValueError(f"{path}: format {fmt!r}, expected {FORMAT!r}")
        units = {}
        for name, d in f.items():
            out[name] = d[()]
            if "unit" in d.attrs:
                units[name] = _decode(d.attrs["unit"])
    out["attrs"] = attrs
    out["units"] = units
    out["config"] = parse_config(attrs.get("config", ""))
    out["path"] = path
    return out


def config_float(snap, section, key, default=None):
    """A numeric key of the snapshot's resolved config (first token)."""
    try:
        return float(str(snap["config"][section][key]).split()[0])
    except (KeyError, IndexError, ValueError):
        return default


def nearest_snapshot(snaps, shortening):
    """The snapshot whose shortening is nearest to `shortening` (m)."""
    if not snaps:
        raise ValueError("no snapshots")

    def distance(s):
        if s.shortening is None or np.isnan(s.shortening):
            return float("inf")
        return abs(s.shortening - shortening)
    return min(snaps, key=distance)
