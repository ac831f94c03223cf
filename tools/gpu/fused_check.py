"""The fused transformer block (sppo_jax/fused.py) on this machine's device against the XLA block: the largest
error of its output and of its input and parameter gradients, and the time of one gradient (forward + backward) of
each at the follower minibatch's shape (2048 states x 29 slots x 64).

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
from sppo_jax.fused import fused_block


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
    interpret = jax.default_backend() == "cpu"
    paths = {
        "xla": lambda h, p: block.apply({"params": p}, h, mask, _same, _same),
        "fused": lambda h, p: fused_block(h, mask, p, a.group, interpret),
    }
    out = {"device": str(jax.devices()[0]), "jax": jax.__version__, "states": a.states, "group": a.group}
    grads = {}
    for name, f in paths.items():
        loss = lambda h, p, f=f: jnp.sum(jnp.where(mask[..., None], f(h, p), 0) * w)  # noqa: E731
        g = jax.jit(jax.value_and_grad(loss, argnums=(0, 1)))
        t0 = time.perf_counter()
        grads[name] = jax.block_until_ready(g(h, params))
        compile_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        for _ in range(a.repeats):
            r = g(h, params)
        jax.block_until_ready(r)
        out[name] = {"compile_s": compile_s, "grad_ms": 1e3 * (time.perf_counter() - t0) / a.repeats}
        print(name, out[name], flush=True)
    errs = {}
    for (path, x), y in zip(jax.tree_util.tree_flatten_with_path(grads["xla"])[0], jax.tree.leaves(grads["fused"])):
        scale = float(jnp.max(jnp.abs(x)))
        errs[jax.tree_util.keystr(path)] = float(jnp.max(jnp.abs(x - y))) / max(scale, 1e-30)
    out["max_relative_error"] = errs
    print("worst relative error (key bias: zero gradient, rounding only):", max(errs.items(), key=lambda kv: kv[1]))
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(out, fh, indent=1)
    return out


if __name__ == "__main__":
    main()
