"""`sppo bench`: throughput on whatever device jax sees, with the JIT time reported separately.

Measures, for one task (parts, in the order they run):
  (a) physics    env steps/s of the padded batch, random actions, no networks (the ceiling)
  (b) rollout    transitions/s of policy + env over one update's rollout
  (c) train      transitions/s of the whole jitted update (rollout + advantages + update) per method (--methods,
                 default bodygen and sppo) at the paper's ~50k transitions per update (`paper`: the same in the
                 reference's RK4 physics, `big`: at 4x the envs and minibatch)
  (d) seeds      time per update of 7 vmapped seeds / 1 seed
      reference  the reference sampler (whole episodes): its rollout loops and 1 vs 7 vmapped seeds
  (e) memory     peak device memory
and extrapolates the wall-clock of a 50M-transition run (faithful RK4 physics and the fast preset) from the
measured time per update plus the measured JIT time. Writes bench.json and bench.md into the output folder
(`runs/bench/` unless told otherwise). What the numbers mean, and the measured ones: docs/performance.md. The
per-scope device profile of one update is a developer tool, `tools/profile_trace.py`.
"""

from __future__ import annotations

import json
import math
import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

PAPER_TRANSITIONS = 50_000_000


def _block(x):
    import jax

    return jax.block_until_ready(x)


def _peak_memory():
    import jax

    try:
        stats = jax.devices()[0].memory_stats() or {}
    except Exception:  # noqa: BLE001 - backends without memory stats
        stats = {}
    if "peak_bytes_in_use" in stats:
        return int(stats["peak_bytes_in_use"])
    import resource

    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024  # CPU: the process's peak RSS


def _compile_s(fn, *args) -> float:
    """Seconds to lower and compile ``fn`` for ``args`` without running it (fills the persistent compilation
    cache, when one is set, for a later call with the same arguments)."""
    t0 = time.perf_counter()
    fn.lower(*args).compile()
    return time.perf_counter() - t0


def physics_rate(
    task: str, num_envs: int, physics: dict, steps: int = 100, repeats: int = 3, compile_only: bool = False
) -> dict:
    """(a) env steps/s: ``steps`` env steps of ``num_envs`` envs with random actions in one scan."""
    import jax
    import jax.numpy as jnp

    import envs_mjx
    import morphologies as M

    env = envs_mjx.make(task, physics=physics)
    n = env.num_nodes

    def run(s, key):
        def body(s, k):
            k1, k2 = jax.random.split(k)
            a = envs_mjx.Action(
                skeleton=jax.random.randint(k1, (num_envs, n), 0, 3),
                attributes=jnp.zeros((num_envs, n, M.NUM_ATTRS)),
                control=jax.random.uniform(k2, (num_envs, n), minval=-1.0, maxval=1.0),
            )
            return jax.vmap(env.step)(s, a), None

        return jax.lax.scan(body, s, jax.random.split(key, steps))[0]

    s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(0), num_envs))
    fn = jax.jit(run, donate_argnums=0)
    if compile_only:
        return {"num_envs": num_envs, "compile_s": _compile_s(fn, s, jax.random.PRNGKey(1))}
    t0 = time.perf_counter()
    s = _block(fn(s, jax.random.PRNGKey(1)))
    jit = time.perf_counter() - t0
    t0 = time.perf_counter()
    for r in range(repeats):
        s = fn(s, jax.random.PRNGKey(2 + r))
    _block(s)
    dt = (time.perf_counter() - t0) / repeats
    return {"num_envs": num_envs, "steps_per_s": num_envs * steps / dt, "jit_s": jit}


def bench_trainer(task, method, overrides, num_seeds=1):
    """(Trainer, initial state of ``num_seeds`` seeds) for ``method`` with ``overrides``, one update per call."""
    import jax
    import numpy as np

    from sppo_jax.config import TrainConfig
    from sppo_jax.train import make_train

    cfg = TrainConfig(task=task, method=method, **{**overrides, "updates_per_chunk": 1, "num_updates": 10})
    tr = make_train(cfg)
    keys = jax.vmap(jax.random.PRNGKey)(np.arange(num_seeds))
    return tr, tr.init_seeds(keys)


def rollout_rate(task: str, overrides: dict, repeats: int = 3, compile_only: bool = False) -> dict:
    """(b) transitions/s of policy + env over one update's rollout (`Trainer._collect`)."""
    import jax

    tr, st = bench_trainer(task, "sppo", overrides)
    st = jax.tree.map(lambda x: x[0], st)
    cfg = tr.config

    def roll(state, key):
        carry, batch = tr._collect(state, *jax.random.split(key))
        return state.replace(carry=carry), jax.numpy.sum(batch.valid)

    fn = jax.jit(roll, donate_argnums=0)
    if compile_only:
        return {"num_envs": cfg.num_envs, "compile_s": _compile_s(fn, st, jax.random.PRNGKey(0))}
    t0 = time.perf_counter()
    st, _ = _block(fn(st, jax.random.PRNGKey(0)))
    jit = time.perf_counter() - t0
    t0 = time.perf_counter()
    collected = 0
    for r in range(repeats):
        st, n = fn(st, jax.random.PRNGKey(r + 1))
        collected += int(n)
    dt = (time.perf_counter() - t0) / repeats
    return {
        "num_envs": cfg.num_envs,
        "episode_mode": cfg.episode_mode,
        "rollout_loop": cfg.rollout_loop,
        "seconds_per_rollout": dt,
        "transitions_per_s": collected / repeats / dt,
        "jit_s": jit,
    }


