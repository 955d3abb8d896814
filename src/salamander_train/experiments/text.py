"""Sentence pieces of the report, templated on comparisons computed from the records.

Rule: a number in a sentence is either read from a record or taken from paper_values and called
the paper's; interpretation ("higher", "lower", "wider") is chosen by comparing such numbers,
never typed in. The likely causes of a difference are likewise listed from recorded facts
(platform, training budget, preset, protocol, stand-ins).
"""

from collections.abc import Sequence

from salamander_train.experiments.data import METHODS, Record
from salamander_train.experiments.paper_values import PAPER_EPISODE_STEPS, PAPER_TRAINING_EPISODES

PAPER_ENV_STEPS = PAPER_TRAINING_EPISODES * PAPER_EPISODE_STEPS
"""The paper's training budget in control steps (Table "para": 100,000 episodes of 300 steps)."""


def compare(a: float, b: float, more: str = "higher than", less: str = "lower than") -> str:
    """The word for a against b."""
    return more if a > b else less if a < b else "equal to"


def wins(values: dict[str, dict[int, float]], target: str, lower_is_better: bool = False) -> tuple[int, int]:
    """(gaits where `target` beats every other method, gaits compared); needs >= 2 methods."""
    others = [m for m in values if m != target]
    gaits = [g for g in values[target] if all(g in values[o] for o in others)]
    sign = -1.0 if lower_is_better else 1.0
    n = sum(all(sign * values[target][g] > sign * values[o][g] for o in others) for g in gaits)
    return n, len(gaits)


def labels(methods: Sequence[str]) -> str:
    """'Ours, w/o Cov. and w/o Aug.' style list of method labels."""
    names = [METHODS[m] for m in methods]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def missing_note(groups: dict[str, list[Record]], needed: Sequence[str]) -> str:
    """A sentence naming the methods without a record, or ''."""
    absent = [m for m in needed if m not in groups]
    if not absent:
        return ""
    return f"No record for {labels(absent)}: its cells are empty and comparisons with it are left out. "


def protocol_notes(records: Sequence[Record], episodes_key: str, duration_key: str, paper_episodes: int,
                   paper_duration: float) -> list[str]:
    """One note per record whose rollouts were fewer or shorter than the paper's protocol."""
    notes = []
    for r in records:
        p = r.manifest["protocol"]
        if p[episodes_key] != paper_episodes or p[duration_key] != paper_duration:
            notes.append(f"`{r.path.name}` used {p[episodes_key]} × {p[duration_key]:g} s per gait "
                         f"instead of the paper's {paper_episodes} × {paper_duration:g} s.")
    return notes


def budget_notes(records: Sequence[Record]) -> list[str]:
    """Training budget and preset of each record against the paper's."""
    notes = []
    for r in records:
        run, tr = r.manifest["run"], r.manifest["training"]
        share = 100.0 * run["env_steps"] / PAPER_ENV_STEPS
        notes.append(f"`{r.path.name}` ({METHODS[r.method]}) trained {run['env_steps']:,} env steps "
                     f"({share:.1f} % of the paper's {PAPER_ENV_STEPS:,}) with the `{tr['preset']}` preset"
                     + (f" and the network {tr['hidden_dims']}" if tr["preset"] != "paper" else "") + ".")
        if not run["run_finished_at_checkpoint"]:
            notes.append(f"`{r.path.name}`: no finished training session ends at {run['checkpoint']} "
                         "(the run was still training, or was stopped, when it was recorded).")
    return notes


def stand_in_notes(records: Sequence[Record]) -> list[str]:
    """What each stand-in record really is."""
    notes = []
    for r in records:
        if r.manifest["stand_in"]:
            diffs = ", ".join(f"{k} = {v['run_has']!r} (method needs {v['method_needs']!r})"
                              for k, v in r.manifest["stand_in_for"].items())
            notes.append(f"`{r.path.name}` is a STAND-IN for {METHODS[r.method]}: its run has {diffs}. "
                         "Its numbers say nothing about that method.")
    return notes


def sentences(parts: Sequence[str]) -> str:
    """Join sentence groups with single spaces, skipping empty ones."""
    return " ".join(p.strip() for p in parts if p.strip())


def bullets(items: Sequence[str]) -> str:
    """Markdown bullet list ('' when empty)."""
    return "\n".join(f"- {s}" for s in items)


def causes(records: Sequence[Record], platform: str | None, protocol: list[str]) -> str:
    """The 'where we differ' list: platform, stand-ins, protocol, budget."""
    items = ([platform] if platform else []) + stand_in_notes(records) + protocol + budget_notes(records)
    lead = "Where the numbers differ, the recorded differences from the paper's setting are:"
    return lead + "\n\n" + bullets(items)
