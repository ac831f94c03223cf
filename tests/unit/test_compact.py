"""Token packing (sppo_jax/compact.py): on random designs whose real nodes are scattered over the template slots,
the networks' outputs, log-probs, gradients and the Fisher-vector product with the per-node layers on the packed
real nodes equal the padded computation (docs/algorithm.md, networks: padded rows never change a real node)."""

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
from sppo_jax.config import TOKEN_LAYOUTS

SPEC = ObsSpec(num_nodes=12, depth_dim=4, sim_dim=5)
COUNTS = np.array([1, 3, 8, 5, 2, 8])  # real nodes per sample: 27 in all, 4.5 per sample
K = 5  # tokens per sample that hold them (4 do not)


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


@functools.lru_cache(maxsize=2)
def _setup(layout="list"):
    """(padded networks, their parameters, observations, actions, (tokens per state that hold the batch in the
    ``layout``, whether it is tiles): `Networks.with_tokens`' arguments)."""
    with jax.enable_x64(True):
        nets = nw.make_networks(SPEC, control_log_std_init=-0.5)
        params = jax.jit(nw.init_params, static_argnums=0)(nets, jax.random.key(0))
        obs, act = _batch()
        tokens = K if layout == "list" else int(cp.tiled_tokens_per_state(obs.node_mask))
    return nets, params, obs, act, (tokens, layout == "tiles")


LAYOUTS = pytest.mark.parametrize("layout", TOKEN_LAYOUTS)


@functools.partial(jax.jit, static_argnums=0)
def _terms(nets, params, obs, act):
    """Per-sample log-probs of every stage and the three critics' values: [6, B]."""
    leader, follower, critic = params
    graph = (obs.nodes, obs.node_mask, obs.body_index)
    out = [nw.stage_log_prob(nets, leader if s != CONTROL else follower, s, obs, act) for s in nw.STAGES]
    return jnp.stack(out + [nw.stage_value(nets, critic, s, *graph) for s in nw.STAGES])


def test_pack_lists_the_real_nodes_in_slot_order_and_unpack_restores_them():
    obs, _ = _batch()
    pack, unpack, overflow, root = cp.token_layout(obs.node_mask, K)
    rows = pack(obs.nodes)
    real = np.asarray(obs.nodes)[np.asarray(obs.node_mask)]  # row-major: sample by sample, slots in order
    assert rows.shape == (len(COUNTS) * K, SPEC.feature_dim) and not bool(overflow)
    np.testing.assert_array_equal(np.asarray(rows[: len(real)]), real)
    np.testing.assert_array_equal(np.asarray(rows[len(real) :]), 0.0)  # empty rows read zero
    back = np.asarray(unpack(rows))
    mask = np.asarray(obs.node_mask)
    np.testing.assert_array_equal(back[mask], real)
    np.testing.assert_array_equal(back[~mask], 0.0)
    assert mask[:, 0].all()
    np.testing.assert_array_equal(np.asarray(root(rows)), np.asarray(obs.nodes)[:, 0])  # each state's slot 0
    assert bool(cp.token_layout(obs.node_mask, K - 1)[2])  # 27 real nodes > 6 x 4 rows
    same = cp.token_layout(obs.node_mask, SPEC.num_nodes)  # no fewer rows than slots: the padded layout
    assert same[2] is None and same[0](obs.nodes) is obs.nodes
    np.testing.assert_array_equal(np.asarray(same[3](obs.nodes)), np.asarray(obs.nodes)[:, 0])


