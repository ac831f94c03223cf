"""Where one update's device time goes: a `jax.profiler` trace of one jitted update, summed per named scope.

    python tools/profile_trace.py --methods sppo,bodygen [--set KEY=VALUE] --out runs/profile/profile.json

For each method, one update of `sppo bench`'s train part (the `fast` preset's 2048 envs x 25 steps on a GPU, the
smoke batch on a CPU) runs once to compile, then once under the profiler. The Perfetto trace's device kernels are
summed per named scope of `sppo_jax` (rollout, leader / follower / bodygen minibatch, CG, learn; see
docs/performance.md, where an update's time goes) and the busiest kernels listed. On the GPU the update's kernels
run inside CUDA graphs, whose events name only the command buffer, so each kernel's scope is read from the
compiled program's optimised HLO instead (`kernel_scopes`). A CPU trace has no device kernels: the tool runs
there, but counts nothing. Writes ``--out`` (JSON) and keeps the raw trace under ``--trace-dir``.
"""

from __future__ import annotations

import argparse
import glob
import gzip
import json
import os
import re
import sys
import time

SCOPES = ("rollout", "leader_minibatch", "cg", "follower_minibatch", "bodygen_minibatch", "learn")


def _scope_in(text: str) -> str:
    """The innermost named scope of `sppo_jax` (train.update / updates.py) that ``text`` names, else "other"."""
    found = [s for s in SCOPES if s in text]
    if not found:
        return "other"
    order = {"cg": 0, "leader_minibatch": 1, "follower_minibatch": 1, "bodygen_minibatch": 1, "rollout": 1, "learn": 2}
    return min(found, key=order.get)


def _scope_of(event: dict, kernel_scopes: dict | None = None) -> str:
    """The scope a device event belongs to: from its own metadata (an HLO op's name), else, for a kernel launched
    inside a CUDA graph (whose events name only the command buffer), from the fusion it was generated from."""
    scope = _scope_in(" ".join(str(v) for v in (event.get("args") or {}).values()) + " " + event.get("name", ""))
    if scope == "other" and kernel_scopes:
        return kernel_scopes.get(event.get("name", ""), "other")
    return scope


_HLO_OP = re.compile(r'^\s*(?:ROOT\s+)?%?([\w.\-]+)\s*=[^\n]*?metadata=\{[^}\n]*?op_name="([^"\n]*)"', re.M)


def kernel_scopes(hlo_text: str) -> dict:
    """{kernel name: scope} from a compiled module's optimised HLO (`jax.stages.Compiled.as_text()`): XLA names
    a fusion's GPU kernel after the fusion instruction with '.'/'-' as '_' (``loop_add_fusion.39`` ->
    ``loop_add_fusion_39``), and the instruction's metadata holds the JAX op name with its named scopes.
    Library kernels (cuBLAS, cuSOLVER) keep their own names and stay unattributed."""
    out = {}
    for name, op_name in _HLO_OP.findall(hlo_text):
        scope = _scope_in(op_name)
        if scope != "other":
            out[re.sub(r"[.\-]", "_", name)] = scope
    return out


def summarize_trace(trace: dict, wall_s: float, top: int = 25, scopes: dict | None = None) -> dict:
    """Device busy time per scope and the busiest kernels from a Perfetto/Chrome trace (jax.profiler).
    ``scopes``: `kernel_scopes` of the traced program, for kernels whose events carry no scope."""
    from collections import defaultdict

    events = trace.get("traceEvents", trace if isinstance(trace, list) else [])
    pname = {
        e["pid"]: e.get("args", {}).get("name", "")
        for e in events
        if e.get("ph") == "M" and e.get("name") == "process_name"
    }
    tname = {
        (e["pid"], e.get("tid")): e.get("args", {}).get("name", "")
        for e in events
        if e.get("ph") == "M" and e.get("name") == "thread_name"
    }
    dev = {p for p, n in pname.items() if "/device:gpu" in n.lower() or "/device:tpu" in n.lower()}
    per_thread = defaultdict(lambda: [0.0, 0])
    for e in events:
        if e.get("ph") == "X" and e.get("pid") in dev:
            t = per_thread[f"{pname[e['pid']]} | {tname.get((e['pid'], e.get('tid')), '')}"]
            t[0] += float(e.get("dur", 0.0)) * 1e-6
            t[1] += 1
    kernels = [
        e
        for e in events
        if e.get("ph") == "X" and e.get("pid") in dev and "stream" in tname.get((e["pid"], e.get("tid")), "").lower()
    ]
    ops = [
        e
        for e in events
        if e.get("ph") == "X" and e.get("pid") in dev and "xla ops" in tname.get((e["pid"], e.get("tid")), "").lower()
    ]
    by_scope, by_name, by_scope_ops = (defaultdict(lambda: [0.0, 0]) for _ in range(3))
    for e in kernels:
        d = float(e.get("dur", 0.0)) * 1e-6
        for table, key in ((by_scope, _scope_of(e, scopes)), (by_name, e.get("name", "?")[:80])):
            table[key][0] += d
            table[key][1] += 1
    for e in ops:  # the HLO-op view of the same device time: its metadata carries the named scopes
        t = by_scope_ops[_scope_of(e)]
        t[0] += float(e.get("dur", 0.0)) * 1e-6
        t[1] += 1
    busy = sum(v[0] for v in by_scope.values())
    return {
        "wall_s": wall_s,
        "kernel_s": busy,
        "kernels": len(kernels),
        "busy_fraction": busy / wall_s if wall_s else None,
        "mean_kernel_us": 1e6 * busy / max(len(kernels), 1),
        "threads": {k: {"s": v[0], "events": v[1]} for k, v in per_thread.items()},
        "example_args": [
            {k: str(v)[:300] for k, v in list((e.get("args") or {}).items())[:6]} for e in kernels[:2] + ops[:2]
        ],
        "by_scope_ops": {k: {"s": v[0], "ops": v[1]} for k, v in sorted(by_scope_ops.items(), key=lambda x: -x[1][0])},
        "by_scope": {k: {"s": v[0], "kernels": v[1]} for k, v in sorted(by_scope.items(), key=lambda x: -x[1][0])},
        "top_kernels": [
            {"name": k, "s": v[0], "count": v[1]} for k, v in sorted(by_name.items(), key=lambda x: -x[1][0])[:top]
        ],
    }


