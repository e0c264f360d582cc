#!/usr/bin/python3
"""The benchmark report: one static HTML page of one or more ViGO bench results databases.

Run through `vigo report` (which passes --vigo, the binary to ask for tables, failure
breakdowns and replays); by hand:

  /usr/bin/python3 tools/report/report.py --vigo build/src/app/vigo --db results/paper.sqlite \
      --out build/report

What the page holds, per database: Table II per method with the paper's figures beside ours
and 95 % Wilson intervals on every rate, the same per environment, rate bars, the
distributions of flight time, path length and replanning time, the failure breakdown with a
top-down map of each failed episode (a thumbnail linking to the full picture) and the command
that replays it, and the provenance (suite digest, seed, code version, host, date, every
method's settings). With several databases, the tables side by side with every difference
marked, and marked significant where a two-proportion z-test gives |z| > 1.96; the success
rates of two databases of the same suite and seed, by McNemar's exact test on the paired
episodes instead (`vigo compare`, p < 0.05).

Everything the page shows comes from the databases and from `vigo table`, `vigo failures` and
`vigo episode --map` (the same code as the command line): nothing here re-derives a rate's
definition or the failure classes. The page needs no network and no server; its pictures are
files beside it (plots/, maps/). The same databases give the same page, byte for byte, except
the generation line at its foot.

Exit codes: 0 ok, 2 bad input (a missing or foreign database, a bad option), 1 a failed
`vigo` call or an unwritable output directory.
"""

import argparse
import concurrent.futures
import json
import math
import os
import sqlite3
import subprocess
import sys

APPLICATION_ID = 0x5649474F  # "VIGO": what `vigo bench` writes into every results database
OUTCOMES = ("success", "collision", "freeze")
Z95 = 1.959963984540054


class InputError(Exception):
    """Bad input: exit 2 with the message."""


def wilson(k, n, z=Z95):
    """The Wilson score interval of k successes in n trials (fractions), (lo, hi)."""
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def two_proportion_z(k1, n1, k2, n2):
    """The pooled two-proportion z statistic of k2/n2 against k1/n1 (0 when undefined)."""
    if n1 == 0 or n2 == 0:
        return 0.0
    p = (k1 + k2) / (n1 + n2)
    se = math.sqrt(p * (1 - p) * (1 / n1 + 1 / n2))
    return 0.0 if se == 0 else (k2 / n2 - k1 / n1) / se


def run_vigo(vigo, args):
    """The JSON a `vigo` subcommand prints; a failed call is an error that names it."""
    cmd = [vigo] + args
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError("'%s' exited with %d: %s" % (" ".join(cmd), proc.returncode,
                                                         proc.stderr.strip()))
    return json.loads(proc.stdout)


def open_db(path):
    if not os.path.isfile(path):
        raise InputError("%s: no such file" % path)
    try:
        con = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
        app_id = con.execute("PRAGMA application_id").fetchone()[0]
    except sqlite3.DatabaseError as e:
        raise InputError("%s: not a SQLite database (%s)" % (path, e))
    if app_id != APPLICATION_ID:
        raise InputError("%s: not a ViGO bench results database (application_id %d)" %
                         (path, app_id))
    return con


def rate_cells(counts, n):
    """Per outcome: count, rate and its Wilson interval, in percent."""
    cells = {}
    for o in OUTCOMES:
        k = counts.get(o, 0)
        lo, hi = wilson(k, n)
        cells[o] = {"k": k, "pct": 100.0 * k / n if n else 0.0, "lo": 100 * lo, "hi": 100 * hi}
    return cells


