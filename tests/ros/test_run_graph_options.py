"""scripts/run_graph.py refuses a bad option before any node starts: exit code 2, argparse's usage
and one line naming the option, the value and what is allowed, and a file it was pointed at left
as it was. Each case is the launcher alone (no node is built, so nothing to wait for)."""

import hashlib
import subprocess

import pytest
from ros_graph import PYTHON, WORKSPACE, ros_env

SCRIPT = WORKSPACE / "scripts" / "run_graph.py"
RTF = "allowed 0.01..10000"


def sha256(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


CASES = [  # (options after --setup, the error line after "run_graph.py: error: ")
    *((["sim", "--real-time-factor", v], f"argument --real-time-factor: {v}, {RTF}")
      for v in ("-1", "0", "nan", "inf", "1e9")),
    (["sim", "--real-time-factor", "fast"], f"argument --real-time-factor: 'fast' is not a number, {RTF}"),
    (["hardware", "--real-time-factor", "2"], "--real-time-factor: sim only, the hardware graph runs on the "
     "wall clock"),
    (["sim", "--domain-id", "233"], "argument --domain-id: domain id 233 is outside 0..232"),
    (["sim", "--namespace", "/2fast"], "argument --namespace: namespace '/2fast': each part between '/' must be "
     "letters, digits and '_', not starting with a digit"),
    (["sim", "--discovery", "WAN"], "argument --discovery: invalid choice: 'WAN' (choose from "),  # quoting: Python's
    (["sim", "--policy", "{missing}"], "--policy {missing}: no such directory (an exported policy: policy.json, "
     "policy.pt)"),
    (["sim", "--policy", "{file}"], "--policy {file}: no such directory (an exported policy: policy.json, "
     "policy.pt)"),
    (["sim", "--record", "{file}", "--real-time-factor", "nan"], f"argument --real-time-factor: nan, {RTF}"),
    (["hardware", "--chain", "polling"], "argument --chain: invalid choice: 'polling' (choose from "),
]


@pytest.mark.parametrize("options, message", CASES, ids=[" ".join(o) for o, _ in CASES])
def test_a_bad_option_stops_the_launcher_before_any_node(tmp_path, options, message) -> None:
    given = tmp_path / "run.mcap"
    given.write_bytes(b"an earlier recording")
    before = sha256(given)
    paths = {"missing": str(tmp_path / "nowhere"), "file": str(given)}
    options = [o.format(**paths) for o in options]
    r = subprocess.run([PYTHON, str(SCRIPT), "--setup", *options], cwd=WORKSPACE, env=ros_env(),
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, (r.stdout, r.stderr)
    *usage, line = r.stderr.splitlines()
    expected = f"run_graph.py: error: {message.format(**paths)}"
    assert line == expected or (message.endswith("(choose from ") and line.startswith(expected))
    assert usage[0].startswith("usage: run_graph.py") and all(u.startswith(" ") for u in usage[1:])
    assert r.stdout == ""  # "run_graph: sim graph in ..." comes once the nodes have started
    assert sha256(given) == before