def test_buckets_are_the_smallest_size_holding_the_mean_real_nodes():
    assert cp.bucket_sizes((8, 24, 12, 29, 40), 29) == (8, 12, 24, 29)
    assert cp.bucket_sizes(None, 29) == (29,)
    sizes = cp.bucket_sizes((8, 12), 29)
    assert [int(cp.bucket_index(sizes, jnp.asarray(c))) for c in (1, 8, 9, 12, 13, 29)] == [0, 0, 1, 1, 2, 2]
    many = jnp.asarray([[0, 1, 8, 9], [12, 13, 29, 40]])  # one index per element, as a binary search gives
    want = np.minimum(np.searchsorted(np.asarray(sizes), np.asarray(many), side="left"), len(sizes) - 1)
    np.testing.assert_array_equal(np.asarray(cp.bucket_index(sizes, many)), want)
    # tiles of states of 17+ nodes need 32 rows each, more than the 29 slots: the padded layout, never an index past
    # it (which in a grid of episode x token buckets would name the next episode bucket's smallest token bucket)
    big = jnp.asarray(np.arange(29)[None, :] < 17).repeat(64, axis=0)
    assert int(cp.tiled_tokens_per_state(big)) == 32 and int(cp.bucket_index(sizes, jnp.asarray(32))) == 2
    obs, _ = _batch()
    assert int(cp.tokens_per_state(obs.node_mask)) == K  # ceil(27 / 6)
    assert int(cp.tokens_per_state(obs.node_mask[:2], obs.node_mask[2:])) == 6  # the larger: ceil(23 / 4)


@LAYOUTS
def test_outputs_and_per_node_heads_on_packed_real_nodes_equal_the_padded_ones(layout):
    nets, params, obs, act, k = _setup(layout)
    packed = nets.with_tokens(*k)
    chex.assert_trees_all_close(_terms(packed, params, obs, act), _terms(nets, params, obs, act), rtol=1e-12)
    dist = functools.partial(jax.jit, static_argnums=0)(
        lambda n, o: nw.control_dist(n, params[1], o.nodes, o.node_mask, o.body_index)[0]
    )
    mask = np.asarray(obs.node_mask)
    np.testing.assert_allclose(np.asarray(dist(packed, obs))[mask], np.asarray(dist(nets, obs))[mask], rtol=1e-12)
    # too few rows for the batch's real nodes: NaN, never a silently different number
    assert np.all(np.isnan(np.asarray(_terms(nets.with_tokens(k[0] - 1, k[1]), params, obs, act))))


@LAYOUTS
def test_gradients_on_packed_real_nodes_equal_the_padded_ones(layout):
    nets, params, obs, act, k = _setup(layout)
    weights = jnp.asarray(np.random.default_rng(1).normal(size=(6, len(COUNTS))))

    @functools.partial(jax.jit, static_argnums=0)
    def grad(n, p):
        return jax.grad(lambda p_: jnp.sum(weights * _terms(n, p_, obs, act)))(p)

    chex.assert_trees_all_close(grad(nets.with_tokens(*k), params), grad(nets, params), rtol=1e-10, atol=1e-13)


@LAYOUTS
@pytest.mark.parametrize("form", ["gauss_newton", "hessian"])
def test_fisher_vector_product_on_packed_real_nodes_equals_the_padded_one(form, layout):
    nets, (_, follower, _), obs, _, k = _setup(layout)
    sample_mask = jnp.asarray(np.arange(len(COUNTS)) != 3)  # one padded sample, as in a leader minibatch

    def dist_fn(n):
        def dist(theta):
            mean, log_std = nw.control_dist(n, theta, obs.nodes, obs.node_mask, obs.body_index)
            return mean, log_std, obs.node_mask & sample_mask[:, None]

        return dist

    rng = np.random.default_rng(2)
    u = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape)), follower)
    fvp_of = functools.partial(jax.jit, static_argnums=0)(
        lambda n, v: sb.fisher_vector_product(dist_fn(n), follower, form)(v)
    )
    chex.assert_trees_all_close(fvp_of(nets.with_tokens(*k), u), fvp_of(nets, u), rtol=1e-10, atol=1e-13)