def load_database(path, vigo, label):
    con = open_db(path)
    exps = con.execute("SELECT suite_name, suite_digest, seed, code_version, host, date, config "
                       "FROM experiments ORDER BY id").fetchall()
    if not exps:
        raise InputError("%s: holds no experiment" % path)
    methods = con.execute("SELECT name, settings FROM methods ORDER BY id").fetchall()
    rows = con.execute(
        "SELECT m.name, e.env, e.run, e.goal, e.outcome, e.flight_time_s, e.path_length_m, "
        "t.plan_median_ms, t.wall_ms, t.frames FROM episodes e JOIN methods m ON m.id = e.method_id "
        "LEFT JOIN timings t ON t.episode_id = e.id ORDER BY m.id, e.env, e.run, e.goal").fetchall()
    con.close()
    if not rows:
        raise InputError("%s: holds no episodes" % path)
    table = run_vigo(vigo, ["table", "--db", path, "--format", "json", "--paper", "--by", "env"])
    failures = run_vigo(vigo, ["failures", "--db", path, "--format", "json"])
    order = list(table["methods"].keys())
    envs = list(table["environments"].keys())
    overall = []
    for name in order:
        t = table["methods"][name]
        entry = {"name": name, "n": t["episodes"], "cells": rate_cells(t, t["episodes"])}
        if "paper" in t:
            p = t["paper"]
            entry["paper"] = rate_cells(p, p["episodes"])
        overall.append(entry)
    by_env = []
    for env in envs:
        ms = table["environments"][env]["methods"]
        by_env.append({"env": env, "methods": [
            {"name": name, "n": ms[name]["episodes"], "cells": rate_cells(ms[name],
                                                                           ms[name]["episodes"])}
            for name in order if name in ms]})
    episodes = [{"method": r[0], "env": r[1], "run": r[2], "goal": r[3],
                 "outcome": OUTCOMES[r[4]], "flight_time_s": r[5], "path_length_m": r[6],
                 "plan_median_ms": r[7], "wall_ms": r[8], "frames": r[9]} for r in rows]
    return {
        "path": path, "label": label, "order": order, "envs": envs, "overall": overall,
        "by_env": by_env, "episodes": episodes, "failures": failures,
        "experiments": [dict(zip(("suite", "suite_digest", "seed", "code_version", "host", "date",
                                  "config"), e)) for e in exps],
        "settings": [{"name": n, "settings": s} for n, s in methods],
    }


# ---------------------------------------------------------------------------------------------
# Plots (matplotlib, Agg: no display). Every figure has fixed metadata so that the same data
# give the same PNG bytes.

PNG_META = {"Software": None}
COLOURS = {"success": "#4c9f70", "collision": "#d0543f", "freeze": "#e0a030"}


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 9, "svg.hashsalt": "vigo"})
    return plt


def plot_rates(plt, db, path):
    groups = [("all", db["overall"])] + [(e["env"], e["methods"]) for e in db["by_env"]]
    names = db["order"]
    fig, axes = plt.subplots(1, len(groups), figsize=(2.3 * len(groups) + 1, 3.2), sharey=True)
    axes = axes if len(groups) > 1 else [axes]
    for ax, (title, methods) in zip(axes, groups):
        by_name = {m["name"]: m for m in methods}
        for i, name in enumerate(names):
            m = by_name.get(name)
            if not m:
                continue
            bottom = 0.0
            for o in OUTCOMES:
                v = m["cells"][o]["pct"]
                ax.bar(i, v, bottom=bottom, color=COLOURS[o], width=0.75,
                       label=o if i == 0 else None)
                bottom += v
        ax.set_title(title)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=60, ha="right", fontsize=7)
        ax.set_ylim(0, 100)
    axes[0].set_ylabel("% of trajectories")
    axes[-1].legend(loc="lower right", fontsize=7, framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path, dpi=90, metadata=PNG_META)
    plt.close(fig)


