#!/usr/bin/env bash
# The GPU jobs behind experiments/results/ (bench.json, crawler.*), as run on the lent one-GPU machine.
# Usage (repository root, mujoco/mujoco-mjx importable, $OUT a folder for results):
#   bash experiments/gpu/jobs.sh start M   # compile the bench programs (four processes, timings discarded) while
#                                          # crawler sppo + bodygen (3 vmapped seeds each) train side by side, M min
#   bash experiments/gpu/jobs.sh bench     # `sppo bench` alone on the card, from the compile cache: the numbers
#   bash experiments/gpu/jobs.sh resume M  # continue both crawler runs for M more minutes
# JAX_COMPILATION_CACHE_DIR must name one folder for all of them, so `bench` loads what `start` compiled.
# PRESET (fast), SEEDS (0-2), BENCH_ARGS (""), WARM (the warm-up bench processes, "memory-fraction:parts" each) and
# RUNS (/tmp/sppo-runs) override the defaults, e.g. for a CPU dry run of this script:
#   PRESET=smoke SEEDS=0 BENCH_ARGS=--quick WARM="0.1:physics" OUT=/tmp/o JAX_COMPILATION_CACHE_DIR=/tmp/c \
#   bash experiments/gpu/jobs.sh start 0.5
# Every process gets a hard `timeout` two minutes past its budget (init + export), and the run folders are packed into $OUT
# (metrics, config, summary, designs; no checkpoints) even when the command itself is stopped.
set -u
: "${OUT:?set OUT}" "${JAX_COMPILATION_CACHE_DIR:?set JAX_COMPILATION_CACHE_DIR}"
export PYTHONUNBUFFERED=1
PRESET=${PRESET:-fast}; SEEDS=${SEEDS:-0-2}; BENCH_ARGS=${BENCH_ARGS:-}; RUNS=${RUNS:-/tmp/sppo-runs}
py() { python3 -m experiments.cli "$@"; }
m() { XLA_PYTHON_CLIENT_MEM_FRACTION=$1 "${@:2}"; }  # cap each process's share of the card's memory
train() {  # method minutes [--resume]
  local where
  if [ "${3:-}" = "--resume" ]; then where=(--resume "$RUNS/crawler-$1"); else
    where=(crawler --method "$1" --preset "$PRESET" --seeds "$SEEDS" --out "$RUNS/crawler-$1" --force); fi
  timeout "$(python3 -c "print(int(float('$2') * 60 + 120))")" python3 -m experiments.cli train "${where[@]}" \
    --checkpoint-every 20 --time-limit "$2"
}
runs() {  # minutes [--resume]
  m 0.25 train sppo "$@" > "$OUT/run_sppo.log" 2>&1 &
  m 0.25 train bodygen "$@" > "$OUT/run_bodygen.log" 2>&1 &
}
pack() {
  for meth in sppo bodygen; do
    if [ -d "$RUNS/crawler-$meth" ]; then
      tar czf "$OUT/crawler-$meth.tgz" -C "$RUNS" --exclude checkpoints --exclude tb "crawler-$meth"
    fi
  done
  tail -n 3 "$OUT"/*.log
}
trap 'echo "jobs.sh: stopped, packing what there is"; pack; exit 124' TERM INT
case "${1:-}" in
  start)
    minutes=${2:?minutes}
    mkdir -p /tmp/warm
    # shellcheck disable=SC2086
    for spec in ${WARM:-0.08:physics,rollout 0.10:train 0.15:seeds 0.10:paper}; do
      frac=${spec%%:*}; parts=${spec#*:}
      m "$frac" py bench $BENCH_ARGS --parts "$parts" --out "/tmp/warm/$parts.json" > "$OUT/warm_${parts%%,*}.log" 2>&1 &
    done
    runs "$minutes"
    wait
    pack
    du -sh "$JAX_COMPILATION_CACHE_DIR"
    ;;
  bench)
    # shellcheck disable=SC2086
    SPPO_TRACE_DIR=/tmp/trace py bench $BENCH_ARGS --task crawler --out "$OUT/bench.json" 2>&1 | tee "$OUT/bench.log"
    ;;
  resume)
    runs "${2:?minutes}" --resume
    wait
    pack
    ;;
  *) echo "usage: $0 start MINUTES | bench | resume MINUTES" >&2; exit 2 ;;
esac