def test_tile_layout_packs_each_state_whole_into_one_tile_in_order():
    """`compact.tile_layout`: states placed by next fit in state order, exactly as a loop over the states would
    place them (a state of no nodes takes no rows), so no state crosses a tile; pack/unpack/root and the segments
    agree with the real nodes; and `tiled_tokens_per_state` is the fewest rows per state whose tiles hold the
    states (one fewer overflows)."""
    rng = np.random.default_rng(4)
    next_fit = jax.jit(cp._next_fit, static_argnums=1)
    cases = [rng.integers(0, 33, 300), rng.integers(5, 24, 2048), np.zeros(5, int), np.array([0, 0, 32, 1, 31, 32])]
    for counts in cases:
        offset, used = next_fit(jnp.asarray(counts), 32)
        offset = np.asarray(offset)
        tile, fill, row = -1, 32, 0
        for s, c in enumerate(counts):  # the loop the prefix scan replaces
            if c == 0:
                continue
            if fill + c > 32:
                tile, fill = tile + 1, 0
            assert offset[s] == 32 * tile + fill, (s, c)
            fill += c
            row = 32 * tile + fill
        assert int(used) == row
        for s, c in enumerate(counts):
            assert c == 0 or offset[s] // 32 == (offset[s] + c - 1) // 32  # within one tile

    n = 29
    mask = np.zeros((3, 7, n), bool)
    for i in np.ndindex(3, 7):
        mask[i + (0,)] = True
        mask[i + tuple([1 + rng.choice(n - 1, rng.integers(0, 19), replace=False)])] = True
    mask = jnp.asarray(mask)
    k = int(cp.tiled_tokens_per_state(mask))
    assert int(cp.tokens_per_state(mask)) <= k < n and cp.tile_rows(n) == 32
    pack, unpack, overflow, root, segments = cp.tile_layout(mask, k)
    assert not bool(overflow) and bool(cp.tile_layout(mask, k - 1)[2])
    x = jnp.asarray(rng.normal(size=(3, 7, n, 2)))
    packed = pack(x)
    assert packed.shape == (-(-21 * k // 32), 32, 2) and segments.shape == packed.shape[:2]
    np.testing.assert_array_equal(unpack(packed), jnp.where(mask[..., None], x, 0))
    np.testing.assert_array_equal(root(packed), x[..., 0, :])
    seg, packed = np.asarray(segments).astype(int), np.asarray(packed)
    states, real = np.asarray(x).reshape(21, n, 2), np.asarray(mask).reshape(21, n)
    for s in range(1, 22):  # each state's rows: its real nodes in slot order, in one tile
        tiles, cols = np.nonzero(seg == s)
        assert len(set(tiles)) == 1 and len(cols) == real[s - 1].sum()
        np.testing.assert_array_equal(packed[tiles, cols], states[s - 1][real[s - 1]])
    assert np.all(packed[seg == 0] == 0)


def test_tile_offsets_pair_large_designs_with_small_ones():
    """`compact.tile_offsets`: next fit over the states in `fold_order` (largest, smallest, 2nd largest, ...),
    each state whole in one tile, no two states' rows overlapping; where state order wastes a tile on designs
    that cannot share one (17 then 16), the folded order pairs them with small ones."""
    rng = np.random.default_rng(5)
    offsets = jax.jit(cp.tile_offsets, static_argnums=1)
    for counts in [rng.integers(0, 33, 301), rng.integers(5, 24, 2048), np.zeros(4, int), np.array([7])]:
        order = np.asarray(cp.fold_order(jnp.asarray(counts)))
        assert sorted(order) == list(range(len(counts)))
        big, small = counts[order[0::2]], counts[order[1::2]]
        assert np.all(np.diff(big) <= 0) and np.all(np.diff(small) >= 0) and big.min() >= small.max(initial=0)
        offset, used = offsets(jnp.asarray(counts), 32)
        offset = np.asarray(offset)
        _, used_in_order = cp._next_fit(jnp.asarray(counts[order]), 32)
        assert int(used) == int(used_in_order)
        rows = np.zeros(int(used) + 32, int)
        for o, c in zip(offset, counts):
            assert c == 0 or o // 32 == (o + c - 1) // 32  # within one tile
            rows[o : o + c] += 1
        assert rows.max(initial=0) <= 1 and rows.sum() == counts.sum()
    counts = jnp.asarray([17, 16, 15, 14])
    assert int(cp._next_fit(counts, 32)[1]) == 78 and int(cp.tile_offsets(counts, 32)[1]) == 63
    assert int(cp.tiled_tokens_per_state(jnp.arange(29) < counts[:, None])) == 9  # 2 tiles (state order: 3, k 17)


def test_node_buckets_config_takes_integers_or_none():
    from sppo_jax.config import ConfigError, TrainConfig

    assert TrainConfig(node_buckets=[8.0, 16]).node_buckets == (8, 16) and TrainConfig(node_buckets=None)
    for bad in ((0,), (2.5,)):
        with pytest.raises(ConfigError, match="node_buckets must be a list of integers >= 1"):
            TrainConfig(node_buckets=bad)
