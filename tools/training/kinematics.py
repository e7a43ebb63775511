"""Forward kinematics of the project's 55-joint rig (tools/smplx_rig.py, rest pose from
data/smplx_neutral_joints.csv, as the BVH export uses) and the foot contacts of the feature
vector."""
import csv
import os

import torch

from smplx_rig import JOINT_NAMES, N_JOINTS, PARENTS

REST_CSV = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data",
                        "smplx_neutral_joints.csv")
# Ankles then feet, as host/motion/skeleton.h kContactJoints (feature order of the 4 flags).
CONTACT_JOINTS = (7, 8, 10, 11)
# A contact joint is on the ground when it moves less than CONTACT_VELOCITY metres per frame
# (host/motion/skeleton.h kContactVelocity) AND is within CONTACT_HEIGHT metres of its own lowest
# point in the take (no floor height is stored in either layout, so each joint's minimum is it).
CONTACT_VELOCITY = 0.01
CONTACT_HEIGHT = 0.05


def rest_joints() -> torch.Tensor:
    """[55, 3] rest-pose joint positions (metres, +Y up), checked against the rig's names."""
    rows = []
    with open(REST_CSV, newline="") as f:
        for row in csv.reader(line for line in f if not line.startswith("#")):
            if row and row[0].strip() != "index":
                rows.append(row)
    assert [r[1].strip() for r in rows] == JOINT_NAMES, f"{REST_CSV}: joint names differ"
    assert [int(r[2]) for r in rows] == PARENTS, f"{REST_CSV}: parents differ from the rig"
    return torch.tensor([[float(v) for v in r[3:6]] for r in rows], dtype=torch.float64)


REST_JOINTS = rest_joints()


def forward_kinematics(rot: torch.Tensor, trans: torch.Tensor,
                       joints=range(N_JOINTS)) -> torch.Tensor:
    """Local rotations [..., 55, 3, 3] and root translation [..., 3] → world positions of `joints`
    [..., len(joints), 3]. SMPL-X: the pelvis sits at trans + its rest position; each joint at its
    parent's position plus the parent's global rotation applied to the rest-pose bone."""
    rest = REST_JOINTS.to(device=rot.device, dtype=rot.dtype)
    wanted = set(joints)
    need = set()
    for j in wanted:
        while j >= 0:
            need.add(j)
            j = PARENTS[j]
    glob, pos = {}, {}
    for j in sorted(need):  # parents precede children in the rig's order
        p = PARENTS[j]
        if p < 0:
            glob[j] = rot[..., j, :, :]
            pos[j] = trans + rest[j]
        else:
            glob[j] = glob[p] @ rot[..., j, :, :]
            pos[j] = pos[p] + (glob[p] @ (rest[j] - rest[p]).unsqueeze(-1)).squeeze(-1)
    return torch.stack([pos[j] for j in joints], dim=-2)


def foot_contacts(feet: torch.Tensor) -> torch.Tensor:
    """Positions of the 4 contact joints [N, 4, 3] of one take → flags [N, 4] (0/1). Frame n's
    velocity is p[n] − p[n−1]; frame 0 takes frame 1's."""
    speed = (feet[1:] - feet[:-1]).norm(dim=-1)
    speed = torch.cat([speed[:1], speed], 0) if feet.shape[0] > 1 else torch.zeros(feet.shape[:2])
    height = feet[..., 1] - feet[..., 1].min(dim=0).values
    return ((speed < CONTACT_VELOCITY) & (height < CONTACT_HEIGHT)).to(feet.dtype)