def _time_calls(fn, state, repeats: int):
    """(state, metrics, seconds of the first call, seconds per later call) of ``repeats`` calls of ``fn: state ->
    (state, metrics)`` after a first one that compiles (or loads) the program."""
    t0 = time.perf_counter()
    state, metrics = fn(state)
    _block(state)
    first = time.perf_counter() - t0
    t0 = time.perf_counter()
    for _ in range(repeats):
        state, metrics = fn(state)
    _block(state)
    return state, metrics, first, (time.perf_counter() - t0) / repeats


def bucket_tokens(metrics: dict) -> dict:
    """{name: rows per state} that an update's minibatches ran at, with node buckets on (the ``update/*
    tokens_per_state`` metrics: the follower's mean over its minibatches, the leader's last minibatch, BodyGen's
    mean), averaged over seeds and updates; {} with buckets off."""
    import numpy as np

    return {
        k.split("/", 1)[1]: float(np.mean(np.asarray(v)))
        for k, v in metrics.items()
        if k.startswith("update/") and k.endswith("tokens_per_state")
    }


def train_rate(
    task: str, method: str, overrides: dict, num_seeds: int = 1, repeats: int = 3, compile_only: bool = False
) -> dict:
    """(c)/(d) seconds per update of the whole jitted iteration (seeds vmapped), after one warm-up call."""
    tr, st = bench_trainer(task, method, overrides, num_seeds)
    fn = tr.jit_train_chunk_seeds
    if compile_only:
        return {
            "method": method,
            "num_envs": tr.config.num_envs,
            "num_seeds": num_seeds,
            "compile_s": _compile_s(fn, st),
        }
    st, m, jit, dt = _time_calls(fn, st, repeats)
    import numpy as np

    cg = np.asarray(m.get("update/cg_iterations", np.zeros(1)))
    per_update = float(np.mean(np.asarray(m["train/valid_transitions"])))  # per seed (reference: varies)
    buckets = bucket_tokens(m)
    return {
        "method": method,
        "episode_mode": tr.config.episode_mode,
        "num_envs": tr.config.num_envs,
        "unroll_length": tr.unroll_length,
        "num_seeds": num_seeds,
        "transitions_per_update": per_update,
        "seconds_per_update": dt,
        "transitions_per_s": per_update * num_seeds / dt,
        "jit_s": jit,
        "cg_iterations": float(cg.mean()),
        **({"bucket_tokens": buckets} if buckets else {}),
    }


def evolution_rate(
    task: str, method: str, overrides: dict, small: bool = False, repeats: int = 3, compile_only: bool = False
) -> dict:
    """(c) for a population search (nge, ess): seconds per generation (`Evolution.generation`, one jitted program)
    at the main table's population and per-candidate budget (`presets.EVOLUTION_SETTINGS`; the `evo-sanity`
    preset's when ``small``) in the bench's physics; a generation's transitions are P x updates x E x T."""
    import jax

    from experiments import presets
    from sppo_jax.config import TrainConfig
    from sppo_jax.evolution import make_evolution

    settings = presets.preset_overrides("evo-sanity") if small else presets.EVOLUTION_SETTINGS
    cfg = TrainConfig(task=task, method=method, **{**overrides, **settings})
    evo = make_evolution(cfg)
    st = jax.jit(evo.init)(jax.random.PRNGKey(0))
    fn, c = evo.jit_generation, evo.config
    row = {"method": method, "num_envs": c.num_envs, "population": c.population}
    if compile_only:
        return {**row, "num_seeds": 1, "compile_s": _compile_s(fn, st)}
    _, _, jit, dt = _time_calls(fn, st, repeats)
    per = evo.transitions_per_generation
    return {
        **row,
        "episode_mode": c.episode_mode,
        "unroll_length": c.unroll_length,
        "updates_per_generation": c.updates_per_generation,
        "num_seeds": 1,
        "transitions_per_update": float(per),  # an update of these methods is a generation
        "seconds_per_update": dt,
        "transitions_per_s": per / dt,
        "jit_s": jit,
        "cg_iterations": 0.0,
    }


def run_seconds(per_update: dict) -> float:
    """Wall-clock of a 50M-transition run from a measured per-update time plus its JIT time: the cold compile
    (``compile_s``, from a `--compile-only` bench) where known, else this process's first call (``jit_s``)."""
    updates = math.ceil(PAPER_TRANSITIONS / per_update["transitions_per_update"])
    return per_update.get("compile_s", per_update["jit_s"]) + updates * per_update["seconds_per_update"]


MEASURED = (
    ("physics", "fast"),
    ("physics", "paper"),
    ("rollout",),
    ("train", "sppo"),
    ("train", "bodygen"),
    ("seeds7",),
    ("train_paper_physics",),
    ("train_big", "sppo"),
    ("train_big", "bodygen"),
)  # the parts' entries that carry a jit time


