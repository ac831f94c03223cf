"""The cost model (`experiments.cost`): kernels, bytes and matmul FLOPs counted from small compiled programs whose
costs are known by hand: loop trip counts, data-dependent loops, conditionals, sliced operands."""

import jax
import jax.numpy as jnp
import pytest

from experiments import cost

B, D = 64, 32
X_BYTES, W_BYTES = B * D * 4, D * D * 4
DOT_FLOPS = 2 * B * D * D


def _hlo(f, *args) -> str:
    return jax.jit(f).lower(*args).compile().as_text()


def _x_w():
    return jnp.ones((B, D)), jnp.ones((D, D))


def test_array_bytes_of_arrays_and_tuples():
    assert cost.array_bytes("f32[64,32]{1,0}") == 8192
    assert cost.array_bytes("(s32[], bf16[3,5]{1,0}, pred[7])") == 4 + 30 + 7
    assert cost.array_bytes("f64[]") == 8


def test_a_scanned_matmul_counts_each_step_once_per_trip():
    """7 steps of tanh(x @ w): each step is a matmul kernel (reads x and w, writes x) and a tanh kernel (reads and
    writes x), 7 times; the matmul FLOPs are 2 B D D per step."""

    def f(x, w):
        def body(c, _):
            with jax.named_scope("step"):
                return jnp.tanh(c @ w), None

        return jax.lax.scan(body, x, None, length=7)[0]

    c = cost.hlo_cost(_hlo(f, *_x_w()), scopes=("step",))
    step = c["scopes"]["step"]
    assert step["runs"] == 7
    assert step["per_run"]["flops"] == DOT_FLOPS
    assert step["per_run"]["bytes"] == (X_BYTES + W_BYTES + X_BYTES) + 2 * X_BYTES
    assert c["total"]["flops"] == 7 * DOT_FLOPS


def test_data_dependent_loops_take_their_scopes_trip_count_and_others_are_listed():
    def f(x, w):
        def solve(x):
            return jax.lax.while_loop(lambda s: jnp.sum(s) < 1e9, lambda s: s @ w, x)

        with jax.named_scope("cg"):
            y = solve(x)
        return solve(y)  # outside any scope: counted once and listed

    hlo = _hlo(f, *_x_w())
    c = cost.hlo_cost(hlo, scopes=("cg",), trip_counts={"cg": 4})
    assert c["scopes"]["cg"]["total"]["flops"] == 4 * DOT_FLOPS
    assert c["total"]["flops"] == 5 * DOT_FLOPS
    assert len(c["unknown_trip_counts"]) == 1
    assert cost.hlo_cost(hlo, trip_counts={"cg": 9})["total"]["flops"] == 10 * DOT_FLOPS


def test_a_conditional_costs_its_dearest_branch_or_the_node_bucket_that_fits():
    def skip_or_run(x, w):
        return jax.lax.cond(jnp.sum(x) > 0, lambda a: (a @ w) @ w, lambda a: a, x)

    assert cost.hlo_cost(_hlo(skip_or_run, *_x_w()))["total"]["flops"] == 2 * DOT_FLOPS

    def scoped(x, w):
        with jax.named_scope("design_states"):
            return skip_or_run(x, w)

    def scanned(x, w):
        return jax.lax.scan(lambda c, _: (scoped(c, w), None), x, None, length=8)[0]

    mixed = cost.hlo_cost(_hlo(scanned, *_x_w()), scopes=("design_states",), branch_weights={"design_states": 0.25})
    assert mixed["total"]["flops"] == 8 * 0.25 * 2 * DOT_FLOPS  # the dear branch in a quarter of the runs
    assert mixed["scopes"]["design_states"]["runs"] == 8  # runs count loop trips, whichever branch is taken

    def buckets(x, w, i):
        def bucket(k):
            def run(a):
                with jax.named_scope(f"nodes{k}"):
                    out = a[:, :k] @ w[:k]  # a matmul over the first k columns
                return jnp.tanh(out)

            return run

        return jax.lax.switch(i, [bucket(8), bucket(16), bucket(D)], x)

    hlo = _hlo(buckets, *_x_w(), 0)
    flops = {n: cost.hlo_cost(hlo, real_nodes=n)["total"]["flops"] for n in (5, 8, 9, 40)}
    assert flops == {5: 2 * B * 8 * D, 8: 2 * B * 8 * D, 9: 2 * B * 16 * D, 40: 2 * B * D * D}


