"""Journeys: a file that posegeo writes measures like its source (issue 20, part 4).

AMC -> `geodesic --out g.bvh` / `--out g.amc` -> `distance` and `matrix` on the written
file give the same `position` and `spheres` as on the source, |d' - d| <= 1e-9 *
max(d, the model's height); so does a BVH written from a BVH model (mixamo's End Sites
at OFFSET 0). The angle-based measures may differ: the written angles are another
parametrisation (docs/limits.md).

One exception, from the ASF file itself: `spheres` weighs bone b by the ASF `length` l_b,
and CMU directions d_b are not unit vectors (printed to 6 digits, used as written), so a
BVH written from an ASF model has the segment |OFFSET| = l_b·|d_b|. Its `spheres` may then
differ by up to d · max_b ||d_b| - 1| more (CMU: 6e-7 relative); with unit directions the
two agree to 1e-14 (checked below on a copy of the ASF with its directions normalised).

Run by ctest (test `journeys_written_files`, label `journeys`) with POSEGEO_CLI set; the
CMU data is found as the library finds it ($POSEGEO_DATA, data/cmu, ../shared/data/cmu).
"""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
TOL = 1e-9


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("POSEGEO_CLI") or str(REPO / "build" / "posegeo")
    if not os.path.isfile(path):
        pytest.fail(f"the posegeo command line is not at {path}: build it or set POSEGEO_CLI")
    return path


@pytest.fixture(scope="session")
def cmu():
    for d in (os.environ.get("POSEGEO_DATA"), REPO / "data" / "cmu", REPO.parent / "shared" / "data" / "cmu"):
        if d and (pathlib.Path(d) / "manifest.tsv").is_file():
            return pathlib.Path(d)
    pytest.fail("the CMU data is missing: set POSEGEO_DATA or put it at ../shared/data/cmu")


