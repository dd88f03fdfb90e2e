"""posegeo.load / load_model / load_motion: the library's one loading path,
checked against the readers called directly and numpy."""
import os

import numpy as np
import pytest

import posegeo

HERE = os.path.dirname(os.path.abspath(__file__))
BVH = os.path.join(HERE, "..", "..", "tests", "data", "bvh")


def test_bvh_model_and_motion_match_the_raw_file():
    path = os.path.join(BVH, "mocapbank_walk.bvh")
    raw = posegeo.load_bvh(path)
    model = posegeo.load_model(path)
    motion = posegeo.load_motion(path)
    assert model.joints == raw.joints
    assert motion.theta.shape == (len(raw), model.dofs)
    # Global FK of the model is the file's own joint positions (BvhMotion.positions), each
    # distinct place once: Neck, LeftCollar and RightCollar share one OFFSET under Chest2.
    f = len(raw) - 1
    F = model.fk(motion.theta[f], root=motion.root[f])
    P = raw.positions(f)
    assert model.points == model.joints - 2 == len(model.point_names)
    assert np.allclose(np.asarray(F).reshape(-1, 3), P[model.point_joints], rtol=0, atol=1e-9)
    names = model.names
    assert [names[j] for j in model.point_joints] == model.point_names
    for j in set(range(model.joints)) - set(model.point_joints):  # each on a point
        assert np.abs(np.asarray(F) - P[j]).max(axis=1).min() <= 1e-9, names[j]


def test_load_selects_frames_like_the_cli(data_dir):
    cmu_dir = str(data_dir)
    files = [f"{cmu_dir}/subjects/16/16_35.amc.gz", f"{cmu_dir}/subjects/02/02_01.amc.gz"]
    rows = posegeo.load(files, reference=f"{cmu_dir}/subjects/16/16.asf", fps=12)
    skel16 = posegeo.load_asf(f"{cmu_dir}/subjects/16/16.asf")
    walk16 = posegeo.load_amc(files[0], skel16)
    n16 = len(range(0, len(walk16), 10))
    assert rows.theta.shape[1] == skel16.dofs
    assert np.array_equal(rows.theta[:n16], walk16.theta[::10])
    assert list(rows.motion[:n16]) == [0] * n16 and rows.motion[n16] == 1
    assert np.array_equal(rows.frame[:3], [0, 10, 20])
    assert np.allclose(rows.time[:3], [0, 10 / 120, 20 / 120])
    assert rows.trials == ["16_35", "02_01"]
    last = posegeo.load(files[:1], frames=[-1])
    assert np.array_equal(last.theta[0], walk16.theta[-1])
    with pytest.raises(ValueError):
        posegeo.load(files[:1], fps=500)  # above the source rate
    with pytest.raises(posegeo.FormatError):
        posegeo.load([os.path.join(BVH, "mocapbank_walk.bvh"), os.path.join(BVH, "mixamo_freebvh.bvh")])


def test_load_rows_reads_back_what_labels_tsv_wrote(data_dir, tmp_path):
    """PoseSet.labels_tsv(path) -> a rows file in another folder -> load_rows: the same rows and θ."""
    cmu_dir = str(data_dir)
    files = [f"{cmu_dir}/subjects/16/16_35.amc.gz", f"{cmu_dir}/subjects/16/16_15.amc.gz"]
    rows = posegeo.load(files, fps=12)
    tsv = tmp_path / "deep" / "rows.tsv"
    tsv.parent.mkdir()
    tsv.write_text(rows.labels_tsv(tsv))
    lines = tsv.read_text().splitlines()
    assert lines[0] == "row\tfile\tindex\ttime\ttrial\tlabel"
    # `file` is relative to the TSV's folder and names the same file.
    first = lines[1].split("\t")[1]
    assert not os.path.isabs(first) and os.path.samefile(tsv.parent / first, files[0])
    back = posegeo.load_rows(tsv)
    assert len(back) == len(rows)
    assert np.array_equal(back.theta, rows.theta)
    assert np.array_equal(back.frame, rows.frame) and np.array_equal(back.motion, rows.motion)
    assert back.trials == rows.trials


def test_load_rows_names_the_bad_line(tmp_path):
    bad = tmp_path / "rows.tsv"
    bad.write_text("row\tfile\tindex\ttime\ttrial\tlabel\n0\tx.amc\t0\n")
    with pytest.raises(posegeo.FormatError, match=r"rows.tsv:2: expected 6 tab-separated columns"):
        posegeo.load_rows(bad)


def test_bvh_position_channel_options():
    # Bandai-Namco excerpts (tests/data/README.md): six channels on every joint. In BOW the
    # top joint holds still (the frame, not a point) and the noise is placement; in RUN the
    # top joint moves, so it is the root and Hips' position channels truly vary.
    bow = os.path.join(BVH, "bandai_namco_bow_active.bvh")
    run = os.path.join(BVH, "bandai_namco_run_normal.bvh")
    raw = posegeo.load_bvh(bow)
    model = posegeo.load_model(bow)
    assert model.names[0] == "Hips" and model.joints == raw.joints - 1
    motion = posegeo.load_motion(bow)
    # Global FK is the file's own positions (joint_Root's row left out).
    F = model.fk(motion.theta[3], root=motion.root[3])
    # (F lists the points: each distinct place once, under the first joint there)
    assert np.allclose(np.asarray(F).reshape(-1, 3), raw.positions(3)[1:][model.point_joints], rtol=0, atol=1e-9)
    with pytest.raises(posegeo.FormatError, match="--position-tolerance|--position-channels ignore"):
        posegeo.load_model(bow, position_tolerance=0)
    with pytest.raises(posegeo.FormatError, match="--position-channels ignore"):
        posegeo.load_motion(run)
    ignored = posegeo.load_motion(run, position_channels="ignore")
    assert ignored.theta.shape == (len(posegeo.load_bvh(run)), posegeo.load_model(run, position_channels="ignore").dofs)
    assert len(posegeo.load([run], position_channels="ignore", frames=[0, 1])) == 2
    with pytest.raises(ValueError):
        posegeo.load_model(run, position_channels="add")
    with pytest.raises(ValueError):
        posegeo.load_model(bow, position_tolerance=-1)
