"""`tools/profile_trace.py`: device time per named scope from a profiler trace, and each fusion kernel's scope
from the compiled program's HLO (for kernels inside CUDA graphs, whose events carry no scope)."""

import json
import math
import os

import profile_trace as pt


def _trace():
    meta = [
        {"ph": "M", "pid": 1, "name": "process_name", "args": {"name": "/device:GPU:0"}},
        {"ph": "M", "pid": 1, "tid": 7, "name": "thread_name", "args": {"name": "Stream #13(Compute)"}},
        {"ph": "M", "pid": 1, "tid": 8, "name": "thread_name", "args": {"name": "XLA Ops"}},
        {"ph": "M", "pid": 2, "name": "process_name", "args": {"name": "/host:CPU"}},
        {"ph": "M", "pid": 2, "tid": 9, "name": "thread_name", "args": {"name": "python"}},
    ]
    k = lambda name, dur, scope, tid=7, pid=1: {
        "ph": "X",
        "pid": pid,
        "tid": tid,
        "ts": 0,
        "dur": dur,  # noqa
        "name": name,
        "args": {"tf_op": f"jit(train_chunk)/{scope}/dot"},
    }
    ev = [
        k("gemm_a", 300.0, "while/body/learn/follower_minibatch"),
        k("gemm_a", 100.0, "while/body/learn/leader_minibatch/cg/while/body"),
        k("fusion_1", 50.0, "while/body/rollout/while/body"),
        k("fusion_2", 50.0, "learn/leader_minibatch"),
        k("copy", 25.0, "somewhere"),
        k("fusion.9", 400.0, "learn/follower_minibatch", tid=8),  # an HLO-op event: not a kernel
        k("host_work", 1e6, "learn", tid=9, pid=2),
    ]  # host events are never device time
    return {"traceEvents": meta + ev}


def test_trace_summary_counts_device_kernels_by_scope():
    s = pt.summarize_trace(_trace(), wall_s=0.001)
    assert s["kernels"] == 5
    assert math.isclose(s["kernel_s"], 525e-6)
    assert math.isclose(s["busy_fraction"], 0.525)
    sc = s["by_scope"]
    assert math.isclose(sc["follower_minibatch"]["s"], 300e-6)
    assert math.isclose(sc["cg"]["s"], 100e-6)  # the innermost scope wins over leader_minibatch / learn
    assert math.isclose(sc["leader_minibatch"]["s"], 50e-6) and sc["rollout"]["kernels"] == 1
    assert math.isclose(sc["other"]["s"], 25e-6)
    top = s["top_kernels"][0]
    assert top["name"] == "gemm_a" and top["count"] == 2 and math.isclose(top["s"], 400e-6)
    assert s["by_scope_ops"]["follower_minibatch"]["ops"] == 1
    for scope, kinds in s["by_scope_kind"].items():  # each scope's kinds add up to its time and kernels
        assert math.isclose(sum(v["s"] for v in kinds.values()), sc[scope]["s"])
        assert sum(v["kernels"] for v in kinds.values()) == sc[scope]["kernels"]
    (other,) = s["by_scope_kind"]["other"].items()
    assert other[0] == "copy" and other[1]["kernels"] == 1 and math.isclose(other[1]["s"], 25e-6)
    assert list(s["by_scope_kind"])[0] == "follower_minibatch"  # largest time first


