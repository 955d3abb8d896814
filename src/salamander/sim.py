"""N independent robots stepped in parallel threads (one MjData each; mj_step releases the GIL).

This is the physics half of the training env and of the sim node: set joint targets, advance
one control period of `n_substeps` physics steps, read the girdle positions the mocap would see.
The robots share one MjModel unless `own_models()` gives each its copy (domain randomisation).
"""

import copy
from concurrent.futures import ThreadPoolExecutor

import mujoco
import numpy as np

from salamander.robot import Robot
from salamander.state import checked

_STATE = mujoco.mjtState.mjSTATE_INTEGRATION  # all that mj_step reads, warm start included


class BatchSim:
    """Batched MuJoCo physics for `num` robots on `threads` worker threads."""

    def __init__(self, robot: Robot, num: int, n_substeps: int, threads: int = 1):
        self.robot = robot
        self.model = robot.model
        self.models = [self.model] * num  # robot i steps in models[i]
        self.num = num
        self.n_substeps = n_substeps
        self.data = [mujoco.MjData(self.model) for _ in range(num)]
        self.threads = max(1, min(threads, num))
        bounds = np.linspace(0, num, self.threads + 1).astype(int)
        self._chunks = [range(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
        self._pool = ThreadPoolExecutor(self.threads) if self.threads > 1 else None
        self.front = np.zeros((num, 3))
        self.hind = np.zeros((num, 3))
        self._ctrl = np.zeros((num, self.model.nu))
        self._hold: np.ndarray | None = None

    def own_models(self) -> list[mujoco.MjModel]:
        """Give every robot its own copy of the model, whose parameters may then differ."""
        self.models = [copy.copy(self.model) for _ in range(self.num)]
        return self.models

    def _run(self, fn, chunks) -> None:
        if self._pool is None:
            for c in chunks:
                fn(c)
        else:
            list(self._pool.map(fn, chunks))

    def _step_chunk(self, ids) -> None:
        n, hold = self.n_substeps, self._hold
        for i in ids:
            m, d = self.models[i], self.data[i]
            held = 0 if hold is None else int(hold[i])
            if held:  # the previous targets, still in d.ctrl, act during the latency
                mujoco.mj_step(m, d, nstep=held)
            d.ctrl[:] = self._ctrl[i]
            mujoco.mj_step(m, d, nstep=n - held)
            self._read_girdles(i)

    def step(self, ctrl: np.ndarray, hold_steps: np.ndarray | None = None) -> None:
        """Hold joint targets `ctrl` (num, 15) for one control period on every robot; where
        `hold_steps` (num,) is given, robot i keeps its previous targets for its first
        hold_steps[i] physics steps (a control latency).
        """
        self._ctrl[:] = ctrl
        self._hold = hold_steps
        self._run(self._step_chunk, self._chunks)

    def step_raw(self, ctrl: np.ndarray) -> None:
        """The same physics work with nothing else (no girdle read-out, no controller): the raw
        ceiling that `bench` compares the env to, replaying the env's own joint targets.
        """
        n = self.n_substeps

        def chunk(ids):
            for i in ids:
                self.data[i].ctrl[:] = ctrl[i]
                mujoco.mj_step(self.models[i], self.data[i], nstep=n)

        self._run(chunk, self._chunks)

    def copy_state_from(self, other: "BatchSim") -> None:
        """Make every robot's MjData a copy of `other`'s (same model and number of robots)."""
        for dst, src in zip(self.data, other.data, strict=True):
            mujoco.mj_copyData(dst, self.model, src)

    def state(self) -> np.ndarray:
        """(num, k) MuJoCo integration state of every robot: physics restored from it steps bit
        for bit as the original would have (the contacts and other derived quantities are
        recomputed from it by every step).
        """
        size = mujoco.mj_stateSize(self.model, _STATE)
        out = np.empty((self.num, size))
        for i, d in enumerate(self.data):
            mujoco.mj_getState(self.model, d, out[i], _STATE)
        return out

    def set_state(self, state: np.ndarray) -> None:
        """Restore what `state` returned (same model and number of robots), girdles included."""
        state = checked(np.empty((self.num, mujoco.mj_stateSize(self.model, _STATE))), state, "sim")
        for i, d in enumerate(self.data):
            mujoco.mj_setState(self.model, d, state[i], _STATE)
            self._read_girdles(i)

    def _read_girdles(self, i: int) -> None:
        """Robot `i`'s girdle positions from its current qpos (what the mocap would see)."""
        d = self.data[i]
        mujoco.mj_kinematics(self.models[i], d)
        self.front[i] = d.xpos[self.robot.front_girdle]
        self.hind[i] = d.xpos[self.robot.hind_girdle]

    def reset(self, ids: np.ndarray, joint_pos: np.ndarray, height: float, settle_steps: int,
              yaw: np.ndarray | None = None) -> None:
        """Place robots `ids` at the origin with joint angles `joint_pos` and let them settle."""
        ids = np.asarray(ids)
        robot = self.robot
        yaw = np.zeros(len(ids)) if yaw is None else yaw
        job = {int(i): k for k, i in enumerate(ids)}

        def chunk(rng):
            for i in rng:
                if i not in job:
                    continue
                k = job[i]
                m, d = self.models[i], self.data[i]
                mujoco.mj_resetData(m, d)
                d.qpos[0:3] = (0.0, 0.0, height)
                d.qpos[3:7] = (np.cos(yaw[k] / 2), 0.0, 0.0, np.sin(yaw[k] / 2))
                d.qpos[robot.qpos_adr] = joint_pos[k]
                d.ctrl[:] = joint_pos[k]
                mujoco.mj_step(m, d, nstep=settle_steps)
                self._read_girdles(i)

        self._run(chunk, self._chunks)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
