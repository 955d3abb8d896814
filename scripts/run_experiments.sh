#!/usr/bin/env bash
# The paper's experiments in simulation, end to end: train the four methods, record each run,
# write docs/REPORT.md. Every number in the report comes from the records this writes.
#
#   1. train  Ours (full method), w/o Cov. (--no-coverage), w/o Aug. (--no-augmentation) and the
#             end-to-end joint-angle baseline E2E (--e2e), one run per method and seed, with the
#             PRESET for ITERATIONS updates, the same for every method (default 601: 1,923,200
#             control steps, 6.4 % of the paper's 30 M; ~30 min per run with two jobs on 2 cores).
#             E2E takes its action-smoothing weight from E2E_TRAIN_ARGS, chosen beforehand by
#             scripts/sweep_e2e.py at a fraction of the budget. A run directory that already holds
#             checkpoints is continued with --resume (a finished run costs seconds), so the script
#             can be re-run after an interruption.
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
#   ITERATIONS=601      updates per run, the same for every method; the record is model_<ITERATIONS-1>.pt
#   METHODS="ours wo_cov wo_aug e2e"
#   E2E_TRAIN_ARGS=     extra `train` words for E2E only, e.g. "--smoothness-weight 0.003" (the sweep's choice)
#   RUNS=runs           where run directories go (runs/<preset>_<variant>_seed<N>, as `train` names them)
#   EXPERIMENTS=experiments
#   REPORT=docs/REPORT.md
#   SKIP_TRAIN=1        only record and report (the runs must exist)
#   SKIP_RECORD=1       only report
#   SKIP_REPORT=1       only train and record (e.g. one job of many; the report comes once at the end)
#   JOBS=1              method x seed jobs at a time (or --jobs N); a job trains and records one run.
#                       With JOBS > 1 a job's output goes to $RUNS/<preset>_<variant>_seed<N>.out and
#                       the report waits for all jobs. The jobs share the cores: on 2 cores JOBS=2
#                       wants TRAIN_ARGS="--threads 1" and OMP_NUM_THREADS=1.
#   TRAIN_LAUNCH=$PYTHON  the command before `-m salamander_train train`; a data-parallel run per
#                       job: TRAIN_LAUNCH="$PYTHON -m torch.distributed.run --standalone --nproc_per_node 4"
#   ROLLOUT_SEED=0      seeds the initial phases of every evaluation rollout
#   PYTHON=.venv/bin/python
#   TRAIN_ARGS=, RECORD_ARGS=  extra words for `train` / `experiment record`; for a smoke check of
#                       this script only (the report then flags the reduced protocol), e.g.
#     ITERATIONS=2 TRAIN_ARGS="--num-envs 4 --steps-per-env 8" RUNS=/tmp/runs EXPERIMENTS=/tmp/exp \
#     REPORT=/tmp/docs/REPORT.md RECORD_ARGS="--episodes-reward 1 --duration-reward 2 --episodes-dev 1 \
#     --duration-dev 2 --duration-figures 3 --segment 1" bash scripts/run_experiments.sh
#
# On a cluster, one job per method and seed, e.g. a job array over (method, seed) whose job runs
#     METHODS=wo_cov SEEDS=3 SKIP_REPORT=1 bash scripts/run_experiments.sh
# with RUNS and EXPERIMENTS on storage that every node sees: a job writes only its own run
# directory and its own record ($EXPERIMENTS/<method>_seed<N>/), so jobs never share a file. A
# preempted job re-submitted with the same words resumes its run. Once all jobs have finished,
#     python -m salamander_train experiment report --experiments experiments --out docs/REPORT.md
# (or SKIP_RECORD=1 bash scripts/run_experiments.sh) merges the records into the report.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
while (( $# )); do
  case "$1" in
    --jobs) JOBS="${2:?--jobs needs a number}"; shift 2 ;;
    --jobs=*) JOBS="${1#--jobs=}"; shift ;;
    *) echo "usage: $0 [--jobs N] (settings are environment variables, see the top of this file)" >&2
       exit 2 ;;
  esac
