"""MuJoCo's passive viewer beside the sim node, where a display exists; never a reason to fail.

The viewer is for watching: a node started with `viewer: true` on a machine without a display
(CI, a robot computer over ssh) says so once in its log and runs headless, exactly as without
the parameter. The viewer draws from its own copy of the state, taken in `sync`, at most
`max_rate_hz` times per wall second, so a fast real_time_factor does not spend the node's time
on frames nobody can see.
"""

import os
import time
from collections.abc import Mapping


def display_missing(environ: Mapping[str, str] = os.environ) -> str | None:
    """Why no window can open here (None when an X11 or Wayland display is set)."""
    if environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return None
    return "no display (DISPLAY and WAYLAND_DISPLAY are unset)"


class SimViewer:
    """A passive viewer on one MjData, synced at a bounded wall-clock rate."""

    def __init__(self, handle, max_rate_hz: float = 60.0):
        self.handle = handle
        self.min_interval = 1.0 / max_rate_hz
        self.last_sync = 0.0

    @classmethod
    def open(cls, model, data) -> "tuple[SimViewer | None, str]":
        """(viewer, log line) or (None, why not): the caller logs the line either way."""
        reason = display_missing()
        if reason is None:
            try:
                import mujoco.viewer

                return cls(mujoco.viewer.launch_passive(model, data)), "viewer: MuJoCo passive viewer open"
            except Exception as err:  # GLFW reports a missing or refused display in many ways
                reason = f"cannot open MuJoCo's viewer ({err.__class__.__name__}: {err})"
        return None, f"viewer: {reason}; running headless"

    def sync(self) -> bool:
        """Show the current state if due; False once the user closed the window."""
        if not self.handle.is_running():
            return False
        now = time.monotonic()
        if now - self.last_sync >= self.min_interval:
            self.handle.sync()
            self.last_sync = now
        return True

    def close(self) -> None:
        self.handle.close()
