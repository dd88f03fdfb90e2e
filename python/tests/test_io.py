"""Reading and writing ASF/AMC/BVH/npy, and errors as Python exceptions."""

import pathlib
import pickle
import textwrap

import numpy as np
import pytest

import posegeo
from conftest import run_cli, two_bone_fk

AMC = textwrap.dedent(
    """\
    # two frames
    :FULLY-SPECIFIED
    :DEGREES
    1
    root 1 2 3 10 20 30
    upper 10 -20 30
    lower 45 -5
    2
    root 0 0 0 0 0 0
    upper 0 0 0
    lower -90 1e1
    """
)


def test_parse_amc_degrees_to_radians(two_bone):
    m = posegeo.parse_amc(AMC, two_bone, "two.amc")
    assert m.theta.shape == (2, 5)
    np.testing.assert_allclose(m.theta, np.radians([[10, -20, 30, 45, -5], [0, 0, 0, -90, 10]]), rtol=1e-15)
    np.testing.assert_allclose(m.root[0], [1, 2, 3, *np.radians([10, 20, 30])], rtol=1e-15)
    assert m.frame_numbers.tolist() == [1, 2] and m.fps == 120.0 and m.source == "two.amc"
    assert posegeo.parse_amc(AMC, two_bone, fps=60).fps == 60


def test_load_amc_file_and_gzip(two_bone, tmp_path):
    import gzip

    (tmp_path / "a.amc").write_text(AMC.replace("\n", "\r\n"))
    with gzip.open(tmp_path / "a.amc.gz", "wt") as f:
        f.write(AMC)
    a = posegeo.load_amc(tmp_path / "a.amc", two_bone)  # pathlib.Path works
    b = posegeo.load_amc(str(tmp_path / "a.amc.gz"), two_bone, fps=30)
    np.testing.assert_array_equal(a.theta, b.theta)
    assert b.fps == 30


def test_format_error_attributes(tmp_path):
    bad = tmp_path / "bad.asf"
    bad.write_text(":version 1.10\n:name x\n:units\n  length banana\n")
    with pytest.raises(posegeo.FormatError) as info:
        posegeo.load_asf(bad)
    e = info.value
    assert isinstance(e, Exception) and not isinstance(e, ValueError)
    assert e.file == str(bad)
    assert e.line > 0
    assert str(e) == f"{bad}:{e.line}: {e.message}"
    # The same words as the command line.
    e2 = pickle.loads(pickle.dumps(e))
    assert (e2.file, e2.line, e2.message, str(e2)) == (e.file, e.line, e.message, str(e))


def test_format_error_same_as_cli(cli, tmp_path):
    bad = tmp_path / "bad.asf"
    bad.write_text(":version 1.10\n:name x\n:units\n  length banana\n")
    with pytest.raises(posegeo.FormatError) as info:
        posegeo.load_asf(bad)
    _, err = run_cli(cli, "info", "--asf", bad, expect=3)
    assert err.strip() == f"posegeo: {info.value}"


def test_amc_error_has_line(two_bone, tmp_path):
    p = tmp_path / "bad.amc"
    p.write_text(AMC.replace("lower -90 1e1", "lower -90 nan"))
    with pytest.raises(posegeo.FormatError) as info:
        posegeo.load_amc(p, two_bone)
    assert info.value.file == str(p) and info.value.line == 11
    p.write_text(AMC.replace("lower 45 -5\n", ""))
    with pytest.raises(posegeo.FormatError) as info:
        posegeo.load_amc(p, two_bone)
    assert info.value.file == str(p) and info.value.line > 0


def test_missing_file(tmp_path):
    with pytest.raises(posegeo.FormatError) as info:
        posegeo.load_asf(tmp_path / "nope.asf")
    assert info.value.file == str(tmp_path / "nope.asf")
    assert str(info.value).startswith(str(tmp_path / "nope.asf"))


def test_format_error_from_python():
    e = posegeo.FormatError("bad thing", "f.amc", 3)
    assert str(e) == "f.amc:3: bad thing"
    assert str(posegeo.FormatError("bad", "f.amc")) == "f.amc: bad"
    assert str(posegeo.FormatError("bad")) == "bad"
    assert posegeo.FormatError.__module__ == "posegeo"


