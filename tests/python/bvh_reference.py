"""An independent BVH evaluator in plain numpy (no posegeo code), for the tests.

It reads a BVH file and gives the positions of every joint and End Site, per
frame, in file order, by ../shared/docs/conventions.md:

    local  = T(t) · R(ch1) · R(ch2) · R(ch3)   (rotations in listed order)
    global = parent · local

where t is the joint's OFFSET with its position channels in place of OFFSET's
components on their axes (Blender's reading; three.js would add them instead).

* the root (`root_joint`) is the topmost joint with a channel that changes between
  frames (if none changes, the top joint); the joints above it hold still and are
  the frame it moves in, not points of the model (`model_joints` leaves them out);
* global positions: the file's own chain, frame joints and root channels included;
* pose-only positions ("BVH as a kinematic model"): the root's translation is 0 and
  its rotation the identity, so the root joint is at the origin and every joint
  below it is where the root's frame puts it (the frame joints are NaN).

Position channels below the root are evaluated frame by frame as the formula says;
`varying_position_channels` lists those that move more than the tolerance times the
skeleton's height (`height`, the largest side of the first frame's bounding box),
which the kinematic model refuses; `ignore_positions=True` evaluates them at their
first frame's value instead (--position-channels ignore).

F(θ) holds each distinct place once (conventions.md): `distinct_points` finds them
by evaluation, not from the hierarchy's structure: a joint that lands on an earlier
joint in random poses of the file's own rig is where that one is for every θ.

Run as a script it prints one frame:  bvh_reference.py FILE.bvh [FRAME] [--global]
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

CHANNELS = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")


@dataclasses.dataclass
class Joint:
    name: str
    parent: int
    end_site: bool
    offset: np.ndarray
    channels: list  # channel names as in the file
    first: int  # column of the first channel in a frame row


@dataclasses.dataclass
class Bvh:
    joints: list
    frame_time: float
    values: np.ndarray  # frames x channels, as in the file (degrees, lengths)

    @property
    def frames(self) -> int:
        return self.values.shape[0]


def parse(path) -> Bvh:
    with open(path, "r", encoding="utf-8", newline=None) as f:
        text = f.read()
    head, sep, motion = text.partition("MOTION")
    if not sep:
        raise ValueError(f"{path}: no MOTION section")
    tok = head.split()
    if not tok or tok[0].upper() != "HIERARCHY":
        raise ValueError(f"{path}: no HIERARCHY")
    joints: list[Joint] = []
    stack: list[int] = []
    pending = None  # (name, end_site) waiting for its '{'
    ncol = 0
    i = 1
    while i < len(tok):
        t = tok[i]
        if t in ("ROOT", "JOINT"):
            pending = (tok[i + 1], False)
            i += 2
        elif t == "End":
            pending = (joints[stack[-1]].name + "_end", True)
            i += 2  # "End Site"
        elif t == "{":
            name, end = pending
            joints.append(Joint(name, stack[-1] if stack else -1, end, np.zeros(3), [], ncol))
            stack.append(len(joints) - 1)
            pending = None
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            joints[stack[-1]].offset = np.array([float(x) for x in tok[i + 1 : i + 4]])
            i += 4
        elif t == "CHANNELS":
            n = int(tok[i + 1])
            ch = tok[i + 2 : i + 2 + n]
            for c in ch:
                if c not in CHANNELS:
                    raise ValueError(f"{path}: unknown channel {c}")
            j = joints[stack[-1]]
            j.channels, j.first = list(ch), ncol
            ncol += n
            i += 2 + n
        else:
            raise ValueError(f"{path}: unexpected {t!r} in HIERARCHY")
    lines = [ln for ln in motion.splitlines() if ln.strip()]
    nframes = int(lines[0].split(":", 1)[1])
    frame_time = float(lines[1].split(":", 1)[1])
    rows = [[float(x) for x in ln.split()] for ln in lines[2 : 2 + nframes]]
    values = np.array(rows, dtype=float).reshape(len(rows), ncol)
    if values.shape[0] != nframes:
        raise ValueError(f"{path}: {values.shape[0]} frame lines, Frames: {nframes}")
    return Bvh(joints, frame_time, values)


def rotation(axis: str, degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    if axis == "X":
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def children(bvh: Bvh, k: int) -> list:
    return [i for i, j in enumerate(bvh.joints) if j.parent == k]


def root_joint(bvh: Bvh) -> int:
    """The topmost joint with a channel that changes, down the one-child chain from the top."""
    def moves(j):
        cols = bvh.values[:, j.first : j.first + len(j.channels)]
        return cols.size > 0 and bool(np.any(cols != cols[0]))

    if not any(moves(j) for j in bvh.joints):
        return 0
    r = 0
    while not moves(bvh.joints[r]):
        kids = children(bvh, r)
        if len(kids) != 1 or bvh.joints[kids[0]].end_site:
            break
        r = kids[0]
    return r


def model_joints(bvh: Bvh) -> list:
    """Indices of the model's joints: the root and every joint below it, file order."""
    r = root_joint(bvh)
    keep, out = {r}, [r]
    for i, j in enumerate(bvh.joints):
        if j.parent in keep:
            keep.add(i)
            out.append(i)
    return out


