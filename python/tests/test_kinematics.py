"""Skeleton, forward kinematics, Jacobian and metric tensor against plain numpy."""

import gc

import numpy as np
import pytest

import posegeo
from conftest import TWO_BONE_BONES, run_cli, cli_json, two_bone_fk


def test_skeleton_tables(two_bone, two_bone_path):
    s = two_bone
    assert s.name == "twobone"
    assert s.source == str(two_bone_path)
    assert (s.joints, s.bones, s.dofs) == (4, 3, 5)
    assert s.names == ["root", "upper", "lower", "tip"]
    assert s.bone_names == ["upper", "lower", "tip"]
    assert s.parents.tolist() == [-1, 0, 1, 2]
    assert s.bone_parents.tolist() == [-1, 0, 1]
    assert s.dof_names == ["upper.rx", "upper.ry", "upper.rz", "lower.rz", "lower.rx"]
    assert s.dof_bones.tolist() == [0, 0, 0, 1, 1]
    np.testing.assert_array_equal(s.lengths, [2.0, 1.5, 0.5])
    np.testing.assert_array_equal(s.directions, [b[2] for b in TWO_BONE_BONES])
    np.testing.assert_allclose(s.lower_limits, np.radians([-90, -45, -30, -120, -20]), rtol=1e-15)
    np.testing.assert_allclose(s.upper_limits, np.radians([90, 45, 30, 10, 20]), rtol=1e-15)
    assert s.find_bone("lower") == 1 and s.find_bone("nope") == -1
    assert s.same_topology(s) == (True, "")
    assert "twobone" in repr(s)


def test_fk_one_pose_by_hand(two_bone, rng):
    for _ in range(5):
        theta = rng.uniform(-1.5, 1.5, two_bone.dofs)
        F = two_bone.fk(theta)
        assert F.shape == (4, 3) and F.dtype == np.float64 and F.flags.c_contiguous
        np.testing.assert_allclose(F, two_bone_fk(theta)[0], rtol=0, atol=1e-13)
    np.testing.assert_allclose(two_bone.fk(np.zeros(5)), [[0, 0, 0], [0, -2, 0], [0.9, -3.2, 0], [0.9, -3.2, 0.5]],
                               atol=1e-15)


def test_fk_batch_equals_one_by_one(two_bone, rng):
    thetas = rng.uniform(-1.5, 1.5, (7, two_bone.dofs))
    F = two_bone.fk(thetas)
    assert F.shape == (7, 4, 3)
    for i in range(7):
        np.testing.assert_array_equal(F[i], two_bone.fk(thetas[i]))
    # Other layouts and dtypes give the same numbers (converted once).
    np.testing.assert_array_equal(two_bone.fk(np.asfortranarray(thetas)), F)
    np.testing.assert_array_equal(two_bone.fk(thetas.tolist()), F)
    wide = np.zeros((7, 10))
    wide[:, ::2] = thetas
    np.testing.assert_array_equal(two_bone.fk(wide[:, ::2]), F)
    np.testing.assert_allclose(two_bone.fk(thetas.astype(np.float32)), two_bone.fk(thetas.astype(np.float32).astype(float)))
    assert two_bone.fk(np.zeros((0, 5))).shape == (0, 4, 3)


def test_fk_global(two_bone, rng):
    theta = rng.uniform(-1, 1, two_bone.dofs)
    root = np.concatenate([rng.uniform(-5, 5, 3), rng.uniform(-1, 1, 3)])
    np.testing.assert_allclose(two_bone.fk(theta, root=root), two_bone_fk(theta, root)[0], atol=1e-13)
    thetas = np.vstack([theta, -theta])
    roots = np.vstack([root, np.zeros(6)])
    F = two_bone.fk(thetas, root=roots)
    np.testing.assert_allclose(F[0], two_bone_fk(theta, root)[0], atol=1e-13)
    np.testing.assert_allclose(F[1], two_bone.fk(-theta), atol=1e-13)


def test_bone_directions(two_bone, rng):
    theta = rng.uniform(-1.5, 1.5, two_bone.dofs)
    np.testing.assert_allclose(two_bone.bone_directions(theta), two_bone_fk(theta)[1], atol=1e-14)


def numeric_jacobian(f, theta, h=1e-6):
    cols = []
    for k in range(theta.size):
        e = np.zeros_like(theta)
        e[k] = h
        cols.append((f(theta + e) - f(theta - e)).ravel() / (2 * h))
    return np.column_stack(cols)


