"""XLA's networks on the three token layouts on this machine's device: the control policy's and a critic's
gradient, and the control policy's JVP (the Fisher-vector product's forward half), timed at a follower
minibatch's shape (2048 states x 29 slots, ``--real`` real nodes each) on the padded layout, on the packed list
(`compact.token_layout`, ``--list-tokens`` rows per state) and in tiles (`compact.tile_layout`, ``--tile-tokens``).
It says whether a layout speeds up a minibatch's networks without compiling a whole update (~8 s per program
on an H100 instead of minutes); every layout's results are checked against the first layout's.

  python tools/gpu/layout_check.py [--states 2048] [--real 13] [--list-tokens 14] [--tile-tokens 16]
      [--layouts padded,list,tiles] [--compute-dtype float32] [--repeats 20] [--out FILE.json]

On a CPU use --states 64 (a smoke check; the times say nothing about a GPU)."""

from __future__ import annotations

import argparse
import json
import os
import sys

import jax
import jax.numpy as jnp
import numpy as np

from sppo_jax import networks as nets

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # its sibling, when imported from elsewhere
from fused_check import timed  # noqa: E402

FEATURES = 40  # node-row width; the layers after the input projection do not depend on it


def batch(states: int, slots: int, real: int, seed: int = 0):
    """(nodes [S, N, F], node_mask [S, N] with ``real`` real nodes per state, the root always, body_index [S, N])."""
    rng = np.random.default_rng(seed)
    order = np.argsort(rng.random((states, slots - 1)), axis=1)[:, : real - 1] + 1
    mask = np.zeros((states, slots), bool)
    mask[:, 0] = True
    np.put_along_axis(mask, order, True, axis=1)
    nodes = rng.normal(size=(states, slots, FEATURES)).astype(np.float32)
    index = rng.integers(0, nets.MAX_INDEX, size=(states, slots)).astype(np.int32)
    return jnp.asarray(nodes), jnp.asarray(mask), jnp.asarray(index)


LAYOUTS = ("padded", "list", "tiles")


def layouts(names, list_tokens: int, tile_tokens: int) -> dict:
    """{name: (tokens, tiles)} of `Networks.with_tokens` for the ``names`` of `LAYOUTS`, in that order."""
    every = {"padded": (None, False), "list": (list_tokens, False), "tiles": (tile_tokens, True)}
    label = {"padded": "padded", "list": f"list {list_tokens}", "tiles": f"tiles {tile_tokens}"}
    return {label[n]: every[n] for n in names}


def programs(compute_dtype, tokens, tiles, nodes, mask, index):
    """{name: (jitted fn, its arguments)}: the control policy's gradient and JVP, a critic's gradient. The batch is
    an argument, not a constant, so XLA cannot fold a layout's index arithmetic into the program."""
    dtype = None if compute_dtype == "float32" else jnp.bfloat16
    policy = nets.Policy(
        None, 1, "action_mean", mean_head=True, log_std_shape=(), dtype=dtype, tokens=tokens, tiles=tiles
    )
    critic = nets.Critic(dtype=dtype, tokens=tokens, tiles=tiles)
    pp = policy.init(jax.random.key(0), nodes[:1], mask[:1], index[:1])["params"]
    cp = critic.init(jax.random.key(1), nodes[:1], mask[:1], index[:1])["params"]
    w = jnp.where(mask, jnp.linspace(-1.0, 1.0, mask.size).reshape(mask.shape), 0.0)
    data = (nodes, mask, index)

    def mean(p, nodes, mask, index):
        return jnp.where(mask, policy.apply({"params": p}, nodes, mask, index)[0][..., 0], 0.0)

    def policy_loss(p, w, *data):
        return jnp.sum(mean(p, *data) * w)

    def critic_loss(p, *data):
        return jnp.sum(critic.apply({"params": p}, *data) ** 2)

    def jvp(p, u, *data):
        return jax.jvp(lambda q: mean(q, *data), (p,), (u,))[1]

    return {
        "policy_grad": (jax.jit(jax.grad(policy_loss)), (pp, w, *data)),
        "critic_grad": (jax.jit(jax.grad(critic_loss)), (cp, *data)),
        "policy_jvp": (jax.jit(jvp), (pp, jax.tree.map(jnp.ones_like, pp), *data)),
    }


def _error(got, want) -> float:
    """Largest difference over the leaves, relative to each leaf's largest reference value, leaving out the key
    bias's gradient (zero in exact arithmetic: softmax ignores a constant per row, so rounding only)."""
    errs = [0.0]
    for (path, x), g in zip(jax.tree_util.tree_flatten_with_path(want)[0], jax.tree.leaves(got)):
        if "['key']['bias']" not in jax.tree_util.keystr(path):
            errs.append(float(jnp.max(jnp.abs(g - x)) / jnp.maximum(jnp.max(jnp.abs(x)), 1e-30)))
    return float(jnp.max(jnp.asarray(errs)))  # NaN (an overflowing layout) propagates, as Python's max would not


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2048)
    ap.add_argument("--slots", type=int, default=29)
    ap.add_argument("--real", type=int, default=13, help="real nodes per state")
    ap.add_argument("--list-tokens", type=int, default=14)
    ap.add_argument("--tile-tokens", type=int, default=16)
    ap.add_argument("--compute-dtype", default="float32", choices=nets.COMPUTE_DTYPES)
    ap.add_argument(
        "--layouts",
        default=",".join(LAYOUTS),
        help="comma-separated subset of padded,list,tiles, in the order run; errors are against the first",
    )
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    names = [n.strip() for n in a.layouts.split(",") if n.strip()]
    if not names or set(names) - set(LAYOUTS):
        ap.error(f"--layouts takes names of {', '.join(LAYOUTS)}, got {a.layouts!r}")
    if not 1 <= a.real <= a.slots:
        ap.error(f"--real must be in 1..{a.slots}, got {a.real}")
    data = batch(a.states, a.slots, a.real)
    dev = jax.devices()[0]
    res = {"device": dev.device_kind, "platform": dev.platform, "args": vars(a), "times": {}, "errors": {}}
    reference = {}
    for name, (tokens, tiles) in layouts(names, a.list_tokens, a.tile_tokens).items():
        for prog, (fn, args) in programs(a.compute_dtype, tokens, tiles, *data).items():
            timing, out = timed(fn, args, a.repeats)
            res["times"][f"{name} {prog}"] = timing
            reference.setdefault(prog, out)
            err = _error(out, reference[prog])
            res["errors"][f"{name} {prog}"] = err
            print(
                f"{name:>10} {prog:<12} {timing['ms']:8.3f} ms (compile {timing['compile_s']:.1f} s, error {err:.1e})",
                flush=True,
            )
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(res, fh, indent=2)
        print(f"wrote {a.out}")
    return res


if __name__ == "__main__":
    main()
