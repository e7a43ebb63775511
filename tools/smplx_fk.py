"""Forward kinematics of the 55-joint SMPL-X rig (tools/smplx_rig.py) on the neutral rest skeleton
of data/smplx_neutral_joints.csv, the same skeleton `sigcl generate --bvh` writes; and reading a
BEAT2-layout motion .npz (what `generate` writes, and gesture-bank clips) at 30 FPS.

Rotations act on column vectors (v' = R v) as smplx's batch_rodrigues: a joint's world rotation
is its parent's times its own, and its position is the parent's plus the parent's world rotation
applied to the rest-pose bone (child − parent).
"""
import csv
import os

import numpy as np
from scipy.spatial.transform import Rotation

from smplx_rig import JOINT_NAMES, N_JOINTS, PARENTS

FPS = 30
REST_CSV = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                        "smplx_neutral_joints.csv")


class MotionFileError(ValueError):
    """Bad input file: the message names the file and what was expected."""


def rest_joints(path: str = REST_CSV) -> np.ndarray:
    """[55, 3] rest-pose joint positions (metres), checked against the rig's names and parents."""
    rows = []
    with open(path, newline="") as f:
        for row in csv.reader(line for line in f if line.strip() and not line.startswith("#")):
            rows.append(row)
    if rows and rows[0][0] == "index":  # the header line
        rows = rows[1:]
    if len(rows) != N_JOINTS:
        raise MotionFileError(f"{path}: expected {N_JOINTS} joint rows, found {len(rows)}")
    joints = np.zeros((N_JOINTS, 3))
    for i, (index, name, parent, x, y, z) in enumerate(rows):
        if int(index) != i or name != JOINT_NAMES[i] or int(parent) != PARENTS[i]:
            raise MotionFileError(f"{path}: row {i} is {index},{name},{parent}; expected "
                                  f"{i},{JOINT_NAMES[i]},{PARENTS[i]}")
        joints[i] = float(x), float(y), float(z)
    return joints


def forward_kinematics(rotations: Rotation, trans=None, rest=None, root_frame=False):
    """rotations: local joint rotations, shape [T·55] (frame-major); trans [T, 3] or None.
    Returns world joint positions [T, 55, 3]. root_frame=True measures them in the pelvis's frame
    (no root translation, no root orientation): the body's pose, wherever it stands and faces."""
    rest = rest_joints() if rest is None else rest
    local = rotations.as_matrix().reshape(-1, N_JOINTS, 3, 3)
    T = local.shape[0]
    world_rot = np.zeros_like(local)
    pos = np.zeros((T, N_JOINTS, 3))
    world_rot[:, 0] = np.eye(3) if root_frame else local[:, 0]
    pos[:, 0] = rest[0]
    if trans is not None and not root_frame:
        pos[:, 0] += trans
    for j in range(1, N_JOINTS):
        p = PARENTS[j]
        world_rot[:, j] = world_rot[:, p] @ local[:, j]
        pos[:, j] = pos[:, p] + world_rot[:, p] @ (rest[j] - rest[p])
    return pos


def _scalar(npz, name, path):
    a = npz[name]
    if a.size != 1:
        raise MotionFileError(f"{path}: {name}: expected a scalar, found shape {a.shape}")
    return float(a.reshape(()))


def load_motion(path: str):
    """A BEAT2-layout .npz → (rotations [T·55] as a scipy Rotation, trans [T, 3], T), resampled
    to 30 FPS as sigcl does with clips (docs/decisions.md "Clips": frame i is the source at i/30,
    per-joint slerp between the two nearest source frames, linear translation)."""
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise MotionFileError(f"{path}: not a readable .npz ({e})") from None
    with npz:
        if "poses" not in npz:
            raise MotionFileError(f"{path}: poses: missing (expected [T, 165] axis-angle)")
        poses = np.asarray(npz["poses"], dtype=np.float64)
        if poses.ndim != 2 or poses.shape[1] != 3 * N_JOINTS or poses.shape[0] < 1:
            raise MotionFileError(f"{path}: poses: expected [T, 165], found {list(poses.shape)}")
        T = poses.shape[0]
        trans = np.asarray(npz["trans"], np.float64) if "trans" in npz else np.zeros((T, 3))
        if trans.shape != (T, 3):
            raise MotionFileError(f"{path}: trans: expected [{T}, 3], found {list(trans.shape)}")
        rate = None
        for name in ("mocap_frame_rate", "mocap_framerate"):
            if name in npz:
                rate = _scalar(npz, name, path)
                break
        if rate is None or not 0 < rate <= 1000:
            raise MotionFileError(f"{path}: mocap_frame_rate: expected a rate in (0, 1000] FPS")
    if not np.isfinite(poses).all() or not np.isfinite(trans).all():
        raise MotionFileError(f"{path}: poses/trans: non-finite values")
    rot = Rotation.from_rotvec(poses.reshape(-1, 3))
    if rate == FPS:
        return rot, trans, T
    n = int(np.floor((T - 1) * FPS / rate + 1e-9)) + 1
    src = np.arange(n) * rate / FPS
    i0 = np.minimum(np.floor(src).astype(int), T - 1)
    i1 = np.minimum(i0 + 1, T - 1)
    w = src - i0
    q0 = rot.as_quat().reshape(T, N_JOINTS, 4)[i0]
    q1 = rot.as_quat().reshape(T, N_JOINTS, 4)[i1]
    q = slerp(q0, q1, w[:, None])
    t = (1 - w)[:, None] * trans[i0] + w[:, None] * trans[i1]
    return Rotation.from_quat(q.reshape(-1, 4)), t, n


def slerp(q0, q1, w):
    """Shortest-path slerp of unit quaternions [..., 4] (scipy's x, y, z, w order), w in [0, 1]."""
    dot = np.sum(q0 * q1, axis=-1)
    q1 = np.where((dot < 0)[..., None], -q1, q1)
    dot = np.clip(np.abs(dot), -1.0, 1.0)
    theta = np.arccos(dot)
    s = np.sin(theta)
    near = s < 1e-6
    safe = np.where(near, 1.0, s)
    a = np.where(near, 1 - w, np.sin((1 - w) * theta) / safe)
    b = np.where(near, w, np.sin(w * theta) / safe)
    q = a[..., None] * q0 + b[..., None] * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)
