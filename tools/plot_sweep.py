#!/usr/bin/python3
"""Success rate against a swept parameter, one line per method.

Usage: /usr/bin/python3 tools/plot_sweep.py SWEEP.json [--out DIR]

SWEEP.json:
  {
    "parameter": "speed_max",            # name of the swept parameter (axis label, file name)
    "values": [0.5, 1.0, 1.5],           # the swept values, in plotting order
    "tables": [                          # one entry per value
      {"value": 0.5,
       "methods": {"vigo": {"success_rate": 0.95, "collision_rate": 0.02,
                            "freeze_rate": 0.03, "episodes": 42},
                   "ego": {...}}},
      ...
    ]
  }
Rates are fractions in [0, 1], as `vigo table --format json` prints them. Numeric values
give a numeric axis; any other values are placed in order as categories. A method missing at
some value leaves a gap in its line.

Writes DIR/sweep_<parameter>.png (default DIR: the JSON file's folder): success rate per method,
and below it collision and freeze rates.
Exit codes: 0 ok, 2 bad input (missing file, not JSON, not in this format).
"""

import argparse
import json
import math
import os
import re
import sys

plt = None  # matplotlib.pyplot, imported once the input is known to be good (it is slow)


def import_pyplot():
    global plt
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot

    plt = matplotlib.pyplot

PAPER_ORDER = ("ego", "vigo_no_vision", "vigo_no_rh", "vigo")


class BadInput(Exception):
    pass


def load(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise BadInput(f"{path}: not a JSON file ({e})")
    if not isinstance(doc, dict):
        raise BadInput(f"{path}: expected a JSON object with parameter, values and tables")
    for key in ("parameter", "values", "tables"):
        if key not in doc:
            raise BadInput(f"{path}: missing key '{key}'")
    if not isinstance(doc["parameter"], str) or not doc["parameter"]:
        raise BadInput(f"{path}: 'parameter' must be a non-empty string")
    if not isinstance(doc["values"], list) or not doc["values"]:
        raise BadInput(f"{path}: 'values' must be a non-empty list")
    if not isinstance(doc["tables"], list):
        raise BadInput(f"{path}: 'tables' must be a list")
    tables = {}
    for i, t in enumerate(doc["tables"]):
        where = f"{path}: tables[{i}]"
        if not isinstance(t, dict) or "value" not in t or not isinstance(t.get("methods"), dict):
            raise BadInput(f"{where}: expected {{\"value\": v, \"methods\": {{...}}}}")
        if t["value"] not in doc["values"]:
            raise BadInput(f"{where}: value {t['value']!r} is not in 'values'")
        for m, row in t["methods"].items():
            if not isinstance(row, dict) or "success_rate" not in row:
                raise BadInput(f"{where}.methods.{m}: missing 'success_rate'")
            for k in ("success_rate", "collision_rate", "freeze_rate"):
                if k in row and (not isinstance(row[k], (int, float)) or isinstance(row[k], bool)
                                 or not math.isfinite(row[k]) or not 0 <= row[k] <= 1):
                    raise BadInput(f"{where}.methods.{m}.{k}: expected a fraction in [0, 1], got {row[k]!r}")
        tables[json.dumps(t["value"])] = t["methods"]
    return doc["parameter"], doc["values"], tables


def percent(x):
    return None if x is None else 100.0 * x


def plot(parameter, values, tables, out_dir):
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
    xs = list(values) if numeric else list(range(len(values)))
    names = {m for t in tables.values() for m in t}
    methods = [m for m in PAPER_ORDER if m in names] + sorted(m for m in names if m not in PAPER_ORDER)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    for m in methods:
        rows = [tables.get(json.dumps(v), {}).get(m) for v in values]
        success = [percent(r["success_rate"]) if r else None for r in rows]
        line, = top.plot(xs, [math.nan if s is None else s for s in success], marker="o", label=m)
        for key, style in (("collision_rate", "-"), ("freeze_rate", ":")):
            ys = [percent(r.get(key)) if r else None for r in rows]
            if any(y is not None for y in ys):
                bottom.plot(xs, [math.nan if y is None else y for y in ys], style, marker=".",
                            color=line.get_color(), label=f"{m} {key.split('_')[0]}")
    top.set_ylabel("success rate (%)")
    top.set_ylim(0, 105)
    top.grid(alpha=0.3)
    top.legend(fontsize=8)
    top.set_title(f"Success rate against {parameter}")
    bottom.set_ylabel("rate (%)")
    bottom.set_xlabel(parameter)
    bottom.grid(alpha=0.3)
    if bottom.lines:
        bottom.legend(fontsize=7, ncol=2)
    if not numeric:
        bottom.set_xticks(xs)
        bottom.set_xticklabels([str(v) for v in values])
    fig.tight_layout()
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", parameter)
    path = os.path.join(out_dir, f"sweep_{safe}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv):
    ap = argparse.ArgumentParser(description="Plot sweep results: success rate against the swept value.")
    ap.add_argument("sweep", help="sweep results JSON (format in this script's docstring)")
    ap.add_argument("--out", help="output directory (default: the JSON file's folder)")
    args = ap.parse_args(argv)
    try:
        parameter, values, tables = load(args.sweep)
        out_dir = args.out or os.path.dirname(os.path.abspath(args.sweep))
        os.makedirs(out_dir, exist_ok=True)
        import_pyplot()
        print(plot(parameter, values, tables, out_dir))
    except BadInput as e:
        print(f"plot_sweep: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"plot_sweep: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
