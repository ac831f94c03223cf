"""`sppo bench` with the fused kernels' launch settings, which are module constants of `sppo_jax.fused` and not
config options: warps per program, tiles per program and where the VJP puts its partial gradients. Given
`tools/gpu/fused_check.py` results (``--check``), it takes the settings of their fastest fused path (gradient time
plus a third of the JVP's: by the loops' trip counts an sppo update runs about three block VJPs per JVP, from 250
follower minibatches of two networks and ~270 CG iterations of one J u and one Jᵀ each), so one machine can time
a block and then the update at the block's best settings without a person in between.

  python tools/gpu/fused_check.py --rows 32,128 --groups 0 --out /tmp/fc.json
  python tools/gpu/fused_bench.py --check /tmp/fc.json -- --parts train --methods sppo --set fused_blocks=true \\
      --set node_buckets=16,22 --out $OUT/fused.json

or with the settings given (``--warps 8 --group 0 --rows 128 --tile-partials 1``; 0: `fused.program_group`'s
tiles per program). Everything after ``--`` goes to `sppo bench`, with ``--set fused_tile_rows=R`` added."""

from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def fastest(paths: dict) -> tuple[str, dict]:
    """(name, settings) of the fastest fused path of `fused_check` results ``paths`` ({name: {settings, grad, jvp,
    ...}}; settings {warps, group, rows, tile_partials} as fused_check.py ran it)."""

    def is_timed(v):
        return "settings" in v and "ms" in v.get("grad", {}) and "ms" in v.get("jvp", {})

    timed = {k: v for k, v in paths.items() if is_timed(v)}
    if not timed:
        raise SystemExit(
            "fused_bench: no fused path with settings and timings in the --check files (fused_check.py output)"
        )
    name = min(timed, key=lambda k: timed[k]["grad"]["ms"] + timed[k]["jvp"]["ms"] / 3)
    return name, timed[name]["settings"]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    ours, bench = (argv[: argv.index("--")], argv[argv.index("--") + 1 :]) if "--" in argv else (argv, [])
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", help="comma-separated fused_check.py JSON files: take their fastest path's settings")
    ap.add_argument("--warps", type=int, default=8, help="Triton warps per program (0: Pallas' default)")
    ap.add_argument("--group", type=int, default=0, help="kernel tiles per program (0: fused.program_group)")
    ap.add_argument("--rows", type=int, default=32, help="rows per kernel tile (fused_tile_rows)")
    ap.add_argument("--tile-partials", type=int, default=0, help="1: partial gradients per tile")
    a = ap.parse_args(ours)
    settings = {"warps": a.warps, "group": a.group, "rows": a.rows, "tile_partials": bool(a.tile_partials)}
    if a.check:
        paths = {}
        for f in a.check.split(","):
            try:
                with open(f) as fh:
                    paths.update({k: v for k, v in json.load(fh).items() if isinstance(v, dict)})
            except (OSError, ValueError) as e:
                raise SystemExit(f"fused_bench: cannot read {f}: {e}") from None
        name, settings = fastest(paths)
        print(f"fused_bench: {name} is the fastest: {settings}", flush=True)
    from experiments.cli import main as sppo
    from sppo_jax import fused

    fused.NUM_WARPS = settings["warps"] or None
    fused.TILE_PARTIALS = settings["tile_partials"]
    if settings["group"]:
        fused.GROUP, fused.PROGRAMS = settings["group"], 0  # program_group keeps GROUP when no program count binds
    return sppo(["bench", *bench, "--set", f"fused_tile_rows={settings['rows']}"])


if __name__ == "__main__":
    sys.exit(main())
