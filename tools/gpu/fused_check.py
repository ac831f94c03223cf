"""The fused transformer block (sppo_jax/fused.py) on this machine's device against the XLA block: the largest
errors of its gradients (reverse mode, `fused_block`) and of its tangents (forward mode, `fused_block_tangent`), and
the time of one gradient and of one JVP of each at the follower minibatch's shape (2048 states x 29 slots x 64),
for every combination of kernel tiles per program (``--groups``; 0: `fused.program_group`'s), Triton warps per
program (``--num-warps``; 0: Pallas' default), rows per kernel tile (``--rows``: states' tiles of 32 joined into
64 or 128, `fused.TILE_ROWS`) and where the VJP puts its partial gradients (``--tile-partials``: 0 one block per
program, 1 one per tile, `fused.TILE_PARTIALS`).

  python tools/gpu/fused_check.py [--states 2048] [--repeats 20] [--groups 16] [--num-warps 0] [--rows 32]
      [--tile-partials 0] [--out FILE.json]

On a GPU the kernels run as Triton kernels; on the CPU in interpret mode (slow; use --states 64)."""

from __future__ import annotations

import argparse
import itertools
import json
import time

import jax
import jax.numpy as jnp
import numpy as np

from sppo_jax import fused
from sppo_jax import networks as nets
from sppo_jax.compact import identity
from sppo_jax.fused import fused_block, fused_block_tangent


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2048)
    ap.add_argument("--slots", type=int, default=29)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--groups", default="16", help="comma-separated kernel tiles per program (0: program_group)")
    ap.add_argument("--rows", default="32", help="comma-separated rows per kernel tile (32, 64, 128)")
    ap.add_argument("--tile-partials", default="0", help="comma-separated 0 / 1: partial gradients per tile")
    ap.add_argument("--num-warps", default="0", help="comma-separated Triton warps per program (0: default)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    h = jnp.asarray(rng.normal(size=(a.states, a.slots, nets.HIDDEN)), jnp.float32)
    mask = jnp.asarray(rng.random((a.states, a.slots)) < 0.45).at[:, 0].set(True)
    w = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    block = nets.Block(jnp.float32)
    params = block.init(jax.random.key(0), h[:2], mask[:2], identity, identity)["params"]
    paths = {"xla": (None, (lambda h, p: block.apply({"params": p}, h, mask, identity, identity),) * 2)}
    for rows, g, warps, per_tile in itertools.product(
        *(map(int, x.split(",")) for x in (a.rows, a.groups, a.num_warps, a.tile_partials))
    ):
        reverse = lambda h, p, g=g or None, r=rows: fused_block(h, mask, p, g, r)  # noqa: E731
        forward = lambda h, p, g=g or None, r=rows: fused_block_tangent(h, mask, p, g, r)  # noqa: E731
        name = f"fused g{g or 'auto'} w{warps or 'default'}" + (f" r{rows}" if rows != 32 else "")
        settings = {"warps": warps, "group": g, "rows": rows, "tile_partials": bool(per_tile)}  # fused_bench.py's
        paths[name + (" per-tile" if per_tile else "")] = (settings, (reverse, forward))
    dh = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    dp = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape), jnp.float32), params)
    out = {"device": str(jax.devices()[0]), "jax": jax.__version__, "states": a.states, "slots": a.slots}
    results = {}
    for name, (settings, (reverse, forward)) in paths.items():
        kernel = settings or {"warps": 0, "tile_partials": False}  # XLA's path: no kernels, fused.py's defaults
        fused.NUM_WARPS, fused.TILE_PARTIALS = kernel["warps"] or None, kernel["tile_partials"]  # read when traced
        loss = lambda h, p, f=reverse: jnp.sum(jnp.where(mask[..., None], f(h, p), 0) * w)  # noqa: E731
        tangent = lambda h, p, f=forward: jnp.where(mask[..., None], jax.jvp(f, (h, p), (dh, dp))[1], 0)  # noqa: E731
        out[name] = {} if settings is None else {"settings": settings}
        for kind, fn in (("grad", jax.value_and_grad(loss, argnums=(0, 1))), ("jvp", tangent)):
            try:
                out[name][kind], results[name, kind] = timed(jax.jit(fn), (h, params), a.repeats)
            except Exception as e:  # a configuration Triton cannot compile: reported, the others still run
                out[name][kind] = {"error": f"{type(e).__name__}: {str(e)[:300]}"}
        if name != "xla":
            out[name]["max_relative_error"] = _errors(results, name)
        shown = {
            k: v.get("worst", v) if k == "max_relative_error" else v for k, v in out[name].items() if k != "settings"
        }
        print(name, shown, flush=True)
        if a.out:  # after every path, so that a run cut short keeps what it measured
            with open(a.out, "w") as fh:
                json.dump(out, fh, indent=1)
    return out


def timed(fn, args, repeats):
    """({compile_s, ms}, the result) of ``fn(*args)``: the first call's seconds, then the mean of ``repeats``."""
    t0 = time.perf_counter()
    result = jax.block_until_ready(fn(*args))
    compile_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    for _ in range(repeats):
        r = fn(*args)
    jax.block_until_ready(r)
    return {"compile_s": compile_s, "ms": 1e3 * (time.perf_counter() - t0) / repeats}, result


def _errors(results, name):
    """The largest error of each leaf of path ``name``'s gradient and tangent relative to the leaf's largest XLA
    value, and the worst of them without the key bias's gradient (zero in exact arithmetic: softmax ignores a
    constant per row, so rounding only)."""
    errs = {}
    for kind in ("grad", "jvp"):
        if (name, kind) not in results:
            continue
        want = jax.tree_util.tree_flatten_with_path(results["xla", kind])[0]
        for (path, x), y in zip(want, jax.tree.leaves(results[name, kind])):
            scale = float(jnp.max(jnp.abs(x)))
            errs[kind + jax.tree_util.keystr(path)] = float(jnp.max(jnp.abs(x - y))) / max(scale, 1e-30)
    kept = {k: v for k, v in errs.items() if "['key']['bias']" not in k}
    return {"worst": max(kept.items(), key=lambda kv: kv[1]) if kept else None, "leaves": errs}


if __name__ == "__main__":
    main()
