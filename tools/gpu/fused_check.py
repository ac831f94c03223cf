"""The fused transformer block (sppo_jax/fused.py) on this machine's device against the XLA block: the largest
errors of its gradients (reverse mode, `fused_block`) and of its tangents (forward mode, `fused_block_tangent`), and
the time of one gradient and of one JVP of each at the follower minibatch's shape (2048 states x 29 slots x 64).

  python tools/gpu/fused_check.py [--states 2048] [--repeats 20] [--group 16] [--out FILE.json]

On a GPU the kernels run as Triton kernels; on the CPU in interpret mode (slow; use --states 64)."""

from __future__ import annotations

import argparse
import json
import time

import jax
import jax.numpy as jnp
import numpy as np

from sppo_jax import networks as nets
from sppo_jax.fused import fused_block, fused_block_tangent


def _same(x):
    return x


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2048)
    ap.add_argument("--slots", type=int, default=29)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--group", type=int, default=16)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    h = jnp.asarray(rng.normal(size=(a.states, a.slots, nets.HIDDEN)), jnp.float32)
    mask = jnp.asarray(rng.random((a.states, a.slots)) < 0.45).at[:, 0].set(True)
    w = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    block = nets.Block(jnp.float32)
    params = block.init(jax.random.key(0), h[:2], mask[:2], _same, _same)["params"]
    paths = {
        "xla": (lambda h, p: block.apply({"params": p}, h, mask, _same, _same),) * 2,
        "fused": (
            lambda h, p: fused_block(h, mask, p, a.group),
            lambda h, p: fused_block_tangent(h, mask, p, a.group),
        ),
    }
    dh = jnp.asarray(rng.normal(size=h.shape), jnp.float32)
    dp = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape), jnp.float32), params)
    out = {"device": str(jax.devices()[0]), "jax": jax.__version__, "states": a.states, "group": a.group}
    results = {}
    for name, (reverse, forward) in paths.items():
        loss = lambda h, p, f=reverse: jnp.sum(jnp.where(mask[..., None], f(h, p), 0) * w)  # noqa: E731
        tangent = lambda h, p, f=forward: jnp.where(mask[..., None], jax.jvp(f, (h, p), (dh, dp))[1], 0)  # noqa: E731
        out[name] = {}
        for kind, fn in (("grad", jax.value_and_grad(loss, argnums=(0, 1))), ("jvp", tangent)):
            g = jax.jit(fn)
            t0 = time.perf_counter()
            results[name, kind] = jax.block_until_ready(g(h, params))
            compile_s = time.perf_counter() - t0
            t0 = time.perf_counter()
            for _ in range(a.repeats):
                r = g(h, params)
            jax.block_until_ready(r)
            out[name][kind] = {"compile_s": compile_s, "ms": 1e3 * (time.perf_counter() - t0) / a.repeats}
        print(name, out[name], flush=True)
    errs = {}
    for kind in ("grad", "jvp"):
        want = jax.tree_util.tree_flatten_with_path(results["xla", kind])[0]
        for (path, x), y in zip(want, jax.tree.leaves(results["fused", kind])):
            scale = float(jnp.max(jnp.abs(x)))
            errs[kind + jax.tree_util.keystr(path)] = float(jnp.max(jnp.abs(x - y))) / max(scale, 1e-30)
    out["max_relative_error"] = errs
    # the key bias's gradient is zero in exact arithmetic (softmax ignores a constant per row): rounding only
    worst = max(((k, v) for k, v in errs.items() if "['key']['bias']" not in k), key=lambda kv: kv[1])
    print("worst relative error (the key bias's gradient left out):", worst)
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(out, fh, indent=1)
    return out


if __name__ == "__main__":
    main()
