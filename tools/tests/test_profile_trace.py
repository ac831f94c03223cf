"""`tools/profile_trace.py`: device time per named scope from a profiler trace, and each fusion kernel's scope
from the compiled program's HLO (for kernels inside CUDA graphs, whose events carry no scope)."""

import math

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
