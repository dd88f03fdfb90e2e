#!/usr/bin/env python3
"""Journeys (ctest -L journeys): chains of commands a user runs, on real files, each command fed
the files the one before it wrote (never hand-made stand-ins).

usage: journeys.py CASE      (POSEGEO_CLI, POSEGEO_CHROMIUM, POSEGEO_DATA or ../shared/data/cmu,
                              PYTHONPATH with the built module, in the environment)

Every check compares with an independent source: the files the previous command wrote, read by
numpy; `posegeo matrix` against `posegeo knn` on the same rows; numpy's own MDS.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "viewer"))
from cdp import Browser  # noqa: E402

POSEGEO = os.environ["POSEGEO_CLI"]
CHROMIUM = os.environ.get("POSEGEO_CHROMIUM", "/usr/bin/chromium")
DATA = os.environ.get("POSEGEO_DATA") or next(
    (d for d in (os.path.join(ROOT, "data/cmu"), os.path.join(ROOT, "../shared/data/cmu")) if os.path.isdir(d)), None)
if not DATA or not os.path.isfile(os.path.join(DATA, "manifest.tsv")):
    raise SystemExit("journeys: no CMU data (POSEGEO_DATA, ./data/cmu, ../shared/data/cmu): the journeys need it")
D16 = os.path.join(os.path.abspath(DATA), "subjects", "16")
BVH = os.path.join(ROOT, "tests", "data", "bvh", "pymo_meredith_walk.bvh")


def run(*args, cwd=None, code=0):
    p = subprocess.run([POSEGEO, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if p.returncode != code:
        raise AssertionError(f"posegeo {' '.join(map(str, args))}: exit {p.returncode}, expected {code}\n{p.stderr}")
    return p


def run_json(*args, cwd=None):
    return json.loads(run(*args, "--json", cwd=cwd).stdout)


STATE_JS = "(e => e ? e.textContent : null)(document.getElementById('posegeo-state'))"


def page_data(page):
    """The scene data a page embeds (what `posegeo view` wrote into it)."""
    text = open(page, encoding="utf-8").read()
    m = re.search(r'<script type="application/json" id="posegeo-data">(.*?)</script>', text, re.S)
    assert m, f"{page}: no posegeo-data"
    return json.loads(m.group(1))


def page_states(page, frames):
    """The page's documented state (#frame=K, or a hash such as 'page=2&frame=0') in headless
    Chromium, with no console or page errors."""
    b = Browser(CHROMIUM)
    try:
        out = []
        for k in frames:
            h = k if isinstance(k, str) else f"frame={k}"
            text, console = b.open(f"file://{os.path.abspath(page)}#{h}", expression=STATE_JS)
            assert not console, f"{page}#frame={k}: console: {console}"
            assert text is not None, f"{page}#frame={k}: no posegeo-state"
            s = json.loads(text)
            assert s.get("errors") == [], f"{page}#frame={k}: page errors {s.get('errors')}"
            out.append(s)
        return out
    finally:
        b.close()


def relpath_from(folder, path):
    return os.path.relpath(path, folder)


def check_neighbour_page(page, prefix, queries):
    """The page's neighbour distances are PREFIX.distances.npy's, bit for bit; rows as PREFIX.indices.npy."""
    idx = np.load(prefix + ".indices.npy")
    dist = np.load(prefix + ".distances.npy")
    states = page_states(page, range(queries))
    for q, s in enumerate(states):
        assert s["scene"] == "neighbours", s["scene"]
        got_rows = [nb["row"] for nb in s["neighbours"]]
        got = np.array([nb["distance"] for nb in s["neighbours"]])
        assert got_rows == idx[q].tolist(), f"query {q}: rows {got_rows} vs {idx[q].tolist()}"
        assert np.array_equal(got, dist[q]), f"query {q}: distances {got.tolist()} vs {dist[q].tolist()}"
        assert got.tobytes() == dist[q].tobytes(), f"query {q}: not bit for bit"


def knn_view(kind):
    """knn in one folder -> view neighbours from another folder (CLI), its rows read as knn wrote them."""
    with tempfile.TemporaryDirectory() as work:
        a, b = os.path.join(work, "knn_here"), os.path.join(work, "elsewhere", "pages")
        os.makedirs(os.path.join(a, "out"))
        os.makedirs(b)
        if kind == "asf":
            # knn run with paths relative to its own folder, as a user in a project folder would.
            motions = [relpath_from(a, os.path.join(D16, t)) for t in ("16_15.amc.gz", "16_35.amc.gz")]
            extra = ["--fps", "12"]
        else:
            shutil.copy(BVH, os.path.join(a, "walk.bvh"))
            motions = ["walk.bvh"]
            extra = ["--stride", "4"]
        j = run_json("knn", *motions, "--k", 3, "--metric", "geodesic-approx", *extra, "--out", "out/nn", cwd=a)
        assert j["queries"] == j["n"] > 10, j
        rows = open(os.path.join(a, "out", "nn.rows.tsv")).read().splitlines()
        assert rows[0] == "row\tfile\tindex\ttime\ttrial\tlabel", rows[0]
        # file is relative to the TSV's folder (a/out): ../<motion>
        first_file = rows[1].split("\t")[1]
        assert os.path.samefile(os.path.join(a, "out", first_file), os.path.join(a, motions[0])), first_file
        prefix = os.path.join(a, "out", "nn")
        page = os.path.join(b, "nn.html")
        asf = ["--asf", os.path.join(D16, "16.asf")] if kind == "asf" else []
        run("view", "neighbours", *asf, "--knn", os.path.relpath(prefix, b), "--out", "nn.html", cwd=b)
        check_neighbour_page(page, prefix, 3)
        if kind == "bvh":
            # Python reads the same BVH rows (the CLI's loading path) and makes the same page data.
            import posegeo
            sk = posegeo.load_model(os.path.join(a, "walk.bvh"))
            py_page = os.path.join(b, "py.html")
            posegeo.view("neighbours", py_page, sk, knn=prefix)
            check_neighbour_page(py_page, prefix, 3)


def matrix_rows_embedding():
    """matrix --labels -> posegeo.load_rows of those rows -> pairwise equals D.npy -> view embedding."""
    import posegeo
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "out")
        os.makedirs(out)
        motions = [os.path.join(D16, t) for t in ("16_15.amc.gz", "16_35.amc.gz")]
        run("matrix", *motions, "--metric", "geodesic-approx", "--fps", "12", "--out", os.path.join(out, "D.npy"),
            "--labels", os.path.join(out, "rows.tsv"))
        D = np.load(os.path.join(out, "D.npy"))
        os.chdir(tempfile.mkdtemp(dir=work))  # read from another folder than the rows file's
        rows = posegeo.load_rows(os.path.join(out, "rows.tsv"))
        assert len(rows) == D.shape[0], (len(rows), D.shape)
        P = posegeo.pairwise(rows.skeleton, rows.theta, metric="geodesic-approx")
        assert P.tobytes() == D.tobytes(), "pairwise on the loaded rows differs from matrix's D.npy"
        # numpy's own classical MDS of D (coordinates up to sign, the first component's share).
        n = D.shape[0]
        J = np.eye(n) - 1.0 / n
        w, V = np.linalg.eigh(-0.5 * J @ (D ** 2) @ J)
        w, V = w[::-1], V[:, ::-1]
        X = V[:, :2] * np.sqrt(w[:2])
        page = os.path.join(work, "emb.html")
        ms = [posegeo.load_motion(m) for m in motions]
        posegeo.view("embedding", page, rows.skeleton, ms, metric="geodesic-approx", stride=10)
        data = page_data(page)
        share = w[0] / w[w > 0].sum()
        assert abs(data["first_component_share"] - share) < 1e-9, (data["first_component_share"], share)
        tol = 1e-6 * max(1.0, np.abs(X).max())
        for k, s in zip((0, n // 2, n - 1), page_states(page, (0, n // 2, n - 1))):
            assert s["scene"] == "embedding" and s["frameCount"] == n, (s["scene"], s["frameCount"], n)
            assert s["point"]["index"] == rows.frame[k], (s["point"], rows.frame[k])
            assert np.allclose(np.abs(s["point"]["xy"]), np.abs(X[k]), atol=tol), (k, s["point"]["xy"], X[k])


def knn_geodesic_options():
    """knn --metric geodesic with a non-default regularisation and a time limit equals matrix with the same."""
    with tempfile.TemporaryDirectory() as work:
        motion = os.path.join(D16, "16_35.amc.gz")
        sel = ["--frames", "0:120", "--stride", "12"]  # 10 frames
        opts = ["--metric", "geodesic", "--regularization", "1e-5", "--max-seconds", "30"]
        m = run_json("matrix", motion, *sel, *opts, "--out", os.path.join(work, "D.npy"))
        k = run_json("knn", motion, *sel, *opts, "--k", 3, "--out", os.path.join(work, "nn"))
        assert m["regularization"] == k["regularization"] == 1e-5, (m, k)
        assert set(m["geodesic_status_counts"]) == {"converged"}, m["geodesic_status_counts"]
        assert set(k["geodesic_status_counts"]) == {"converged"}, k["geodesic_status_counts"]
        D = np.load(os.path.join(work, "D.npy"))
        idx, dist = np.load(os.path.join(work, "nn.indices.npy")), np.load(os.path.join(work, "nn.distances.npy"))
        for q in range(D.shape[0]):
            d = D[q].copy()
            d[q] = np.inf
            order = np.lexsort((np.arange(len(d)), d))[:3]  # ascending, ties by the smaller index
            assert idx[q].tolist() == order.tolist(), (q, idx[q], order)
            assert dist[q].tobytes() == d[order].tobytes(), (q, dist[q], d[order])
        # The default regularisation gives other numbers: the option reached the solver.
        k0 = run_json("knn", motion, *sel, "--metric", "geodesic", "--k", 3, "--out", os.path.join(work, "nn0"))
        assert k0["regularization"] != k["regularization"]
        assert not np.array_equal(np.load(os.path.join(work, "nn0.distances.npy")), dist)
        # A limit that always fires: time_limit in both.
        tiny = ["--metric", "geodesic", "--max-seconds", "1e-9"]
        m = run_json("matrix", motion, *sel, *tiny, "--out", os.path.join(work, "T.npy"))
        k = run_json("knn", motion, *sel, *tiny, "--k", 3, "--out", os.path.join(work, "tt"))
        assert m["geodesic_status_counts"].get("time_limit", 0) > 0, m["geodesic_status_counts"]
        assert k["geodesic_status_counts"].get("time_limit", 0) > 0, k["geodesic_status_counts"]
        # One metric where a command takes one: a list is exit 2.
        p = run("knn", motion, *sel, "--metric", "angle,position", "--k", 3, "--out", os.path.join(work, "x"), code=2)
        assert "one metric" in p.stderr, p.stderr


def reproduce_viewer():
    """reproduce --quick -> viewer.html opens with no page errors in every scene."""
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "r")
        run("reproduce", "--quick", "--data", DATA, "--out", out)
        page = os.path.join(out, "viewer.html")
        assert os.path.isfile(page), os.listdir(out)
        pages = page_data(page)["pages"]
        states = page_states(page, [f"page={i}&frame=0" for i in range(len(pages))])
        for i, s in enumerate(states):
            assert s["page"] == i and s["scene"] == pages[i]["data"]["scene"], (i, s["scene"])


CASES = {
    "knn_view_asf": lambda: knn_view("asf"),
    "knn_view_bvh_python": lambda: knn_view("bvh"),
    "matrix_rows_embedding": matrix_rows_embedding,
    "knn_geodesic_options": knn_geodesic_options,
    "reproduce_viewer": reproduce_viewer,
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in CASES:
        raise SystemExit(f"usage: journeys.py {'|'.join(CASES)}")
    CASES[sys.argv[1]]()
    print(f"journey {sys.argv[1]}: 1 passed, 0 failed")
