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

REAL = ["mixamo_freebvh.bvh", "mocapbank_walk.bvh", "pymo_meredith_walk.bvh", "threejs_pirouette.bvh",
        "bandai_namco_bow_active.bvh"]
# Bandai-Namco excerpts (tests/data/README.md): six channels on every joint, the non-root
# ones repeating OFFSET (±1e-12 in `BOW`), a static top joint `joint_Root` above `Hips`.
BOW = "bandai_namco_bow_active.bvh"
RUN = "bandai_namco_run_normal.bvh"  # joint_Root moves, so it is the root and Hips' positions vary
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


def check_against_reference(b, j, frames, pose_only, what, ignore_positions=False):
    # F's points: the root and below (the frame joints above it are no points), each distinct
    # place once, under the first joint there (conventions.md).
    points = ref.distinct_points(b)
    names = [b.joints[k].name for k in points]
    got_names = j["joints"]
    assert len(got_names) == len(names), f"{what}: {len(got_names)} points, the file has {len(names)} distinct places"
    for k, g in zip(points, got_names):
        if not b.joints[k].end_site:  # End Site names are a naming choice; joints keep the file's names
            assert g == b.joints[k].name, what
    assert [fr["index"] for fr in j["frames"]] == frames, what
    for fr in j["frames"]:
        want = ref.positions(b, fr["index"], pose_only=pose_only, ignore_positions=ignore_positions)[points]
        got = np.asarray(fr["positions"], float)
        assert got.shape == want.shape, what
        scale = max(1.0, float(np.abs(want).max()))
        err = np.abs(got - want).max() / scale
        worst = names[int(np.abs(got - want).max(axis=1).argmax())]
        assert err <= RTOL, f"{what} frame {fr['index']}: relative error {err:.3g} (worst joint {worst})"


def test_reference_by_hand():
    # The reference itself against positions worked out by hand (the same file and
    # numbers as tests/io/bvh_test.cpp, MiniPositionsByHand). The leg's Xposition
    # channel is its x in place of OFFSET's 1 (Blender's reading): 0, then 0.5.
    b = ref.parse(DATA / "mini.bvh")
    rest = [[0, 0, 0], [0, 1, 0], [0, 3, 0], [0, 0, 0], [0, -3, 0]]
    np.testing.assert_allclose(ref.positions(b, 0, pose_only=False), rest, atol=1e-15)
    moved = [[10, 20, 30], [9, 20, 30], [9, 18, 30], [10, 20.5, 30], [10, 23.5, 30]]
    np.testing.assert_allclose(ref.positions(b, 1, pose_only=False), moved, atol=1e-13)
    # Pose-only: root at the origin, unturned; the leg's own 90° about z and its
    # 0.5 along x remain.
    np.testing.assert_allclose(ref.positions(b, 1), [[0, 0, 0], [0, 1, 0], [-2, 1, 0], [0.5, 0, 0], [3.5, 0, 0]],
                               atol=1e-13)
    assert ref.root_joint(b) == 0 and ref.height(b) == 6.0


