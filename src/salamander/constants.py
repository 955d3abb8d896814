"""Single source of truth for the order of body parts, phases, joints and observation entries.

Every array in the project that is indexed by body part, phase or joint uses the orders below;
the symmetry tables, the trajectory generator, the messages and the servo map all follow them.
"""

import math

BODY_PARTS: tuple[str, ...] = ("LF", "LH", "RF", "RH", "S")
"""Body parts, also the order of phases and phase velocities (paper: a_t)."""

LEGS: tuple[str, ...] = BODY_PARTS[:4]
NUM_PHASES = len(BODY_PARTS)
NUM_LEGS = len(LEGS)

JOINT_NAMES: tuple[str, ...] = (
    "lf_1", "lf_2", "lf_3",
    "lh_1", "lh_2", "lh_3",
    "rf_1", "rf_2", "rf_3",
    "rh_1", "rh_2", "rh_3",
    "s_1", "s_2", "s_3",
)  # fmt: skip
"""The 15 joints in the order of the paper's target vector u_tg (spine numbered front to hind)."""

NUM_JOINTS = len(JOINT_NAMES)

FRONT_GIRDLE_BODY = "front_girdle"
HIND_GIRDLE_BODY = "hind_girdle"

TG_AMPLITUDE = math.pi / 12
"""A: amplitude of every sinusoid of the trajectory generator [rad]."""

TG_OFFSET = 31.0 * math.pi / 180.0
"""theta_offset: baseline of leg joint 2, which holds the body off the ground [rad]."""

OMEGA_MAX = math.pi / 2
"""Phase velocities are clipped to [-OMEGA_MAX, OMEGA_MAX] rad/s."""

CTRL_DT = 0.1
"""Control interval Delta t [s]: policy, phase integration and TG all run at this period."""

GAIT_PERIOD = 5.0
"""Desired gait period T* [s]; the pose and phase stacks span it."""

STACK_LENGTH = round(GAIT_PERIOD / CTRL_DT)
"""Entries in the pose stack and the phase stack (T*/Delta t = 50)."""

EPISODE_STEPS = 300
"""Control steps per training episode."""

OBS_LAYOUT: tuple[tuple[str, int], ...] = (
    ("command", 3),  # v*_x, v*_y, omega*
    ("pose_change", 3),  # dx, dy, dpsi over the pose stack
    ("phase", 2 * NUM_PHASES),  # sin(phi_i), cos(phi_i) per body part
    ("coverage", NUM_LEGS),  # cov_i per leg
)
"""The 20-D observation of the paper, in order, as (name, width) blocks."""

OBS_DIM = sum(width for _, width in OBS_LAYOUT)


def obs_block(name: str) -> slice:
    """Where block `name` of OBS_LAYOUT sits in the observation vector."""
    start = 0
    for block, width in OBS_LAYOUT:
        if block == name:
            return slice(start, start + width)
        start += width
    raise KeyError(f"no observation block {name!r}; the blocks are {[n for n, _ in OBS_LAYOUT]}")

ACTION_DIM = NUM_PHASES

SERVO_NO_LOAD_SPEED = 40.0 / 60.0 * 2.0 * math.pi
"""No-load speed of the XW540-T260 at 12 V, 40 rpm = 4.19 rad/s: no joint of the robot turns faster."""

RESET_HEIGHT = 0.11
"""Height [m] the body is dropped from at a reset (the highest stance hip height plus margin)."""

SETTLE_TIME = 0.3
"""Time [s] a reset robot settles in its start posture before the episode (or the sim node) starts."""