def test_kernels_inside_cuda_graphs_get_their_scope_from_the_compiled_hlo():
    """On the GPU the update's kernels run in CUDA graphs and their events name only the command buffer; the
    optimised HLO of the program names each fusion (= the kernel's name, '.' as '_') and its JAX scope."""
    import jax
    import jax.numpy as jnp

    def f(x, w):
        with jax.named_scope("follower_minibatch"):
            a = jnp.tanh(x @ w).sum(0)
        with jax.named_scope("learn"), jax.named_scope("cg"):
            b = jnp.exp(x * 2.0).sum()
        return a, b

    hlo = jax.jit(f).lower(jnp.ones((8, 4)), jnp.ones((4, 4))).compile().as_text()
    scopes = pt.kernel_scopes(hlo)
    entry = hlo[hlo.index("ENTRY") :]
    fusions = {ln.split("=")[0].strip().lstrip("%"): ln for ln in entry.splitlines() if " fusion(" in ln}
    assert fusions, "the CPU compile fuses nothing: this test's premise changed"
    for name, line in fusions.items():
        want = "cg" if "/cg/" in line else "follower_minibatch"
        assert scopes[name.replace(".", "_")] == want

    meta = [
        {"ph": "M", "pid": 1, "name": "process_name", "args": {"name": "/device:GPU:0"}},
        {"ph": "M", "pid": 1, "tid": 7, "name": "thread_name", "args": {"name": "Stream #14(Compute)"}},
    ]
    graph = lambda name, dur: {
        "ph": "X",
        "pid": 1,
        "tid": 7,
        "ts": 0,
        "dur": dur,
        "name": name,  # noqa: E731
        "args": {"hlo_op": "command_buffer_3", "hlo_module": "jit_train_chunk_seeds"},
    }
    trace = {
        "traceEvents": meta
        + [graph("loop_add_fusion_39", 30.0), graph("gemm_fusion_dot_7", 20.0), graph("sm90_xmma_gemm_f32f32", 5.0)]
    }
    s = pt.summarize_trace(
        trace, wall_s=1e-4, scopes={"loop_add_fusion_39": "cg", "gemm_fusion_dot_7": "follower_minibatch"}
    )
    sc = s["by_scope"]
    assert math.isclose(sc["cg"]["s"], 30e-6) and math.isclose(sc["follower_minibatch"]["s"], 20e-6)
    assert sc["other"]["kernels"] == 1  # a library kernel: no fusion of that name
    assert pt.summarize_trace(trace, wall_s=1e-4)["by_scope"]["other"]["kernels"] == 3


def test_kernels_by_kind_and_duration_and_the_idle_time_between_them():
    meta = [
        {"ph": "M", "pid": 1, "name": "process_name", "args": {"name": "/device:GPU:0"}},
        {"ph": "M", "pid": 1, "tid": 7, "name": "thread_name", "args": {"name": "Stream #13(Compute)"}},
        {"ph": "M", "pid": 1, "tid": 8, "name": "thread_name", "args": {"name": "Stream #14(Compute)"}},
    ]
    k = lambda name, ts, dur, tid=7: {"ph": "X", "pid": 1, "tid": tid, "ts": ts, "dur": dur, "name": name}  # noqa
    ev = [
        k("sm90_xmma_gemm_f32f32_tf32", 0.0, 100.0),
        k("gemm_fusion_dot_3", 100.0, 50.0),
        k("loop_multiply_fusion_2", 200.0, 1.0),  # 50 us idle before it
        k("input_reduce_fusion_1", 201.0, 3.0),
        k("MemcpyD2D", 300.0, 10.0),  # 96 us idle before it
        k("scatter_add_7", 305.0, 10.0, tid=8),  # overlaps the copy on another stream: 5 us busy more
        k("cub_sort", 400.0, 300.0),  # 85 us idle before it
    ]
    s = pt.summarize_trace({"traceEvents": meta + ev}, wall_s=1e-3)
    kinds = s["by_kind"]
    assert kinds["library gemm"]["kernels"] == 1 and math.isclose(kinds["library gemm"]["s"], 100e-6)
    assert kinds["triton gemm"]["kernels"] == 1 and kinds["fusion"]["kernels"] == 1
    assert {kinds[x]["kernels"] for x in ("copy", "scatter", "reduction", "other")} == {1}
    assert list(kinds)[0] == "other"  # largest time first
    bins = s["by_duration"]
    assert list(bins) == ["0-2 us", "2-5 us", "10-50 us", "50-200 us", ">=200 us"]  # in order, empty bins left out
    assert [bins[b]["kernels"] for b in bins] == [1, 1, 2, 2, 1]
    assert math.isclose(s["kernel_span_s"], 700e-6)
    assert math.isclose(s["idle_in_span_s"], (50 + 96 + 85) * 1e-6)