def _at(d, *path):
    """``d[path[0]][path[1]]...``, or None where a key is missing."""
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def merge_compile_times(res: dict, compiled: list) -> int:
    """Copy ``compile_s`` from `--compile-only` bench results (same task and sizes) onto the matching measured
    entries of ``res``; returns how many were matched. Physics rows match by ``num_envs``."""
    n = 0
    for c in compiled:
        if c.get("task") != res.get("task"):
            continue
        for path in MEASURED:
            mine, theirs = _at(res, *path), _at(c, *path)
            if isinstance(mine, list) and isinstance(theirs, list):
                by_size = {r["num_envs"]: r["compile_s"] for r in theirs if "compile_s" in r}
                for r in mine:
                    if r["num_envs"] in by_size:
                        r["compile_s"] = by_size[r["num_envs"]]
                        n += 1
            elif (
                isinstance(mine, dict)
                and isinstance(theirs, dict)
                and "compile_s" in theirs
                and theirs.get("num_envs") == mine.get("num_envs")
            ):
                mine["compile_s"] = theirs["compile_s"]
                n += 1
    return n


PART_KEYS = {
    "cost": "cost",
    "physics": "physics",
    "rollout": "rollout",
    "train": "train",
    "seeds": "seeds7",
    "paper": "train_paper_physics",
    "reference": "reference",
    "big": "train_big",
}  # part -> its result key
SAME = (
    "device",
    "platform",
    "task",
    "host",
    "num_envs",
    "batch",
    "overrides",
    "versions",
    "xla_flags",
    "matmul_precision",
)  # what merged benches must share


def merge_results(results: dict) -> dict:
    """One bench result from several timed benches of one machine ({file name: result}, in the order run), e.g.
    the parts of a bench that did not fit one GPU command. Parts measured twice: the later file's numbers; the
    per-method tables (physics, train, big) merge per entry. Refuses compile-only results and results of
    another device, host, task, batch or software version (their numbers are not comparable)."""
    if not results:
        raise ValueError("nothing to merge")
    names, rs = list(results), list(results.values())
    for name, r in results.items():
        if not isinstance(r, dict) or "device" not in r or r.get("compile_only", False):
            raise ValueError(f"{name} is not the output of a timed `sppo bench`")
        for k in SAME:
            if r.get(k) != rs[0].get(k):
                raise ValueError(
                    f"{name} differs from {names[0]} in {k!r} ({r.get(k)!r} vs {rs[0].get(k)!r}): "
                    "only benches of one machine and one configuration merge"
                )
    out = {k: rs[0][k] for k in SAME + ("compile_only", "compilation_cache") if k in rs[0]}
    for r in rs:
        for k in PART_KEYS.values():
            if k not in r:
                continue
            if k in ("physics", "train", "train_big"):
                out[k] = {**out.get(k, {}), **r[k]}
            else:
                out[k] = r[k]
    out["parts"] = [p for p in PARTS if PART_KEYS[p] in out]  # the parts measured, not those asked for
    mem = [r["peak_memory_bytes"] for r in rs if r.get("peak_memory_bytes") is not None]
    out["peak_memory_bytes"] = max(mem) if mem else None
    out["merged_from"] = [
        {
            "file": n,
            "parts": [p for p in PARTS if PART_KEYS[p] in r],
            "compile_times_from": r.get("compile_times_from", []),
        }
        for n, r in results.items()
    ]
    out.update(summarize(out))
    return out


CG_ITERATIONS = 9.0  # CG steps per leader minibatch in the cost model: the H100 crawler bench's mean (bench.json)
PARTS = ("cost", "physics", "rollout", "train", "seeds", "paper", "reference", "big")  # the order they run in


def reference_config(small: bool) -> dict:
    """The reference sampler at the `paper` preset's batch (64 envs, >= 50,000 transitions per update) with the
    fast physics; on a CPU the smoke preset's episodes and a >= 512-transition batch of 8 envs."""
    from experiments import presets

    cfg = {**presets.preset_overrides("paper"), "physics": dict(presets.PRESETS["fast"][1]["physics"])}
    if small:
        smoke = presets.preset_overrides("smoke")
        cfg.update(
            {k: smoke[k] for k in ("num_epochs", "minibatch_size", "leader_episodes_per_minibatch", "env", "physics")},
            num_envs=8,
            min_batch_size=512,
        )
    return cfg


def bench_configs(small: bool, num_envs=None):
    """(physics batch sizes, batch overrides, fast-physics, paper-physics and 4x-batch `TrainConfig` overrides):
    the smoke batch when ``small`` (CPU), else the `fast-lagged` preset's 2048 envs x 25 steps (~51k transitions
    per update; the reference sampler has its own part, `reference_config`)."""
    from experiments import presets
    from sppo_jax.config import TrainConfig

    name = "smoke" if small else "fast-lagged"  # the throughput parts keep one batch: 2048 envs x 25 steps
    batch = {k: v for k, v in presets.preset_overrides(name).items() if k != "physics"}
    sizes = list(num_envs or ([8] if small else [2048, 8192]))
    fast = {**batch, "physics": dict(presets.PRESETS["fast"][1]["physics"])}
    paper = {**batch, "physics": {}}
    mb = batch.get("minibatch_size", TrainConfig.minibatch_size)
    big = {**fast, "num_envs": 4 * batch["num_envs"], "minibatch_size": 4 * mb}
    return sizes, batch, fast, paper, big