def test_reference_root_rule_by_hand():
    # A still top joint above a moving one: the moving one is the root; with one frame,
    # nothing moves and the top joint is the root.
    text = ("HIERARCHY\nROOT top\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zrotation\n"
            "JOINT hips\n{\nOFFSET 0 5 0\nCHANNELS 4 Xposition Yposition Zposition Zrotation\n"
            "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n"
            "7 0 0 0 2 0 0\n7 0 0 1 2 0 90\n")
    path = pathlib.Path(os.environ.get("TMPDIR", "/tmp")) / "posegeo_root_rule.bvh"
    path.write_text(text)
    try:
        b = ref.parse(path)
        assert ref.root_joint(b) == 1 and ref.model_joints(b) == [1, 2]
        # Global: top at (7, 0, 0); hips at its channels (1, 2, 0) in place of OFFSET (0, 5, 0).
        np.testing.assert_allclose(ref.positions(b, 1, pose_only=False), [[7, 0, 0], [8, 2, 0], [7, 2, 0]], atol=1e-15)
        np.testing.assert_allclose(ref.positions(b, 1)[1:], [[0, 0, 0], [0, 1, 0]], atol=1e-15)
        b.values = b.values[:1]
        assert ref.root_joint(b) == 0
    finally:
        path.unlink()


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
    for name in (BOW, RUN):
        b = ref.parse(DATA / "bvh" / name)
        assert all(len(j.channels) == 6 for j in b.joints if not j.end_site), name
        assert b.joints[0].name == "joint_Root" and b.joints[1].name == "Hips"
    bow = ref.parse(DATA / "bvh" / BOW)
    assert not np.any(bow.values[:, :6] != bow.values[0, :6])  # the top joint holds still
    assert ref.root_joint(bow) == 1
    # Float noise: position channels below the root move by ~1e-12, within the tolerance.
    assert ref.varying_position_channels(bow, 0) and not ref.varying_position_channels(bow)
    assert ref.root_joint(ref.parse(DATA / "bvh" / RUN)) == 0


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
    # The rule itself, on the reference: the first frame's value in place of OFFSET, with
    # the channel dropped, gives the same points (to the channels' own noise) whichever
    # way the channels were listed.
    for name in ("six_channel_constant.bvh", BOW):
        b = ref.parse(DATA / "bvh" / name)
        assert ref.varying_position_channels(b) == []
        moved = ref.parse(DATA / "bvh" / name)
        below = set(ref.model_joints(b)[1:])
        keep_cols, col = [], 0
        for k, j in enumerate(moved.joints):
            kept = []
            for c, ch in enumerate(j.channels):
                if k in below and ch.endswith("position"):
                    j.offset = j.offset.copy()
                    j.offset["XYZ".index(ch[0])] = b.values[0, j.first + c]
                else:
                    kept.append(ch)
                    keep_cols.append(j.first + c)
            j.channels, j.first = kept, col
            col += len(kept)
        moved.values = b.values[:, keep_cols]
        assert ref.root_joint(moved) == ref.root_joint(b)
        for f in frames_of(b):
            np.testing.assert_allclose(ref.positions(moved, f), ref.positions(b, f), rtol=0, atol=1e-9, err_msg=name)


def test_bones_are_their_offsets_where_the_channels_repeat_them(cli):
    # Bandai-Namco's channels repeat OFFSET (to ~1e-5): every segment is |OFFSET| long, in
    # posegeo and in the reference; three.js' reading (OFFSET + channels) doubles them.
    path = DATA / "bvh" / BOW
    b = ref.parse(path)
    keep = ref.model_joints(b)
    points = ref.distinct_points(b)  # fk lists F's points: each distinct place once
    j = fk_json(cli, path, [0, 5])
    for fr in j["frames"]:
        P = np.asarray(fr["positions"], float)
        R = ref.positions(b, fr["index"])
        # the point each joint sits at, by the reference's own positions
        at = {k: min(range(len(points)), key=lambda i: np.abs(R[points[i]] - R[k]).max()) for k in keep}
        for k in keep[1:]:
            jt = b.joints[k]
            seg = np.linalg.norm(P[at[k]] - P[at[jt.parent]])
            assert abs(seg - np.linalg.norm(jt.offset)) <= 1e-9 * max(1.0, np.linalg.norm(jt.offset)), jt.name
            if not jt.end_site and np.linalg.norm(jt.offset) > 1:
                doubled = np.linalg.norm(jt.offset + b.values[fr["index"], jt.first : jt.first + 3])
                assert abs(doubled - 2 * np.linalg.norm(jt.offset)) < 1e-4, jt.name


