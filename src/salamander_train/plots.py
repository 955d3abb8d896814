"""`plot`: the paper's figures as PNG files.

- `trajectories`: one subplot per gait category, every gait of it from the origin, arrows for
  body yaw at regular intervals, colour fading light -> dark with time (paper, Fig. "traj").
- `phases`: phases of the five body parts while a command sequence is switched in place every
  segment, background coloured by category (paper, Fig. "phase").
- `curves`: training reward curves from TensorBoard logs, mean +- half std over a window
  (paper, Fig. "rwd").
matplotlib is imported inside the commands (Agg backend) so that the CLI starts fast.
"""

import argparse
from pathlib import Path

import numpy as np

from salamander.constants import BODY_PARTS
from salamander.gaits import CATEGORIES, GAITS
from salamander.pose import pose_change
from salamander_train.checkpoint import load_any
from salamander_train.cli import cli_errors, fail
from salamander_train.evaluate import parse_gait_sequence
from salamander_train.files import atomic_write
from salamander_train.rollout import Command, rollout, rollout_sequence

CATEGORY_CMAPS: dict[str, str] = {
    "linear": "Blues", "lateral": "Oranges", "rotational": "Greens", "curved": "Reds",
    "diagonal": "Purples", "oblique_1": "YlOrBr", "oblique_2": "RdPu",
}
"""One colour map per category, shared by the trajectory and the phase figures."""
assert set(CATEGORY_CMAPS) == set(CATEGORIES)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, out: str) -> None:
    fmt = Path(out).suffix.lstrip(".") or "png"
    atomic_write(out, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight"))
    print(f"wrote {out}")


def _in_start_frame(pose: np.ndarray) -> np.ndarray:
    """(T+1, 3) poses relative to the first one: start at the origin facing +x."""
    return pose_change(np.broadcast_to(pose[0], pose.shape), pose)


def plot_trajectories(args: argparse.Namespace) -> None:
    plt = _pyplot()
    from matplotlib.collections import LineCollection

    with cli_errors():
        policy = load_any(args.checkpoint)
    rec = rollout(policy, [Command.from_gait(g.number) for g in GAITS], 1, args.duration, args.seed)
    every = max(1, round(args.arrow_every / rec.dt))
    fig, axes = plt.subplots(2, 4, figsize=(16, 8))
    for ax, category in zip(axes.flat, CATEGORIES, strict=False):
        cmap = plt.get_cmap(CATEGORY_CMAPS[category])
        members = [(c, s) for c, s in rec.groups() if c.category == category]
        paths = [_in_start_frame(rec.pose[s][0]) for _, s in members]
        extent = max(0.2, max(np.ptp(p[:, :2], axis=0).max() for p in paths))
        length = 0.06 * extent
        for (command, _), path in zip(members, paths, strict=True):
            shade = np.linspace(0.3, 1.0, len(path))
            seg = np.stack([path[:-1, :2], path[1:, :2]], axis=1)
            ax.add_collection(LineCollection(seg, colors=cmap(shade[1:]), linewidths=1.0))
            k = np.arange(0, len(path), every)
            ax.quiver(path[k, 0], path[k, 1], np.cos(path[k, 2]), np.sin(path[k, 2]), color=cmap(shade[k]),
                      angles="xy", scale_units="xy", scale=1.0 / length, width=0.006)
            ax.annotate(str(command.gait), path[-1, :2], textcoords="offset points", xytext=(4, 4),
                        fontsize=9, color=cmap(1.0))
        ax.plot(0.0, 0.0, "k+", ms=8)
        ax.set_title(category.replace("_", " "))
        ax.set_aspect("equal", adjustable="datalim")
        ax.autoscale_view()
        ax.set_xlabel("x [m] (initial body frame)")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(CATEGORIES):]:
        ax.axis("off")
    fig.suptitle(f"Trajectories, {rec.duration:g} s per gait, arrows every {every * rec.dt:g} s: body yaw")
    fig.tight_layout()
    _save(fig, args.out)


