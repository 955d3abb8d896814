"""`export`: a deployable policy directory (policy.pt + policy.json) from a training checkpoint.

The action space is read from the checkpoint's actor input width, so the e2e baseline and the
phase policy export with the same command; the core writes both files all-or-nothing.
"""

import argparse
from pathlib import Path

from salamander.policy_io import METADATA_FILE, load_policy
from salamander_train.checkpoint import export_checkpoint
from salamander_train.cli import cli_errors


def run(args: argparse.Namespace) -> None:
    with cli_errors():
        out = export_checkpoint(args.checkpoint, args.out)
        meta = load_policy(out).metadata  # read back: what was written is loadable
    net = meta["network"]
    print(f"exported {args.checkpoint} (iteration {meta['iteration']}, {meta['action_space']} actions, "
          f"{net['obs_dim']} -> {net['hidden_dims']} -> {net['action_dim']}) to {Path(out) / METADATA_FILE}")


def add_parser(sub) -> None:
    x = sub.add_parser("export", help="export a training checkpoint as a deployable policy")
    x.add_argument("--checkpoint", required=True, help="training checkpoint model_*.pt")
    x.add_argument("--out", required=True, help="output directory (policy.pt, policy.json)")
    x.set_defaults(func=run)
