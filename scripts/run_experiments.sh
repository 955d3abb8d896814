#!/usr/bin/env bash
# The paper's experiments in simulation, end to end: train the four methods, record each run,
# write docs/REPORT.md. Every number in the report comes from the records this writes.
#
#   1. train  Ours (full method), w/o Cov. (--no-coverage), w/o Aug. (--no-augmentation) and the
#             end-to-end joint-angle baseline E2E (--e2e), one run per method and seed, with the
#             PRESET for ITERATIONS updates (default 1,501: the cpu preset's paper-settings part,
#             4.8 M control steps, ~1 h per run on 2 cores; its stages from update 1,501 on are the
#             shipped policy's fine-tuning, not the method the ablations compare). A run directory
#             that already holds checkpoints is continued with --resume (a finished run costs
#             seconds), so the script can be re-run after an interruption.
#   2. record each run's checkpoint model_<ITERATIONS-1>.pt into experiments/<method>_seed<N>/
#             with the paper's protocols: cumulative reward 3 x 25 s per gait, deviation 10 x 100 s per gait, plus
#             the figure rollouts (30 s per gait; the 1,4,2,3,5,6 sequence at 15 s per command) and
#             the equivariance error (minutes per record on 2 cores, mostly the 22 x 10 x 100 s
#             deviation rollouts). The record is < 2 MB with the cpu preset's network; commit it.
#   3. report: docs/REPORT.md and docs/figures/*.png from experiments/ alone (seconds). After
#             committing the records, this step alone regenerates the report:
#               python -m salamander_train experiment report --experiments experiments --out docs/REPORT.md
#
# Settings (environment variables):
#   SEEDS="0"           training seeds, space separated (each seed: 4 runs and 4 records)
#   PRESET=cpu          training preset (cpu or paper; paper needs a GPU-sized budget)
#   ITERATIONS=1501     updates per run, the same for every method; the record is model_<ITERATIONS-1>.pt
#   METHODS="ours wo_cov wo_aug e2e"
#   RUNS=runs           where run directories go (runs/<preset>_<variant>_seed<N>, as `train` names them)
#   EXPERIMENTS=experiments
#   REPORT=docs/REPORT.md
#   SKIP_TRAIN=1        only record and report (the runs must exist)
#   SKIP_RECORD=1       only report
#   ROLLOUT_SEED=0      seeds the initial phases of every evaluation rollout
#   PYTHON=.venv/bin/python
#   TRAIN_ARGS=, RECORD_ARGS=  extra words for `train` / `experiment record`; for a smoke check of
#                       this script only (the report then flags the reduced protocol), e.g.
#     ITERATIONS=2 TRAIN_ARGS="--num-envs 4 --steps-per-env 8" RUNS=/tmp/runs EXPERIMENTS=/tmp/exp \
#     REPORT=/tmp/docs/REPORT.md RECORD_ARGS="--episodes-reward 1 --duration-reward 2 --episodes-dev 1 \
#     --duration-dev 2 --duration-figures 3 --segment 1" bash scripts/run_experiments.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
SEEDS="${SEEDS:-0}"
PRESET="${PRESET:-cpu}"
ITERATIONS="${ITERATIONS:-1501}"
METHODS="${METHODS:-ours wo_cov wo_aug e2e}"
RUNS="${RUNS:-runs}"
EXPERIMENTS="${EXPERIMENTS:-experiments}"
REPORT="${REPORT:-docs/REPORT.md}"
ROLLOUT_SEED="${ROLLOUT_SEED:-0}"
PYTHON="${PYTHON:-.venv/bin/python}"
read -r -a TRAIN_EXTRA <<< "${TRAIN_ARGS:-}"
read -r -a RECORD_EXTRA <<< "${RECORD_ARGS:-}"
TOOL=("$PYTHON" -m salamander_train)

# method -> train flags and the run directory name `train` would choose
flags_for() {
  case "$1" in
    ours) echo "" ;;
    wo_cov) echo "--no-coverage" ;;
    wo_aug) echo "--no-augmentation" ;;
    e2e) echo "--e2e" ;;
    *) echo "unknown method $1" >&2; exit 2 ;;
  esac
}
variant_for() {
  case "$1" in
    ours) echo "ours" ;;
    wo_cov) echo "ours_nocov" ;;
    wo_aug) echo "ours_noaug" ;;
    e2e) echo "e2e" ;;
  esac
}

for seed in $SEEDS; do
  for method in $METHODS; do
    run_dir="$RUNS/${PRESET}_$(variant_for "$method")_seed${seed}"
    if [[ -z "${SKIP_TRAIN:-}" && -z "${SKIP_RECORD:-}" ]]; then
      resume=()
      if compgen -G "$run_dir/model_*.pt" > /dev/null; then
        resume=(--resume)
      fi
      echo "== train $method seed $seed -> $run_dir ${resume[*]}"
      # shellcheck disable=SC2046  # the flags are words on purpose
      "${TOOL[@]}" train --preset "$PRESET" --seed "$seed" --run-dir "$run_dir" \
        --iterations "$ITERATIONS" $(flags_for "$method") "${resume[@]}" "${TRAIN_EXTRA[@]}"
    fi
    if [[ -z "${SKIP_RECORD:-}" ]]; then
      echo "== record $method seed $seed -> $EXPERIMENTS/${method}_seed${seed}"
      "${TOOL[@]}" experiment record --run-dir "$run_dir" --method "$method" \
        --checkpoint "model_$((ITERATIONS - 1)).pt" --out "$EXPERIMENTS/${method}_seed${seed}" \
        --seed "$ROLLOUT_SEED" --force "${RECORD_EXTRA[@]}"
    fi
  done
done

echo "== report -> $REPORT"
"${TOOL[@]}" experiment report --experiments "$EXPERIMENTS" --out "$REPORT"
du -sh "$EXPERIMENTS"/* 2>/dev/null || true