def positions(bvh: Bvh, frame: int, pose_only: bool = True, ignore_positions: bool = False) -> np.ndarray:
    """(joints, 3): every joint and End Site of one frame, file order."""
    row = bvh.values[frame]
    first = bvh.values[0]
    n = len(bvh.joints)
    r = root_joint(bvh)
    below = set(model_joints(bvh)) - {r}
    R = [None] * n
    p = np.full((n, 3), np.nan)
    for k, j in enumerate(bvh.joints):
        t = j.offset.astype(float).copy()
        rot = np.eye(3)
        for c, name in enumerate(j.channels):
            v = row[j.first + c]
            if name.endswith("position"):
                t["XYZ".index(name[0])] = first[j.first + c] if ignore_positions and k in below else v
            else:
                rot = rot @ rotation(name[0], v)
        if k == r and pose_only:
            R[k], p[k] = np.eye(3), np.zeros(3)
        elif j.parent < 0:
            R[k], p[k] = rot, t
        else:
            R[k] = R[j.parent] @ rot
            p[k] = p[j.parent] + R[j.parent] @ t
    return p


def height(bvh: Bvh) -> float:
    """The largest side of the box around the first frame's global joint positions."""
    if bvh.frames == 0:
        return 0.0
    P = positions(bvh, 0, pose_only=False)
    return float((P.max(axis=0) - P.min(axis=0)).max())


def distinct_points(bvh: Bvh, poses: int = 4, seed: int = 1) -> list:
    """Indices of the joints that are points of F: each joint from the root down (the frame
    joints above it are none) unless, in `poses` random poses (every rotation channel uniform
    in [-180, 180) degrees, position channels as in frame 0), it lies on an earlier joint (to
    1e-12 of the rig's size) in all of them."""
    rng = np.random.default_rng(seed)
    rot = np.array([c.endswith("rotation") for j in bvh.joints for c in j.channels], bool)
    P = []
    for _ in range(poses):
        row = bvh.values[0].copy()
        row[rot] = rng.uniform(-180, 180, int(rot.sum()))
        P.append(positions(Bvh(bvh.joints, bvh.frame_time, row[None, :]), 0))
    P = np.stack(P)  # poses x joints x 3
    tol = 1e-12 * max(1.0, float(np.abs(P).max()))
    keep = []
    for k in model_joints(bvh):
        if not any(np.abs(P[:, k] - P[:, i]).max() <= tol for i in keep):
            keep.append(k)
    return keep


def varying_position_channels(bvh: Bvh, tolerance: float = 1e-9) -> list:
    """(joint name, channel name) of every position channel below the root that moves more
    than tolerance × height from its first frame's value."""
    out = []
    r = root_joint(bvh)
    limit = tolerance * height(bvh)
    for k in model_joints(bvh):
        if k == r:
            continue
        j = bvh.joints[k]
        for c, name in enumerate(j.channels):
            col = bvh.values[:, j.first + c]
            if name.endswith("position") and col.size and np.abs(col - col[0]).max() > limit:
                out.append((j.name, name))
    return out


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--global"]
    b = parse(args[0])
    f = int(args[1]) if len(args) > 1 else 0
    P = positions(b, f, pose_only="--global" not in sys.argv)
    for j, x in zip([b.joints[k] for k in model_joints(b)], P[model_joints(b)]):
        print(f"{j.name:24s} {x[0]: .9f} {x[1]: .9f} {x[2]: .9f}")
