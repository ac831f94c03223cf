"""Where one update's device time goes: a `jax.profiler` trace of one jitted update, summed per named scope.

    python tools/profile_trace.py --methods sppo,bodygen [--set KEY=VALUE] --out runs/profile/profile.json

For each method, one update of `sppo bench`'s train part (the `fast` preset's 2048 envs x 25 steps on a GPU, the
smoke batch on a CPU) is compiled once and runs three times: a warm-up, a timed one, one under the profiler. The
trace's device kernels are summed per named scope of `sppo_jax` (rollout, leader / follower / bodygen minibatch,
CG, learn; see docs/performance.md, where an update's time goes), per kind (GEMMs, fusions, copies, ...) and per
duration, with the device's idle time between kernels and the busiest kernels. By default the program runs
without XLA's CUDA graphs (`--command-buffers off`: traced inside them, an update stalled on an H100). Inside them
(`--command-buffers on`) a kernel's events name only the command buffer, so each kernel's scope is also read from
the compiled program's optimised HLO (`kernel_scopes`). A CPU trace has no device kernels: the tool runs there,
but counts nothing. Writes ``--out`` (JSON) and keeps the raw trace under ``--trace-dir``.
"""

from __future__ import annotations

import argparse
import glob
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


_KINDS = (  # (kind, name fragments), first match wins: what sort of work a GPU kernel's name says it does
    ("triton gemm", ("gemm_fusion", "triton_gemm")),
    ("library gemm", ("xmma", "cutlass", "gemm", "gemv", "splitk")),
    ("copy", ("memcpy", "memset", "copy")),
    ("scatter", ("scatter",)),
    ("reduction", ("reduce", "reduction")),
    ("fusion", ("fusion",)),
)
DURATION_EDGES_US = (2.0, 5.0, 10.0, 50.0, 200.0)  # the kernel-duration histogram's bin edges


def kernel_kind(name: str) -> str:
    """The sort of work a kernel does, from its name (`_KINDS`): library or Triton GEMMs, copies, scatters,
    reductions, other XLA fusions, else "other"."""
    low = name.lower()
    return next((kind for kind, parts in _KINDS if any(p in low for p in parts)), "other")


def _duration_bin(us: float) -> str:
    """The histogram bin of a kernel of ``us`` microseconds, labelled by its edges ("2-5 us", ">=200 us")."""
    lo = 0.0
    for hi in DURATION_EDGES_US:
        if us < hi:
            return f"{lo:g}-{hi:g} us"
        lo = hi
    return f">={lo:g} us"


_DURATION_BINS = [_duration_bin(lo) for lo in (0.0, *DURATION_EDGES_US)]  # the bins in order


