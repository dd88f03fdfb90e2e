"""Shared fixtures of the posegeo Python tests.

Run by ctest (test `python_tests`) with PYTHONPATH=build/python and
POSEGEO_CLI=<the built CLI>, from the repository root; by hand:

    PYTHONPATH=build/python /usr/bin/python3 -m pytest -q python/tests

Tests that need the CMU data find it like the library (POSEGEO_DATA, ./data/cmu,
../shared/data/cmu from the repository root) and FAIL when it is missing.
"""

import json
import os
import pathlib
import subprocess
import textwrap

import numpy as np
import pytest

import posegeo

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session", autouse=True)
def _repo_cwd():
    # The data search (./data/cmu, ../shared/data/cmu) is relative to the repository root.
    old = os.getcwd()
    os.chdir(REPO)
    yield
    os.chdir(old)


# ---- the command line ---------------------------------------------------------


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("POSEGEO_CLI") or str(REPO / "build" / "posegeo")
    if not os.path.isfile(path):
        pytest.fail(f"the posegeo command line is not at {path}: build it or set POSEGEO_CLI")
    return path


def run_cli(cli, *args, expect=0):
    """Runs the CLI; returns (stdout, stderr), failing unless it exits with `expect`."""
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == expect, f"{args}: exit {r.returncode}\n{r.stderr}"
    return r.stdout, r.stderr


def cli_json(cli, *args):
    out, _ = run_cli(cli, *args, "--json")
    return json.loads(out)


# ---- CMU data -----------------------------------------------------------------


@pytest.fixture(scope="session")
def data_dir():
    try:
        return pathlib.Path(posegeo.find_data_dir())
    except posegeo.FormatError as e:
        pytest.fail(f"CMU data not found (set POSEGEO_DATA): {e}")


class Trial:
    def __init__(self, data_dir, trial):
        subject = trial.split("_")[0]
        self.asf = data_dir / "subjects" / subject / f"{subject}.asf"
        self.amc = data_dir / "subjects" / subject / f"{trial}.amc.gz"
        self.skeleton = posegeo.load_asf(self.asf)
        self.motion = posegeo.load_amc(self.amc, self.skeleton)


@pytest.fixture(scope="session")
def run16(data_dir):
    """CMU 16_35 (run/jog, 162 frames) on subject 16's skeleton."""
    return Trial(data_dir, "16_35")


@pytest.fixture(scope="session")
def run16b(data_dir):
    """CMU 16_36 (run/jog, 189 frames), same subject."""
    return Trial(data_dir, "16_36")


# ---- a small skeleton to check against numpy by hand ---------------------------

TWO_BONE_ASF = textwrap.dedent(
    """\
    # A small skeleton for checks by hand: two bones with dofs, one without.
    :version 1.10
    :name twobone
    :units
      mass 1.0
      length 1.0
      angle deg
    :documentation
      test skeleton
    :root
       order TX TY TZ RX RY RZ
       axis XYZ
       position 0 0 0
       orientation 0 0 0
    :bonedata
      begin
         id 1
         name upper
         direction 0 -1 0
         length 2.0
         axis 0 0 20 XYZ
         dof rx ry rz
         limits (-90.0 90.0)
                (-45.0 45.0)
                (-30.0 30.0)
      end
      begin
         id 2
         name lower
         direction 0.6 -0.8 0
         length 1.5
         axis 10 -30 5 XZY
         dof rz rx
         limits (-120.0 10.0)
                (-20.0 20.0)
      end
      begin
         id 3
         name tip
         direction 0 0 1
         length 0.5
         axis 0 0 0 XYZ
      end
    :hierarchy
      begin
        root upper
        upper lower
        lower tip
      end
    """
)


@pytest.fixture(scope="session")
def two_bone_path(tmp_path_factory):
    p = tmp_path_factory.mktemp("asf") / "twobone.asf"
    p.write_text(TWO_BONE_ASF)
    return p


@pytest.fixture(scope="session")
def two_bone(two_bone_path):
    return posegeo.load_asf(two_bone_path)


def _rot(axis, a):
    c, s = np.cos(a), np.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def euler(order, angles):
    """First letter applied first: for 'xyz', Rz(c)·Ry(b)·Rx(a)."""
    R = np.eye(3)
    for axis, a in zip(order, angles):
        R = _rot(axis, a) @ R
    return R


# (name, parent index or -1, direction, length, axis degrees, axis order, dofs)
TWO_BONE_BONES = [
    ("upper", -1, [0, -1, 0], 2.0, [0, 0, 20], "xyz", "xyz"),
    ("lower", 0, [0.6, -0.8, 0], 1.5, [10, -30, 5], "xzy", "zx"),
    ("tip", 1, [0, 0, 1], 0.5, [0, 0, 0], "xyz", ""),
]


def two_bone_fk(theta, root=None):
    """F(θ) of TWO_BONE_ASF by conventions.md, in plain numpy: (joints, 3); also the
    world directions of the bones (bones, 3)."""
    theta = np.asarray(theta, float)
    if root is None:
        p0, R0 = np.zeros(3), np.eye(3)
    else:
        p0, R0 = np.asarray(root[:3], float), euler("xyz", root[3:])
    pos, rot, dirs = [], [], []
    k = 0
    for name, parent, d, length, axis, axis_order, dofs in TWO_BONE_BONES:
        # `axis ax ay az ORDER`: the angles are about x, y, z, applied in ORDER.
        C = euler(axis_order, np.radians([axis["xyz".index(c)] for c in axis_order]))
        M = euler(dofs, theta[k : k + len(dofs)])
        k += len(dofs)
        Rp, pp = (R0, p0) if parent < 0 else (rot[parent], pos[parent])
        R = Rp @ C @ M @ C.T
        u = R @ np.asarray(d, float)
        rot.append(R)
        pos.append(pp + length * u)
        dirs.append(u)
    return np.vstack([p0, *pos]), np.array(dirs)


@pytest.fixture
def rng():
    return np.random.default_rng(2012)
