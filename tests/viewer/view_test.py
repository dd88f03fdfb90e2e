#!/usr/bin/env python3
"""posegeo view in a real browser (issue 14): headless Chromium opens every scene's page.

Checks, per scene: no console errors; the page's state (#frame=K, <script id="posegeo-state">)
against independent sources: `posegeo fk` / `fk --global` for the drawn joint positions (1e-6),
`posegeo distance` for the lengths, numpy's own classical MDS of `posegeo matrix` for the
embedding, the hand-made knn files for the neighbours; a screenshot of each scene is neither
blank nor clipped (pixel statistics). Exit 77 (skipped) when the page or Chromium is missing.

usage: view_test.py POSEGEO CHROMIUM WORKDIR [DATA_DIR]
"""
import html
import json
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Browser  # noqa: E402

POSEGEO, CHROMIUM, WORK = sys.argv[1:4]
DATA = sys.argv[4] if len(sys.argv) > 4 else os.environ.get("POSEGEO_DATA", "")
if not DATA:  # as the library looks for it (README, Data)
    DATA = next((d for d in ("data/cmu", "../shared/data/cmu") if os.path.isdir(d)), "")
FAILURES = []
TOL = 1e-6


def fail(msg):
    FAILURES.append(msg)
    print("FAIL:", msg, flush=True)


def check(cond, msg):
    if not cond:
        fail(msg)
    return cond


def run(*args, code=0):
    p = subprocess.run([POSEGEO, *args], capture_output=True, text=True)
    if p.returncode != code:
        raise SystemExit(f"posegeo {' '.join(args)}: exit {p.returncode}, expected {code}\n{p.stderr}")
    return p


def posegeo_json(*args):
    return json.loads(run(*args, "--json").stdout)


def dump_dom_state(page, frame):
    """The documented hook: chromium --headless --dump-dom 'file:///...#frame=K'."""
    url = f"file://{os.path.abspath(page)}#frame={frame}"
    profile = os.path.join(WORK, "profile-dump-dom")
    p = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                        "--no-first-run", f"--user-data-dir={profile}", "--dump-dom", url],
                       capture_output=True, text=True, timeout=90)
    shutil.rmtree(profile, ignore_errors=True)
    m = re.search(r'<script type="application/json" id="posegeo-state">(.*?)</script>', p.stdout, re.S)
    return json.loads(html.unescape(m.group(1))) if m else None


STATE_JS = "(e => e ? e.textContent : null)(document.getElementById('posegeo-state'))"


def state_of(browser, page, frame):
    text, console = browser.open(f"file://{os.path.abspath(page)}#frame={frame}", expression=STATE_JS)
    check(not console, f"{page}#frame={frame}: console: {console}")
    if not check(text is not None, f"{page}#frame={frame}: no posegeo-state element"):
        return None
    s = json.loads(text)
    check(s.get("errors") == [], f"{page}#frame={frame}: page errors {s.get('errors')}")
    return s


def screenshot(browser, page, png, frame):
    _, console = browser.open(f"file://{os.path.abspath(page)}#frame={frame}", screenshot=png)
    check(not console, f"{png}: console: {console}")
    return os.path.exists(png)