def test_write_amc_round_trip(two_bone, tmp_path, rng):
    curve = rng.uniform(-1.5, 1.5, (11, two_bone.dofs))
    for name in ["c.amc", "c.amc.gz"]:
        posegeo.write_amc(tmp_path / name, two_bone, curve)
        m = posegeo.load_amc(tmp_path / name, two_bone)
        np.testing.assert_allclose(m.theta, curve, rtol=1e-14, atol=1e-15)
        np.testing.assert_array_equal(m.root, 0)
        assert m.frame_numbers.tolist() == list(range(1, 12))
    # A Motion writes the same file as its θ when its root is at the origin.
    posegeo.write_amc(tmp_path / "m.amc", two_bone, posegeo.Motion(curve))
    assert (tmp_path / "m.amc").read_bytes() == (tmp_path / "c.amc").read_bytes()
    with pytest.raises(ValueError, match=r"\(n, 5\)"):
        posegeo.write_amc(tmp_path / "x.amc", two_bone, np.zeros((3, 4)))
    with pytest.raises(ValueError, match="dofs"):
        posegeo.write_amc(tmp_path / "x.amc", two_bone, posegeo.Motion(np.zeros((3, 4))))


def test_write_bvh_positions_are_fk(two_bone, tmp_path, rng):
    curve = rng.uniform(-1.5, 1.5, (4, two_bone.dofs))
    posegeo.write_bvh(tmp_path / "c.bvh", two_bone, curve)
    b = posegeo.load_bvh(tmp_path / "c.bvh")
    assert b.frames == 4 and b.fps == pytest.approx(120)
    P = b.positions()
    assert P.shape == (4, b.joints, 3)
    for f in range(4):
        np.testing.assert_array_equal(b.positions(f), P[f])
        F = two_bone_fk(curve[f])[0]
        # Every ASF joint is a BVH joint (the BVH also has joints at bone starts).
        gap = np.linalg.norm(P[f][None, :, :] - F[:, None, :], axis=2).min(axis=1)
        assert gap.max() < 1e-9
    np.testing.assert_array_equal(b.positions(-1), P[3])
    with pytest.raises(IndexError):
        b.positions(4)
    # write_bvh(path, BvhMotion) writes it back unchanged.
    posegeo.write_bvh(tmp_path / "d.bvh", b)
    assert posegeo.load_bvh(tmp_path / "d.bvh").values.tolist() == b.values.tolist()
    assert posegeo.to_bvh(two_bone, posegeo.Motion(curve)).values.shape == b.values.shape


BVH = textwrap.dedent(
    """\
    HIERARCHY
    ROOT hips
    {
      OFFSET 0 0 0
      CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
      JOINT knee
      {
        OFFSET 0 -2 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -1.5 0
        }
      }
    }
    MOTION
    Frames: 2
    Frame Time: 0.04
    1 2 3 0 0 0 0 0 0
    0 0 0 90 0 0 0 30 0
    """
)


def test_bvh_by_hand():
    b = posegeo.parse_bvh(BVH, "h.bvh")
    assert b.names == ["hips", "knee", "knee_end"]
    assert b.parents.tolist() == [-1, 0, 1]
    assert b.end_sites.tolist() == [False, False, True]
    assert b.channels[0] == ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
    assert b.channel_offsets.tolist()[:2] == [0, 6]
    np.testing.assert_array_equal(b.offsets, [[0, 0, 0], [0, -2, 0], [0, -1.5, 0]])
    assert b.values.shape == (2, 9) and np.shares_memory(b.values, b.values)
    assert (b.frames, b.joints, b.rotation_dofs) == (2, 3, 3)
    assert b.fps == pytest.approx(25) and b.frame_time == 0.04
    np.testing.assert_allclose(b.positions(0), [[1, 2, 3], [1, 0, 3], [1, -1.5, 3]], atol=1e-15)
    # Frame 1: hips turned 90° about z, knee 30° about x (local = T·Rz·Rx·Ry, listed order).
    Rz = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    Rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    knee = Rz @ [0, -2, 0]
    end = knee + Rz @ Rx @ [0, -1.5, 0]
    np.testing.assert_allclose(b.positions(1), [[0, 0, 0], knee, end], atol=1e-14)


def test_npy_round_trip(tmp_path, rng):
    a = rng.normal(size=(5, 3))
    posegeo.write_npy(tmp_path / "a.npy", a)
    np.testing.assert_array_equal(np.load(tmp_path / "a.npy"), a)
    np.save(tmp_path / "b.npy", a)
    np.testing.assert_array_equal(posegeo.read_npy(tmp_path / "b.npy"), a)


