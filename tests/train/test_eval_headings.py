"""`eval --headings K [--headings-seed S]` and `eval --randomize [PRESET]`: headings off the 22, the
flags' refusals in one line, and rollouts under a preset's ranges.
"""

import json
import math

import pytest

from salamander.gaits import GAITS
from salamander.resources import data_path
from salamander_train.__main__ import main
from salamander_train.evaluation.cli import heading_offset, heading_set
from salamander_train.presets import load_preset

SHIPPED = data_path("policies", "default")
REPERTOIRE_HEADINGS = sorted({g.heading for g in GAITS if g.heading is not None})


def _off_the_repertoire(heading: float) -> bool:
    grid = heading / (math.pi / 8)
    return abs(grid - round(grid)) > 1e-6


@pytest.mark.parametrize("count, first", [(1, math.pi / 16), (3, math.pi / 16), (8, math.pi / 16),
                                          (16, math.pi / 16), (22, math.pi / 16), (32, math.pi / 32),
                                          (48, math.pi / 48), (360, math.pi / 16)])
def test_k_headings_are_evenly_spaced_and_none_is_a_repertoire_heading(count, first):
    headings = heading_set(count)
    assert len(headings) == count and heading_offset(count) == first
    expected = sorted(math.fmod(first + 2 * math.pi * j / count, 2 * math.pi) for j in range(count))
    assert headings == pytest.approx(expected, abs=1e-12) and headings == sorted(headings)
    gaps = [b - a for a, b in zip(headings, headings[1:] + [headings[0] + 2 * math.pi], strict=True)]
    assert gaps == pytest.approx([2 * math.pi / count] * count)
    assert all(0 <= h < 2 * math.pi and _off_the_repertoire(h) for h in headings)
    assert len(REPERTOIRE_HEADINGS) == 16 and all(not _off_the_repertoire(h) for h in REPERTOIRE_HEADINGS)


def test_every_k_from_1_to_360_misses_the_repertoire():
    for count in range(1, 361):
        assert all(_off_the_repertoire(h) for h in heading_set(count)), count


def test_a_headings_seed_draws_k_sorted_headings_on_the_circle():
    headings = heading_set(32, seed=5)
    assert len(headings) == 32 and headings == sorted(headings) and headings == heading_set(32, seed=5)
    assert all(0 <= h < 2 * math.pi and _off_the_repertoire(h) for h in headings)
    assert headings != heading_set(32, seed=6)


def _refused(argv: list[str], capsys) -> str:
    with pytest.raises(SystemExit) as exc:
        main(["eval", "--checkpoint", "missing.pt", *argv])
    assert exc.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")
    return lines[0]


@pytest.mark.parametrize("argv, fragment", [
    (["--headings", "0"], "argument --headings: must be > 0, got 0"),
    (["--headings", "361"], "argument --headings: must be <= 360 (the ceiling), got 361"),
    (["--headings", "x"], "argument --headings: expected an integer, got 'x'"),
    (["--headings", "4", "--gaits", "1"], "argument --gaits: not allowed with argument --headings"),
    (["--headings", "4", "--command", "0.3,0"], "argument --command: not allowed with argument --headings"),
    (["--headings", "4", "--headings-seed", "-1"], "argument --headings-seed: must be an integer in 0.."),
    (["--headings-seed", "3"], "--headings-seed needs --headings K"),
    (["--randomize", "cpu"], "--randomize cpu: the preset has no randomization (env.randomization is null)"),
    (["--randomize", "paper"], "--randomize paper: the preset has no randomization"),
    (["--randomize", "nonesuch"], "--randomize nonesuch: unknown preset 'nonesuch'"),
])
def test_the_flags_are_refused_in_one_line(argv, fragment, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert fragment in _refused(argv, capsys)
    assert not list(tmp_path.iterdir())


def test_headings_under_the_robust_ranges_are_custom_commands_in_other_physics(tmp_path):
    docs = {}
    for name, extra in (("plain", []), ("randomized", ["--randomize"])):
        out = tmp_path / f"{name}.json"
        assert main(["eval", "--checkpoint", str(SHIPPED), "--headings", "3", "--episodes", "2",
                     "--duration", "2", "--json", str(out), *extra]) == 0
        docs[name] = json.loads(out.read_text())
    plain, randomized = docs["plain"], docs["randomized"]
    assert plain["randomization"] is None
    ranges = load_preset("robust").env.randomization
    assert randomized["randomization"] == {k: list(v) for k, v in ranges.__dict__.items()}
    for doc in docs.values():
        assert [(g["gait"], g["category"], g["turn"]) for g in doc["gaits"]] == [(0, "custom", 0)] * 3
        assert [g["heading_rad"] for g in doc["gaits"]] == pytest.approx(heading_set(3), abs=1e-6)
        assert all(g["deviation_angle_deg"] is not None for g in doc["gaits"])
    speeds = [[g["speed_mps"]["mean"] for g in d["gaits"]] for d in (plain, randomized)]
    assert speeds[0] != speeds[1]  # the same policy and seed, other physics