@dataclass
class _Bench:
    """What every part of one `run_bench` call shares: the task, the device, the batch configurations, the
    results so far and how to report them. ``done`` logs a part's line and saves the results after each
    measurement, so a run cut short keeps what it measured; ``rate``/``jit``/``per_update`` format a result's
    numbers, or its compile time alone when ``compile_only``."""

    task: str
    device: Any
    small: bool
    sizes: list
    batch: dict
    fast: dict
    paper: dict
    big: dict
    methods: Sequence[str]
    res: dict
    log: Callable[[str], Any]
    save: Callable[[dict], Any]
    compile_only: bool
    cost_batch: dict = None  # the cost part's batch: the GPU bench's even on a CPU (nothing runs)
    cg_iterations: float = CG_ITERATIONS
    real_nodes: int | None = None  # the cost part's mean real nodes per state (None: every slot)
    leader_episodes: int | None = None  # the cost part's valid episodes per leader batch (None: its capacity)
    repeats: int = 2

    @property
    def co(self) -> dict:
        """The keyword arguments that make a measuring function only compile."""
        return {"compile_only": True} if self.compile_only else {}

    def done(self, msg: str) -> None:
        """Log ``msg``, update the peak memory and summary keys, and save the results so far."""
        self.log(msg)
        self.res["peak_memory_bytes"] = _peak_memory()
        if not self.compile_only:
            self.res.update(summarize(self.res))
        self.save(self.res)

    def jit(self, r: dict) -> str:
        return f"compile {r['compile_s']:.0f} s" if self.compile_only else f"jit {r['jit_s']:.0f} s"

    def rate(self, r: dict, key: str = "transitions_per_s", unit: str = "transitions/s") -> str:
        return "" if self.compile_only else f"{r[key]:.0f} {unit}, "

    def per_update(self, r: dict) -> str:
        return "" if self.compile_only else f", {r['seconds_per_update']:.3f} s/update"


def _cost_part(b: _Bench) -> None:
    """The cost model of each method's learning phase (`experiments.cost`): compiled, never run, so it needs no GPU
    and uses the GPU bench's batch (the `fast-lagged` preset's) on any device unless ``--quick``."""
    from experiments import cost
    from sppo_jax.config import TrainConfig
    from sppo_jax.train import make_train

    b.res["cost"] = out = {}
    for m in b.methods:
        cfg = TrainConfig(task=b.task, method=m, **{**b.cost_batch, "updates_per_chunk": 1, "num_updates": 10})
        tr = make_train(cfg)
        r = cost.learning_phase_cost(tr, b.cg_iterations, real_nodes=b.real_nodes, leader_episodes=b.leader_episodes)
        out[m] = r
        b.done(
            f"(cost) {m}: {r['bytes_per_update'] / 1e12:.2f} TB, {r['flops_per_update'] / 1e12:.1f} TFLOP, "
            f"{r['kernels_per_update']:,.0f} kernels per update; {r['predicted_s']:.2f} s at "
            f"{r['bandwidth'] / 1e12:.1f} TB/s (compile {r['compile_s']:.0f} s)"
        )
    first = out[b.methods[0]]  # the top-level keys: the first method's (sppo unless --methods says otherwise)
    out.update({k: first[k] for k in ("bytes_per_update", "flops_per_update", "kernels_per_update")})
    out.update(batch={k: v for k, v in b.cost_batch.items() if not isinstance(v, dict)}, methods=list(b.methods))


def _physics_part(b: _Bench) -> None:
    """(a) env steps/s of the fast physics at every batch size and of the paper physics at the first."""
    b.res["physics"] = {"fast": [], "paper": []}
    for name, ph, sizes in (("fast", b.fast["physics"], b.sizes), ("paper", b.paper["physics"], b.sizes[:1])):
        for n in sizes:
            b.res["physics"][name].append(r := physics_rate(b.task, n, ph, steps=25, repeats=b.repeats, **b.co))
            b.done(f"(a) physics {name}: {n} envs {b.rate(r, 'steps_per_s', 'env steps/s')}{b.jit(r)}")


def _rollout_part(b: _Bench) -> None:
    """(b) transitions/s of one update's rollout in the fast physics."""
    b.res["rollout"] = r = rollout_rate(b.task, b.fast, repeats=b.repeats, **b.co)
    b.done(f"(b) rollout (fast physics): {b.rate(r)}{b.jit(r)}")


def _train_part(b: _Bench) -> None:
    """(c) the whole update of each method in the fast physics, with its CG iterations (a population search: one
    generation, `evolution_rate`)."""
    from sppo_jax.config import EVOLUTION_METHODS

    b.res["train"] = {}
    for m in b.methods:
        if m in EVOLUTION_METHODS:
            b.res["train"][m] = r = evolution_rate(b.task, m, b.fast, b.small, repeats=b.repeats, **b.co)
            b.done(f"(c) train {m} (fast physics, {r['population']} bodies): {b.rate(r)}{b.jit(r)}{b.per_update(r)}")
            continue
        b.res["train"][m] = r = train_rate(b.task, m, b.fast, repeats=b.repeats, **b.co)
        cg = "" if b.compile_only else f", CG iterations {r['cg_iterations']:.1f}"
        rows = ", ".join(f"{k} {v:g}" for k, v in r.get("bucket_tokens", {}).items())
        b.done(
            f"(c) train {m} (fast physics): {b.rate(r)}{b.jit(r)}{b.per_update(r)}{cg}{rows and ', buckets: ' + rows}"
        )


