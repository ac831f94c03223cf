#!/usr/bin/env bash
# Speed A/B on one GPU: `sppo bench --parts train` of a baseline checkout and of this tree, one after the other on
# the same card, each with its own compilation cache, so that both numbers come from one machine.
# Usage (repository root, mujoco/mujoco-mjx importable, $OUT a folder for results):
#   BASE=DIR OUT=DIR bash tools/gpu/ab.sh [METHODS]    # METHODS: comma-separated (default sppo)
# BASE is a checkout of the baseline commit (e.g. `git archive COMMIT | tar -x -C DIR`); AB_TIMEOUT_BASE and
# AB_TIMEOUT_NEW (280 each) cap the sides in seconds; SIDES="base" or "new" runs one side (default both). A cold
# compile of the crawler's sppo update takes ~190 s on an H100 without node buckets and ~300 s with two, so give
# each side its own call when the new side has buckets. Writes $OUT/base.json|md and $OUT/new.json|md; prints
# each side's table. One tree with and without an option: `sppo bench --parts train --set KEY=VALUE`.
set -u
: "${OUT:?set OUT}" "${BASE:?set BASE to a checkout of the baseline commit}"
METHODS=${1:-sppo}
export PYTHONUNBUFFERED=1 XLA_PYTHON_CLIENT_PREALLOCATE=false
here=$PWD
for side in ${SIDES:-base new}; do
  dir=$here
  limit=${AB_TIMEOUT_NEW:-280}
  [ "$side" = base ] && dir=$(cd "$BASE" && pwd) && limit=${AB_TIMEOUT_BASE:-280}
  echo "== $side ($dir)"
  (cd "$dir" && JAX_COMPILATION_CACHE_DIR=/tmp/jc-ab-$side PYTHONPATH="$dir:${PYTHONPATH:-}" \
    timeout "$limit" python3 -m experiments.cli bench --parts train --methods "$METHODS" \
    --out "$OUT/$side.json") 2>&1 | grep -v Warning | tail -n 25
done