def test_the_xspace_file_is_read_as_device_trace_events(tmp_path):
    """`xspace_events` reads the profiler's own output (an XSpace protobuf) without the Perfetto conversion:
    device planes only, every line a thread, every event with its stats."""
    from jax.profiler import ProfileData

    text = """
    planes {
      id: 1 name: "/device:GPU:0"
      lines {
        id: 7 name: "Stream #13(Compute)" timestamp_ns: 1000
        events {
          metadata_id: 1 offset_ps: 0 duration_ps: 3000000 stats { metadata_id: 1 str_value: "command_buffer_3" }
        }
        events { metadata_id: 2 offset_ps: 5000000 duration_ps: 2000000 }
      }
      lines { id: 8 name: "XLA Ops" timestamp_ns: 1000 events { metadata_id: 1 offset_ps: 0 duration_ps: 3000000 } }
      event_metadata { key: 1 value { id: 1 name: "loop_add_fusion_39" } }
      event_metadata { key: 2 value { id: 2 name: "sm90_xmma_gemm" } }
      stat_metadata { key: 1 value { id: 1 name: "hlo_op" } }
    }
    planes {
      id: 2 name: "/host:CPU"
      lines { id: 1 name: "python" events { metadata_id: 1 duration_ps: 9000000 } }
      event_metadata { key: 1 value { id: 1 name: "host_work" } }
    }
    """
    path = tmp_path / "host.xplane.pb"
    path.write_bytes(ProfileData.text_proto_to_serialized_xspace(text))
    trace = pt.xspace_events(str(path))
    names = [e["name"] for e in trace["traceEvents"] if e["ph"] == "X"]
    assert names == ["loop_add_fusion_39", "sm90_xmma_gemm", "loop_add_fusion_39"]  # no host event
    first = next(e for e in trace["traceEvents"] if e["ph"] == "X")
    assert first["args"] == {"hlo_op": "command_buffer_3"} and math.isclose(first["dur"], 3.0)
    s = pt.summarize_trace(trace, wall_s=1e-5, scopes={"loop_add_fusion_39": "cg"})
    assert s["kernels"] == 2  # the stream's kernels; the XLA Ops line is the op view
    assert math.isclose(s["by_scope"]["cg"]["s"], 3e-6) and math.isclose(s["idle_in_span_s"], 2e-6)


def test_main_turns_off_command_buffers_and_reports_each_method(tmp_path, monkeypatch, capsys):
    """By default the profiled program runs without XLA's CUDA graphs (traced inside them an update stalled on
    an H100): the flag is added to XLA_FLAGS before jax's backend starts, and the output says so."""
    monkeypatch.setenv("XLA_FLAGS", "--xla_cpu_enable_concurrency_optimized_scheduler=false")
    summary = pt.summarize_trace(_trace(), wall_s=0.001)
    monkeypatch.setattr(pt, "profile_update", lambda task, method, overrides, trace_dir: {**summary, "untraced_s": 2.0})
    out = tmp_path / "p.json"
    assert pt.main(["--methods", "sppo", "--out", str(out)]) == 0
    assert os.environ["XLA_FLAGS"].endswith(" --xla_gpu_enable_command_buffer=")
    res = json.loads(out.read_text())
    assert res["command_buffers"] == "off" and res["profile"]["sppo"]["kernels"] == 5
    printed = capsys.readouterr().out
    assert "sppo: wall 0.001 s (untraced 2.000 s)" in printed and "by scope: follower_minibatch 0.000 s" in printed
