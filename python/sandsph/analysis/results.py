"""The files the analysis of a run writes (docs/analysis.md, "Files
written by analyze_run.py"): analysis.csv, thrusts.csv and summary.json,
their columns, and reading them back."""
import csv
import json
import os

import numpy as np

NAN = float("nan")
WEDGE_COLUMNS = ("snapshot", "time", "shortening", "stage", "alpha", "taper", "alpha_p",
                 "alpha_r", "taper_p", "taper_r", "toe_x", "toe_fit_x", "toe_r_x", "crest_x",
                 "crest_y", "height", "length", "wall_x", "volume_change", "n_bands_forward",
                 "n_bands_backward", "ei_angle", "ei_area", "alpha_mean", "alpha_p_mean",
                 "alpha_r_mean", "alpha_tangent", "alpha_p_tangent", "alpha_r_tangent")
# extension runs (sandsph.analysis.extension): extension = shortening (the
# pusher's travel, away from the sand), the faults reaching the surface by
# dip direction against the receding wall, the surface's lowest point
# below the initial layer top
EXTENSION_COLUMNS = ("snapshot", "time", "extension", "shortening", "stage", "wall_x",
                     "volume_change", "n_faults_towards", "n_faults_away", "surface_drop")
SLOPE_COLUMNS = ("snapshot", "time", "stage", "alpha", "phi_b", "N", "T", "n_base", "vx_mean")
THRUST_COLUMNS = ("id", "vergence", "order", "shortening", "dip_top", "dip", "dip_top_horizontal",
                  "x_top", "y_top", "x_bottom", "y_bottom", "length", "n", "n_seen",
                  "last_shortening")


def _fmt(v):
    if isinstance(v, (bool, np.bool_)):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, float) or isinstance(v, np.floating):
        return "nan" if not np.isfinite(v) else "%.8g" % v
    return str(v)


def write_csv(path, columns, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow([_fmt(r.get(c, NAN)) for c in columns])


def read_csv(path):
    """analysis.csv / thrusts.csv as a list of dicts (numbers as float)."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d = {}
        for k, v in r.items():
            try:
                d[k] = float(v)
            except (TypeError, ValueError):
                d[k] = v
        out.append(d)
    return out


def clean(o):
    """json-safe (nan -> None, numpy -> python)."""
    if isinstance(o, dict):
        return {k: clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [clean(v) for v in o]
    if isinstance(o, (np.bool_, bool)):
        return bool(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (float, np.floating)):
        return float(o) if np.isfinite(o) else None
    return o


def write_summary(run_dir, summary):
    with open(os.path.join(run_dir, "summary.json"), "w") as fh:
        json.dump(clean(summary), fh, indent=1, sort_keys=True)
        fh.write("\n")
