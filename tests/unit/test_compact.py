"""Node compaction (sppo_jax/compact.py): on random designs whose real nodes are scattered over the template
slots, the networks' outputs, log-probs, gradients and the Fisher-vector product on the compacted samples equal
the padded computation (docs/algorithm.md, networks: permutation-equivariant, padding-invariant)."""

import functools

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import CONTROL, Action, Observation, ObsSpec
from sppo_jax import compact as cp
from sppo_jax import networks as nw
from sppo_jax import stackelberg as sb

SPEC = ObsSpec(num_nodes=12, depth_dim=4, sim_dim=5)
COUNTS = np.array([1, 3, 8, 5, 2, 8])  # real nodes per sample; at most K
K = 8


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def _batch(seed=0):
    """Observations and actions of len(COUNTS) samples: the root real, the other real nodes in random slots,
    padded rows holding large garbage."""
    rng = np.random.default_rng(seed)
    b, n = len(COUNTS), SPEC.num_nodes
    mask = np.zeros((b, n), bool)
    for i, c in enumerate(COUNTS):
        mask[i, 0] = True
        mask[i, 1 + rng.choice(n - 1, c - 1, replace=False)] = True
    nodes = np.where(mask[..., None], rng.normal(size=(b, n, SPEC.feature_dim)), 50.0 * rng.normal(size=(b, n, 1)))
    obs = Observation(
        nodes=jnp.asarray(nodes),
        node_mask=jnp.asarray(mask),
        body_index=jnp.asarray(rng.integers(0, 256, (b, n)), jnp.int32),
        stage=jnp.zeros(b, jnp.int32),
    )
    act = Action(
        skeleton=jnp.asarray(rng.integers(0, 3, (b, n)), jnp.int32),
        attributes=jnp.asarray(rng.normal(size=(b, n, SPEC.design_dim))),
        control=jnp.asarray(rng.normal(size=(b, n))),
    )
    return obs, act


@functools.lru_cache(maxsize=1)
def _setup():
    with jax.enable_x64(True):
        nets = nw.make_networks(SPEC, control_log_std_init=-0.5)
        params = jax.jit(nw.init_params, static_argnums=0)(nets, jax.random.key(0))
        obs, act = _batch()
    return nets, params, obs, act


@functools.partial(jax.jit, static_argnums=0)
def _terms(nets, params, obs, act):
    """Per-sample log-probs of every stage and the three critics' values: [6, B]."""
    leader, follower, critic = params
    graph = (obs.nodes, obs.node_mask, obs.body_index)
    out = [nw.stage_log_prob(nets, leader if s != CONTROL else follower, s, obs, act) for s in nw.STAGES]
    return jnp.stack(out + [nw.stage_value(nets, critic, s, *graph) for s in nw.STAGES])


def test_compact_moves_real_nodes_to_the_front_stably():
    obs, act = _batch()
    c_obs, c_act = cp.compact(obs, act, K)
    assert c_obs.nodes.shape == (len(COUNTS), K, SPEC.feature_dim) and c_act.attributes.shape[1] == K
    for i, c in enumerate(COUNTS):
        real = np.flatnonzero(np.asarray(obs.node_mask[i]))
        np.testing.assert_array_equal(np.asarray(c_obs.node_mask[i]), np.arange(K) < c)
        np.testing.assert_array_equal(np.asarray(c_obs.nodes[i, :c]), np.asarray(obs.nodes[i, real]))
        np.testing.assert_array_equal(np.asarray(c_obs.body_index[i, :c]), np.asarray(obs.body_index[i, real]))
        np.testing.assert_array_equal(np.asarray(c_act.skeleton[i, :c]), np.asarray(act.skeleton[i, real]))
        np.testing.assert_array_equal(np.asarray(c_act.control[i, :c]), np.asarray(act.control[i, real]))
    np.testing.assert_array_equal(np.asarray(c_obs.nodes[:, 0]), np.asarray(obs.nodes[:, 0]))  # the root stays


def test_buckets_are_the_smallest_size_holding_the_largest_body():
    assert cp.bucket_sizes((8, 24, 12, 29, 40), 29) == (8, 12, 24, 29)
    assert cp.bucket_sizes(None, 29) == (29,)
    sizes = cp.bucket_sizes((8, 12), 29)
    assert [int(cp.bucket_index(sizes, jnp.asarray(c))) for c in (1, 8, 9, 12, 13, 29)] == [0, 0, 1, 1, 2, 2]


def test_outputs_and_per_node_heads_on_compacted_samples_equal_the_padded_ones():
    nets, params, obs, act = _setup()
    c_obs, c_act = cp.compact(obs, act, K)
    chex.assert_trees_all_close(_terms(nets, params, c_obs, c_act), _terms(nets, params, obs, act), rtol=1e-12)
    dist = jax.jit(lambda o: nw.control_dist(nets, params[1], o.nodes, o.node_mask, o.body_index)[0])
    mean, c_mean = dist(obs), dist(c_obs)
    for i, c in enumerate(COUNTS):  # each real node's own output, not only the sums
        real = np.flatnonzero(np.asarray(obs.node_mask[i]))
        np.testing.assert_allclose(np.asarray(c_mean[i, :c]), np.asarray(mean[i, real]), rtol=1e-12)
    # a cut below the largest body drops real nodes: the comparison above can fail
    short_obs, short_act = cp.compact(obs, act, K - 1)
    assert not np.allclose(_terms(nets, params, short_obs, short_act), _terms(nets, params, obs, act))


def test_gradients_on_compacted_samples_equal_the_padded_ones():
    nets, params, obs, act = _setup()
    c_obs, c_act = cp.compact(obs, act, K)
    weights = jnp.asarray(np.random.default_rng(1).normal(size=(6, len(COUNTS))))

    @jax.jit
    def grad(p, o, a):
        return jax.grad(lambda p_: jnp.sum(weights * _terms(nets, p_, o, a)))(p)

    chex.assert_trees_all_close(grad(params, c_obs, c_act), grad(params, obs, act), rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize("form", ["gauss_newton", "hessian"])
def test_fisher_vector_product_on_compacted_samples_equals_the_padded_one(form):
    nets, (_, follower, _), obs, act = _setup()
    c_obs, _ = cp.compact(obs, act, K)
    sample_mask = jnp.asarray(np.arange(len(COUNTS)) != 3)  # one padded sample, as in a leader minibatch

    def dist_fn(o):
        def dist(theta):
            mean, log_std = nw.control_dist(nets, theta, o.nodes, o.node_mask, o.body_index)
            return mean, log_std, o.node_mask & sample_mask[:, None]

        return dist

    rng = np.random.default_rng(2)
    u = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape)), follower)
    fvp_of = jax.jit(lambda o, v: sb.fisher_vector_product(dist_fn(o), follower, form)(v))
    fvp, c_fvp = fvp_of(obs, u), fvp_of(c_obs, u)
    chex.assert_trees_all_close(c_fvp, fvp, rtol=1e-10, atol=1e-13)


def test_node_buckets_config_takes_integers_or_none():
    from sppo_jax.config import ConfigError, TrainConfig

    assert TrainConfig(node_buckets=[8.0, 16]).node_buckets == (8, 16) and TrainConfig(node_buckets=None)
    for bad in ((0,), (2.5,)):
        with pytest.raises(ConfigError, match="node_buckets must be a list of integers >= 1"):
            TrainConfig(node_buckets=bad)