def profile_update(task: str, method: str, overrides: dict, trace_dir: str) -> dict:
    """One whole update (rollout + learning) under `jax.profiler`, after a warm-up call; returns
    `summarize_trace` of it (device kernels only, so on CPU there is nothing to count)."""
    import jax

    from experiments import bench

    tr, st = bench.bench_trainer(task, method, overrides)
    fn = tr.jit_train_chunk_seeds
    st, _ = fn(st)
    jax.block_until_ready(st)
    scopes = {}
    if jax.devices()[0].platform != "cpu":  # (the CPU trace has no kernels to attribute)
        try:  # the program's HLO names the scope of each fusion kernel (from the compilation cache, if it is on)
            scopes = kernel_scopes(fn.lower(st).compile().as_text())
        except Exception:  # noqa: BLE001 - attribution is a help, the profile stands without it
            pass
    d = os.path.join(trace_dir, method)
    opts = jax.profiler.ProfileOptions()
    opts.host_tracer_level = 0  # device activity only: the trace keeps at most ~1M events
    opts.python_tracer_level = 0
    jax.profiler.start_trace(d, create_perfetto_trace=True, profiler_options=opts)
    t0 = time.perf_counter()
    st, _ = fn(st)
    jax.block_until_ready(st)
    wall = time.perf_counter() - t0
    jax.profiler.stop_trace()
    files = sorted(glob.glob(os.path.join(d, "**", "perfetto_trace.json.gz"), recursive=True))
    if not files:
        return {"wall_s": wall, "error": f"no perfetto trace under {d}"}
    with gzip.open(files[-1], "rt") as fh:
        out = summarize_trace(json.load(fh), wall, scopes=scopes)
    out["trace_file"] = files[-1]
    out["hlo_kernels_with_scope"] = len(scopes)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", default="crawler")
    p.add_argument("--methods", default="sppo,bodygen", help="comma-separated (default sppo,bodygen)")
    p.add_argument("--quick", action="store_true", help="the smoke batch (the default on a CPU)")
    p.add_argument(
        "--trace-dir",
        default=os.path.join("runs", "profile", "trace"),
        help="where jax.profiler writes its trace (one folder per method)",
    )
    p.add_argument("--out", default=os.path.join("runs", "profile", "profile.json"))
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, as `sppo bench --set` (e.g. --set token_layout=tiles)",
    )
    args = p.parse_args(argv)

    import jax

    from experiments import bench

    dev = jax.devices()[0]
    fast = bench.bench_configs(args.quick or dev.platform == "cpu")[2]
    if args.set:
        from experiments.cli import UsageError, apply_overrides

        try:
            fast = apply_overrides(fast, args.set)
        except UsageError as e:
            p.error(str(e))
    res = {"device": dev.device_kind, "platform": dev.platform, "task": args.task, "sets": args.set, "profile": {}}
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    for m in (s.strip() for s in args.methods.split(",")):
        res["profile"][m] = r = profile_update(args.task, m, fast, args.trace_dir)
        shares = ", ".join(f"{k} {v['s']:.3f} s" for k, v in list((r.get("by_scope") or {}).items())[:6])
        print(
            f"{m}: wall {r['wall_s']:.3f} s, device kernels {r.get('kernel_s', 0):.3f} s in "
            f"{r.get('kernels', 0)} launches ({r.get('mean_kernel_us', 0):.1f} us each); {shares}",
            flush=True,
        )
        with open(args.out, "w") as fh:  # after each method: a run cut short keeps the finished ones
            json.dump(res, fh, indent=2)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