def _seeds_part(b: _Bench) -> None:
    """(d) 7 vmapped sppo seeds in the fast physics (compared with one seed's `train` entry)."""
    b.res["seeds7"] = r = train_rate(b.task, "sppo", b.fast, num_seeds=7, repeats=b.repeats, **b.co)
    b.done(f"(d) 7 seeds sppo: {b.rate(r)}{b.jit(r)}{b.per_update(r)}")


def _paper_part(b: _Bench) -> None:
    """(c) the sppo update in the reference's RK4 physics: the faithful run's time per update."""
    b.res["train_paper_physics"] = r = train_rate(b.task, "sppo", b.paper, repeats=b.repeats, **b.co)
    b.done(f"(c) train sppo (paper RK4 physics): {b.rate(r)}{b.jit(r)}")


def _reference_part(b: _Bench) -> None:
    """The reference sampler (whole episodes): its while and scan rollout loops, and 1 vs 7 vmapped seeds."""
    ref = reference_config(b.small)
    b.res["reference"] = out = {"rollout": {}}
    for loop in ("while", "scan"):
        out["rollout"][loop] = r = rollout_rate(b.task, {**ref, "rollout_loop": loop}, repeats=b.repeats, **b.co)
        b.done(f"(ref) rollout, {loop} loop: {b.rate(r)}{b.jit(r)}")
    for n in (1, 7):
        out[f"seeds{n}"] = r = train_rate(b.task, "sppo", ref, num_seeds=n, repeats=b.repeats, **b.co)
        b.done(f"(ref) {n} seed(s) sppo: {b.rate(r)}{b.jit(r)}{b.per_update(r)}")


def _big_part(b: _Bench) -> None:
    """(c) each method at a batch that fills the GPU: 4x the paper's envs and minibatch."""
    b.res["train_big"] = {}
    for m in b.methods:
        b.res["train_big"][m] = r = train_rate(b.task, m, b.big, repeats=b.repeats, **b.co)
        b.done(f"(c) train {m} at {b.big['num_envs']} envs (fast physics): {b.rate(r)}{b.jit(r)}{b.per_update(r)}")


PART_RUNS = {
    "cost": _cost_part,
    "physics": _physics_part,
    "rollout": _rollout_part,
    "train": _train_part,
    "seeds": _seeds_part,
    "paper": _paper_part,
    "reference": _reference_part,
    "big": _big_part,
}  # part -> the function that measures it into the results


def _with_sets(cfg, sets, task: str):
    """A part's `TrainConfig` overrides ``cfg`` with ``sets`` (``key=value``, as `sppo train --set`) applied,
    validated as a config of ``task`` (ConfigError naming the bad value); ``cfg`` itself when not a dict (the
    physics sizes) or without sets."""
    if not sets or not isinstance(cfg, dict):
        return cfg
    from experiments.cli import apply_overrides
    from sppo_jax.config import TrainConfig

    out = apply_overrides(cfg, sets)
    TrainConfig(task=task, **out)
    return out


def check_sets(task: str, sets) -> None:
    """ConfigError (or TypeError) when ``sets`` do not make a valid config of ``task`` at the bench's batch."""
    for cfg in bench_configs(False)[1:]:
        _with_sets(cfg, sets, task)


def _check_parts(parts: tuple, methods) -> None:
    """KeyError naming the valid choices for an unknown part or method, before anything is compiled."""
    unknown = set(parts) - set(PARTS)
    if unknown:
        raise KeyError(f"unknown bench part(s) {sorted(unknown)}; valid: {', '.join(PARTS)}")
    from sppo_jax.config import EVOLUTION_METHODS, METHODS

    if not methods or set(methods) - set(METHODS):
        raise KeyError(f"unknown bench method(s) in {list(methods)}; valid: {', '.join(METHODS)}")
    evolution = [m for m in methods if m in EVOLUTION_METHODS]
    other = [p for p in parts if p in ("cost", "big")]
    if evolution and other:  # a population search has a generation to time, no learner update to model
        raise KeyError(f"method(s) {', '.join(evolution)} have a train row only, not the {', '.join(other)} part(s)")


def _bench_header(task: str, dev, batch: dict, parts: tuple, compile_only: bool, sets=()) -> dict:
    """The keys of bench.json that describe the run rather than measure it: device, software, batch, flags."""
    import jax

    return {
        "device": dev.device_kind,
        "platform": dev.platform,
        "task": task,
        "versions": _versions(),
        "host": platform.node(),
        "num_envs": batch["num_envs"],
        "parts": list(parts),
        "batch": {k: v for k, v in batch.items() if not isinstance(v, dict)},
        "overrides": list(sets),
        "compile_only": compile_only,
        "compilation_cache": getattr(jax.config, "jax_compilation_cache_dir", None),
        "xla_flags": os.environ.get("XLA_FLAGS", ""),
        "matmul_precision": str(jax.config.jax_default_matmul_precision),
    }


