#!/usr/bin/env bash
# The GPU jobs behind experiments/results/ (bench.json, crawler.*), as run on the lent one-GPU machine.
# Usage (repository root, mujoco/mujoco-mjx importable, $OUT a folder for results):
#   bash experiments/gpu/jobs.sh start M   # compile the bench programs (four processes, timings discarded) while
#                                          # crawler sppo + bodygen (3 vmapped seeds each) train side by side, M min
#   bash experiments/gpu/jobs.sh bench     # `sppo bench` alone on the card, from the compile cache: the numbers
#   bash experiments/gpu/jobs.sh resume M  # continue both crawler runs for M more minutes
# JAX_COMPILATION_CACHE_DIR must name one folder for all of them, so `bench` loads what `start` compiled.
set -u
: "${OUT:?set OUT}" "${JAX_COMPILATION_CACHE_DIR:?set JAX_COMPILATION_CACHE_DIR}"
export PYTHONUNBUFFERED=1
py() { python3 -m experiments.cli "$@"; }
m() { XLA_PYTHON_CLIENT_MEM_FRACTION=$1 "${@:2}"; }  # cap each process's share of the card's memory
RUNS=${RUNS:-/tmp/sppo-runs}
train() {  # method minutes [--resume]
  if [ "${3:-}" = "--resume" ]; then where=(--resume "$RUNS/crawler-$1"); else
    where=(crawler --method "$1" --preset fast --seeds 0-2 --out "$RUNS/crawler-$1" --force); fi
  py train "${where[@]}" --checkpoint-every 20 --time-limit "$2"
}
runs() {  # minutes [--resume]
  m 0.25 train sppo "$@" > "$OUT/run_sppo.log" 2>&1 &
  m 0.25 train bodygen "$@" > "$OUT/run_bodygen.log" 2>&1 &
}
pack() {
  wait
  for meth in sppo bodygen; do
    [ -d "$RUNS/crawler-$meth" ] && tar czf "$OUT/crawler-$meth.tgz" -C "$RUNS" --exclude checkpoints --exclude tb \
      "crawler-$meth"
  done
  tail -n 3 "$OUT"/*.log
}
case "${1:-}" in
  start)
    mkdir -p /tmp/warm
    m 0.08 py bench --parts physics,rollout --out /tmp/warm/a.json > "$OUT/warm_a.log" 2>&1 &
    m 0.10 py bench --parts train --out /tmp/warm/b.json > "$OUT/warm_b.log" 2>&1 &
    m 0.15 py bench --parts seeds --out /tmp/warm/c.json > "$OUT/warm_c.log" 2>&1 &
    m 0.10 py bench --parts paper --out /tmp/warm/d.json > "$OUT/warm_d.log" 2>&1 &
    runs "$2"
    pack
    du -sh "$JAX_COMPILATION_CACHE_DIR"
    ;;
  bench)
    SPPO_TRACE_DIR=/tmp/trace py bench --task crawler --out "$OUT/bench.json" 2>&1 | tee "$OUT/bench.log"
    ;;
  resume)
    runs "$2" --resume
    pack
    ;;
  *) echo "usage: $0 start MINUTES | bench | resume MINUTES" >&2; exit 2 ;;
esac
