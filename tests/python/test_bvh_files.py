"""`posegeo fk` on real BVH files against the independent numpy evaluator (bvh_reference.py).

Run by ctest (test `bvh_files`) with POSEGEO_CLI=<the built CLI>; by hand, from the
repository root:

    POSEGEO_CLI=build/posegeo /usr/bin/python3 -m pytest -q tests/python

The files and their sources are listed in tests/data/README.md. Positions must agree to
1e-9 relative (of the frame's largest coordinate), pose-only (the default: root at the
origin, root rotation identity) and with --global, as conventions.md defines them.
"""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[1]
DATA = REPO / "tests" / "data"
sys.path.insert(0, str(HERE))

import bvh_reference as ref  # noqa: E402

REAL = ["mixamo_freebvh.bvh", "mocapbank_walk.bvh", "pymo_meredith_walk.bvh", "threejs_pirouette.bvh"]
RTOL = 1e-9


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("POSEGEO_CLI") or str(REPO / "build" / "posegeo")
    if not os.path.isfile(path):
        pytest.fail(f"the posegeo command line is not at {path}: build it or set POSEGEO_CLI")
    return path


def run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=120)


def frames_of(b):
    n = b.frames
    return sorted({0, 1, n // 3, n // 2, n - 1})


def fk_json(cli, path, frames, *extra):
    r = run(cli, "fk", path, "--frames", ",".join(map(str, frames)), "--json", *extra)
    assert r.returncode == 0, f"fk {path.name} {extra}: exit {r.returncode}\n{r.stderr}"
    return json.loads(r.stdout)


def check_against_reference(b, j, frames, pose_only, what):
    # F's points: each distinct place once, under the first joint there (conventions.md).
    points = ref.distinct_points(b)
    names = [b.joints[k].name for k in points]
    got_names = j["joints"]
    assert len(got_names) == len(names), f"{what}: {len(got_names)} points, the file has {len(names)} distinct places"
    for k, g in zip(points, got_names):
        if not b.joints[k].end_site:  # End Site names are a naming choice; joints keep the file's names
            assert g == b.joints[k].name, what
    assert [fr["index"] for fr in j["frames"]] == frames, what
    for fr in j["frames"]:
        want = ref.positions(b, fr["index"], pose_only=pose_only)[points]
        got = np.asarray(fr["positions"], float)
        assert got.shape == want.shape, what
        scale = max(1.0, float(np.abs(want).max()))
        err = np.abs(got - want).max() / scale
        worst = names[int(np.abs(got - want).max(axis=1).argmax())]
        assert err <= RTOL, f"{what} frame {fr['index']}: relative error {err:.3g} (worst joint {worst})"


def test_reference_by_hand():
    # The reference itself against positions worked out by hand (the same file and
    # numbers as tests/io/bvh_test.cpp, MiniPositionsByHand).
    b = ref.parse(DATA / "mini.bvh")
    rest = [[0, 0, 0], [0, 1, 0], [0, 3, 0], [1, 0, 0], [1, -3, 0]]
    np.testing.assert_allclose(ref.positions(b, 0, pose_only=False), rest, atol=1e-15)
    moved = [[10, 20, 30], [9, 20, 30], [9, 18, 30], [10, 21.5, 30], [10, 24.5, 30]]
    np.testing.assert_allclose(ref.positions(b, 1, pose_only=False), moved, atol=1e-13)
    # Pose-only: root at the origin, unturned; the leg's own 90° about z and its
    # 0.5 along x remain.
    np.testing.assert_allclose(ref.positions(b, 1), [[0, 0, 0], [0, 1, 0], [-2, 1, 0], [1.5, 0, 0], [4.5, 0, 0]],
                               atol=1e-13)


def test_real_files_have_what_they_are_here_for():
    # Each file covers a case: channel orders, a root without position channels, a
    # root with an OFFSET, many joints (fingers), End Sites with zero offsets.
    orders = {}
    for name in REAL:
        b = ref.parse(DATA / "bvh" / name)
        orders[name] = {tuple(c[0] for c in j.channels if c.endswith("rotation")) for j in b.joints if j.channels}
        assert b.frames >= 6
    assert orders["mixamo_freebvh.bvh"] == {("Z", "Y", "X")}
    assert orders["mocapbank_walk.bvh"] == {("Z", "X", "Y")}
    assert orders["pymo_meredith_walk.bvh"] == {("X", "Y", "Z")}
    assert ref.parse(DATA / "bvh" / "threejs_pirouette.bvh").joints[0].channels == ["Zrotation", "Yrotation", "Xrotation"]
    assert np.any(ref.parse(DATA / "bvh" / "pymo_meredith_walk.bvh").joints[0].offset != 0)


def test_distinct_points_of_the_files():
    # Counted by hand from the hierarchies: mixamo's three End Sites at OFFSET 0 (HeadTop_End,
    # LeftEye, RightEye) sit on their joints; mocapbank's Chest2 holds Neck, LeftCollar and
    # RightCollar at one OFFSET; pymo's two thumbs and hand End Sites are at OFFSET 0 and its
    # shoulders share one OFFSET under Spine; three.js's are all distinct.
    want = {"mixamo_freebvh.bvh": (70, 67), "mocapbank_walk.bvh": (24, 22), "pymo_meredith_walk.bvh": (30, 25),
            "threejs_pirouette.bvh": (25, 25)}
    for name, (joints, points) in want.items():
        b = ref.parse(DATA / "bvh" / name)
        assert (len(b.joints), len(ref.distinct_points(b))) == (joints, points), name


@pytest.mark.parametrize("name", REAL + ["six_channel_constant.bvh"])
def test_fk_pose_only_matches_reference(cli, name):
    path = DATA / "bvh" / name
    b = ref.parse(path)
    frames = frames_of(b)
    check_against_reference(b, fk_json(cli, path, frames), frames, True, f"{name} pose-only")


@pytest.mark.parametrize("name", REAL + ["six_channel_constant.bvh"])
def test_fk_global_matches_reference(cli, name):
    path = DATA / "bvh" / name
    b = ref.parse(path)
    frames = frames_of(b)
    check_against_reference(b, fk_json(cli, path, frames, "--global"), frames, False, f"{name} --global")


def test_constant_non_root_position_channels_are_fixed_placement():
    # The rule itself, on the reference: OFFSET + the constant value, with the channel
    # dropped, gives the same points whichever way the channels were listed.
    b = ref.parse(DATA / "bvh" / "six_channel_constant.bvh")
    assert ref.varying_position_channels(b) == []
    moved = ref.parse(DATA / "bvh" / "six_channel_constant.bvh")
    for j in moved.joints:
        if j.parent >= 0 and any(c.endswith("position") for c in j.channels):
            for c, name in enumerate(j.channels):
                if name.endswith("position"):
                    j.offset = j.offset + np.eye(3)["XYZ".index(name[0])] * b.values[0, j.first + c]
                    moved.values[:, j.first + c] = 0
    for f in frames_of(b):
        np.testing.assert_allclose(ref.positions(moved, f), ref.positions(b, f), rtol=0, atol=1e-12)


def test_varying_non_root_position_channels_are_refused(cli):
    path = DATA / "bvh" / "six_channel_varying.bvh"
    assert ref.varying_position_channels(ref.parse(path)) == [("RightKnee", "Yposition")]
    for extra in ([], ["--global"]):
        r = run(cli, "fk", path, "--frames", "0,1", "--json", *extra)
        assert r.returncode == 3, f"fk {extra}: exit {r.returncode}, expected 3 (not a rigid skeleton)\n{r.stdout[:200]}"
        assert r.stdout == ""
        assert "RightKnee" in r.stderr and "Yposition" in r.stderr, r.stderr
        assert r.stderr.startswith("posegeo: ") and "six_channel_varying.bvh" in r.stderr, r.stderr