def run_bench(
    task: str = "crawler",
    num_envs=None,
    quick: bool = False,
    parts=None,
    log=print,
    save=None,
    compile_only: bool = False,
    methods=("sppo", "bodygen"),
    cg_iterations: float = CG_ITERATIONS,
    real_nodes: int | None = None,
    sets=(),
    leader_episodes: int | None = None,
) -> dict:
    """Measure ``parts`` (default: all) in order of cost; after each one ``save(res)`` is called with the results
    so far, so a run cut short by a time limit still leaves its numbers behind. ``compile_only``: only compile
    each part's programs and record ``compile_s`` (no timing): run beside other jobs to fill the
    persistent compilation cache, then merge its compile times into the timed bench (`merge_compile_times`).
    ``methods``: those of the train, big and cost parts; ``cg_iterations``, ``real_nodes`` and ``leader_episodes``:
    the cost model's CG steps per solve, mean real nodes per state and valid episodes per leader batch
    (`experiments.cost.learning_phase_cost`). ``sets``: `sppo train
    --set`'s ``key=value`` overrides, applied to every part's configuration (e.g. ``node_buckets=none`` for an A/B)
    and checked before anything is compiled. The default parts are all but ``cost``."""
    import jax

    parts = tuple(parts or (p for p in PARTS if p != "cost"))
    _check_parts(parts, methods)
    dev = jax.devices()[0]
    small = quick or dev.platform == "cpu"
    sizes, batch, fast, paper, big = (_with_sets(c, sets, task) for c in bench_configs(small, num_envs))
    b = _Bench(
        task=task,
        device=dev,
        small=small,
        sizes=sizes,
        batch=batch,
        fast=fast,
        paper=paper,
        big=big,
        methods=methods,
        res=_bench_header(task, dev, batch, parts, compile_only, sets),
        log=log,
        save=save or (lambda r: None),
        compile_only=compile_only,
        cost_batch=_with_sets(bench_configs(quick)[2], sets, task),
        cg_iterations=cg_iterations,
        real_nodes=real_nodes,
        leader_episodes=leader_episodes,
    )
    log(
        f"bench on {dev.device_kind} ({dev.platform}), task {task}, parts {', '.join(parts)}"
        + (" (compile only)" if compile_only else "")
    )
    for p in PARTS:  # in order of cost, whatever the order asked for
        if p in parts:
            PART_RUNS[p](b)
    return b.res


def summarize(res: dict) -> dict:
    """The top-level keys of bench.json from the parts measured so far (None where a part is missing)."""

    def get(*path):
        return _at(res, *path)

    def at_batch(rows, n=None):  # the row of n envs (default: the paper batch's, else the first row)
        if not rows:
            return None
        if n is not None:
            return next((r["steps_per_s"] for r in rows if r["num_envs"] == n), None)
        return next((r for r in rows if r["num_envs"] == res["num_envs"]), rows[0])["steps_per_s"]

    phys = at_batch(get("physics", "fast"))
    sppo, bodygen = get("train", "sppo"), get("train", "bodygen")
    seeds7, paper = get("seeds7"), get("train_paper_physics")
    big = get("train_big") or {}
    sppo_big, bodygen_big = big.get("sppo"), big.get("bodygen")
    ratio = lambda a, b: a / b if a is not None and b else None  # noqa: E731
    return {
        "physics_steps_per_s": phys,
        "physics_steps_per_s_paper": at_batch(get("physics", "paper")),
        "rollout_steps_per_s": get("rollout", "transitions_per_s"),
        "train_steps_per_s": {
            "bodygen": bodygen and bodygen["transitions_per_s"],
            "sppo": sppo and sppo["transitions_per_s"],
            **{m: r["transitions_per_s"] for m, r in (res.get("train") or {}).items() if m not in ("sppo", "bodygen")},
        },
        "paper_run_seconds": paper and run_seconds(paper),
        "fast_run_seconds": sppo and run_seconds(sppo),
        "seed7_time_ratio": ratio(seeds7 and seeds7["seconds_per_update"], sppo and sppo["seconds_per_update"]),
        "sppo_over_bodygen": ratio(sppo and sppo["seconds_per_update"], bodygen and bodygen["seconds_per_update"]),
        "sppo_fraction_of_physics": ratio(sppo and sppo["transitions_per_s"], phys),
        "train_steps_per_s_big": {m: r["transitions_per_s"] for m, r in big.items()},
        "sppo_over_bodygen_big": ratio(
            sppo_big and sppo_big["seconds_per_update"], bodygen_big and bodygen_big["seconds_per_update"]
        ),
        "sppo_fraction_of_physics_big": ratio(
            sppo_big and sppo_big["transitions_per_s"],
            sppo_big and at_batch(get("physics", "fast"), sppo_big["num_envs"]),
        ),
        "reference_seconds_per_update": {
            f"{n}_seeds": get("reference", f"seeds{n}", "seconds_per_update") for n in (1, 7)
        },
        "reference_seed7_time_ratio": ratio(
            get("reference", "seeds7", "seconds_per_update"), get("reference", "seeds1", "seconds_per_update")
        ),
        "reference_rollout_seconds": {
            loop: get("reference", "rollout", loop, "seconds_per_rollout") for loop in ("while", "scan")
        },
        "jit_seconds": sppo and sppo.get("compile_s", sppo["jit_s"]),
        "jit_seconds_source": sppo
        and ("cold compile (--compile-only bench)" if "compile_s" in sppo else "first call in this process"),
    }


