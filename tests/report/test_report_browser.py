#!/usr/bin/python3
"""`vigo report` in a real browser: a small database made by `vigo bench`, its report (two
databases, so the comparison is drawn too), then headless Chromium loads the page, dumps the
DOM and takes a screenshot. Passes when the page loaded without console errors, every picture
on it loaded, the tables hold the cells `vigo table` gives, the failure list links a map for
each failed episode with its replay command, and the screenshot is not blank.

Usage: test_report_browser.py VIGO SOURCE_DIR WORK_DIR
"""

import html.parser
import json
import os
import shutil
import subprocess
import sys

CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                  "--no-first-run", "--disable-extensions", "--enable-logging=stderr", "--v=0",
                  "--virtual-time-budget=10000"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, **kw):
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if proc.returncode != 0:
        fail("%s exited %d\n%s%s" % (" ".join(cmd), proc.returncode, proc.stdout, proc.stderr))
    return proc


class Cells(html.parser.HTMLParser):
    """The text of every <td>/<th> per table id, the img sources and the links."""

    def __init__(self):
        super().__init__()
        self.tables, self.current, self.cell, self.imgs, self.links = {}, None, None, [], []
        self.selfcheck, self.in_selfcheck = "", False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.current = a.get("id", "table%d" % len(self.tables))
            self.tables[self.current] = []
        elif tag == "tr" and self.current:
            self.tables[self.current].append([])
        elif tag in ("td", "th") and self.current:
            self.cell = ""
        elif tag == "img":
            self.imgs.append(a.get("src"))
        elif tag == "a" and "href" in a:
            self.links.append(a["href"])
        elif a.get("id") == "selfcheck":
            self.in_selfcheck = True

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None and self.current:
            self.tables[self.current][-1].append(" ".join(self.cell.split()))
            self.cell = None
        elif tag == "table":
            self.current = None
        elif tag == "p":
            self.in_selfcheck = False

    def handle_data(self, data):
        if self.cell is not None:
            self.cell += data
        if self.in_selfcheck:
            self.selfcheck += data


def main():
    vigo, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    chromium = shutil.which("chromium")
    if not chromium:
        fail("chromium is not installed (tools/bootstrap.sh installs it)")
    db = os.path.join(work, "small.sqlite")
    run([vigo, "bench", os.path.join(source, "tests/data/failures_suite.yaml"), "--methods",
         "straight,ego", "--runs", "2", "--jobs", "2", "-q", "--db", db])
    out = os.path.join(work, "report")
    run([vigo, "report", "--db", db, "--db", db, "--label", "first", "--label", "second",
         "--out", out, "--jobs", "2"])
    page = "file://" + os.path.abspath(os.path.join(out, "index.html"))
    shot = os.path.join(work, "screenshot.png")
    dom = run([chromium] + CHROMIUM_FLAGS + ["--dump-dom", page])
    run([chromium] + CHROMIUM_FLAGS + ["--window-size=1280,1600", "--screenshot=" + shot, page],
        cwd=work)

    # No console errors (a script error, a picture that failed to load).
    errors = [l for l in dom.stderr.splitlines()
              if "CONSOLE" in l and ("Uncaught" in l or "Failed to load" in l or "Error" in l)]
    if errors:
        fail("console errors:\n" + "\n".join(errors))
    p = Cells()
    p.feed(dom.stdout)
    if "broken=0" not in p.selfcheck or "images=0" in p.selfcheck:
        fail("pictures did not load: selfcheck '%s'" % p.selfcheck)

    # Table II holds the rates `vigo table` prints, for both methods.
    table = json.loads(run([vigo, "table", "--db", db, "--format", "json"]).stdout)
    rows = {r[0]: r for r in p.tables.get("db1-table2", []) if r}
    for name, t in table["methods"].items():
        if name not in rows:
            fail("Table II has no row for %s: %s" % (name, sorted(rows)))
        want = "%.2f %%" % (100.0 * t["success"] / t["episodes"])
        if not rows[name][2].startswith(want):
            fail("%s success cell '%s', expected %s" % (name, rows[name][2], want))
        if rows[name][1] != str(t["episodes"]):
            fail("%s trajectories cell '%s', expected %d" % (name, rows[name][1], t["episodes"]))
    if "[" not in rows["ego"][2]:
        fail("no Wilson interval in '%s'" % rows["ego"][2])
    if rows["ego"][3] == "–" or rows["straight"][3] != "–":
        fail("the paper's figures: ego '%s', straight '%s'" % (rows["ego"][3], rows["straight"][3]))
    # The comparison of a database with itself: every difference is zero.
    comp = p.tables.get("comparison-table", [])
    if len(comp) != 2 + len(table["methods"]) or any("(+0.00)" not in c for c in comp[2][4:]):
        fail("comparison table: %s" % comp)

    # Each failed episode: a map thumbnail linking to the full map, and its replay command.
    failures = json.loads(run([vigo, "failures", "--db", db, "--format", "json"]).stdout)
    n_failed = sum(len(v) for v in failures["failures"].values())
    if n_failed == 0:
        fail("the test database has no failed episode")
    maps = [l for l in p.links if l.startswith("maps/")]
    thumbs = [s for s in p.imgs if s and s.endswith("_thumb.png")]
    if len(maps) != 2 * n_failed or len(thumbs) != 2 * n_failed:
        fail("%d failed episodes (in two databases), %d map links, %d thumbnails" %
             (n_failed, len(maps), len(thumbs)))
    for l in maps:
        if not os.path.isfile(os.path.join(out, l)):
            fail("map link %s points to no file" % l)
    replay = next(iter(failures["failures"].values()))[0]["replay"]
    if replay not in dom.stdout:
        fail("the replay command '%s' is not on the page" % replay)

    # The screenshot shows a page, not a blank window.
    from PIL import Image
    with Image.open(shot) as im:
        colours = im.convert("RGB").getcolors(maxcolors=1 << 20)
    if im.size != (1280, 1600) or colours is None or len(colours) < 50:
        fail("screenshot %s looks blank (%s colours)" % (shot, None if colours is None else len(colours)))
    print("ok: %d episodes, %d failed with maps, screenshot %s" % (len(rows), n_failed, shot))


if __name__ == "__main__":
    main()
