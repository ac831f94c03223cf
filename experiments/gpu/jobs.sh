#!/usr/bin/env bash
# The GPU jobs behind experiments/results/ (bench.json, crawler.*), as run on the lent one-GPU machine.
# Usage (repository root, mujoco/mujoco-mjx importable, $OUT a folder for results):
#   bash experiments/gpu/jobs.sh warm    # compile every program once, several processes at a time (fills the cache)
#   bash experiments/gpu/jobs.sh bench   # `sppo bench` alone on the GPU: the committed numbers
#   bash experiments/gpu/jobs.sh runs M  # crawler sppo + bodygen, 3 vmapped seeds each, side by side, M minutes
# JAX_COMPILATION_CACHE_DIR must point at one folder for all three, so `bench` and `runs` load what `warm` compiled.
set -u
: "${OUT:?set OUT}" "${JAX_COMPILATION_CACHE_DIR:?set JAX_COMPILATION_CACHE_DIR}"
export PYTHONUNBUFFERED=1
py() { python3 -m experiments.cli "$@"; }
RUNS=${RUNS:-/tmp/sppo-runs}
train() {  # method minutes
  py train crawler --method "$1" --preset fast --seeds 0-2 --out "$RUNS/crawler-$1" --force \
     --checkpoint-every 50 --time-limit "$2"
}
case "${1:-}" in
  warm)  # six processes share the card while they compile (memory capped per process)
    m() { XLA_PYTHON_CLIENT_MEM_FRACTION=$1 "${@:2}"; }
    m 0.10 py bench --parts physics,rollout --out /tmp/warm/a.json > "$OUT/warm_a.log" 2>&1 &
    m 0.12 py bench --parts train --out /tmp/warm/b.json > "$OUT/warm_b.log" 2>&1 &
    m 0.20 py bench --parts seeds --out /tmp/warm/c.json > "$OUT/warm_c.log" 2>&1 &
    m 0.12 py bench --parts paper --out /tmp/warm/d.json > "$OUT/warm_d.log" 2>&1 &
    m 0.12 train sppo 0.1 > "$OUT/warm_sppo.log" 2>&1 &
    m 0.12 train bodygen 0.1 > "$OUT/warm_bodygen.log" 2>&1 &
    wait
    du -sh "$JAX_COMPILATION_CACHE_DIR"; tail -n 3 "$OUT"/warm_*.log
    ;;
  bench)
    SPPO_TRACE_DIR=/tmp/trace py bench --task crawler --out "$OUT/bench.json" 2>&1 | tee "$OUT/bench.log"
    ;;
  runs)
    export XLA_PYTHON_CLIENT_MEM_FRACTION=0.45
    train sppo "$2" > "$OUT/run_sppo.log" 2>&1 &
    train bodygen "$2" > "$OUT/run_bodygen.log" 2>&1 &
    wait
    for m in sppo bodygen; do
      tar czf "$OUT/crawler-$m.tgz" -C "$RUNS" --exclude checkpoints --exclude tb "crawler-$m"
    done
    tail -n 4 "$OUT"/run_*.log
    ;;
  *) echo "usage: $0 warm|bench|runs MINUTES" >&2; exit 2 ;;
esac
