"""The action spaces: which controller a policy drives, chosen in one place.

`phase` is the paper's method (PhaseController: phase velocities into the TG); `joint` is its
end-to-end baseline (JointController: joint angles directly). Everything that differs between
them is a class attribute or method of the controller, so callers ask the controller instead
of comparing names.
"""

from salamander.controller import PhaseController
from salamander.e2e import JointController

Controller = PhaseController | JointController

CONTROLLERS: dict[str, type[Controller]] = {c.action_space: c for c in (PhaseController, JointController)}
"""Controller class by action-space name, as in presets and policy files."""


def controller_class(action_space: str) -> type[Controller]:
    """The controller of `action_space`; a ValueError names the known ones."""
    try:
        return CONTROLLERS[action_space]
    except KeyError:
        raise ValueError(f"unknown action space {action_space!r}, expected one of "
                         f"{', '.join(CONTROLLERS)}") from None
