"""posegeo.view(...): the browser viewer's page (issue 14). The page's drawing is tested in a
browser by tests/viewer/view_test.py; here the data it embeds is checked against the module."""

import json
import os
import re
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import posegeo


def page_data(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r'<script type="application/json" id="posegeo-data">(.*?)</script>', text, re.S)
    assert m, "no posegeo-data element"
    assert not re.search(r"<script[^>]*\bsrc\s*=|<link\b", text), "the page loads something"
    return json.loads(m.group(1))


@pytest.fixture
def need_page(tmp_path, run16):
    try:
        posegeo.view("between", tmp_path / "probe.html", run16.skeleton, a=run16.motion.theta[0], b=run16.motion.theta[1])
    except ValueError as e:
        if "not built" in str(e):
            pytest.skip(str(e))
        raise


def test_motion_positions_are_global_fk(tmp_path, run16, need_page):
    out = posegeo.view("motion", tmp_path / "m.html", run16.skeleton, [run16.motion], labels=["run"])
    d = page_data(out)
    assert d["scene"] == "motion"
    a = d["actors"][0]
    s, m = run16.skeleton, run16.motion
    assert a["label"] == "run" and a["frames"] == m.frames
    assert a["skeleton"]["joints"] == list(s.names)
    assert a["skeleton"]["parents"] == list(s.parents)
    P = np.array(a["positions"]).reshape(m.frames, -1, 3)
    np.testing.assert_allclose(P[7], s.fk(m.theta[7], m.root[7]), atol=1e-6, rtol=0)


def test_between_lengths_match_geodesic(tmp_path, run16, need_page):
    s, m = run16.skeleton, run16.motion
    d = page_data(posegeo.view("between", tmp_path / "b.html", s, a=m.theta[0], b=m.theta[60], segments=8))
    curve, report = posegeo.geodesic(s, m.theta[0], m.theta[60], segments=8)
    assert d["lengths"]["geodesic"] == pytest.approx(report["length"], rel=1e-12)
    assert d["lengths"]["line"] == pytest.approx(report["line_length"], rel=1e-12)
    assert d["lengths"]["ratio"] == pytest.approx(report["ratio"], rel=1e-12)
    geo = [x for x in d["actors"] if x["curve"] == "geodesic"][0]
    P = np.array(geo["positions"]).reshape(9, -1, 3)
    np.testing.assert_allclose(P, s.fk(curve), atol=1e-6, rtol=0)


def test_embedding_and_errors(tmp_path, run16, need_page):
    s, m = run16.skeleton, run16.motion
    d = page_data(posegeo.view("embedding", tmp_path / "e.html", s, [m], metric="angle", stride=20))
    n = len(range(0, m.frames, 20))
    assert len(d["points"]) == n and d["frames"] == list(range(0, m.frames, 20))
    X = posegeo.classical_mds(posegeo.pairwise(s, m.theta[::20], metric="angle")).coordinates
    np.testing.assert_allclose(np.array(d["points"]), X, atol=1e-9)
    with pytest.raises(ValueError, match="unknown scene"):
        posegeo.view("nope", tmp_path / "x.html", s, [m])
    with pytest.raises(ValueError, match="two poses"):
        posegeo.view("between", tmp_path / "x.html", s)
    with pytest.raises(posegeo.FormatError):
        posegeo.view("neighbours", tmp_path / "x.html", s, knn=tmp_path / "missing")
    assert not (tmp_path / "x.html").exists()


def test_pose_only_and_a_stride_past_the_end(tmp_path, run16, need_page):
    s, m = run16.skeleton, run16.motion
    d = page_data(posegeo.view("motion", tmp_path / "p.html", s, [m], pose_only=True, stride=40))
    P = np.array(d["actors"][0]["positions"]).reshape(-1, len(s.names), 3)
    assert len(P) == len(range(0, m.frames, 40))
    np.testing.assert_allclose(P[2], s.fk(m.theta[80]), atol=1e-6, rtol=0)
    # A stride past the end keeps the first frame (docs/limits.md), with no int overflow.
    for stride in (2**31 - 1, 2**63 - 1):
        a = page_data(posegeo.view("motion", tmp_path / "one.html", s, [m], stride=stride))["actors"][0]
        assert a["frames"] == 1
        np.testing.assert_allclose(np.reshape(a["positions"], (-1, 3)), s.fk(m.theta[0], m.root[0]), atol=1e-6, rtol=0)