def test_info_states_the_reading(cli):
    r = run(cli, "info", DATA / "bvh" / BOW, "--json")
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert j["bvh"]["position_channels"] == "local translation in place of OFFSET (Blender); three.js adds them to OFFSET"
    assert j["bvh"]["root"] == "Hips" and j["bvh"]["frame_joints"] == ["joint_Root"]
    b = ref.parse(DATA / "bvh" / BOW)
    assert j["skeleton"]["joints"] == len(ref.model_joints(b)) == len(b.joints) - 1
    assert j["motion"]["frames"] == b.frames
    r = run(cli, "info", DATA / "bvh" / BOW)
    assert r.returncode == 0 and "in place of OFFSET" in r.stdout and "joint_Root" in r.stdout, r.stdout


def test_distance_on_a_six_channel_file_matches_reference(cli):
    # position = ‖F(θ₁) − F(θ₂)‖ over the points `fk` reports; angle = ‖θ₁ − θ₂‖ over the
    # rotation channels below the root (radians); both from the reference's numbers.
    path = DATA / "bvh" / BOW
    b = ref.parse(path)
    r = run(cli, "distance", f"{path}@0", f"{path}@7", "--metric", "angle,position", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)["distances"]
    keep = ref.model_joints(b)
    names = fk_json(cli, path, [0])["joints"]
    own = [b.joints[k].name for k in keep]
    rows = [keep[own.index(n)] for n in names]
    want = np.linalg.norm(ref.positions(b, 0)[rows] - ref.positions(b, 7)[rows])
    assert abs(d["position"] - want) <= 1e-9 * want
    cols = [j.first + c for k in keep[1:] for j in [b.joints[k]] for c, ch in enumerate(j.channels) if ch.endswith("rotation")]
    want = np.linalg.norm(np.radians(b.values[0, cols] - b.values[7, cols]))
    assert abs(d["angle"] - want) <= 1e-12 * want


def test_varying_non_root_position_channels_are_refused(cli):
    path = DATA / "bvh" / "six_channel_varying.bvh"
    assert ref.varying_position_channels(ref.parse(path)) == [("RightKnee", "Yposition")]
    for extra in ([], ["--global"]):
        r = run(cli, "fk", path, "--frames", "0,1", "--json", *extra)
        assert r.returncode == 3, f"fk {extra}: exit {r.returncode}, expected 3 (not a rigid skeleton)\n{r.stdout[:200]}"
        assert r.stdout == ""
        assert "RightKnee" in r.stderr and "Yposition" in r.stderr, r.stderr
        assert "--position-channels ignore" in r.stderr, r.stderr
        assert r.stderr.startswith("posegeo: ") and "six_channel_varying.bvh" in r.stderr, r.stderr


@pytest.mark.parametrize("name", ["six_channel_varying.bvh", RUN])
def test_position_channels_ignore_reads_rotations_only(cli, name):
    # Every joint below the root placed by its first frame's position channels.
    path = DATA / "bvh" / name
    b = ref.parse(path)
    assert ref.varying_position_channels(b)
    frames = frames_of(b)
    for pose_only, extra in ((True, []), (False, ["--global"])):
        j = fk_json(cli, path, frames, "--position-channels", "ignore", *extra)
        check_against_reference(b, j, frames, pose_only, f"{name} ignore {extra}", ignore_positions=True)


def test_position_tolerance(cli):
    # 1e-12 of noise is more than a tolerance of 0: exit 3 naming the joint; a bad value is exit 2.
    path = DATA / "bvh" / BOW
    (joint, channel), *_ = ref.varying_position_channels(ref.parse(path), 0)
    r = run(cli, "fk", path, "--frames", "0", "--position-tolerance", "0")
    assert r.returncode == 3 and joint in r.stderr and channel in r.stderr and r.stdout == "", r.stderr
    r = run(cli, "fk", path, "--frames", "0", "--position-tolerance", "-1")
    assert r.returncode == 2 and "--position-tolerance" in r.stderr, r.stderr
    r = run(cli, "fk", path, "--frames", "0", "--position-channels", "add")
    assert r.returncode == 2 and "--position-channels" in r.stderr, r.stderr