def _union_s(intervals: list) -> float:
    """The length of the union of (start, end) intervals (us in, s out): time at least one kernel ran."""
    total, end = 0.0, float("-inf")
    for a, b in sorted(intervals):
        if b > end:
            total += b - max(a, end)
            end = b
    return total * 1e-6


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
    by_scope, by_name, by_kind, by_duration, by_scope_ops = (defaultdict(lambda: [0.0, 0]) for _ in range(5))
    by_scope_kind = defaultdict(lambda: defaultdict(lambda: [0.0, 0]))  # which kinds of kernel each scope spends on
    for e in kernels:  # one pass: each kernel's scope is looked up once
        us, scope, kind = float(e.get("dur", 0.0)), _scope_of(e, scopes), kernel_kind(e.get("name", ""))
        keys = (scope, e.get("name", "?")[:80], kind, _duration_bin(us), kind)
        for table, key in zip((by_scope, by_name, by_kind, by_duration, by_scope_kind[scope]), keys):
            table[key][0] += us * 1e-6
            table[key][1] += 1
    for e in ops:  # the HLO-op view of the same device time: its metadata carries the named scopes
        t = by_scope_ops[_scope_of(e)]
        t[0] += float(e.get("dur", 0.0)) * 1e-6
        t[1] += 1
    busy = sum(v[0] for v in by_scope.values())
    spans = [(float(e.get("ts", 0.0)), float(e.get("ts", 0.0)) + float(e.get("dur", 0.0))) for e in kernels]
    span = (max(b for _, b in spans) - min(a for a, _ in spans)) * 1e-6 if spans else 0.0
    return {
        "wall_s": wall_s,
        "kernel_s": busy,
        "kernels": len(kernels),
        "busy_fraction": busy / wall_s if wall_s else None,
        "mean_kernel_us": 1e6 * busy / max(len(kernels), 1),
        # from the first kernel's start to the last one's end, and the part of it in which no kernel ran (the
        # launches' and the host's share, when kernels are short)
        "kernel_span_s": span,
        "idle_in_span_s": span - _union_s(spans),
        "by_kind": {k: {"s": v[0], "kernels": v[1]} for k, v in sorted(by_kind.items(), key=lambda x: -x[1][0])},
        "by_duration": {
            k: {"s": by_duration[k][0], "kernels": by_duration[k][1]} for k in _DURATION_BINS if k in by_duration
        },
        "threads": {k: {"s": v[0], "events": v[1]} for k, v in per_thread.items()},
        "example_args": [
            {k: str(v)[:300] for k, v in list((e.get("args") or {}).items())[:6]} for e in kernels[:2] + ops[:2]
        ],
        "by_scope_ops": {k: {"s": v[0], "ops": v[1]} for k, v in sorted(by_scope_ops.items(), key=lambda x: -x[1][0])},
        "by_scope": {k: {"s": v[0], "kernels": v[1]} for k, v in sorted(by_scope.items(), key=lambda x: -x[1][0])},
        "by_scope_kind": {
            scope: {k: {"s": v[0], "kernels": v[1]} for k, v in sorted(kinds.items(), key=lambda x: -x[1][0])}
            for scope, kinds in sorted(by_scope_kind.items(), key=lambda x: -sum(v[0] for v in x[1].values()))
        },
        "top_kernels": [
            {"name": k, "s": v[0], "count": v[1]} for k, v in sorted(by_name.items(), key=lambda x: -x[1][0])[:top]
        ],
    }


def xspace_events(path: str) -> dict:
    """The device planes of a `jax.profiler` XSpace file (``*.xplane.pb``) as Chrome trace events, the shape
    `summarize_trace` reads: one process per plane, one thread per line, one "X" event per event, its stats as
    args. Reading the XSpace directly (`jax.profiler.ProfileData`) skips the Perfetto conversion of the whole
    trace, host planes included."""
    from jax.profiler import ProfileData

    events = []
    for pid, plane in enumerate(ProfileData.from_file(path).planes):
        if "/device:" not in plane.name.lower():
            continue
        events.append({"ph": "M", "pid": pid, "name": "process_name", "args": {"name": plane.name}})
        for tid, line in enumerate(plane.lines):
            events.append({"ph": "M", "pid": pid, "tid": tid, "name": "thread_name", "args": {"name": line.name}})
            for e in line.events:
                events.append(
                    {
                        "ph": "X",
                        "pid": pid,
                        "tid": tid,
                        "ts": e.start_ns * 1e-3,
                        "dur": e.duration_ns * 1e-3,
                        "name": e.name,
                        "args": dict(e.stats),
                    }
                )
    return {"traceEvents": events}


def _stage(t0: float, what: str) -> None:
    print(f"  [{time.perf_counter() - t0:7.1f} s] {what}", flush=True)


