#!/usr/bin/python3
"""Pictures of a ViGO bench results database (the SQLite file `vigo bench` writes).

Usage: /usr/bin/python3 tools/plot_bench.py DB.sqlite [--out DIR]

Writes into DIR (default: the database's folder):
  rates_overall.png   stacked collision / freeze / success rates per method, with the paper's
                      Table II figures beside ours (hatched bars) for the methods it reports
  rates_by_env.png    the same per environment (ours only; the paper gives no breakdown)
  planner_times.png   per-episode planner time distributions per method: the median planning
                      call (timings.plan_median_ms) and the total planner time (timings.planning_ms)

Methods appear in the order ego, vigo_no_vision, vigo_no_rh, vigo, then the others by name.
Exit codes: 0 ok, 2 bad input (missing file, not a ViGO bench database, no episodes).
"""

import argparse
import os
import sqlite3
import sys

plt = None  # matplotlib.pyplot, imported once the input is known to be good (it is slow)


def import_pyplot():
    global plt
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot

    plt = matplotlib.pyplot

APPLICATION_ID = 0x5649474F  # "VIGO", see src/bench/result_store.h
REQUIRED_TABLES = ("experiments", "methods", "enums", "episodes", "timings")
PAPER_ORDER = ("ego", "vigo_no_vision", "vigo_no_rh", "vigo", "vigo_fake")
# Table II of the paper (percent of 420 trajectories): collision, freeze, success.
PAPER_TABLE_II = {
    "ego": (31.67, 2.14, 66.19),
    "vigo_no_vision": (34.52, 0.95, 64.53),
    "vigo_no_rh": (7.14, 4.76, 88.10),
    "vigo": (1.43, 5.95, 92.62),
    # The paper's simulated ViGO used the authors' ground-truth detector: vigo_fake's reference.
    "vigo_fake": (1.43, 5.95, 92.62),
}
OUTCOMES = ((1, "collision", "#d62728"), (2, "freeze", "#ff7f0e"), (0, "success", "#2ca02c"))


class BadInput(Exception):
    pass


def method_order(names):
    first = [m for m in PAPER_ORDER if m in names]
    return first + sorted(m for m in names if m not in PAPER_ORDER)