def run(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, f"posegeo {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r.stdout


def distances(cli, *args):
    return json.loads(run(cli, "distance", *args, "--metric", "position,spheres", "--json"))["distances"]


def height(cli, *model_and_motion):
    # The model's height: the extent of its points in the first frame (fk, pose only).
    j = json.loads(run(cli, "fk", *model_and_motion, "--frames", "0", "--json"))
    P = np.asarray(j["frames"][0]["positions"], float)
    return float((P.max(axis=0) - P.min(axis=0)).max())


def direction_slack(asf):
    # max_b ||d_b| - 1| over the ASF's `direction` lines, read here from the text.
    norms = [np.linalg.norm([float(x) for x in line.split()[1:4]])
             for line in pathlib.Path(asf).read_text().splitlines() if line.split()[:1] == ["direction"]]
    assert norms, asf
    return float(np.max(np.abs(np.asarray(norms) - 1)))


def assert_same(got, want, h, what, spheres_slack=0.0):
    for m in ("position", "spheres"):
        bound = TOL * max(want[m], h) + (spheres_slack * want[m] if m == "spheres" else 0.0)
        assert abs(got[m] - want[m]) <= bound, f"{what} {m}: {got[m]!r} against {want[m]!r}"


def unit_directions(asf, out):
    lines = []
    for line in pathlib.Path(asf).read_text().splitlines():
        t = line.split()
        if t[:1] == ["direction"]:
            d = np.array([float(x) for x in t[1:4]])
            line = "     direction " + " ".join(repr(float(x)) for x in d / np.linalg.norm(d))
        lines.append(line)
    out.write_text("\n".join(lines) + "\n")
    return out


def test_bvh_written_from_an_asf_model(cli, cmu, tmp_path):
    asf, amc = cmu / "subjects/16/16.asf", cmu / "subjects/16/16_35.amc.gz"
    want = distances(cli, "--asf", asf, f"{amc}@0", f"{amc}@60")
    out = tmp_path / "g.bvh"
    run(cli, "geodesic", "--asf", asf, f"{amc}@0", f"{amc}@60", "--line", "--out", out)
    got = distances(cli, f"{out}@0", f"{out}@-1")
    h = height(cli, "--asf", asf, amc)
    assert_same(got, want, h, "g.bvh", spheres_slack=direction_slack(asf))
    # The written rig has one point per ASF joint (31), though it has more joints (36).
    info = json.loads(run(cli, "info", out, "--json"))["skeleton"]
    assert (info["joints"], info["points"]) == (36, 31), info


def test_bvh_written_from_an_asf_model_with_unit_directions(cli, cmu, tmp_path):
    # Without the direction norms (module docstring) spheres agrees to 1e-9 too.
    asf, amc = unit_directions(cmu / "subjects/16/16.asf", tmp_path / "unit.asf"), cmu / "subjects/16/16_35.amc.gz"
    want = distances(cli, "--asf", asf, f"{amc}@0", f"{amc}@60")
    out = tmp_path / "g.bvh"
    run(cli, "geodesic", "--asf", asf, f"{amc}@0", f"{amc}@60", "--line", "--out", out)
    assert_same(distances(cli, f"{out}@0", f"{out}@-1"), want, height(cli, "--asf", asf, amc), "unit g.bvh")


def test_amc_written_from_an_asf_model(cli, cmu, tmp_path):
    asf, amc = cmu / "subjects/16/16.asf", cmu / "subjects/16/16_35.amc.gz"
    want = distances(cli, "--asf", asf, f"{amc}@0", f"{amc}@60")
    out = tmp_path / "g.amc"
    run(cli, "geodesic", "--asf", asf, f"{amc}@0", f"{amc}@60", "--line", "--out", out)
    got = distances(cli, "--asf", asf, f"{out}@0", f"{out}@-1")
    assert_same(got, want, height(cli, "--asf", asf, amc), "g.amc")


def test_matrix_on_the_written_bvh_is_the_matrix_on_the_written_amc(cli, cmu, tmp_path):
    # The same curve written both ways: every pair of its frames measures the same.
    asf, amc = cmu / "subjects/16/16.asf", cmu / "subjects/16/16_35.amc.gz"
    for ext in ("bvh", "amc"):
        run(cli, "geodesic", "--asf", asf, f"{amc}@0", f"{amc}@60", "--segments", "6", "--out",
            tmp_path / f"g.{ext}")
    h = height(cli, "--asf", asf, amc)
    for metric in ("position", "spheres"):
        run(cli, "matrix", tmp_path / "g.bvh", "--metric", metric, "--out", tmp_path / f"b_{metric}.npy")
        run(cli, "matrix", "--asf", asf, tmp_path / "g.amc", "--metric", metric, "--out", tmp_path / f"a_{metric}.npy")
        B, A = np.load(tmp_path / f"b_{metric}.npy"), np.load(tmp_path / f"a_{metric}.npy")
        assert A.shape == B.shape == (7, 7), metric
        slack = direction_slack(asf) * A if metric == "spheres" else 0.0
        assert np.all(np.abs(B - A) <= TOL * np.maximum(A, h) + slack), f"{metric}: {np.abs(B - A).max()}"


def test_bvh_written_from_a_bvh_model(cli, tmp_path):
    src = REPO / "tests" / "data" / "bvh" / "mixamo_freebvh.bvh"
    want = distances(cli, f"{src}@0", f"{src}@-1")
    out = tmp_path / "g.bvh"
    run(cli, "geodesic", f"{src}@0", f"{src}@-1", "--line", "--out", out)
    got = distances(cli, f"{out}@0", f"{out}@-1")
    assert_same(got, want, height(cli, src), "mixamo g.bvh")
    # Its three End Sites at OFFSET 0 are no points of their own, in both files.
    for f in (src, out):
        info = json.loads(run(cli, "info", f, "--json"))["skeleton"]
        assert (info["joints"], info["points"]) == (70, 67), (f, info)
