"""posegeo.view(...): the browser viewer's page (issue 14). The page's drawing is tested in a
browser by tests/viewer/view_test.py; here the data it embeds is checked against the module."""

import json
import re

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