def open_database(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    try:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        app_id = db.execute("PRAGMA application_id").fetchone()[0]
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.DatabaseError as e:
        raise BadInput(f"{path}: not a ViGO bench database ({e})")
    if app_id != APPLICATION_ID or not all(t in tables for t in REQUIRED_TABLES):
        raise BadInput(f"{path}: not a ViGO bench database (application_id {app_id:#x}, tables {sorted(tables)})")
    return db


def read_episodes(db, path):
    rows = db.execute(
        "SELECT m.name, e.env, e.outcome, t.plan_median_ms, t.planning_ms "
        "FROM episodes e JOIN methods m ON m.id = e.method_id "
        "LEFT JOIN timings t ON t.episode_id = e.id ORDER BY m.name, e.env, e.run, e.goal").fetchall()
    if not rows:
        raise BadInput(f"{path}: the database holds no episodes")
    return rows


def rates(rows):
    """{method: (collision %, freeze %, success %, episodes)}"""
    out = {}
    for m in sorted({r[0] for r in rows}):
        mine = [r for r in rows if r[0] == m]
        n = len(mine)
        out[m] = tuple(100.0 * sum(1 for r in mine if r[2] == v) / n for v, _, _ in OUTCOMES) + (n,)
    return out


def stacked(ax, x, values, width, hatch=None, alpha=1.0, labels=False):
    bottom = [0.0] * len(x)
    for k, (_, name, colour) in enumerate(OUTCOMES):
        h = [v[k] for v in values]
        ax.bar(x, h, width, bottom=bottom, color=colour, alpha=alpha, hatch=hatch, edgecolor="black",
               linewidth=0.5, label=name if labels else None)
        bottom = [b + v for b, v in zip(bottom, h)]


def plot_overall(rows, out_dir):
    r = rates(rows)
    methods = method_order(r.keys())
    fig, ax = plt.subplots(figsize=(max(5.0, 1.6 * len(methods) + 2), 4.5))
    xs = list(range(len(methods)))
    with_paper = any(m in PAPER_TABLE_II for m in methods)
    w = 0.38 if with_paper else 0.6
    ours_x = [x - w / 2 if methods[x] in PAPER_TABLE_II else x for x in xs]
    stacked(ax, ours_x, [r[m] for m in methods], w, labels=True)
    for x, m in zip(ours_x, methods):
        ax.text(x, 101, f"{r[m][2]:.1f}%\n(n={r[m][3]})", ha="center", va="bottom", fontsize=8)
    paper = [m for m in methods if m in PAPER_TABLE_II]
    if paper:
        px = [methods.index(m) + w / 2 for m in paper]
        stacked(ax, px, [PAPER_TABLE_II[m] for m in paper], w, hatch="//", alpha=0.45)
        for x, m in zip(px, paper):
            ax.text(x, 101, f"{PAPER_TABLE_II[m][2]:.1f}%\npaper", ha="center", va="bottom", fontsize=8)
    ax.set_xticks(xs)
    ax.set_xticklabels(methods, rotation=15)
    ax.set_ylim(0, 118)
    ax.set_ylabel("episodes (%)")
    ax.set_title("Outcomes per method")
    handles, labels = ax.get_legend_handles_labels()
    if paper:
        from matplotlib.patches import Patch

        handles.append(Patch(facecolor="white", hatch="//", edgecolor="black"))
        labels.append("paper (Table II)")
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, framealpha=0.9)
    fig.tight_layout()
    path = os.path.join(out_dir, "rates_overall.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_by_env(rows, out_dir):
    envs = sorted({r[1] for r in rows})
    methods = method_order({r[0] for r in rows})
    fig, axes = plt.subplots(1, len(envs), figsize=(max(4.0, 1.0 * len(methods) + 1.5) * len(envs), 4.2),
                             squeeze=False, sharey=True)
    for i, env in enumerate(envs):
        ax = axes[0][i]
        r = rates([row for row in rows if row[1] == env])
        present = [m for m in methods if m in r]
        stacked(ax, list(range(len(present))), [r[m] for m in present], 0.6, labels=(i == 0))
        ax.set_xticks(list(range(len(present))))
        ax.set_xticklabels(present, rotation=30, ha="right", fontsize=8)
        ax.set_title(env)
        ax.set_ylim(0, 105)
    axes[0][0].set_ylabel("episodes (%)")
    axes[0][0].legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    path = os.path.join(out_dir, "rates_by_env.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_times(rows, out_dir):
    methods = method_order({r[0] for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(max(6.0, 2.2 * len(methods) + 2), 4.2))
    for ax, col, title in ((axes[0], 3, "median planning call per episode (ms)"),
                           (axes[1], 4, "total planner time per episode (ms)")):
        data = [[r[col] for r in rows if r[0] == m and r[col] is not None] for m in methods]
        shown = [d if d else [0.0] for d in data]
        ax.boxplot(shown, showfliers=True)
        ax.set_xticks(list(range(1, len(methods) + 1)))
        ax.set_xticklabels(methods, rotation=15, fontsize=8)
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, "planner_times.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv):
    ap = argparse.ArgumentParser(description="Plot a ViGO bench results database.")
    ap.add_argument("db", help="results database (SQLite) written by `vigo bench`")
    ap.add_argument("--out", help="output directory (default: the database's folder)")
    args = ap.parse_args(argv)
    try:
        db = open_database(args.db)
        rows = read_episodes(db, args.db)
        out_dir = args.out or os.path.dirname(os.path.abspath(args.db))
        os.makedirs(out_dir, exist_ok=True)
        import_pyplot()
        for path in (plot_overall(rows, out_dir), plot_by_env(rows, out_dir), plot_times(rows, out_dir)):
            print(path)
    except BadInput as e:
        print(f"plot_bench: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"plot_bench: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
