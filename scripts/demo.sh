#!/usr/bin/env bash
# The README's main command: set up, start the simulated graph with policies/default, walk the
# gait sequence 1 -> 4 -> 2 -> 3 -> 5 -> 6 (15 s of sim time each), and write
# out/demo/{trajectory.png,phases.png,log.csv}, and the whole run as out/demo/demo.mcap (every
# topic of the graph; `python -m salamander_train plot recording --mcap out/demo/demo.mcap --out DIR`
# draws the same figures from it). The graph is stopped on exit, also on failure or Ctrl-C.
# DEMO_RTF=3 runs the simulation 3x faster than real time; DEMO_POLICY=DIR uses another exported
# policy; DEMO_RECORD=FILE records elsewhere, DEMO_RECORD= not at all; node logs: out/demo/graph.log.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT="${DEMO_OUT:-out/demo}"
RTF="${DEMO_RTF:-1.0}"
POLICY="${DEMO_POLICY:-policies/default}"
RECORD="${DEMO_RECORD-$OUT/demo.mcap}"

bash scripts/setup.sh
# env.sh reads unset variables; the generated message libraries need LD_LIBRARY_PATH from it.
set +u
# shellcheck disable=SC1091
source scripts/env.sh
set -u
if [[ ! -f "$POLICY/policy.json" ]]; then
  echo "demo: $POLICY/policy.json missing (the shipped policy is policies/default)" >&2
  exit 1
fi

mkdir -p "$OUT"
python scripts/run_graph.py --setup sim --real-time-factor "$RTF" --policy "$POLICY" \
  ${RECORD:+--record "$RECORD"} > "$OUT/graph.log" 2>&1 &
GRAPH=$!
stop_graph() {
  if kill -0 "$GRAPH" 2>/dev/null; then
    kill -INT "$GRAPH"  # run_graph.py forwards it to every node
    wait "$GRAPH" || true
  fi
}
trap stop_graph EXIT
echo "demo: graph started (pid $GRAPH, logs in $OUT/graph.log)"
python scripts/demo_client.py --out "$OUT"
if [[ -n "$RECORD" ]]; then
  stop_graph  # the recorder finishes the file when the graph stops
  echo "demo: recorded every topic of the run in $RECORD"
fi