def close(a, b, what, tol=TOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    if not check(a.shape == b.shape, f"{what}: shape {a.shape} vs {b.shape}"):
        return
    err = float(np.max(np.abs(a - b))) if a.size else 0.0
    check(err <= tol, f"{what}: max difference {err:g} > {tol:g}")


def fk(*args):
    j = posegeo_json("fk", *args)
    return j["joints"], [f["positions"] for f in j["frames"]]


def pixel_check(png, name):
    from PIL import Image
    im = np.asarray(Image.open(png).convert("RGB")).astype(int)
    h, w, _ = im.shape
    check(im.std() > 5, f"{name}: the screenshot is blank (std {im.std():.2f})")
    sat = (im.max(axis=2) - im.min(axis=2)) > 80  # the skeletons and points; grid, text, background are grey
    frac = sat.mean()
    check(frac > 0.001, f"{name}: only {frac:.4%} of the screenshot is drawn skeleton or points")
    if sat.any():
        ys, xs = np.nonzero(sat)
        margin = min(xs.min(), ys.min(), w - 1 - xs.max(), h - 1 - ys.max())
        check(margin >= 3, f"{name}: the drawing touches the edge of the page (margin {margin} px): clipped")
    print(f"  {name}: {w}x{h}, drawn {frac:.2%}, std {im.std():.1f}", flush=True)


def main():
    t0 = time.time()
    os.makedirs(WORK, exist_ok=True)
    if not os.path.exists(CHROMIUM):
        print(f"skipped: {CHROMIUM} not found (scripts/install-deps installs chromium)")
        return 77
    probe = subprocess.run([POSEGEO, "view", "motion", "x.amc", "--out", os.path.join(WORK, "probe.html")],
                           capture_output=True, text=True)
    if "not built" in probe.stderr:
        print("skipped:", probe.stderr.strip())
        return 77
    check(probe.returncode == 3 or probe.returncode == 2, f"view of a missing file: exit {probe.returncode}")
    if not DATA or not os.path.isdir(DATA):
        raise SystemExit(f"the CMU data is missing ({DATA!r}); set POSEGEO_DATA or put it at ../shared/data/cmu")
    D16 = os.path.join(DATA, "subjects", "16")
    asf, walk, run_ = os.path.join(D16, "16.asf"), os.path.join(D16, "16_15.amc.gz"), os.path.join(D16, "16_35.amc.gz")
    here = os.path.dirname(os.path.abspath(__file__))
    # A real BVH (tests/data/README.md); mini.bvh has a varying non-root position channel.
    mini_bvh = os.path.join(here, "..", "data", "bvh", "mocapbank_walk.bvh")
    W = lambda n: os.path.join(WORK, n)

    # ---- pages
    run("view", "motion", "--asf", asf, run_, walk, "--out", W("motion.html"))
    run("view", "motion", mini_bvh, "--out", W("bvh.html"))
    run("view", "between", "--asf", asf, f"{run_}@0", f"{run_}@60", "--out", W("between.html"))
    run("view", "embedding", "--asf", asf, walk, run_, "--metric", "geodesic-approx", "--fps", "12",
        "--out", W("embedding.html"))
    # knn output files with planted distances, in the format of cli.md (knn; absolute file names):
    # queries = database rows 0, 1, 2; k = 2. Files that knn itself wrote: tests/journeys.
    rows = [(0, run_, 0), (1, run_, 20), (2, run_, 40), (3, run_, 60), (4, walk, 0), (5, walk, 30)]
    with open(W("nn.rows.tsv"), "w") as f:
        f.write("row\tfile\tindex\ttime\ttrial\tlabel\n" +
                "".join(f"{r}\t{os.path.abspath(p)}\t{i}\t{i / 120}\tx\t\n" for r, p, i in rows))
    idx = np.array([[1, 4], [3, 0], [4, 0]], dtype=np.int64)
    dist = np.array([[1.5, 2.25], [0.5, 3.0], [0.125, 7.0]])
    np.save(W("nn.indices.npy"), idx)
    np.save(W("nn.distances.npy"), dist)
    run("view", "neighbours", "--asf", asf, "--knn", W("nn"), "--metric", "geodesic-approx", "--out", W("nn.html"))
    # Bad knn files: bad input, exit 3, page untouched.
    np.save(W("bad.indices.npy"), idx.astype(float))
    shutil.copy(W("nn.distances.npy"), W("bad.distances.npy"))
    shutil.copy(W("nn.rows.tsv"), W("bad.rows.tsv"))
    p = run("view", "neighbours", "--asf", asf, "--knn", W("bad"), "--out", W("bad.html"), code=3)
    check("bad.indices.npy" in p.stderr and "int64" in p.stderr, f"bad indices message: {p.stderr.strip()}")
    check(not os.path.exists(W("bad.html")), "a failed view wrote its page")
    np.save(W("bad.indices.npy"), np.array([[1, 6]], dtype=np.int64))
    np.save(W("bad.distances.npy"), np.array([[1.0, 2.0]]))
    p = run("view", "neighbours", "--asf", asf, "--knn", W("bad"), "--out", W("bad.html"), code=3)
    check("row number 6" in p.stderr, f"out-of-range row message: {p.stderr.strip()}")
    run("view", "between", "--asf", asf, f"{run_}@0", "--out", W("bad.html"), code=2)

    for page in ["motion", "bvh", "between", "embedding", "nn"]:
        text = open(W(page + ".html"), encoding="utf-8").read()
        check(not re.search(r"<(script|img|iframe)[^>]*\bsrc\s*=|<link\b|@import|url\(\s*['\"]?(https?:)?//", text, re.I),
              f"{page}.html refers to an outside resource")

    # ---- one headless Chromium for every page
    jobs = {"motion": (W("motion.html"), 5), "motion_last": (W("motion.html"), 10**6), "bvh": (W("bvh.html"), 1),
            # Clamped without 32-bit wrap (k | 0 made 2^31 frame 0); negative or non-numeric: frame 0.
            "motion_2p31": (W("motion.html"), 2**31), "motion_negative": (W("motion.html"), -5),
            "motion_text": (W("motion.html"), "abc"),
            "between": (W("between.html"), 4), "embedding": (W("embedding.html"), 7),
            "embedding_run": (W("embedding.html"), 60), "nn": (W("nn.html"), 1)}
    shots = {"motion": (W("motion.html"), 40), "between": (W("between.html"), 5),
             "embedding": (W("embedding.html"), 7), "neighbours": (W("nn.html"), 0)}
    print(f"  pages written in {time.time() - t0:.1f} s", flush=True)
    browser = Browser(CHROMIUM)
    try:
        states = {k: state_of(browser, page, frame) for k, (page, frame) in jobs.items()}
        for k, (page, frame) in shots.items():
            png = W(f"{k}.png")
            if os.path.exists(png):
                os.remove(png)
            if check(screenshot(browser, page, png, frame), f"{k}: no screenshot written"):
                pixel_check(png, k)
    finally:
        browser.close()
    print(f"  browser done at {time.time() - t0:.1f} s", flush=True)
    s = dump_dom_state(W("bvh.html"), 1)
    if check(s is not None, "--dump-dom: no posegeo-state element"):
        check(s["positions"] == states["bvh"]["positions"] and s["frame"] == 1, "--dump-dom state differs")

    # ---- motion: global F of both motions, as fk --global
    s = states["motion"]
    if s:
        names, pos = fk("--asf", asf, run_, "--frames", "5", "--global")
        n = [posegeo_json("info", "--asf", asf, f)["motion"]["frames"] for f in (run_, walk)]
        check(s["scene"] == "motion" and s["frame"] == 5, f"motion state: {s['scene']} frame {s['frame']}")
        check(s["frameCount"] == max(n), f"motion frameCount {s['frameCount']} vs the longer motion's {n}")
        check(s["joints"] == names, "motion joints differ from fk's")
        close(s["positions"], pos[0], "motion positions vs fk --global")
        _, pos2 = fk("--asf", asf, walk, "--frames", str(s["actors"][1]["frame"]), "--global")
        close(s["actors"][1]["positions"], pos2[0], "second motion vs fk --global")
    s = states["motion_last"]
    if s:
        check(s["frame"] == s["frameCount"] - 1, "a frame past the end shows the last frame")
        check(s["actors"][0]["frame"] == n[0] - 1, "the shorter motion stays at its last frame")
        _, pos = fk("--asf", asf, run_, "--frames", str(n[0] - 1), "--global")
        close(s["positions"], pos[0], "last frame vs fk --global")
        _, pos = fk("--asf", asf, walk, "--frames", str(n[1] - 1), "--global")
        close(s["actors"][1]["positions"], pos[0], "the longer motion's last frame vs fk --global")
    s = states["motion_2p31"]
    if s:
        check(s["frame"] == s["frameCount"] - 1, f"#frame=2147483648 shows frame {s['frame']}, not the last")
    _, pos = fk("--asf", asf, run_, "--frames", "0", "--global")
    for key in ("motion_negative", "motion_text"):
        s = states[key]
        if s:
            check(s["frame"] == 0, f"{key}: shows frame {s['frame']}, not 0")
            close(s["positions"], pos[0], f"{key}: frame 0 vs fk --global")
    s = states["bvh"]
    if s:
        names, pos = fk(mini_bvh, "--frames", "1", "--global")
        check(s["joints"] == names, "bvh joints differ from fk's")
        close(s["positions"], pos[0], "bvh positions vs fk --global")

    # ---- between: the curves as written by `posegeo geodesic`, lengths as `distance`
    s = states["between"]
    if s:
        run("geodesic", "--asf", asf, f"{run_}@0", f"{run_}@60", "--out", W("g.amc"))
        run("geodesic", "--asf", asf, f"{run_}@0", f"{run_}@60", "--line", "--out", W("l.amc"))
        _, g = fk("--asf", asf, W("g.amc"), "--frames", "4", "--global")
        _, l = fk("--asf", asf, W("l.amc"), "--frames", "4", "--global")
        check(s["scene"] == "between" and s["frameCount"] == 11, f"between: frameCount {s['frameCount']}")
        close(s["positions"], g[0], "geodesic frame 4 vs fk of posegeo geodesic's AMC")
        close(s["actors"][0]["positions"], l[0], "line frame 4 vs fk of posegeo geodesic --line's AMC")
        d = posegeo_json("distance", "--asf", asf, f"{run_}@0", f"{run_}@60", "--metric", "position,geodesic")
        close(s["length_line"], d["geodesic"]["line_length"], "length_line", 1e-9)
        close(s["length_geodesic"], d["geodesic"]["length"], "length_geodesic", 1e-9)
        close(s["ratio"], d["geodesic"]["ratio"], "ratio", 1e-12)
        close(s["bound"], d["distances"]["position"], "bound", 1e-9)
        check(s["length_geodesic"] <= s["length_line"] + 1e-9 and s["bound"] <= s["length_geodesic"] + 1e-9,
              "bound <= L(geodesic) <= L(line)")

    # ---- embedding: numpy's classical MDS of posegeo matrix's D, poses as fk (pose-only)
    run("matrix", "--asf", asf, walk, run_, "--metric", "geodesic-approx", "--fps", "12", "--out", W("D.npy"),
        "--labels", W("rows.tsv"))
    D = np.load(W("D.npy"))
    labels = [l.split("\t") for l in open(W("rows.tsv")).read().splitlines()[1:]]
    n = len(D)
    J = np.eye(n) - 1.0 / n
    w, V = np.linalg.eigh(-0.5 * J @ (D * D) @ J)
    X = V[:, ::-1][:, :2] * np.sqrt(np.maximum(w[::-1][:2], 0))
    for key, k in (("embedding", 7), ("embedding_run", 60)):
        s = states[key]
        if not s:
            continue
        check(s["frameCount"] == n, f"embedding frameCount {s['frameCount']} vs {n} rows of matrix")
        # `file` is relative to the rows file's own folder (docs/cli.md)
        file, index = os.path.normpath(os.path.join(os.path.dirname(W("rows.tsv")), labels[k][1])), int(labels[k][2])
        check(s["point"]["index"] == index and s["point"]["motion"] == os.path.basename(file),
              f"point {k}: {s['point']} vs rows.tsv {file}@{index}")
        close(np.abs(s["point"]["xy"]), np.abs(X[k]), f"MDS point {k} vs numpy", 1e-6 * max(1.0, np.abs(X).max()))
        _, pos = fk("--asf", asf, file, "--frames", str(index))
        close(s["positions"], pos[0], f"embedding pose {k} vs fk")

    # ---- neighbours: the hand-made files, poses as fk (pose-only)
    s = states["nn"]
    if s:
        check(s["scene"] == "neighbours" and s["frameCount"] == 3, f"neighbours frameCount {s['frameCount']}")
        _, q = fk("--asf", asf, run_, "--frames", "20")
        close(s["positions"], q[0], "query 1 (row 1) vs fk")
        got = [(nb["row"], nb["index"], nb["distance"]) for nb in s["neighbours"]]
        check(got == [(3, 60, 0.5), (0, 0, 3.0)], f"neighbours of query 1: {got}")
        _, p3 = fk("--asf", asf, run_, "--frames", "60")
        close(s["neighbours"][0]["positions"], p3[0], "neighbour row 3 vs fk")

    print(f"view_test: {len(FAILURES)} failures, {time.time() - t0:.1f} s")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