def _versions():
    from experiments.run import versions

    return versions()


def _fmt(x, fmt: str = "{:,.0f}") -> str:
    """``x`` in ``fmt``, or "not measured" for a part that did not run (never a made-up number)."""
    return "not measured" if x is None else fmt.format(x)


def _markdown_head(res: dict) -> list:
    """Title (the XLA flags and matmul precision that change the numbers), batch and parts, merged-from line,
    and the header of the measures table."""
    flags = " ".join(f for f in (res.get("xla_flags") or "").split() if "concurrency_optimized_scheduler" not in f)
    prec = res.get("matmul_precision")
    batch = res["batch"]
    if res.get("parts") == ["cost"] and (res.get("cost") or {}).get("batch"):
        batch = res["cost"]["batch"]  # a cost-only bench: the batch it modelled, not the one it would time
    out = [
        f"# sppo bench: {res['task']} on {res['device']}"
        + (f" (XLA_FLAGS {flags})" if flags else "")
        + (f" (matmul precision {prec})" if prec not in (None, "None") else ""),
        "",
        f"batch: {batch.get('num_envs')} envs x {batch.get('unroll_length')} steps per update; "
        f"parts: {', '.join(res.get('parts', []))}"
        + (f"; overrides: {', '.join(res['overrides'])}" if res.get("overrides") else ""),
    ]
    if res.get("merged_from"):
        out.append(
            "merged from (one machine, in the order run): "
            + "; ".join(f"{m['file']} ({', '.join(m['parts'])})" for m in res["merged_from"])
            + "\n"
        )
    return out + ["", "| measure | value |", "|---|---|"]


def _summary_rows(res: dict) -> list:
    """The table's fixed rows: the summary keys, "not measured" where their part is missing."""
    mem = res.get("peak_memory_bytes")
    tr = res.get("train_steps_per_s") or {}
    rows = [
        ("(a) physics, fast (Euler, 4 iters), env steps/s", _fmt(res.get("physics_steps_per_s"))),
        ("(a) physics, paper (RK4, 10 iters), env steps/s", _fmt(res.get("physics_steps_per_s_paper"))),
        ("(b) rollout (policy + env, fast physics), transitions/s", _fmt(res.get("rollout_steps_per_s"))),
        ("(c) train bodygen, transitions/s", _fmt(tr.get("bodygen"))),
        ("(c) train sppo, transitions/s", _fmt(tr.get("sppo"))),
        ("sppo / bodygen time per update", _fmt(res.get("sppo_over_bodygen"), "{:.2f}")),
        ("sppo / raw physics throughput", _fmt(res.get("sppo_fraction_of_physics"), "{:.2f}")),
        ("50M transitions, paper physics (s)", _fmt(res.get("paper_run_seconds"))),
        ("50M transitions, fast physics (s)", _fmt(res.get("fast_run_seconds"))),
        ("(d) 7 seeds / 1 seed time per update", _fmt(res.get("seed7_time_ratio"), "{:.2f}")),
        (
            f"JIT of the sppo update (s), {res.get('jit_seconds_source') or 'not measured'}",
            _fmt(res.get("jit_seconds")),
        ),
        ("(e) peak memory (GiB)", _fmt(mem and mem / 2**30, "{:.2f}")),
    ]
    return [f"| {a} | {b} |" for a, b in rows]


def _optional_rows(res: dict) -> list:
    """The table's rows of the parts that ran: the big batch per method and its ratios, the reference sampler."""
    out = []
    for m, tr in (res.get("train_steps_per_s") or {}).items():  # methods beyond the fixed rows' two
        if m not in ("sppo", "bodygen"):
            out.append(f"| (c) train {m}, transitions/s | {_fmt(tr)} |")
    for m, tb in (res.get("train_big") or {}).items():
        out.append(f"| (c) train {m} at {tb['num_envs']} envs, transitions/s | {tb['transitions_per_s']:,.0f} |")
    if res.get("sppo_over_bodygen_big") is not None:
        out.append(f"| sppo / bodygen time per update at the big batch | {res['sppo_over_bodygen_big']:.2f} |")
    if res.get("sppo_fraction_of_physics_big") is not None:
        out.append(f"| sppo / raw physics throughput at the big batch | {res['sppo_fraction_of_physics_big']:.2f} |")
    ref = res.get("reference") or {}
    for n in (1, 7):
        if f"seeds{n}" in ref:
            r = ref[f"seeds{n}"]
            out.append(
                f"| reference sampler, {n} seed(s), {r['num_envs']} envs each: s/update "
                f"({r['transitions_per_update']:,.0f} transitions per seed) | {r['seconds_per_update']:.3f} |"
            )
    for loop, r in (ref.get("rollout") or {}).items():
        out.append(f"| reference sampler rollout, {loop} loop (s) | {r['seconds_per_rollout']:.3f} |")
    return out


def _physics_lines(res: dict) -> list:
    """Below the table: each physics at every batch size measured, with its JIT time."""
    out = []
    for name, rs in (res.get("physics") or {}).items():
        out.append(
            f"physics {name}: "
            + ", ".join(f"{r['num_envs']} envs {r['steps_per_s']:,.0f}/s (jit {r['jit_s']:.0f} s)" for r in rs)
        )
        out.append("")
    return out