def plot_distributions(plt, db, path):
    fields = [("flight_time_s", "flight time (s)", False),
              ("path_length_m", "path length (m)", False),
              ("plan_median_ms", "median replanning call (ms)", True)]
    names = db["order"]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
    for ax, (field, title, log) in zip(axes, fields):
        data, labels = [], []
        for name in names:
            vals = [e[field] for e in db["episodes"] if e["method"] == name and e[field] is not None
                    and (field != "plan_median_ms" or e[field] > 0)]
            if vals:
                data.append(vals)
                labels.append(name)
        if data:
            ax.boxplot(data, vert=True, showfliers=True, flierprops={"markersize": 2})
            ax.set_xticks(range(1, len(labels) + 1))
            ax.set_xticklabels(labels, rotation=60, ha="right", fontsize=7)
        if log:
            ax.set_yscale("log")
        ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90, metadata=PNG_META)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# Maps of failed episodes: `vigo episode --map`, then a thumbnail (PIL).

def map_jobs(db, suite_root, per_class):
    """The failed episodes to picture: (key, replay argv, class) in the breakdown's order."""
    suite_file = db["failures"].get("suite_file", "")
    suite = suite_file if os.path.isabs(suite_file) else os.path.join(suite_root, suite_file)
    if not os.path.isfile(suite):
        return [], "the suite file %s is not there (give --suite-root): no maps" % suite
    jobs = []
    for cls, items in db["failures"]["failures"].items():
        taken = {}
        for f in items:
            if per_class >= 0 and taken.get(f["method"], 0) >= per_class:
                continue
            taken[f["method"]] = taken.get(f["method"], 0) + 1
            key = "%s_%s_r%d_g%d" % (f["method"], f["env"], f["run"], f["goal"])
            argv = ["episode", suite, "--env", f["env"], "--goal", str(f["goal"]), "--run",
                    str(f["run"]), "--method", f["method"]]
            jobs.append((key, argv))
    return jobs, None


def make_map(vigo, out_dir, key, argv, cwd):
    """The map of one failed episode (replayed by `vigo episode --map`), kept small: the full
    picture in 64 colours and a 320-pixel-wide thumbnail."""
    big = os.path.join(out_dir, "maps", key + ".png")
    thumb = os.path.join(out_dir, "maps", key + "_thumb.png")
    if not os.path.isfile(big):
        raw = os.path.join(out_dir, "maps", key + ".raw.png")
        proc = subprocess.run([vigo] + argv + ["--map", raw], capture_output=True, text=True,
                              cwd=cwd)
        if proc.returncode != 0:
            raise RuntimeError("'vigo %s' exited with %d: %s" % (" ".join(argv), proc.returncode,
                                                                  proc.stderr.strip()))
        from PIL import Image
        with Image.open(raw) as im:
            rgb = im.convert("RGB")
        rgb.quantize(colors=64).save(big, optimize=True)
        rgb.thumbnail((320, 320))
        rgb.quantize(colors=64).save(thumb, optimize=True)
        os.remove(raw)
    return key


# ---------------------------------------------------------------------------------------------

def paired(a, b):
    """Whether two databases fly the same episodes (one suite and seed): then `vigo compare`
    pairs them episode by episode."""
    ea, eb = a["experiments"][0], b["experiments"][0]
    return ea["suite"] == eb["suite"] and ea["seed"] == eb["seed"]


def paired_p_values(first, db, vigo):
    """McNemar's p of every method name in both databases, from one `vigo compare` call; empty
    when the databases do not fly the same episodes or share no method."""
    common = set(first["order"]) & {m["name"] for m in db["overall"]}
    if not common or not paired(first, db):
        return {}
    compared = run_vigo(vigo, ["compare", first["path"], db["path"], "--format", "json"])
    return {c["method_a"]: c["all"]["p_value"] for c in compared}