done
JOBS="${JOBS:-1}"
if ! [[ "$JOBS" =~ ^[1-9][0-9]*$ ]]; then
  echo "JOBS / --jobs must be a positive integer, got '$JOBS'" >&2
  exit 2
fi
SEEDS="${SEEDS:-0}"
PRESET="${PRESET:-cpu}"
ITERATIONS="${ITERATIONS:-601}"
METHODS="${METHODS:-ours wo_cov wo_aug e2e}"
RUNS="${RUNS:-runs}"
EXPERIMENTS="${EXPERIMENTS:-experiments}"
REPORT="${REPORT:-docs/REPORT.md}"
ROLLOUT_SEED="${ROLLOUT_SEED:-0}"
PYTHON="${PYTHON:-.venv/bin/python}"
read -r -a TRAIN_EXTRA <<< "${TRAIN_ARGS:-}"
read -r -a RECORD_EXTRA <<< "${RECORD_ARGS:-}"
read -r -a TRAIN_TOOL <<< "${TRAIN_LAUNCH:-$PYTHON}"
TOOL=("$PYTHON" -m salamander_train)

# method -> train flags and the run directory name `train` would choose
flags_for() {
  case "$1" in
    ours) echo "" ;;
    wo_cov) echo "--no-coverage" ;;
    wo_aug) echo "--no-augmentation" ;;
    e2e) echo "--e2e ${E2E_TRAIN_ARGS:-}" ;;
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

run_dir_for() {
  echo "$RUNS/${PRESET}_$(variant_for "$1")_seed$2"
}

# one job: train (or continue) the run of method $1 with seed $2, then record it
run_job() {
  local method="$1" seed="$2" run_dir resume
  run_dir="$(run_dir_for "$method" "$seed")"
  if [[ -z "${SKIP_TRAIN:-}" && -z "${SKIP_RECORD:-}" ]]; then
    resume=()
    if compgen -G "$run_dir/model_*.pt" > /dev/null; then
      resume=(--resume)
    fi
    echo "== train $method seed $seed -> $run_dir ${resume[*]}"
    # shellcheck disable=SC2046  # the flags are words on purpose
    "${TRAIN_TOOL[@]}" -m salamander_train train --preset "$PRESET" --seed "$seed" --run-dir "$run_dir" \
      --iterations "$ITERATIONS" $(flags_for "$method") "${resume[@]}" "${TRAIN_EXTRA[@]}"
  fi
  if [[ -z "${SKIP_RECORD:-}" ]]; then
    echo "== record $method seed $seed -> $EXPERIMENTS/${method}_seed${seed}"
    "${TOOL[@]}" experiment record --run-dir "$run_dir" --method "$method" \
      --checkpoint "model_$((ITERATIONS - 1)).pt" --out "$EXPERIMENTS/${method}_seed${seed}" \
      --seed "$ROLLOUT_SEED" --force "${RECORD_EXTRA[@]}"
  fi
}

pids=()
names=()
for seed in $SEEDS; do
  for method in $METHODS; do
    if (( JOBS == 1 )); then
      run_job "$method" "$seed"
      continue
    fi
    while (( $(jobs -rp | wc -l) >= JOBS )); do sleep 1; done
    mkdir -p "$RUNS"
    out="$(run_dir_for "$method" "$seed").out"
    echo "== job $method seed $seed (output: $out)"
    ( run_job "$method" "$seed" ) > "$out" 2>&1 &
    pids+=("$!")
    names+=("$method seed $seed ($out)")
  done
done
failed=()
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || failed+=("${names[$i]}")
done
if (( ${#failed[@]} )); then
  printf 'failed job: %s\n' "${failed[@]}" >&2
  exit 1
fi
if [[ -n "${SKIP_REPORT:-}" ]]; then
  exit 0
fi

echo "== report -> $REPORT"
"${TOOL[@]}" experiment report --experiments "$EXPERIMENTS" --out "$REPORT"
du -sh "$EXPERIMENTS"/* 2>/dev/null || true