def test_npy_with_bytes_that_are_not_utf8_is_a_format_error(tmp_path):
    # A corrupted header (here a non-UTF-8 byte inside 'descr') must give FormatError
    # with a readable message, not a UnicodeDecodeError from the message's bytes.
    np.save(tmp_path / "ok.npy", np.zeros((3, 4)))
    raw = (tmp_path / "ok.npy").read_bytes().replace(b"'<f8'", b"'<f\x82'")
    (tmp_path / "bad.npy").write_bytes(raw)
    with pytest.raises(posegeo.FormatError) as e:
        posegeo.read_npy(tmp_path / "bad.npy")
    assert "only float64" in e.value.message
    assert "'<f?'" in e.value.message
    assert e.value.file.endswith("bad.npy")


def test_data_dir_and_manifest(data_dir):
    assert (data_dir / "manifest.tsv").is_file()
    rows = posegeo.read_manifest(data_dir)
    assert len(rows) == 251
    r = next(r for r in rows if r["trial"] == "16_35")
    assert r["file"] == "subjects/16/16_35.amc.gz" and r["frames"] == 162 and r["label"] == "run"
    assert r["fps"] == 120
    with pytest.raises(posegeo.FormatError):
        posegeo.find_data_dir("/nonexistent/posegeo-data")


def test_cmu_load(run16, data_dir):
    s = run16.skeleton
    assert (s.joints, s.bones, s.dofs) == (31, 30, 56)
    assert s.length_unit == 0.45
    assert s.names[:2] == ["root", "lhipjoint"]
    assert run16.motion.theta.shape == (162, 56)
    assert np.all(np.isfinite(run16.motion.theta))
    # Same trial, retargeted onto its own skeleton: unchanged.
    r = posegeo.retarget(run16.motion, s, s)
    np.testing.assert_array_equal(r.theta, run16.motion.theta)


def test_writers_never_replace_their_inputs(two_bone, two_bone_path, tmp_path, rng):
    """The CLI's output rules (docs/limits.md, "Outputs"): no write over the skeleton's, the
    motion's or the BvhMotion's own file (compared by identity: a symlink counts)."""
    curve = rng.uniform(-1.5, 1.5, (3, two_bone.dofs))
    posegeo.write_amc(tmp_path / "m.amc", two_bone, curve)
    m = posegeo.load_amc(tmp_path / "m.amc", two_bone)
    before = (tmp_path / "m.amc").read_bytes()
    (tmp_path / "link.amc").symlink_to(tmp_path / "m.amc")
    for out in ("m.amc", "link.amc"):
        with pytest.raises(ValueError, match="is the input"):
            posegeo.write_amc(tmp_path / out, two_bone, m)
    assert (tmp_path / "m.amc").read_bytes() == before
    asf_before = pathlib.Path(two_bone_path).read_bytes()
    with pytest.raises(ValueError, match="is the input"):
        posegeo.write_amc(two_bone_path, two_bone, curve)
    with pytest.raises(ValueError, match="is the input"):
        posegeo.write_bvh(two_bone_path, two_bone, m)
    assert pathlib.Path(two_bone_path).read_bytes() == asf_before
    posegeo.write_bvh(tmp_path / "c.bvh", two_bone, curve)
    b = posegeo.load_bvh(tmp_path / "c.bvh")
    with pytest.raises(ValueError, match="is the input"):
        posegeo.write_bvh(tmp_path / "c.bvh", b)
    assert not list(tmp_path.glob("*.tmp*"))
def test_inputs_that_never_end_stop_at_once(tmp_path, two_bone):
    # /dev/zero as a motion or skeleton: refused at the first read (binary bytes
    # are checked as they arrive), not after reading gigabytes. The 2 s bound is
    # a bound on a hang, not a benchmark.
    import time
    for name in ("z.bvh", "z.asf", "z.amc"):
        (tmp_path / name).symlink_to("/dev/zero")
    start = time.monotonic()
    for load in (lambda: posegeo.load_bvh(tmp_path / "z.bvh"), lambda: posegeo.load_asf(tmp_path / "z.asf"),
                 lambda: posegeo.load_amc(tmp_path / "z.amc", two_bone)):
        with pytest.raises(posegeo.FormatError) as info:
            load()
        assert info.value.line == 1 and info.value.message == "not a text file (byte 0x00)"
    assert time.monotonic() - start < 2
