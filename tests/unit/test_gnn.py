"""Transform2Act's GNN networks (sppo_jax/gnn.py; docs/algorithm.md, the Transform2Act baseline): an independent
NumPy forward over an explicit edge list, padded nodes ignored, permutation equivariance over node order, sizes
and init."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec
from sppo_jax import gnn
from sppo_jax import networks as nw

SPEC = ObsSpec(num_nodes=8, depth_dim=4, sim_dim=5)  # D = 14, design input 9
PARENT = np.array([-1, 0, 1, 0, 3, 3, 1, 6])  # template tree
EXISTS = np.array([[1, 1, 1, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 0, 0, 0], [1, 1, 0, 1, 0, 0, 1, 0]], bool)
STAGES = (SKELETON, ATTRIBUTE, CONTROL)


@pytest.fixture(scope="module")
def nets():
    return gnn.make_networks(SPEC, PARENT, control_log_std_init=-0.5, param_dtype=jnp.float32)


@pytest.fixture(scope="module")
def params(nets):
    return nw.init_params(nets, jax.random.key(0))


def make_obs(seed=0, garbage=False):
    """Three graphs of the template; padded rows hold zeros, or garbage (large values, a NaN, other indices)."""
    rng = np.random.default_rng(seed)
    b, n, d = EXISTS.shape + (SPEC.feature_dim,)
    nodes = rng.normal(size=(b, n, d)).astype(np.float32)
    index = rng.integers(0, 256, size=(b, n)).astype(np.int32)
    junk = np.random.default_rng(99)
    pad_nodes = junk.normal(scale=50.0, size=(b, n, d)).astype(np.float32) if garbage else np.zeros((b, n, d))
    pad_index = junk.integers(0, 256, size=(b, n)) if garbage else np.zeros((b, n))
    nodes = np.where(EXISTS[..., None], nodes, pad_nodes).astype(np.float32)
    if garbage:
        nodes[1, 7, 0] = np.nan
    index = np.where(EXISTS, index, pad_index).astype(np.int32)
    return Observation(jnp.asarray(nodes), jnp.asarray(EXISTS), jnp.asarray(index), jnp.asarray(STAGES, jnp.int32))


def make_action(seed=0):
    rng = np.random.default_rng(seed)
    b, n = EXISTS.shape
    return Action(
        jnp.asarray(rng.integers(0, 3, (b, n)), jnp.int32),
        jnp.asarray(rng.normal(size=(b, n, 5)), jnp.float32),
        jnp.asarray(rng.normal(size=(b, n)), jnp.float32),
    )


def outputs(nets, params, obs, act):
    """Per-node heads, per-state log-probs of every stage and values of every stage critic."""
    leader, follower, critic = params
    graph = (obs.nodes, obs.node_mask, obs.body_index)
    return {
        "logits": nw.skeleton_logits(nets, leader, *graph),
        "attr": nw.attribute_dist(nets, leader, *graph)[0],
        "ctrl": nw.control_dist(nets, follower, *graph)[0],
        "log_prob": [nw.stage_log_prob(nets, follower if s == CONTROL else leader, s, obs, act) for s in STAGES],
        "value": [nw.stage_value(nets, critic, s, *graph) for s in STAGES],
    }


# ---- an independent forward: explicit edges of the existing nodes, one node at a time ------------------------------


def _edges(exists):
    return [(int(i), int(PARENT[i])) for i in range(len(PARENT)) if PARENT[i] >= 0 and exists[i] and exists[PARENT[i]]]


def _gnn_np(p, x, exists):
    """T2A's GNNSimple on the existing nodes: in_fc, then per layer h_i <- relu(W_root h_i + W_rel sum_j h_j + b)."""
    real = np.flatnonzero(exists)
    h = {i: x[i] @ p["in_fc"]["kernel"] + p["in_fc"]["bias"] for i in real}
    for layer in range(3):
        c = p[f"conv_{layer}"]
        agg = {i: np.zeros_like(h[i]) for i in real}
        for child, parent in _edges(exists):
            agg[child] = agg[child] + h[parent]
            agg[parent] = agg[parent] + h[child]
        h = {
            i: np.maximum(0, h[i] @ c["lin_root"]["kernel"] + agg[i] @ c["lin_rel"]["kernel"] + c["lin_rel"]["bias"])
            for i in real
        }
    return h


def _policy_np(p, x, exists, index):
    h = _gnn_np(p["gnn"], x, exists)
    out = {}
    for i, hi in h.items():
        k = index[i]
        for name in ("hidden_0", "hidden_1"):
            hi = np.tanh(hi @ p["jsmlp"][name]["kernel"][k] + p["jsmlp"][name]["bias"][k])
        out[i] = hi @ p["jsmlp"]["out"]["kernel"][k] + p["jsmlp"]["out"]["bias"][k]
    return out