def test_out_follows_the_cli_output_rules(tmp_path, run16, need_page):
    """The CLI's rules (docs/limits.md, "Outputs"): a .html path, never an input (by file
    identity: a symlink to one counts), never a folder, nothing half-written left behind."""
    s, m = run16.skeleton, run16.motion
    with pytest.raises(ValueError, match=r"m\.amc: expected a \.html path"):
        posegeo.view("motion", tmp_path / "m.amc", s, [m])
    # The motion's own file, named .html (posegeo reads a gzip by its bytes, not its name).
    amc = tmp_path / "walk.html"
    shutil.copy(run16.amc, amc)
    walk = posegeo.load_amc(amc, s)
    before = amc.read_bytes()
    with pytest.raises(ValueError, match="is the input"):
        posegeo.view("motion", amc, s, [walk])
    (tmp_path / "link.html").symlink_to(amc)
    with pytest.raises(ValueError, match="is the input"):
        posegeo.view("motion", tmp_path / "link.html", s, [walk])
    # The skeleton's file.
    asf = tmp_path / "skel.html"
    shutil.copy(run16.asf, asf)
    with pytest.raises(ValueError, match="is the input"):
        posegeo.view("between", asf, posegeo.load_asf(asf), a=m.theta[0], b=m.theta[1])
    # A motion that knn's rows name.
    (tmp_path / "nn.rows.tsv").write_text("row\tfile\tindex\ttime\ttrial\tlabel\n"
                                          f"0\t{os.path.abspath(amc)}\t0\t0\tm\t\n1\t{os.path.abspath(amc)}\t5\t0.04\tm\t\n")
    np.save(tmp_path / "nn.indices.npy", np.array([[1]], dtype=np.int64))
    np.save(tmp_path / "nn.distances.npy", np.array([[0.5]]))
    with pytest.raises(ValueError, match="is the input"):
        posegeo.view("neighbours", amc, s, knn=tmp_path / "nn")
    assert amc.read_bytes() == before
    (tmp_path / "dir.html").mkdir()
    with pytest.raises(ValueError, match="is a folder"):
        posegeo.view("motion", tmp_path / "dir.html", s, [m])
    assert not list(tmp_path.glob("*.tmp*"))
    # A regular page is still written, whole.
    assert page_data(posegeo.view("neighbours", tmp_path / "nn.html", s, knn=tmp_path / "nn"))["scene"] == "neighbours"


def size_text(b):
    """limits.cpp's size_text: '721 KiB', '1.3 MiB'."""
    units = ["bytes", "KiB", "MiB", "GiB"]
    u = 0
    while b >= 1024 and u < 3:
        b, u = b / 1024, u + 1
    return f"{b:.0f} {units[u]}" if u == 0 else f"{b:.3g} {units[u]}"


def test_pages_count_against_the_memory_limit(tmp_path, run16, need_page):
    """POSEGEO_MAX_MEMORY (read once per process, hence a child): a page is refused before it is
    built, 49 bytes per joint coordinate, an embedding also 24 n² bytes (docs/limits.md)."""
    s, m = run16.skeleton, run16.motion
    code = textwrap.dedent(f"""
        import posegeo
        s = posegeo.load_asf({str(run16.asf)!r})
        m = posegeo.load_amc({str(run16.amc)!r}, s)
        for scene, kw in (("motion", {{}}), ("embedding", {{"stride": 1, "metric": "angle"}})):
            try:
                posegeo.view(scene, {str(tmp_path / "big.html")!r}, s, [m], **kw)
                print(scene, "written")
            except posegeo.FormatError as e:
                print(scene, "refused:", e)
        posegeo.view("motion", {str(tmp_path / "thin.html")!r}, s, [m], stride=2)
        posegeo.view("embedding", {str(tmp_path / "e.html")!r}, s, [m], metric="angle")
        print("thin written")
    """)
    env = dict(os.environ, POSEGEO_MAX_MEMORY="600K",
               PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(posegeo.__file__))))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    coords = m.frames * 3 * len(s.names)
    assert lines[0] == (f"motion refused: {run16.amc}: the page of {m.frames} frames needs {size_text(49 * coords)}, "
                        "more than posegeo's memory limit of 600 KiB (3/4 of the available memory by default; raise "
                        "it with --max-memory SIZE or POSEGEO_MAX_MEMORY=SIZE, e.g. 64G) or keep fewer frames with "
                        "stride=K"), lines[0]
    n = m.frames
    assert lines[1].startswith(f"embedding refused: {run16.amc}: the embedding of {n} frames (a {n} x {n} matrix "
                               f"and its MDS) needs {size_text(49 * coords + 24 * n * n)}, more than"), lines[1]
    assert lines[2] == "thin written"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.html", "probe.html", "thin.html"]  # no big.html, no *.tmp*
