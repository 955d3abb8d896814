"""Representations of the reflection group {e, g1, g2, g1 o g2} (paper, Table "Symmetry
transformations") on observations, actions and joint vectors, and the matching map on the full
MuJoCo state.

g1 reflects front-back (x -> -x), g2 left-right (y -> -y). On body parts each g is a permutation
plus, for some parts, the phase reflection phi -> pi - phi (sin kept, cos and omega negated).
Everything below is derived from those three facts per element, so the tables cannot disagree.
"""

from dataclasses import dataclass

import numpy as np

from salamander.constants import JOINT_NAMES, NUM_LEGS, NUM_PHASES, OBS_DIM


@dataclass(frozen=True)
class Element:
    """One group element: body-part permutation, phase reflections, planar signs."""

    name: str
    part_source: tuple[int, ...]  # target part i takes source part part_source[i]
    reflect_legs: bool  # legs: phi -> pi - phi (front-back reflection)
    reflect_spine: bool  # spine: phi -> pi - phi (left-right reflection)
    planar: tuple[float, float, float]  # signs of (x, y, yaw) quantities

    @property
    def mirror_x(self) -> bool:
        return self.planar[0] < 0

    @property
    def mirror_y(self) -> bool:
        return self.planar[1] < 0


E = Element("e", (0, 1, 2, 3, 4), False, False, (1.0, 1.0, 1.0))
G1 = Element("g1", (1, 0, 3, 2, 4), True, False, (-1.0, 1.0, -1.0))
G2 = Element("g2", (2, 3, 0, 1, 4), False, True, (1.0, -1.0, -1.0))
G1G2 = Element("g1g2", (3, 2, 1, 0, 4), True, True, (-1.0, -1.0, 1.0))
GROUP: tuple[Element, ...] = (E, G1, G2, G1G2)
"""The group in the augmentation order [e; g1; g2; g1 o g2]."""


def _phase_reflected(g: Element) -> np.ndarray:
    return np.array([g.reflect_legs] * NUM_LEGS + [g.reflect_spine])


def action_matrix(g: Element) -> np.ndarray:
    """rho_A(g) on phase velocities (5x5): omega'_i = -+ omega_{source(i)}."""
    m = np.zeros((NUM_PHASES, NUM_PHASES))
    for i, (src, refl) in enumerate(zip(g.part_source, _phase_reflected(g), strict=True)):
        m[i, src] = -1.0 if refl else 1.0
    return m


def phase_map(g: Element, phase: np.ndarray) -> np.ndarray:
    """G acting on phases (..., 5): permute, then phi -> pi - phi where reflected, mod 2 pi."""
    p = np.asarray(phase)[..., list(g.part_source)]
    return np.mod(np.where(_phase_reflected(g), np.pi - p, p), 2.0 * np.pi)


def joint_matrix(g: Element) -> np.ndarray:
    """Rho on 15-D joint vectors: legs swap as parts do, joints 1 and 3 change sign under
    front-back reflection; the spine reverses order under g1 and changes sign under g2.
    """
    m = np.zeros((len(JOINT_NAMES), len(JOINT_NAMES)))
    for leg in range(NUM_LEGS):
        src = g.part_source[leg]
        for k in range(3):
            sign = -1.0 if (g.reflect_legs and k != 1) else 1.0
            m[3 * leg + k, 3 * src + k] = sign
    spine = 3 * NUM_LEGS
    for k in range(3):
        src = 2 - k if g.mirror_x else k
        m[spine + k, spine + src] = -1.0 if g.mirror_y else 1.0
    return m


def observation_matrix(g: Element) -> np.ndarray:
    """rho_S(g) on the 20-D observation."""
    m = np.zeros((OBS_DIM, OBS_DIM))
    m[0:3, 0:3] = np.diag(g.planar)  # v*_x, v*_y, omega*
    m[3:6, 3:6] = np.diag(g.planar)  # dx, dy, dpsi
    refl = _phase_reflected(g)
    for i, src in enumerate(g.part_source):
        m[6 + 2 * i, 6 + 2 * src] = 1.0  # sin(pi - phi) = sin(phi)
        m[7 + 2 * i, 7 + 2 * src] = -1.0 if refl[i] else 1.0
    for i, src in enumerate(g.part_source[:NUM_LEGS]):
        m[16 + i, 16 + src] = 1.0
    return m


def e2e_observation_matrix(g: Element) -> np.ndarray:
    """Rho on the end-to-end baseline's observation [command, pose change, last joint action]."""
    n = 6 + len(JOINT_NAMES)
    m = np.zeros((n, n))
    m[:6, :6] = observation_matrix(g)[:6, :6]
    m[6:, 6:] = joint_matrix(g)
    return m


def compose(a: Element, b: Element) -> Element:
    """The group element a o b, looked up by its action on phases (for tests of closure)."""
    probe = np.array([0.3, 1.1, 2.0, 4.0, 5.5])
    target = phase_map(a, phase_map(b, probe))
    for g in GROUP:
        if np.allclose(phase_map(g, probe), target):
            return g
    raise ValueError("not closed")