def test_forward_matches_an_edge_list_reference(nets, params):
    """Heads and values against the NumPy forward over explicit edges (both directions, existing nodes only) with
    each node's JSMLP rows picked by its body index."""
    leader, follower, critic = jax.tree.map(np.asarray, params)
    obs, act = make_obs(), make_action()
    out = outputs(nets, params, obs, act)
    x, idx = np.asarray(obs.nodes), np.asarray(obs.body_index)
    cols = np.asarray(SPEC.design_columns)
    for b in range(len(EXISTS)):
        ref = {
            "logits": _policy_np(leader["skeleton"], x[b][:, cols], EXISTS[b], idx[b]),
            "attr": _policy_np(leader["attribute"], x[b][:, cols], EXISTS[b], idx[b]),
            "ctrl": _policy_np(follower["control"], x[b], EXISTS[b], idx[b]),
        }
        for key, per_node in ref.items():
            for i, r in per_node.items():
                np.testing.assert_allclose(np.asarray(out[key][b, i]).reshape(-1), r.reshape(-1), rtol=1e-4, atol=1e-6)
        for s, name in zip(STAGES, nw.STAGE_NAMES):
            c = critic[name]
            h = _gnn_np(c["gnn"], x[b], EXISTS[b])[0]
            for layer in ("mlp_0", "mlp_1"):
                h = np.tanh(h @ c[layer]["kernel"] + c[layer]["bias"])
            v = (h @ c["value_head"]["kernel"] + c["value_head"]["bias"])[0]
            np.testing.assert_allclose(float(out["value"][s][b]), v, rtol=1e-4, atol=1e-6)


def test_padded_nodes_change_nothing(nets, params):
    """Garbage (large values, a NaN, other body indices) in the padded rows: the same real-node outputs,
    log-probs and values as zero padding."""
    act = make_action()
    clean, dirty = outputs(nets, params, make_obs(), act), outputs(nets, params, make_obs(garbage=True), act)
    for key in ("logits", "attr", "ctrl"):
        a, b = np.asarray(clean[key]), np.asarray(dirty[key])
        np.testing.assert_array_equal(a[EXISTS], b[EXISTS])
        assert np.all(b[~EXISTS] == 0)
    for key in ("log_prob", "value"):
        for a, b in zip(clean[key], dirty[key]):
            assert np.all(np.isfinite(b))
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_permutation_equivariance_over_node_order(params):
    """Slots reordered, the parent array, rows, masks, indices and actions with them: the per-node heads move
    with their nodes, log-probs stay, and with the root kept at slot 0 the values stay too."""
    obs, act = make_obs(), make_action()
    base = outputs(gnn.make_networks(SPEC, PARENT, -0.5, jnp.float32), params, obs, act)
    perm = np.array([0, 5, 2, 7, 1, 3, 6, 4])  # new slot k holds old node perm[k]; the root stays at 0
    inv = np.argsort(perm)
    parent = np.array([inv[PARENT[p]] if PARENT[p] >= 0 else -1 for p in perm])
    move = lambda x: x[:, perm]  # noqa: E731
    moved_obs = obs.replace(nodes=move(obs.nodes), node_mask=move(obs.node_mask), body_index=move(obs.body_index))
    moved = outputs(gnn.make_networks(SPEC, parent, -0.5, jnp.float32), params, moved_obs, jax.tree.map(move, act))
    for key in ("logits", "attr", "ctrl"):
        np.testing.assert_allclose(np.asarray(base[key])[:, perm], moved[key], rtol=1e-5, atol=1e-6)
    for key in ("log_prob", "value"):
        for a, b in zip(base[key], moved[key]):
            np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5)


def test_sizes_and_init_follow_transform2act(params):
    """T2A's sizes (GNN 64-64-64, JSMLP 128-128 over 256 index rows, value MLP 512-256) and init: JSMLP tables
    ~ U(+-1/sqrt(in * out)), the output table x 0.1 with zero bias; log-stds -2.3 (attribute), as given (control)."""
    leader, follower, critic = params
    n_gnn = lambda d_in: d_in * 64 + 64 + 3 * (2 * 64 * 64 + 64)  # noqa: E731
    n_js = lambda a: 256 * (64 * 128 + 128 + 128 * 128 + 128 + 128 * a + a)  # noqa: E731
    size = lambda t: sum(x.size for x in jax.tree.leaves(t))  # noqa: E731
    assert size(leader["skeleton"]) == n_gnn(9) + n_js(3)
    assert size(leader["attribute"]) == n_gnn(9) + n_js(5) + 5
    assert size(follower["control"]) == n_gnn(14) + n_js(1) + 1
    assert size(critic["control"]) == n_gnn(14) + 64 * 512 + 512 + 512 * 256 + 256 + 257
    js = leader["skeleton"]["jsmlp"]
    w = np.asarray(js["hidden_1"]["kernel"])
    bound = 1 / np.sqrt(128 * 128)
    assert np.abs(w).max() <= bound and np.abs(w).max() > 0.99 * bound
    assert np.abs(np.asarray(js["out"]["kernel"])).max() <= 0.1 / np.sqrt(128 * 3)
    assert np.all(np.asarray(js["out"]["bias"]) == 0)
    np.testing.assert_array_equal(leader["attribute"]["action_log_std"], np.full(5, -2.3, np.float32))
    assert float(follower["control"]["action_log_std"]) == -0.5
