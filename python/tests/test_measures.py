"""Measures, geodesics and distance matrices against numpy and the command line."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import posegeo
from conftest import cli_json, run_cli, two_bone_fk


def numpy_spheres(theta_a, theta_b, lengths):
    ua, ub = two_bone_fk(theta_a)[1], two_bone_fk(theta_b)[1]
    ang = np.arctan2(np.linalg.norm(np.cross(ua, ub), axis=1), np.sum(ua * ub, axis=1))
    return np.sqrt(np.sum((lengths * ang) ** 2))


def numpy_geodesic_approx(a, b, n):
    pts = [two_bone_fk(a + (k / n) * (b - a))[0].ravel() for k in range(n + 1)]
    return sum(np.linalg.norm(pts[k] - pts[k - 1]) for k in range(1, n + 1))


def test_metric_names():
    assert posegeo.metrics == ["angle", "position", "spheres", "geodesic-approx", "geodesic"]


def test_measures_by_hand(two_bone, rng):
    for _ in range(4):
        a, b = rng.uniform(-1.5, 1.5, (2, two_bone.dofs))
        d = lambda m, **kw: posegeo.distance(two_bone, a, b, metric=m, **kw)  # noqa: E731
        assert d("angle") == pytest.approx(np.linalg.norm(a - b), rel=1e-14)
        assert d("position") == pytest.approx(np.linalg.norm(two_bone_fk(a)[0] - two_bone_fk(b)[0]), rel=1e-12)
        assert d("spheres") == pytest.approx(numpy_spheres(a, b, two_bone.lengths), rel=1e-12)
        assert d("geodesic-approx") == pytest.approx(numpy_geodesic_approx(a, b, 10), rel=1e-12)
        assert d("geodesic-approx", segments=3) == pytest.approx(numpy_geodesic_approx(a, b, 3), rel=1e-12)
        assert posegeo.distance(two_bone, a, b) == d("geodesic-approx")  # the default
        # The geodesic is never longer than... its own energy bound: E_geo ≤ E_line, L ≤ sqrt(N·E).
        g = d("geodesic")
        assert 0 < g <= np.sqrt(10 * posegeo.curve_energy(two_bone, posegeo.straight_line(a, b, 10))) + 1e-12
    assert posegeo.distance(two_bone, a, a, metric="position") == 0


def test_distances_dict(two_bone, rng):
    a, b = rng.uniform(-1, 1, (2, two_bone.dofs))
    all_ = posegeo.distances(two_bone, a, b)
    assert list(all_) == posegeo.metrics
    for m in posegeo.metrics:
        assert all_[m] == posegeo.distance(two_bone, a, b, metric=m)
    assert list(posegeo.distances(two_bone, a, b, "spheres,angle")) == ["spheres", "angle"]


def test_argument_errors(two_bone):
    z = np.zeros(two_bone.dofs)
    with pytest.raises(ValueError, match="unknown metric 'nope'"):
        posegeo.distance(two_bone, z, z, metric="nope")
    with pytest.raises(ValueError, match="segments"):
        posegeo.distance(two_bone, z, z, segments=0)
    with pytest.raises(ValueError, match=r"b: expected an array of shape \(5,\), got shape \(4,\)"):
        posegeo.distance(two_bone, z, np.zeros(4))
    with pytest.raises(ValueError, match=r"thetas: expected an array of shape \(n, 5\), got shape \(5,\)"):
        posegeo.pairwise(two_bone, z)
    with pytest.raises(ValueError, match="threads"):
        posegeo.pairwise(two_bone, np.zeros((2, 5)), threads=-1)
    with pytest.raises(ValueError, match="NaN"):
        posegeo.geodesic(two_bone, z, np.full(5, np.inf))


def test_geodesic_curve_and_report(two_bone, rng):
    a, b = rng.uniform(-1.5, 1.5, (2, two_bone.dofs))
    curve, r = posegeo.geodesic(two_bone, a, b, segments=8)
    assert curve.shape == (9, 5)
    np.testing.assert_array_equal(curve[0], a)
    np.testing.assert_array_equal(curve[-1], b)
    for key in ["length", "line_length", "ratio", "energy", "iterations", "converged", "seconds", "status"]:
        assert key in r
    assert r["converged"] and r["status"] == "converged"
    P = np.array([two_bone_fk(t)[0].ravel() for t in curve])
    steps = np.diff(P, axis=0)
    assert r["length"] == pytest.approx(np.linalg.norm(steps, axis=1).sum(), rel=1e-12)
    assert r["energy"] == pytest.approx((steps**2).sum(), rel=1e-12)
    assert r["line_length"] == pytest.approx(posegeo.distance(two_bone, a, b, segments=8), rel=1e-13)
    assert r["energy"] <= r["line_energy"]
    assert r["ratio"] == pytest.approx(r["length"] / r["line_length"], rel=1e-14)
    assert r["length"] == posegeo.distance(two_bone, a, b, metric="geodesic", segments=8)
    # Interior points are where the solver's cost E + w·Σ‖θₙ − θₙ₋₁‖² (w = regularization_weight)
    # is stationary: its half gradient Jᵀ(2F_n − F_{n−1} − F_{n+1}) + w·(2θₙ − θₙ₋₁ − θₙ₊₁) is
    # (nearly) 0, far below its size on the straight line the solver started from.
    w = r["regularization_weight"]
    assert w > 0

    def gradient(c):
        Q = np.array([two_bone_fk(t)[0].ravel() for t in c])
        return np.array([two_bone.jacobian(c[n]).T @ (2 * Q[n] - Q[n - 1] - Q[n + 1]) +
                         w * (2 * c[n] - c[n - 1] - c[n + 1]) for n in range(1, len(c) - 1)])

    # (1.02e-4 here: where the default function tolerance stops this solve)
    assert np.abs(gradient(curve)).max() < 3e-4 * np.abs(gradient(posegeo.straight_line(a, b, 8))).max()

    # Ceres, the reference solver, finds the same minimum (the curve itself is only
    # loosely determined along the energy's flat directions).
    curve_c, rc = posegeo.geodesic(two_bone, a, b, segments=8, solver="ceres")
    assert rc["energy"] == pytest.approx(r["energy"], rel=1e-7)
    assert rc["length"] == pytest.approx(r["length"], rel=1e-6)
    with pytest.raises(ValueError, match="solver"):
        posegeo.geodesic(two_bone, a, b, solver="nope")

    line, r2 = posegeo.geodesic(two_bone, a, b, segments=8, line=True)
    np.testing.assert_array_equal(line, posegeo.straight_line(a, b, 8))
    assert r2["curve"] == "line" and r2["length"] == r["length"]


def test_geodesic_time_limit(run16):
    # A limit shorter than one step stops either solver at its first check: status
    # 'time_limit', not converged, and still no more energy than the straight line.
    a, b = run16.motion.theta[10], run16.motion.theta[120]
    for solver in ["block-tridiagonal", "ceres"]:
        _, r = posegeo.geodesic(run16.skeleton, a, b, solver=solver, max_seconds=1e-9)
        assert r["status"] == "time_limit" and not r["converged"]
        assert r["energy"] <= r["line_energy"]
    with pytest.raises(ValueError, match="max_seconds"):
        posegeo.geodesic(run16.skeleton, a, b, max_seconds=-1.0)


def test_geodesic_regularization_and_gradient_descent(run16):
    # regularization= is GeodesicOptions::regularization: 0 is the bare energy (weight 0), a
    # larger one pulls the curve towards the line; the report's length stays F's own.
    a, b = run16.motion.theta[10], run16.motion.theta[120]
    curve0, r0 = posegeo.geodesic(run16.skeleton, a, b, regularization=0.0)
    curve1, r1 = posegeo.geodesic(run16.skeleton, a, b)
    curve3, r3 = posegeo.geodesic(run16.skeleton, a, b, regularization=1e-3)
    assert r0["regularization_weight"] == 0 and r1["regularization_weight"] > 0
    assert r1["length"] == pytest.approx(r0["length"], rel=1e-6)
    assert r3["length"] == pytest.approx(posegeo.curve_length(run16.skeleton, curve3), rel=1e-12)
    line = posegeo.straight_line(a, b, 10)
    assert np.abs(curve3 - line).max() < np.abs(curve0 - line).max()
    with pytest.raises(ValueError, match="regularization"):
        posegeo.geodesic(run16.skeleton, a, b, regularization=-1.0)
    # gradient-descent: k steps, each lowering E, from the same line.
    energies = [posegeo.geodesic(run16.skeleton, a, b, solver="gradient-descent", max_iterations=k)[1]["energy"]
                for k in (5, 10, 20)]
    assert r0["line_energy"] > energies[0] > energies[1] > energies[2] > r0["energy"]
    _, r = posegeo.geodesic(run16.skeleton, a, b, solver="gradient-descent", max_iterations=5)
    assert r["status"] == "max_iterations" and r["iterations"] == 5


def test_geodesic_limits(two_bone):
    lo, hi = two_bone.lower_limits, two_bone.upper_limits
    a = np.radians([80, 40, 25, -110, 15])
    b = np.radians([-80, -40, -25, 0, -15])
    curve, r = posegeo.geodesic(two_bone, a, b, limits=True)
    box_lo = np.minimum(lo, np.minimum(a, b))
    box_hi = np.maximum(hi, np.maximum(a, b))
    assert np.all(curve >= box_lo - 1e-12) and np.all(curve <= box_hi + 1e-12)
    assert r["energy"] <= r["line_energy"]


def test_pairwise_and_cross(two_bone, rng):
    T = rng.uniform(-1.5, 1.5, (9, two_bone.dofs))
    for metric in ["angle", "position", "spheres", "geodesic-approx"]:
        D = posegeo.pairwise(two_bone, T, metric=metric, segments=6)
        assert D.shape == (9, 9) and D.flags.c_contiguous
        np.testing.assert_array_equal(D, D.T)
        np.testing.assert_array_equal(np.diag(D), 0)
        for i in range(9):
            for j in range(9):
                if i != j:
                    assert D[i, j] == pytest.approx(
                        posegeo.distance(two_bone, T[i], T[j], metric=metric, segments=6), rel=1e-12, abs=1e-14)
        np.testing.assert_array_equal(D, posegeo.pairwise(two_bone, T, metric=metric, segments=6, threads=1))
        C = posegeo.cross(two_bone, T[:4], T[4:], metric=metric, segments=6)
        assert C.shape == (4, 5)
        np.testing.assert_allclose(C, D[:4, 4:], rtol=1e-12, atol=1e-14)


def test_pairwise_geodesic(two_bone, rng):
    T = rng.uniform(-1, 1, (4, two_bone.dofs))
    D = posegeo.pairwise(two_bone, T, metric="geodesic", segments=5)
    for i, j in [(0, 1), (2, 3), (1, 3)]:
        assert D[i, j] == pytest.approx(posegeo.distance(two_bone, T[i], T[j], metric="geodesic", segments=5),
                                        rel=1e-9)


def test_pairwise_progress(two_bone, rng):
    T = rng.uniform(-1, 1, (30, two_bone.dofs))
    seen = []
    D = posegeo.pairwise(two_bone, T, progress=lambda done, total: seen.append((done, total)))
    np.testing.assert_array_equal(D, posegeo.pairwise(two_bone, T))
    assert len({total for _, total in seen}) <= 1
    assert all(0 <= done <= total for done, total in seen)

    def boom(done, total):
        raise RuntimeError("stop")

    if seen:  # the library reports progress at all for this size
        with pytest.raises(RuntimeError, match="stop"):
            posegeo.pairwise(two_bone, T, progress=boom)


# 3000 poses under the exact geodesic: 4.5 million solves, hours of work. These
# tests end only because the computation stops at the next tile (a hang, caught
# by ctest's timeout, is the failure).
def _endless(two_bone):
    return np.random.default_rng(7).uniform(-1, 1, (3000, two_bone.dofs))


def test_pairwise_stops_when_the_progress_callback_raises(two_bone):
    calls = []

    def boom(done, total):
        calls.append(done)
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError, match="stop"):
        posegeo.pairwise(two_bone, _endless(two_bone), metric="geodesic", threads=1, progress=boom)
    assert calls == [0]  # the first report raised; the loop was never resumed


@pytest.mark.parametrize("with_callback", [False, True])
def test_pairwise_stops_on_ctrl_c(two_bone, with_callback):
    def interrupt():
        time.sleep(0.3)  # (the call has begun: it lasts hours unless stopped)
        os.kill(os.getpid(), signal.SIGINT)

    # (A background shell starts Python with SIGINT ignored.)
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Thread(target=interrupt, daemon=True).start()
        progress = (lambda done, total: None) if with_callback else None
        with pytest.raises(KeyboardInterrupt):
            posegeo.pairwise(two_bone, _endless(two_bone), metric="geodesic", threads=1, progress=progress)
    finally:
        signal.signal(signal.SIGINT, old)


def test_complex_input_is_refused(two_bone):
    a = np.zeros(two_bone.dofs, complex)
    a[0] = 0.5 + 1j
    for call in (lambda: posegeo.distance(two_bone, a, a.real),
                 lambda: posegeo.pairwise(two_bone, np.stack([a, a])),
                 lambda: two_bone.fk(a),
                 lambda: two_bone.fk(a.real, root=np.zeros(6, complex))):
        with pytest.raises(TypeError, match="complex"):
            call()
    # Real values of any dtype still convert; a complex dtype is refused even when its
    # imaginary parts are 0 (the caller means something else by it).
    assert posegeo.distance(two_bone, np.zeros(two_bone.dofs, np.float32), np.zeros(two_bone.dofs, int)) == 0
    with pytest.raises(TypeError, match="complex"):
        posegeo.distance(two_bone, a.real.astype(complex), a.real)


def test_pairwise_from_threads(run16):
    # The GIL is released: several Python threads at once get the same matrices.
    s, T = run16.skeleton, run16.motion.theta[::10]
    expected = posegeo.pairwise(s, T, threads=1)
    results = [None] * 4

    def work(k):
        results[k] = posegeo.pairwise(s, T, threads=1)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


# ---- the command line ---------------------------------------------------------


def test_distance_matches_cli(cli, run16):
    m = run16.motion
    j = cli_json(cli, "distance", "--asf", run16.asf, f"{run16.amc}@3", f"{run16.amc}@90")
    assert j["segments"] == 10
    ours = posegeo.distances(run16.skeleton, m.theta[3], m.theta[90])
    assert set(j["distances"]) == set(ours)
    for k, v in ours.items():
        assert v == pytest.approx(j["distances"][k], rel=1e-12), k
    _, r = posegeo.geodesic(run16.skeleton, m.theta[3], m.theta[90])
    for k in ["length", "line_length", "ratio", "energy"]:
        assert r[k] == pytest.approx(j["geodesic"][k], rel=1e-12), k
    for k in ["iterations", "converged"]:
        assert r[k] == j["geodesic"][k], k
    assert j["regularization"] == 1e-7
    assert r["regularization_weight"] == pytest.approx(j["geodesic"]["regularization_weight"], rel=1e-12)


def test_distance_options_match_cli(cli, run16):
    m = run16.motion
    j = cli_json(cli, "distance", "--asf", run16.asf, f"{run16.amc}@0", f"{run16.amc}@50", "--metric",
                 "geodesic-approx,geodesic", "--segments", "4", "--limits")
    assert j["segments"] == 4
    for k, v in j["distances"].items():
        assert posegeo.distance(run16.skeleton, m.theta[0], m.theta[50], metric=k, segments=4,
                                limits=True) == pytest.approx(v, rel=1e-12), k


@pytest.mark.parametrize("metric", ["geodesic-approx", "angle", "spheres", "position"])
def test_matrix_matches_cli(cli, run16, tmp_path, metric):
    out = tmp_path / "D.npy"
    j = cli_json(cli, "matrix", "--asf", run16.asf, run16.amc, "--metric", metric, "--frames", "0:120", "--fps",
                 "12", "--out", out)
    D_cli = np.load(out)
    D = posegeo.pairwise(run16.skeleton, run16.motion.theta[0:120:10], metric=metric)
    assert j["n"] == 12 and D_cli.shape == (12, 12)
    np.testing.assert_array_equal(D, D_cli)  # the same bits


def test_matrix_two_motions_matches_cli(cli, run16, run16b, tmp_path):
    out = tmp_path / "D.npy"
    cli_json(cli, "matrix", "--asf", run16.asf, run16.amc, run16b.amc, "--metric", "geodesic-approx", "--stride",
             "20", "--segments", "5", "--threads", "2", "--out", out)
    T = np.vstack([run16.motion.theta[::20], run16b.motion.theta[::20]])
    np.testing.assert_array_equal(posegeo.pairwise(run16.skeleton, T, segments=5), np.load(out))


@pytest.mark.parametrize("ext", ["amc", "bvh"])
def test_geodesic_file_matches_cli(cli, run16, tmp_path, ext):
    m = run16.motion
    out = tmp_path / f"cli.{ext}"
    j = cli_json(cli, "geodesic", "--asf", run16.asf, f"{run16.amc}@10", f"{run16.amc}@70", "--segments", "6",
                 "--out", out)
    curve, r = posegeo.geodesic(run16.skeleton, m.theta[10], m.theta[70], segments=6)
    for k in ["length", "line_length", "ratio", "energy"]:
        assert r[k] == pytest.approx(j[k], rel=1e-12), k
    assert r["iterations"] == j["iterations"] and r["status"] == j["status"]
    mine = tmp_path / f"mine.{ext}"
    (posegeo.write_amc if ext == "amc" else posegeo.write_bvh)(mine, run16.skeleton, curve)
    assert mine.read_bytes() == out.read_bytes()
    if ext == "amc":
        back = posegeo.load_amc(out, run16.skeleton)
        np.testing.assert_allclose(back.theta, curve, rtol=1e-14, atol=1e-15)


def test_one_measure_specification_everywhere(two_bone, rng):
    """distance, distances, pairwise, cross and knn take the same measure keywords (regularization,
    max_seconds) and measure the same: the report of distance(report=True) is geodesic()'s."""
    X = rng.uniform(-1.5, 1.5, (6, two_bone.dofs))
    kw = dict(metric="geodesic", segments=6, regularization=1e-4, max_seconds=30.0)
    D = posegeo.pairwise(two_bone, X, **kw)
    C = posegeo.cross(two_bone, X[:2], X, **kw)
    for i in range(2):
        for j in range(6):
            d, rep = posegeo.distance(two_bone, X[i], X[j], report=True, **kw)
            assert d == D[i, j] == C[i, j]  # bit for bit, either direction
            if i != j:
                assert rep["status"] == "converged" and rep["length"] == d
    # The pair's report is the geodesic of the pair in the direction a matrix takes it.
    lo, hi = sorted([tuple(X[0]), tuple(X[1])])
    _, r = posegeo.geodesic(two_bone, np.array(lo), np.array(hi), segments=6, regularization=1e-4)
    assert posegeo.distance(two_bone, X[1], X[0], report=True, **kw)[1]["length"] == r["length"]
    # The regularisation reached the solver: another ε, other bits somewhere.
    assert not np.array_equal(posegeo.pairwise(two_bone, X, metric="geodesic", segments=6), D)
    assert posegeo.distances(two_bone, X[0], X[1], metrics="geodesic", **{k: v for k, v in kw.items() if k != "metric"})[
        "geodesic"] == D[0, 1]
    idx, dist = posegeo.knn(two_bone, X, k=2, **kw)
    for q in range(6):
        row = D[q].copy()
        row[q] = np.inf
        order = np.lexsort((np.arange(6), row))[:2]
        assert idx[q].tolist() == order.tolist() and dist[q].tolist() == row[order].tolist()
    with pytest.raises(ValueError, match="max_seconds|time"):
        posegeo.pairwise(two_bone, X, metric="geodesic", max_seconds=-1.0)
    assert posegeo.distance(two_bone, X[0], X[1], metric="angle", report=True)[1] == {}