def profile_update(task: str, method: str, overrides: dict, trace_dir: str) -> dict:
    """One whole update (rollout + learning) under `jax.profiler`, after a warm-up call and a timed one (its
    ``untraced_s``); returns `summarize_trace` of it (device kernels only, so on CPU there is nothing to count).
    The program is compiled once (`lower().compile()`, from the compilation cache if it is on) and that
    executable runs every call and gives the HLO that names each kernel's scope; each stage prints its time, so a
    call cut short says where."""
    import jax

    from experiments import bench

    t0 = time.perf_counter()
    tr, st = bench.bench_trainer(task, method, overrides)
    _stage(t0, f"{method}: initial state")
    compiled = tr.jit_train_chunk_seeds.lower(st).compile()
    _stage(t0, "compiled")
    st, _ = compiled(st)
    jax.block_until_ready(st)
    _stage(t0, "warm-up update done")
    t1 = time.perf_counter()
    st, _ = compiled(st)
    jax.block_until_ready(st)
    untraced = time.perf_counter() - t1
    _stage(t0, f"untraced update: {untraced:.3f} s")
    scopes = {}
    if jax.devices()[0].platform != "cpu":  # (the CPU trace has no kernels to attribute)
        scopes = kernel_scopes(compiled.as_text())
        _stage(t0, f"scopes of {len(scopes)} kernels read from the HLO")
    d = os.path.join(trace_dir, method)
    opts = jax.profiler.ProfileOptions()
    opts.host_tracer_level = 0  # device activity only: the trace keeps at most ~1M events
    opts.python_tracer_level = 0
    jax.profiler.start_trace(d, profiler_options=opts)
    t1 = time.perf_counter()
    st, _ = compiled(st)
    jax.block_until_ready(st)
    wall = time.perf_counter() - t1
    _stage(t0, f"profiled update: {wall:.3f} s")
    jax.profiler.stop_trace()
    _stage(t0, "trace written")
    files = sorted(glob.glob(os.path.join(d, "**", "*.xplane.pb"), recursive=True), key=os.path.getmtime)
    if not files:
        return {"wall_s": wall, "error": f"no xplane.pb under {d}"}
    trace = xspace_events(files[-1])
    _stage(t0, f"trace read: {len(trace['traceEvents'])} device events")
    out = summarize_trace(trace, wall, scopes=scopes)
    out["untraced_s"] = untraced
    out["trace_file"] = files[-1]
    out["hlo_kernels_with_scope"] = len(scopes)
    return out


def report(method: str, r: dict) -> str:
    """The lines `main` prints for one method's `profile_update` result: times, then the largest entries of each
    table."""

    def top(table):
        return ", ".join(f"{k} {v['s']:.3f} s" for k, v in list((r.get(table) or {}).items())[:6])

    return (
        f"{method}: wall {r['wall_s']:.3f} s (untraced {r.get('untraced_s', 0):.3f} s), device kernels "
        f"{r.get('kernel_s', 0):.3f} s in {r.get('kernels', 0)} launches ({r.get('mean_kernel_us', 0):.1f} us each), "
        f"idle between them {r.get('idle_in_span_s', 0):.3f} s\n  by scope: {top('by_scope')}\n"
        f"  by kind: {top('by_kind')}\n  by duration: {top('by_duration')}"
        + "".join(
            f"\n  {scope} by kind: " + ", ".join(f"{k} {v['s']:.3f} s" for k, v in list(kinds.items())[:4])
            for scope, kinds in list((r.get("by_scope_kind") or {}).items())[:4]
        )
    )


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
    p.add_argument(
        "--command-buffers",
        choices=("off", "on"),
        default="off",
        help="XLA's CUDA graphs (command buffers) in the profiled program (default off: traced inside CUDA graphs "
        "an update did not finish in 500 s on an H100; the untraced time of the same program is reported beside)",
    )
    args = p.parse_args(argv)
    if args.command_buffers == "off":  # read when jax's backend starts, so before the first use of jax
        os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_gpu_enable_command_buffer=").strip()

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
    res = {
        "device": dev.device_kind,
        "platform": dev.platform,
        "task": args.task,
        "sets": args.set,
        "command_buffers": args.command_buffers,
        "profile": {},
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    for m in (s.strip() for s in args.methods.split(",")):
        res["profile"][m] = r = profile_update(args.task, m, fast, args.trace_dir)
        print(report(m, r), flush=True)
        with open(args.out, "w") as fh:  # after each method: a run cut short keeps the finished ones
            json.dump(res, fh, indent=2)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
