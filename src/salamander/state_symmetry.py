"""The group acting on the full MuJoCo state (qpos, qvel) of the robot.

This is the map under which the simulated transitions are equivariant; tests step (g > s, g > a)
and compare with g > step(s, a). The free joint sits on spine_front. Under a front-back
reflection spine_front and spine_hind trade places, so the new root pose is the mirror of
spine_hind's pose, which is the root pose rotated by s_2 about the root's z axis.
"""

import mujoco
import numpy as np

from salamander.robot import Robot
from salamander.symmetry import Element, joint_matrix


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.empty(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def _mirror_quat(q: np.ndarray, g: Element) -> np.ndarray:
    """Orientation M R M for the reflection M of g (body frames are aligned with the world)."""
    q = q.copy()
    if g.mirror_x:  # M = diag(-1, 1, 1): (w, x, y, z) -> (w, x, -y, -z)
        q[2:] *= -1.0
    if g.mirror_y:  # M = diag(1, -1, 1): (w, x, y, z) -> (w, -x, y, -z)
        q[1] *= -1.0
        q[3] *= -1.0
    return q


def _mirror_vec(v: np.ndarray, g: Element) -> np.ndarray:
    return v * np.array([g.planar[0], g.planar[1], 1.0])


def _mirror_axial(w: np.ndarray, g: Element) -> np.ndarray:
    """Angular velocities are pseudovectors: w -> det(M) M w."""
    det = g.planar[0] * g.planar[1]
    return det * _mirror_vec(w, g)


def map_state(robot: Robot, g: Element, qpos: np.ndarray, qvel: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """G > (qpos, qvel) for one robot."""
    qpos, qvel = np.asarray(qpos, float), np.asarray(qvel, float)
    P = joint_matrix(g)
    pos, quat, v, w = qpos[0:3], qpos[3:7], qvel[0:3], qvel[3:6]
    if g.mirror_x:  # the root becomes spine_hind: rotate by s_2 about the root's z axis
        s2 = robot.qpos_adr[13]
        half = 0.5 * qpos[s2]
        quat = _quat_mul(quat, np.array([np.cos(half), 0.0, 0.0, np.sin(half)]))
        c, s = np.cos(qpos[s2]), np.sin(qpos[s2])
        w = np.array([c * w[0] + s * w[1], -s * w[0] + c * w[1], w[2] + qvel[robot.qvel_adr[13]]])
    new_qpos, new_qvel = qpos.copy(), qvel.copy()
    new_qpos[0:3] = _mirror_vec(pos, g)
    new_qpos[3:7] = _mirror_quat(quat, g)
    new_qvel[0:3] = _mirror_vec(v, g)
    new_qvel[3:6] = _mirror_axial(w, g)
    new_qpos[robot.qpos_adr] = P @ qpos[robot.qpos_adr]
    new_qvel[robot.qvel_adr] = P @ qvel[robot.qvel_adr]
    return new_qpos, new_qvel


def body_partner(name: str, g: Element) -> str:
    """The body that `name` maps onto under g (front <-> hind, left <-> right)."""
    swaps = []
    if g.mirror_x:
        swaps += [("lf", "lh"), ("rf", "rh"), ("front", "hind")]
    if g.mirror_y:
        swaps += [("lf", "rf"), ("lh", "rh")]
    for a, b in swaps:
        if name.startswith(a):
            name = b + name[len(a):]
        elif name.startswith(b):
            name = a + name[len(b):]
        elif name.endswith(a):
            name = name[: -len(a)] + b
        elif name.endswith(b):
            name = name[: -len(b)] + a
    return name


def map_body_positions(model: mujoco.MjModel, g: Element, xpos: np.ndarray) -> np.ndarray:
    """G > world positions of all bodies: mirror, then move each to its partner's slot."""
    out = np.empty_like(xpos)
    for b in range(model.nbody):
        partner = model.body(body_partner(model.body(b).name, g)).id if b else 0
        out[partner] = _mirror_vec(xpos[b], g)
    return out
