"""rsl-rl-lib's PPO with its advantages standardised within each gait category of the batch.

rsl-rl standardises the advantages over the whole batch before the surrogate loss, so a sample's
weight in the policy gradient is its advantage over the batch's spread. The gait categories
differ in that spread: early in a run the lateral commands' raw advantages spread 2.5 times less
than forward and backward's (`scripts/advantage_by_gait.py`, docs/TRAINING.md), and the one
network that serves all 22 commands learns them with 0.44 of their share of the samples' weight.
Standardised within each category, every category pulls with the weight of its samples. The
category of a sample is read from the command block of its observation (its nearest repertoire
command), so the rollout storage needs nothing beyond what rsl-rl keeps.

A preset's `ppo.category_advantages_from` can keep rsl-rl's batch-wide standardisation for the
first updates of a run: with it from update 0 every command settles on the lateral commands'
two-leg drive, with the batch's the run settles on the forward trot, and switched once the trot
is set every leg keeps sweeping while the sideways headings move toward their commands
(docs/TRAINING.md).
"""

import torch
from rsl_rl.algorithms import PPO

from salamander.constants import obs_block
from salamander.gaits import CATEGORIES, COMMAND_TABLE, GAITS
from salamander_train.shared_backbone import SharedBackbonePPO

_COMMANDS = torch.as_tensor(COMMAND_TABLE, dtype=torch.float32)
_CATEGORY_OF_GAIT = torch.tensor([CATEGORIES.index(g.category) for g in GAITS])
_COMMAND = obs_block("command")
"""The command block [v*_x, v*_y, omega*] of the observation."""


def command_categories(commands: torch.Tensor) -> torch.Tensor:
    """Index in CATEGORIES of each command row (..., 3): the category of its nearest repertoire gait."""
    flat = commands.reshape(-1, commands.shape[-1]).float()
    gait = torch.cdist(flat, _COMMANDS.to(flat.device)).argmin(dim=-1)
    return _CATEGORY_OF_GAIT.to(flat.device)[gait].reshape(commands.shape[:-1])


def standardise_within(values: torch.Tensor, groups: torch.Tensor) -> torch.Tensor:
    """`values` standardised (mean 0, std 1) within each group label; a group of one sample is 0."""
    out = torch.zeros_like(values)
    for g in torch.unique(groups):
        m = groups == g
        v = values[m]
        if v.numel() > 1:
            out[m] = (v - v.mean()) / (v.std() + 1e-8)
    return out


class CategoryAdvantages:
    """Replaces PPO's batch-wide advantage standardisation by one within each gait category, from
    update `first_update` on (0 unless `schedule_categories` says otherwise).

    The runner calls `compute_returns` once per update, so the algorithm counts its own updates
    from the index `schedule_categories` gives it (a resumed run's next update).
    """

    first_update: int = 0
    next_update: int = 0

    def schedule_categories(self, first_update: int, next_update: int) -> None:
        """Standardise within categories from update `first_update` on; the next
        `compute_returns` is update `next_update`'s.
        """
        self.first_update, self.next_update = first_update, next_update

    def compute_returns(self, obs) -> None:
        update, self.next_update = self.next_update, self.next_update + 1
        if update < self.first_update:
            super().compute_returns(obs)
            return
        per_mini_batch = self.normalize_advantage_per_mini_batch
        self.normalize_advantage_per_mini_batch = True  # rsl-rl then leaves the advantages raw
        try:
            super().compute_returns(obs)
        finally:
            self.normalize_advantage_per_mini_batch = per_mini_batch
        st = self.storage
        groups = command_categories(st.observations["policy"][..., _COMMAND])
        st.advantages = standardise_within(st.advantages.squeeze(-1), groups).unsqueeze(-1)


class CategoryPPO(CategoryAdvantages, PPO):
    """rsl-rl's PPO, advantages standardised per gait category."""


class CategorySharedBackbonePPO(CategoryAdvantages, SharedBackbonePPO):
    """The shared-backbone PPO, advantages standardised per gait category."""