def test_a_bucket_switch_follows_the_episode_plan_and_a_conditional_inside_a_bucket_its_own_rule():
    """Three leader minibatches (a scan) of a skip + a 2 x 2 grid of steps scoped ``episodes{c}`` / ``nodes{k}``
    (a matmul over the first c rows and k columns): per run of the episode plan, the skip for 0 episodes, else the
    smallest c holding them and the smallest k >= real_nodes (None: every minibatch full, every slot real). A
    conditional inside a bucket, whose branches carry the same scopes, costs its dearest branch."""

    def step(c, k):
        def run(a, w):
            with jax.named_scope(f"episodes{c}"), jax.named_scope(f"nodes{k}"):
                out = a[:c, :k] @ w[:k]
                if (c, k) == (B, D):  # an inner conditional: one more matmul, or none
                    out = jax.lax.cond(jnp.sum(out) > 0, lambda o: o @ w, lambda o: o, out)
                return a.at[:c].set(jnp.tanh(out))

        return run

    grid = [step(c, k) for c in (16, B) for k in (8, D)]

    def f(x, w, i):
        def minibatch(a, j):
            return jax.lax.switch(i + j, [lambda a, w: a, *grid], a, w), None

        return jax.lax.scan(minibatch, x, jnp.arange(3))[0]

    hlo = _hlo(f, *_x_w(), 0)

    def flops(plan, nodes):
        return cost.hlo_cost(hlo, real_nodes=nodes, episodes=plan)["total"]["flops"]

    mm = lambda c, k: 2 * c * k * D  # noqa: E731
    assert flops(None, None) == 3 * (mm(B, D) + DOT_FLOPS)
    assert flops([B, 10, 0], None) == mm(B, D) + DOT_FLOPS + mm(16, D)
    assert flops([B, 10, 0], 8) == mm(B, 8) + mm(16, 8)
    assert flops([17, 0, 0], 9) == mm(B, D) + DOT_FLOPS


def test_the_leader_plan_fills_minibatches_in_order():
    """A leader batch of ``episodes`` valid episodes (valid ones first) fills its minibatches of 342 in order."""
    from types import SimpleNamespace

    from sppo_jax.config import ConfigError

    tr = SimpleNamespace(config=SimpleNamespace(leader_episodes_per_minibatch=342), leader_capacity=1026)
    assert cost.leader_plan(tr, None) is None
    assert cost.leader_plan(tr, 1026) == [342, 342, 342]
    assert cost.leader_plan(tr, 400) == [342, 58, 0]
    assert cost.leader_plan(tr, 0) == [0, 0, 0]
    with pytest.raises(ConfigError, match=r"leader episodes must lie in \[0, 1026\]"):
        cost.leader_plan(tr, 1027)


@pytest.mark.parametrize("n", [4, 16])
def test_an_operand_read_through_a_dynamic_slice_counts_the_slice_not_the_buffer(n):
    """A minibatch gathered from a large batch costs the minibatch's bytes: a (B*n, D) buffer sliced to (B, D)."""

    def f(big, i):
        return jnp.sin(jax.lax.dynamic_slice_in_dim(big, i * B, B)) * 2.0

    c = cost.hlo_cost(_hlo(f, jnp.ones((B * n, D)), 1))
    assert c["total"]["bytes"] <= 3 * X_BYTES  # the slice read, the result written (+ an index), never B*n rows


def test_scopes_are_found_through_autodiff_names():
    assert cost.in_scope("jit(f)/learn/transpose(jvp(design_states))/cond", "design_states")
    assert cost.in_scope("jit(f)/cg/while/body", "cg") and cost.in_scope("cg", "cg")
    assert not cost.in_scope("jit(f)/cgx/while", "cg") and not cost.in_scope("jit(f)/my_cg/while", "cg")