def comparison(dbs, vigo):
    """Per method present in every database: each later database's rates against the first.
    The success rate of two databases of the same suite and seed is judged by McNemar's exact
    test on the paired episodes (`vigo compare`); every other difference by the two-proportion
    z-test."""
    first = dbs[0]
    p_values = [paired_p_values(first, db, vigo) for db in dbs[1:]]
    rows = []
    for name in first["order"]:
        base = next(m for m in first["overall"] if m["name"] == name)
        cols = []
        for db, ps in zip(dbs[1:], p_values):
            other = next((m for m in db["overall"] if m["name"] == name), None)
            if other is None:
                cols.append(None)
                continue
            cell = {}
            for o in OUTCOMES:
                z = two_proportion_z(base["cells"][o]["k"], base["n"], other["cells"][o]["k"],
                                     other["n"])
                cell[o] = {"pct": other["cells"][o]["pct"],
                           "delta": other["cells"][o]["pct"] - base["cells"][o]["pct"],
                           "significant": abs(z) > Z95, "z": z}
            if name in ps:
                cell["success"]["significant"] = ps[name] < 0.05
                cell["success"]["p"] = ps[name]
            cols.append(cell)
        rows.append({"name": name, "base": base, "cols": cols})
    return rows


def main(argv):
    ap = argparse.ArgumentParser(description="A static HTML report of ViGO bench databases.")
    ap.add_argument("--vigo", required=True, help="the vigo binary")
    ap.add_argument("--db", action="append", required=True, help="a results database (repeat)")
    ap.add_argument("--label", action="append", default=[],
                    help="a name for each database, in order (default: its file name)")
    ap.add_argument("--out", required=True, help="output directory (index.html, plots/, maps/)")
    ap.add_argument("--maps-per-class", type=int, default=-1,
                    help="at most this many maps per method and failure class (-1: all, 0: none)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel replays for the maps")
    ap.add_argument("--suite-root", default=".",
                    help="the directory the recorded suite paths are relative to")
    ap.add_argument("--template", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                       "report.html.j2"))
    a = ap.parse_args(argv)
    if a.jobs < 1 or a.jobs > 256:
        raise InputError("--jobs: expected 1..256, got %d" % a.jobs)
    if a.label and len(a.label) != len(a.db):
        raise InputError("--label: %d labels for %d databases" % (len(a.label), len(a.db)))
    labels = a.label or [os.path.basename(p) for p in a.db]
    if len(set(labels)) != len(labels):
        raise InputError("--label: databases need distinct labels (%s)" % ", ".join(labels))
    dbs = [load_database(p, a.vigo, l) for p, l in zip(a.db, labels)]

    import jinja2  # imported once the input is known to be good
    for sub in ("plots", "maps"):
        os.makedirs(os.path.join(a.out, sub), exist_ok=True)
    plt = pyplot()
    for i, db in enumerate(dbs):
        db["id"] = "db%d" % (i + 1)
        db["rates_png"] = "plots/%s_rates.png" % db["id"]
        db["dist_png"] = "plots/%s_distributions.png" % db["id"]
        plot_rates(plt, db, os.path.join(a.out, db["rates_png"]))
        plot_distributions(plt, db, os.path.join(a.out, db["dist_png"]))
        db["maps"], db["maps_note"] = set(), None
        if a.maps_per_class != 0:
            jobs, db["maps_note"] = map_jobs(db, a.suite_root, a.maps_per_class)
            with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
                for key in pool.map(lambda j: make_map(a.vigo, a.out, j[0], j[1], a.suite_root),
                                    jobs):
                    db["maps"].add(key)
        for cls, items in db["failures"]["failures"].items():
            for f in items:
                f["key"] = "%s_%s_r%d_g%d" % (f["method"], f["env"], f["run"], f["goal"])
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.dirname(a.template)),
                             autoescape=True, trim_blocks=True, lstrip_blocks=True,
                             undefined=jinja2.StrictUndefined)
    page = env.get_template(os.path.basename(a.template)).render(
        dbs=dbs, comparison=comparison(dbs, a.vigo) if len(dbs) > 1 else None, outcomes=OUTCOMES,
        classes=dbs[0]["failures"]["classes"])
    with open(os.path.join(a.out, "index.html"), "w") as f:
        f.write(page)
    print("report: %s" % os.path.join(a.out, "index.html"))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print("vigo report: error: %s" % e, file=sys.stderr)
        sys.exit(2)
    except (RuntimeError, OSError) as e:
        print("vigo report: error: %s" % e, file=sys.stderr)
        sys.exit(1)