_LOOP_LABELS = (
    ("follower_minibatch", "per_run", "follower minibatch"),
    ("leader_minibatch", "outside_cg", "leader minibatch outside CG"),
    ("cg", "per_run", "one CG iteration"),
    ("bodygen_minibatch", "per_run", "BodyGen minibatch"),
)


def cost_lines(res: dict) -> list:
    """The cost part as a table per method: each loop body's runs, kernels, bytes and FLOPs, and the update's."""
    cost = res.get("cost") or {}
    out = []
    for m in cost.get("methods", []):
        c = cost[m]
        a = c["assumptions"]
        cg = f"{a['cg_iterations']:g} CG steps per solve, " if "cg" in c["loops"] else ""
        share = a.get("bodygen_design_minibatch_share")
        design = f" ({share:.0%} with design states)" if share is not None else ""
        nodes = f"{a['real_nodes']} real nodes per state" if a.get("real_nodes") else f"{c['num_nodes']} padded nodes"
        if a.get("bucket_tokens") not in (None, a.get("real_nodes") or c["num_nodes"]):
            nodes += f" ({a['bucket_tokens']} rows per state in tiles)"
        episodes = a.get("leader_minibatch_episodes")
        full = "every minibatch full" if episodes is None else f"leader minibatches of {episodes} episodes"
        out += [
            f"cost model, {m} learning phase ({cg}{full}{design}; {nodes}, minibatch "
            f"{c['minibatch_size']}, leader capacity {c['leader_capacity']}):",
            "",
            "| loop body | runs per update | kernels | GB | GFLOP |",
            "|---|---|---|---|---|",
        ]
        for scope, key, label in _LOOP_LABELS:
            if scope in c["loops"]:
                lp, r = c["loops"][scope], c["loops"][scope][key]
                out.append(
                    f"| {label} | {lp['runs']:,.0f} | {r['kernels']:,.0f} | {r['bytes'] / 1e9:,.2f} | "
                    f"{r['flops'] / 1e9:,.1f} |"
                )
        buckets = ", ".join(f"{k}: {v['bytes'] / 1e12:.2f} TB" for k, v in c.get("by_real_nodes", {}).items())
        out += [
            f"| **learning phase** | | **{c['kernels_per_update']:,.0f}** | **{c['bytes_per_update'] / 1e9:,.0f}** | "
            f"**{c['flops_per_update'] / 1e9:,.0f}** |",
            "",
            f"predicted at {c['bandwidth'] / 1e12:.1f} TB/s: {c['predicted_s']:.2f} s per update",
            "",
            *([f"bytes per update by the real nodes per state (node buckets): {buckets}", ""] if buckets else []),
        ]
    return out


def markdown(res: dict) -> str:
    """bench.md: a timed bench result (or a merged one) as one table of its measures, then the physics rows and
    the cost model's tables."""
    lines = _markdown_head(res) + _summary_rows(res) + _optional_rows(res) + [""] + _physics_lines(res)
    return "\n".join(lines + cost_lines(res))


def output_paths(out: str) -> tuple[str, str]:
    """(json, markdown) paths for ``--out``: a folder gets ``bench.json`` and ``bench.md``; a ``.json`` file
    name (e.g. one of several compile-only benches) gets its ``.md`` beside it."""
    js = out if out.endswith(".json") else os.path.join(out, "bench.json")
    return js, os.path.splitext(js)[0] + ".md"


def main(args, compiled: dict | None = None) -> int:
    """`sppo bench`. ``compiled``: {file name: result of a `--compile-only` bench} whose compile times to merge;
    ``args.merge``: {file name: timed bench result} to merge into one (`merge_results`) instead of measuring."""
    out, md = output_paths(args.out)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    compile_only = bool(getattr(args, "compile_only", False))
    names, compiled = list(compiled or {}), list((compiled or {}).values())

    def save(res):
        if compiled and not compile_only:
            res["compile_times_from"] = names
            res["compile_times_matched"] = merge_compile_times(res, compiled)
            res.update(summarize(res))
        with open(out, "w") as fh:
            json.dump(res, fh, indent=2)
        if not compile_only:
            with open(md, "w") as fh:
                fh.write(markdown(res))

    merged = getattr(args, "merge", None)
    if merged:
        res = merge_results(merged)
        save(res)
        print(markdown(res))
        print(f"wrote {out} and {md}")
        return 0
    parts = [p.strip() for p in args.parts.split(",")] if getattr(args, "parts", None) else None
    methods = [m.strip() for m in args.methods.split(",")] if getattr(args, "methods", None) else ("sppo", "bodygen")
    res = run_bench(
        task=args.task,
        num_envs=args.num_envs,
        quick=args.quick,
        parts=parts,
        save=save,
        compile_only=compile_only,
        methods=methods,
        cg_iterations=getattr(args, "cg_iterations", None) or CG_ITERATIONS,
        real_nodes=getattr(args, "real_nodes", None),
        sets=getattr(args, "set", None) or (),
        leader_episodes=getattr(args, "leader_episodes", None),
    )
    save(res)
    if compile_only:
        print(f"wrote {out}")
        return 0
    print(markdown(res))
    print(f"wrote {out} and {md}")
    return 0