def test_jacobian_finite_differences(two_bone, rng):
    for theta in [np.zeros(5), rng.uniform(-1.5, 1.5, 5), rng.uniform(-3, 3, 5)]:
        J = two_bone.jacobian(theta)
        assert J.shape == (12, 5)
        Jn = numeric_jacobian(lambda t: two_bone_fk(t)[0], theta)
        np.testing.assert_allclose(J, Jn, atol=1e-8)
        G = two_bone.metric_tensor(theta)
        np.testing.assert_allclose(G, J.T @ J, atol=1e-13)
        assert two_bone.metric_trace(theta) == pytest.approx(np.trace(J.T @ J), rel=1e-13)
    # The root joint does not move: its rows are zero.
    np.testing.assert_array_equal(two_bone.jacobian(rng.uniform(-1, 1, 5))[:3], 0)


def test_cmu_jacobian_finite_differences(run16):
    s, theta = run16.skeleton, run16.motion.theta[40]
    J = s.jacobian(theta)
    assert J.shape == (3 * 31, 56)
    Jn = numeric_jacobian(lambda t: s.fk(t), theta.copy())
    np.testing.assert_allclose(J, Jn, atol=1e-6 * np.abs(J).max())
    np.testing.assert_allclose(s.metric_tensor(theta), J.T @ J, rtol=1e-12, atol=1e-12 * np.abs(J.T @ J).max())


def test_shape_errors(two_bone):
    with pytest.raises(ValueError, match=r"theta: expected an array of shape \(5,\), got shape \(3,\)"):
        two_bone.fk(np.zeros(3))
    with pytest.raises(ValueError, match=r"\(n, 5\), got shape \(2, 4\)"):
        two_bone.fk(np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"got shape \(2, 2, 5\)"):
        two_bone.fk(np.zeros((2, 2, 5)))
    with pytest.raises(ValueError, match=r"\(5,\)"):
        two_bone.jacobian(np.zeros(6))
    with pytest.raises(ValueError, match="NaN"):
        two_bone.fk(np.full(5, np.nan))
    with pytest.raises(ValueError, match=r"root: expected an array of shape \(6,\)"):
        two_bone.fk(np.zeros(5), root=np.zeros(3))


def test_motion_views(run16):
    m = run16.motion
    t1, t2 = m.theta, m.theta
    assert t1.shape == (162, 56) and t1.dtype == np.float64 and t1.flags.c_contiguous
    assert np.shares_memory(t1, t2)  # both views of the motion's own memory, no copies
    assert m.root.shape == (162, 6) and np.shares_memory(m.root, run16.motion.root)
    assert (m.frames, m.dofs, len(m), m.fps) == (162, 56, 162, 120.0)
    assert m.frame_numbers.tolist() == list(range(1, 163))
    assert m.source == str(run16.amc)


def test_motion_view_keeps_motion_alive(run16):
    expected = run16.motion.theta.copy()
    theta = posegeo.load_amc(run16.amc, run16.skeleton).theta  # the Motion itself is dropped here
    gc.collect()
    np.testing.assert_array_equal(theta, expected)
    assert theta.base is not None


def test_motion_view_is_live():
    m = posegeo.Motion(np.zeros((3, 2)))
    m.theta[1, 1] = 0.5
    assert m.theta[1, 1] == 0.5
    np.testing.assert_array_equal(m.root, np.zeros((3, 6)))
    with pytest.raises(ValueError, match=r"root: expected an array of shape \(3, 6\)"):
        posegeo.Motion(np.zeros((3, 2)), root=np.zeros((2, 6)))


def test_fk_matches_cli(cli, run16):
    frames = [0, 10, 20, 161]
    j = cli_json(cli, "fk", "--asf", run16.asf, run16.amc, "--frames", ",".join(map(str, frames)))
    assert j["joints"] == run16.skeleton.names
    F = run16.skeleton.fk(run16.motion.theta[frames])
    assert [f["index"] for f in j["frames"]] == frames
    np.testing.assert_allclose(np.array([f["positions"] for f in j["frames"]]), F, rtol=0, atol=1e-12)


def test_fk_global_matches_cli(cli, run16):
    j = cli_json(cli, "fk", "--asf", run16.asf, run16.amc, "--frames", "5", "--global")
    m = run16.motion
    F = run16.skeleton.fk(m.theta[5], root=m.root[5])
    np.testing.assert_allclose(np.array(j["frames"][0]["positions"]), F, rtol=0, atol=1e-11)


def test_info_matches_cli(cli, run16):
    j = cli_json(cli, "info", "--asf", run16.asf, run16.amc)
    s, m = run16.skeleton, run16.motion
    sk = j["skeleton"]
    assert (sk["joints"], sk["bones"], sk["dofs"]) == (s.joints, s.bones, s.dofs)
    assert sk["length_unit"] == s.length_unit and sk["names"] == s.names
    assert j["motion"]["frames"] == m.frames and j["motion"]["fps"] == m.fps
