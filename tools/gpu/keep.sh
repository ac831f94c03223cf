#!/usr/bin/env bash
# Keep what a GPU call of jobs.sh returned: each <task>-<method>.tgz in RETURNED (the call's files) replaces the run
# folder of that name in DEST, and its learner parts (<task>-<method>.learner.npz.part*) go beside them in that folder,
# where `FROM=DEST jobs.sh resume M` on the next machine joins them. Run on the development machine:
#   bash tools/gpu/keep.sh RETURNED runs/crawler-long
# The returned folder replaces the old one whole, old learner parts included (they would not match its metrics): a
# run that came back without learner parts cannot be continued, which this says, exiting non-zero. Prints each kept
# run's summary.
set -euo pipefail
src=${1:?returned files}; dest=${2:?destination folder}
mkdir -p "$dest"
rc=0; found=0
for tgz in "$src"/*.tgz; do
  [ -e "$tgz" ] || continue
  name=$(basename "$tgz" .tgz)
  tar tzf "$tgz" "$name/summary.json" > /dev/null 2>&1 || continue  # not a run (e.g. a bench or flags archive)
  found=1
  tmp=$(mktemp -d)
  tar xzf "$tgz" -C "$tmp"
  rm -rf "${dest:?}/$name"
  mv "$tmp/$name" "$dest/$name"
  if compgen -G "$src/$name.learner.npz.part*" > /dev/null; then
    cp "$src/$name".learner.npz.part* "$dest/$name/"
  else
    echo "keep.sh: $name came back without its learner parts: it cannot be continued from $dest" >&2
    rc=1
  fi
  rm -rf "$tmp"
  chmod -R u+w "$dest/$name"
  echo "$name: $(tr -d '\n' < "$dest/$name/summary.json")"
done
[ $found = 1 ] || { echo "keep.sh: no run archive (<task>-<method>.tgz) in $src" >&2; exit 2; }
exit $rc
