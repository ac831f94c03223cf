#!/usr/bin/env bash
# The GPU jobs behind experiments/results/ (bench.*, crawler.*), as run on a lent one-GPU machine.
# Usage (repository root, mujoco/mujoco-mjx importable, $OUT a folder for results):
#   bash tools/gpu/jobs.sh start M   # compile the bench programs (`sppo bench --compile-only`, six processes, cold
#                                    # compile times kept) while crawler sppo + bodygen (3 vmapped seeds each)
#                                    # train side by side, M min
#   bash tools/gpu/jobs.sh warm      # only the compile-only benches of `start` (WARM_TIMEOUT s at most each)
#   bash tools/gpu/jobs.sh bench     # `sppo bench` alone on the card, programs from the compile cache and the cold
#                                    # compile times of `start` merged in: the numbers
#   bash tools/gpu/jobs.sh profile   # tools/profile_trace.py: one update per method under the profiler, the device
#                                    # time per named scope in $OUT/profile.json (PROFILE_TIMEOUT s at most)
#   bash tools/gpu/jobs.sh runs M    # only the runs of `start` (TASK's, one per METHODS): M/2 min each for two, one
#                                    # after the other (+ ~1.5 min each for init, final eval and export)
#   bash tools/gpu/jobs.sh resume M  # continue those runs for M more minutes; a run that is not in RUNS (a new
#                                    # machine) starts from FROM/<task>-<method>/learner.npz (or its .part* files,
#                                    # as `pack` brings them back), with fresh Adam and envs
#   bash tools/gpu/jobs.sh flags     # sppo's train part once per XLA setting of FLAGSETS (';'-separated XLA_FLAGS
#                                    # additions; "precision=highest" = full-f32 matmuls instead of TF32),
#                                    # FLAG_TIMEOUT s each: flags_N.json|md|log in $OUT/flags.tgz
# Measured on one H100: six compiles side by side were each much slower than one alone (the sppo program did not
# finish in 290 s beside five others; alone it took 89 s), so `warm`/`start` cost more than they save. Prefer `bench`
# alone (it compiles one program at a time; with BENCH_ARGS="--parts ..." split over several calls of one warm
# machine and joined by `sppo bench --merge`), and `runs` / `resume` for the crawler runs.
# On one H100 (80 GB) the two 3-seed crawler runs do not fit side by side (sppo's first chunk asked for a 22.78 GiB
# block beside bodygen and died of RESOURCE_EXHAUSTED), so `runs`/`resume` train one method after the other, half
# the minutes each; PARALLEL=1 trains them side by side (fine on a 141 GB H200).
# JAX_COMPILATION_CACHE_DIR must name one folder for all of them, so `bench` loads what `start` compiled.
# Every process allocates device memory as it needs it (no preallocation), so seven of them share one card.
# Before carrying .whl, `python3 tools/gpu/slim_wheels.py .whl` (37 -> 15 MiB) leaves room for learner files.
# TASK (crawler; the runs' task, e.g. stepper = Stepper-Regular; run folders <task>-<method>), METHODS
# ("sppo bodygen": the runs that `runs`/`resume` train), FROM (""), PRESET (fast), SEEDS (0-2),
# BENCH_ARGS (""), TRAIN_ARGS ("", more options of a new run, e.g. "--set updates_per_chunk=5" for a finer
# --time-limit), WARM (the compile-only bench processes, one comma-separated part list each, optionally /methods of
# the train part), WARM_TIMEOUT / BENCH_TIMEOUT (seconds), SLACK (120: seconds a training process may run past its
# minutes, for init, compile, evaluation and export) and RUNS (/tmp/sppo-runs)
# override the defaults, e.g. for a CPU dry run of this script:
#   PRESET=smoke SEEDS=0 BENCH_ARGS=--quick WARM="physics" OUT=/tmp/o JAX_COMPILATION_CACHE_DIR=/tmp/c \
#   bash tools/gpu/jobs.sh start 0.5
# Every process gets a hard `timeout` SLACK seconds past its budget (init + export), and the run folders are packed
# into $OUT (metrics, config, summary, designs; no checkpoints; learner.npz in parts) even when the command itself
# is stopped. `start`, `runs` and `resume` exit non-zero (after packing) when a training run failed.
# Back on the development machine, `tools/gpu/keep.sh RETURNED runs/<name>` keeps what a call returned (run folders
# with their learner parts in them, for FROM=runs/<name>). That resume state lives in the git-ignored runs/, never
# in the source tree (experiments/results/README.md, the resume-state policy).
set -u
: "${OUT:?set OUT}" "${JAX_COMPILATION_CACHE_DIR:?set JAX_COMPILATION_CACHE_DIR}"
export PYTHONUNBUFFERED=1 XLA_PYTHON_CLIENT_PREALLOCATE=false
PRESET=${PRESET:-fast}; SEEDS=${SEEDS:-0-2}; BENCH_ARGS=${BENCH_ARGS:-}; TRAIN_ARGS=${TRAIN_ARGS:-}
METHODS=${METHODS:-sppo bodygen}; TASK=${TASK:-crawler}
RUNS=${RUNS:-/tmp/sppo-runs}
py() { python3 -m experiments.cli "$@"; }
train() {  # method minutes [--resume]
  local where
  if [ "${3:-}" = "--resume" ]; then where=(--resume "$RUNS/$TASK-$1"); else
    # shellcheck disable=SC2206
    where=("$TASK" --method "$1" --preset "$PRESET" --seeds "$SEEDS" --out "$RUNS/$TASK-$1" --force $TRAIN_ARGS); fi
  timeout "$(python3 -c "print(int(float('$2') * 60 + ${SLACK:-120}))")" python3 -m experiments.cli train "${where[@]}" \
    --checkpoint-every 20 --time-limit "$2"
}
runs() {  # minutes [--resume]: the METHODS one after the other, the minutes split evenly (PARALLEL=1: side by side)
  local -a meths; read -r -a meths <<< "$METHODS"
  if [ "${2:-}" = "--resume" ]; then
    for meth in "${meths[@]}"; do  # a run whose checkpoints were on another machine: start from its learner.npz
      if [ ! -d "$RUNS/$TASK-$meth" ] && [ -n "${FROM:-}" ] && [ -d "$FROM/$TASK-$meth" ]; then
        mkdir -p "$RUNS" && cp -r "$FROM/$TASK-$meth" "$RUNS/"
        if compgen -G "$RUNS/$TASK-$meth/*learner.npz.part*" > /dev/null; then
          cat "$RUNS/$TASK-$meth"/*learner.npz.part* > "$RUNS/$TASK-$meth/learner.npz"
          rm -f "$RUNS/$TASK-$meth"/*learner.npz.part*
        fi
      fi
    done
  fi
  RUN_PIDS=()
  if [ "${PARALLEL:-0}" = 1 ]; then
    for meth in "${meths[@]}"; do train "$meth" "$@" > "$OUT/run_$meth.log" 2>&1 & RUN_PIDS+=($!); done
    return
  fi
  local share rest=("${@:2}")
  share=$(python3 -c "print(float('$1') / ${#meths[@]})")
  ( rc=0  # a failed run does not stop the next one; the status says that one failed
    for meth in "${meths[@]}"; do train "$meth" "$share" "${rest[@]}" > "$OUT/run_$meth.log" 2>&1 || rc=1; done
    exit $rc ) &
  RUN_PIDS=($!)
}
wait_runs() {  # wait for the runs that `runs` started; non-zero when any of them failed (its log is in $OUT)
  local rc=0 pid
  for pid in "${RUN_PIDS[@]}"; do wait "$pid" || rc=1; done
  [ $rc = 0 ] || echo "jobs.sh: a training run failed: see $OUT/run_*.log" >&2
  return $rc
}
pack() {  # each run folder without checkpoints and TensorBoard, and its learner.npz in parts of 15 MiB (a file comes
  # back only up to 16 MiB): `cat <task>-M.learner.npz.part* > learner.npz` joins them
  for meth in sppo bodygen; do
    if [ -d "$RUNS/$TASK-$meth" ]; then
      tar czf "$OUT/$TASK-$meth.tgz" -C "$RUNS" --exclude checkpoints --exclude tb --exclude 'learner.npz*' \
        "$TASK-$meth"
      if [ -f "$RUNS/$TASK-$meth/learner.npz" ]; then
        split -b 15M -d "$RUNS/$TASK-$meth/learner.npz" "$OUT/$TASK-$meth.learner.npz.part"
      fi
    fi
  done
  tail -n 3 "$OUT"/*.log
  grep -h '\] compile ' "$OUT"/run_*.log 2> /dev/null  # what each run compiled and what came from the cache
  return 0
}
warm() {  # compile-only benches side by side, each its part list of WARM
  mkdir -p /tmp/warm
  # shellcheck disable=SC2086
  for spec in ${WARM:-physics,rollout train/sppo train/bodygen seeds paper big}; do  # parts[/methods]
    parts=${spec%%/*}; meth=(); name=${parts%%,*}
    [ "$spec" != "$parts" ] && meth=(--methods "${spec#*/}") && name=$name-${spec#*/}
    timeout "${WARM_TIMEOUT:-900}" python3 -m experiments.cli bench $BENCH_ARGS --compile-only --parts "$parts" \
      "${meth[@]}" --out "/tmp/warm/$name.json" > "/tmp/warm/$name.log" 2>&1 &
  done
  wait
}
trap 'echo "jobs.sh: stopped, packing what there is"; pack; exit 124' TERM INT
case "${1:-}" in
  start)
    minutes=${2:?minutes}
    warm &
    runs "$minutes"
    wait_runs; rc=$?
    wait
    tar czf "$OUT/warm.tgz" -C /tmp warm  # compile times and logs (at most 8 files come back from $OUT)
    tail -n 2 /tmp/warm/*.log
    pack
    du -sh "$JAX_COMPILATION_CACHE_DIR"
    exit $rc
    ;;
  warm)  # the compile-only processes alone (then `bench`, when no runs share the call)
    warm
    tail -n 2 /tmp/warm/*.log
    ;;
  bench)
    # shellcheck disable=SC2086
    compiled=(/tmp/warm/*.json)  # from `start` on this machine, if it is still the same one
    [ -e "${compiled[0]}" ] && compiled=(--compile-times "${compiled[@]}") || compiled=()
    timeout "${BENCH_TIMEOUT:-3000}" python3 -m experiments.cli bench $BENCH_ARGS \
      --task "$TASK" "${compiled[@]}" \
      --out "$OUT/bench.json" 2>&1 | tee "$OUT/bench.log"
    ;;
  profile)  # the per-scope device profile of one update per method (the programs of `bench`'s train part)
    PYTHONPATH=".${PYTHONPATH:+:$PYTHONPATH}" timeout "${PROFILE_TIMEOUT:-900}" python3 tools/profile_trace.py --task "$TASK" \
      --methods "${METHODS// /,}" --trace-dir /tmp/trace --out "$OUT/profile.json" 2>&1 | tee "$OUT/profile.log"
    ;;
  runs)  # the runs alone, M min (after `warm`/`bench` on the same machine)
    runs "${2:?minutes}"
    wait_runs; rc=$?
    pack
    exit $rc
    ;;
  flags)  # the sppo train part once per XLA setting, one process each (flags are read when jax starts)
    IFS=';' read -r -a sets <<< "${FLAGSETS:-;--xla_gpu_enable_triton_gemm=false;--xla_gpu_enable_command_buffer=;precision=highest}"
    i=0; mkdir -p /tmp/flags
    for f in "${sets[@]}"; do
      i=$((i + 1)); prec=()
      if [ "$f" = "precision=highest" ]; then f=""; prec=(JAX_DEFAULT_MATMUL_PRECISION=highest); fi
      # shellcheck disable=SC2086
      env "${prec[@]}" XLA_FLAGS="${XLA_FLAGS:-} $f" timeout "${FLAG_TIMEOUT:-200}" python3 -m experiments.cli bench \
        $BENCH_ARGS --parts train --methods sppo --out "/tmp/flags/flags_$i.json" > "/tmp/flags/flags_$i.log" 2>&1
      echo "flags_$i [${prec[*]} $f]: $(grep -h 'train sppo' "/tmp/flags/flags_$i.log" || tail -n 1 "/tmp/flags/flags_$i.log")"
      tar czf "$OUT/flags.tgz" -C /tmp flags  # after each setting: a stopped command still returns the finished ones
    done
    ;;
  resume)
    runs "${2:?minutes}" --resume
    wait_runs; rc=$?
    pack
    exit $rc
    ;;
  *) echo "usage: $0 start MINUTES | warm | bench | profile | runs MINUTES | resume MINUTES | flags" >&2; exit 2 ;;
esac