def _wrap_breaks(t: np.ndarray, phase: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Insert NaN where the phase wraps at 2 pi, so the line does not jump across the plot."""
    jumps = np.flatnonzero(np.abs(np.diff(phase)) > np.pi) + 1
    return np.insert(t, jumps, np.nan), np.insert(phase, jumps, np.nan)


def plot_phases(args: argparse.Namespace) -> None:
    plt = _pyplot()
    sequence = [Command.from_gait(n) for n in args.sequence]
    with cli_errors():
        policy = load_any(args.checkpoint)
    if policy.action_space != "phase":
        fail(f"{args.checkpoint}: a {policy.action_space}-space policy has no phases to plot")
    rec = rollout_sequence(policy, sequence, args.segment, args.seed)
    t = np.arange(rec.steps + 1) * rec.dt
    per = rec.steps // len(sequence)
    fig, axes = plt.subplots(len(BODY_PARTS), 1, figsize=(12, 9), sharex=True)
    for i, (ax, part) in enumerate(zip(axes, BODY_PARTS, strict=True)):
        for k, command in enumerate(sequence):
            colour = plt.get_cmap(CATEGORY_CMAPS[command.category])(0.25)
            ax.axvspan(k * per * rec.dt, (k + 1) * per * rec.dt, color=colour, lw=0)
            if i == 0:
                ax.text((k + 0.5) * per * rec.dt, 2 * np.pi * 1.05, f"{command.gait} {command.name}",
                        ha="center", va="bottom", fontsize=8)
        ax.plot(*_wrap_breaks(t, rec.phase[0, :, i]), color="k", lw=1.2)
        ax.set_ylim(0, 2 * np.pi)
        ax.set_yticks([0, np.pi, 2 * np.pi], ["0", "π", "2π"])
        ax.set_ylabel(f"φ {part}")
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Phase evolution, command switched every {per * rec.dt:g} s without reset", y=1.0)
    fig.tight_layout()
    _save(fig, args.out)


def read_scalars(run_dir: Path, tag: str) -> tuple[np.ndarray, np.ndarray] | None:
    """(iterations, values) of one TensorBoard scalar in `run_dir`, or None if it was not logged."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir), size_guidance={"scalars": 0})
    acc.Reload()
    if tag not in acc.Tags().get("scalars", []):
        return None
    events = acc.Scalars(tag)
    return np.array([e.step for e in events]), np.array([e.value for e in events])


def smooth(values: np.ndarray, window: int) -> tuple[np.ndarray, np.ndarray]:
    """Trailing-window mean and std: entry i summarises values[max(0, i - window + 1) : i + 1]."""
    v = np.asarray(values, dtype=float)
    mean, std = np.empty_like(v), np.empty_like(v)
    for i in range(len(v)):
        w = v[max(0, i - window + 1): i + 1]
        mean[i], std[i] = w.mean(), w.std()
    return mean, std


CURVE_TAGS = (("Train/mean_reward", "mean episode reward"),
              ("Episode/no_coverage", "episode reward without the coverage term"))


def plot_curves(args: argparse.Namespace) -> None:
    plt = _pyplot()
    runs = [Path(d) for d in args.run_dir]
    labels = args.label or [r.name for r in runs]
    if len(labels) != len(runs):
        fail(f"{len(labels)} --label for {len(runs)} --run-dir")
    for r in runs:
        if not r.is_dir() or not any(r.glob("events.out.tfevents.*")):
            fail(f"{r}: no TensorBoard event files (events.out.tfevents.*)")
    data = {tag: [read_scalars(r, tag) for r in runs] for tag, _ in CURVE_TAGS}
    for r, d in zip(runs, data[CURVE_TAGS[0][0]], strict=True):
        if d is None:
            fail(f"{r}: no {CURVE_TAGS[0][0]} scalars in the TensorBoard logs")
    panels = [(tag, title) for tag, title in CURVE_TAGS if any(d is not None for d in data[tag])]
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.5), squeeze=False)
    for ax, (tag, title) in zip(axes[0], panels, strict=True):
        for label, d in zip(labels, data[tag], strict=True):
            if d is None:
                continue
            mean, std = smooth(d[1], args.window)
            (line,) = ax.plot(d[0], mean, label=label, lw=1.5)
            ax.fill_between(d[0], mean - std / 2, mean + std / 2, color=line.get_color(), alpha=0.25)
        ax.set_title(f"{tag}: {title}")
        ax.set_xlabel("iteration")
        ax.set_ylabel("reward")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(f"Training reward, mean ± half std over {args.window} iterations")
    fig.tight_layout()
    _save(fig, args.out)


def add_parser(sub) -> None:
    p = sub.add_parser("plot", help="trajectory, phase-evolution and training-curve figures (PNG)")
    modes = p.add_subparsers(dest="figure", required=True)

    t = modes.add_parser("trajectories", help="the seven-category trajectory figure")
    t.add_argument("--checkpoint", required=True, help="model_*.pt or an exported policy dir")
    t.add_argument("--out", required=True, help="output PNG")
    t.add_argument("--duration", type=float, default=30.0, help="seconds per gait")
    t.add_argument("--arrow-every", type=float, default=2.0, help="seconds between yaw arrows")
    t.add_argument("--seed", type=int, default=0)
    t.set_defaults(func=plot_trajectories)

    ph = modes.add_parser("phases", help="phase evolution over a command sequence")
    ph.add_argument("--checkpoint", required=True, help="model_*.pt or an exported policy dir")
    ph.add_argument("--out", required=True, help="output PNG")
    ph.add_argument("--sequence", type=parse_gait_sequence, default=[1, 4, 2, 3, 5, 6],
                    help="gait numbers in order (default 1,4,2,3,5,6 as in the paper)")
    ph.add_argument("--segment", type=float, default=15.0, help="seconds per command")
    ph.add_argument("--seed", type=int, default=0)
    ph.set_defaults(func=plot_phases)

    c = modes.add_parser("curves", help="training reward curves from TensorBoard logs")
    c.add_argument("--run-dir", action="append", required=True, help="a run directory (repeatable)")
    c.add_argument("--label", action="append", default=None, help="legend label per --run-dir")
    c.add_argument("--out", required=True, help="output PNG")
    c.add_argument("--window", type=int, default=20, help="smoothing window [iterations]")
    c.set_defaults(func=plot_curves)
