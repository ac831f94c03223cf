"""Whole learner updates with node buckets on (each minibatch's per-node layers on its packed real nodes only,
sppo_jax/compact.py) equal the padded updates with them off, on tiny crawler batches whose bodies have their real
nodes scattered over the 29 template slots."""

import dataclasses
import functools

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from test_learner_updates import _sample_store, _tiny_learner

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def _scatter(rng, o, counts):
    """``o`` with ``counts`` [...] real nodes each: the root and random other slots, random body indices."""
    n = o.node_mask.shape[-1]
    mask = np.zeros(counts.shape + (n,), bool)
    for i in np.ndindex(counts.shape):
        mask[i + (0,)] = True
        mask[i + tuple([1 + rng.choice(n - 1, counts[i] - 1, replace=False)])] = True
    index = rng.integers(1, 256, mask.shape)
    return o.replace(node_mask=jnp.asarray(mask), body_index=jnp.asarray(np.where(mask, index, 0), jnp.int32))


def _batches(tr, st, rng, obs, control_nodes=(2, 7)):
    """A follower and a leader batch whose minibatches all pack below the template's 29 slots: control states with
    2-6 real nodes but two with 9-16 (a follower minibatch of 16 averages <= 7.25: bucket 8, where a cut at the
    largest body could not go below 16); design states with 2-14 and paired samples with 2-12 (bucket 16 for the
    leader and BodyGen minibatches). ``control_nodes``: the range of the control states' real nodes (2-6)."""
    from sppo_jax.batches import FollowerBatch, LeaderBatch, control_logp, design_logp

    cfg, net, num_skel, t_d = tr.config, tr.learner.networks, tr.env.config.num_skeleton_steps, tr.num_design
    n = st.carry.env_state.obs.nodes.shape[1]
    m_slots, e, s = 32, 4, cfg.follower_samples * cfg.num_epochs
    f_counts = rng.integers(*control_nodes, m_slots)
    f_counts[rng.choice(m_slots, 2, replace=False)] = rng.integers(9, 17, 2)
    f_obs, ctrl = _scatter(rng, obs((m_slots,), CONTROL), f_counts), jnp.asarray(0.3 * rng.normal(size=(m_slots, n)))
    fb = FollowerBatch(
        obs=f_obs,
        control=ctrl,
        old_logp=control_logp(net, st.follower, f_obs, ctrl) - 0.01,
        adv=jnp.asarray(rng.normal(size=m_slots)),
        target=jnp.asarray(rng.normal(size=m_slots)),
        mask=jnp.ones(m_slots, bool),
    )
    d_obs = _scatter(rng, obs((e, t_d), SKELETON), rng.integers(2, 15, (e, t_d)))
    d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
    act = Action(
        skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
        attributes=jnp.asarray(0.1 * rng.normal(size=(e, t_d, n, 5))),
        control=jnp.zeros((e, t_d, n)),
    )
    s_obs, s_ctrl = _scatter(rng, obs((e, s), CONTROL), rng.integers(2, 13, (e, s))), 0.3 * rng.normal(size=(e, s, n))
    flat = lambda x: x.reshape((-1,) + x.shape[2:])  # noqa: E731
    s_lp = control_logp(net, st.follower, jax.tree.map(flat, s_obs), jnp.asarray(flat(s_ctrl))).reshape(e, s)
    lb = LeaderBatch(
        design_obs=d_obs,
        design_action=act,
        design_old_logp=design_logp(net, st.leader, d_obs, act, num_skel) + 0.01,
        design_adv=jnp.asarray(rng.normal(size=(e, t_d))),
        design_target=jnp.asarray(rng.normal(size=(e, t_d))),
        **_sample_store(s_obs, jnp.asarray(s_ctrl), s_lp, jnp.asarray(rng.normal(size=(e, s)))),
        mask=jnp.asarray([True, True, True, False]),
    )
    return fb, lb


@pytest.mark.parametrize("method, layout", [("sppo", "list"), ("sppo", "tiles"), ("bodygen", "tiles")])
def test_an_update_with_node_and_episode_buckets_equals_the_padded_full_update(tiny_config, method, layout):
    """Parameters, optimiser states and metrics after one update with node buckets (8, 16) (+ the full 29) equal
    those of the padded full-minibatch update (buckets off), to float rounding, for leader batches of 3 and 1 valid
    episodes; and the update moved every network. On the list the sppo update also has leader episode buckets (2,)
    (+ the full 4), so its leader minibatch runs at episode bucket 4 and 2 (they do not depend on the layout, and
    each doubles the leader step's compiled copies; BodyGen has no leader minibatch). With the "tiles" token layout
    the real nodes lie in tiles of several states (`compact.tile_layout`), whose rows per state pick the bucket.
    The metrics also say which bucket the minibatches ran at (only with buckets on)."""
    from sppo_jax import compact as cp
    from sppo_jax.updates import _leader_buckets, _tokens_per_state, _valid_first_perm, bodygen_update, sppo_update

    tr, st, rng, obs = _tiny_learner(tiny_config, method, seed=3)
    fb, lb = _batches(tr, st, rng, obs)
    upd = bodygen_update if method == "bodygen" else sppo_update
    params, key, num_skel = (st.leader, st.follower, st.critic), jax.random.PRNGKey(4), tr.env.config.num_skeleton_steps
    assert tr.config.leader_episodes_per_minibatch == lb.mask.shape[0] == 4
    episode_buckets = (2,) if (method, layout) == ("sppo", "list") else None
    buckets = dict(node_buckets=(8, 16), leader_episode_buckets=episode_buckets, token_layout=layout)
    on = dataclasses.replace(tr.learner, config=tr.config.replace(**buckets))
    off = dataclasses.replace(tr.learner, config=tr.config.replace(node_buckets=None, leader_episode_buckets=None))
    tokens = _tokens_per_state(on.config)
    assert tokens is (cp.tiled_tokens_per_state if layout == "tiles" else cp.tokens_per_state)
    assert int(cp.bucket_index((8, 16, 29), tokens(fb.obs.node_mask))) < 2  # the follower's states pack below 29
    batches = [(lb, 1), (lb.replace(mask=jnp.asarray([False, False, True, False])), 0)]  # (batch, episode bucket)
    for b, bucket in batches:
        _, branch = _leader_buckets(on, b.pad_one(), 0, num_skel, (8, 16, 29))
        assert int(branch(_valid_first_perm(jax.random.PRNGKey(0), b.mask))[0]) == (bucket if episode_buckets else 0)
    outs = {}
    for name, learner in (("on", on), ("off", off)):
        update = jax.jit(functools.partial(upd, learner, num_skel=num_skel))
        outs[name] = [update(params, st.opt, fb, b, key) for b, _ in batches]
    for a, b in zip(outs["on"], outs["off"]):
        chex.assert_trees_all_close(a[:2], b[:2], rtol=1e-9, atol=1e-12)
        taken = {k: float(a[2].pop(k)) for k in list(a[2]) if k.endswith("tokens_per_state")}  # buckets on only
        chex.assert_trees_all_close(a[2], b[2], rtol=1e-7, atol=1e-10)
        if method == "bodygen":  # its minibatches' mean bucket
            assert list(taken) == ["tokens_per_state"] and 8 <= taken["tokens_per_state"] <= 29
        else:  # the follower's mean over its minibatches, which pack below 29 (above); the leader's last one
            assert 8 <= taken["follower_tokens_per_state"] <= 16 and taken["leader_tokens_per_state"] in (8, 16, 29)
    for out in outs["off"]:
        moved = [not np.array_equal(a, b) for a, b in zip(jax.tree.leaves(out[0]), jax.tree.leaves(params))]
        assert all(moved), "every network learns, from one episode too"


def test_vmapped_seeds_in_different_buckets_match_each_seed_alone_padded(tiny_config):
    """Two seeds vmapped under the named seed axis with buckets (8, 16): seed 0's follower minibatches fit bucket 8,
    seed 1's (control states of 9-14 real nodes) need 16, so the switch runs both at the larger bucket (`_run_if`).
    Each seed's parameters equal its own padded update (buckets off) to float rounding."""
    from sppo_jax.updates import sppo_update

    tr, st, rng, obs = _tiny_learner(tiny_config, "sppo", seed=5)
    data = [_batches(tr, st, rng, obs), _batches(tr, st, rng, obs, control_nodes=(9, 15))]
    params, keys = (st.leader, st.follower, st.critic), jax.random.split(jax.random.PRNGKey(6), 2)
    num_skel = tr.env.config.num_skeleton_steps
    off = dataclasses.replace(tr.learner, config=tr.config.replace(node_buckets=None))
    alone = jax.jit(functools.partial(sppo_update, off, num_skel=num_skel))
    singles = [alone(params, st.opt, fb, lb, k)[:2] for (fb, lb), k in zip(data, keys)]
    on = dataclasses.replace(tr.learner, config=tr.config.replace(node_buckets=(8, 16)), seed_axis="seed")
    both = jax.jit(
        jax.vmap(lambda fb, lb, k: sppo_update(on, params, st.opt, fb, lb, k, num_skel)[:2], axis_name="seed")
    )
    stack = lambda *xs: jax.tree.map(lambda *a: jnp.stack(a), *xs)  # noqa: E731
    out = both(stack(*[d[0] for d in data]), stack(*[d[1] for d in data]), keys)
    for i, ref in enumerate(singles):
        chex.assert_trees_all_close(jax.tree.map(lambda x: x[i], out), ref, rtol=1e-9, atol=1e-12)


# per method and fused option: the update's loop bodies that must hold fused kernels, those that must hold none,
# and its minibatch steps per epoch
_FUSED_SCOPES = {
    ("sppo", "fused_blocks"): (("follower_minibatch", "leader_minibatch", "cg"), (), lambda lb, fb: 2),  # 32 in 16s
    ("sppo", "fused_jvp"): (("cg",), ("follower_minibatch",), lambda lb, fb: 2),
    ("bodygen", "fused_blocks"): (
        ("bodygen_minibatch",),
        (),
        lambda lb, fb: (lb.design_obs.stage.size + fb.mask.size) // 32,  # mixed 32s
    ),
}


@pytest.mark.parametrize("method, option", list(_FUSED_SCOPES))
def test_an_update_with_fused_blocks_equals_the_xla_update(tiny_config, method, option):
    """One update with ``fused_blocks`` (fused kernels, which compute in float32: for sppo in the follower's PPO
    and control-critic steps, and in the leader minibatch's design critics, leader log-probs and the follower
    linearisation of its CG solve; for BodyGen in its joint minibatches), or with ``fused_jvp`` (the CG's J u
    alone), with node buckets (8, 16) and so on tiles of several designs (`compact.tile_layout`; for sppo joined in
    pairs into kernel tiles of 64 rows, ``fused_tile_rows``), equals the padded float64 XLA update to float32
    rounding.

    Adam steps each element by about g / (|g| + 1e-8), so an element whose gradient is at rounding level takes a
    step set by the rounding: the key biases always (their gradient is zero in exact arithmetic: softmax ignores a
    constant per query), and now and then a weight whose gradient cancels to ~1e-8 (BodyGen's attribute FFN here).
    So each leaf's step is compared as a whole (relative error <= 1e-3), every element is held within its Adam
    bound (one learning rate per step), and the key biases to that bound only."""
    from experiments.cost import in_scope, parse_hlo
    from sppo_jax.updates import _leader_buckets, _reverse_only, _valid_first_perm, bodygen_update, sppo_update

    tr, st, rng, obs = _tiny_learner(tiny_config, method, seed=3)
    fb, lb = _batches(tr, st, rng, obs)
    params, key, num_skel = (st.leader, st.follower, st.critic), jax.random.PRNGKey(4), tr.env.config.num_skeleton_steps
    upd = bodygen_update if method == "bodygen" else sppo_update
    outs, texts = {}, {}
    for fused in (True, False):
        rows = 64 if method == "sppo" else 32
        cfg = tr.config.replace(**{option: fused}, node_buckets=(8, 16) if fused else None, fused_tile_rows=rows)
        learner = dataclasses.replace(tr.learner, config=cfg)
        if fused and option == "fused_blocks":
            assert _reverse_only(learner).networks.control.fused_rows == rows  # the config reaches them
        update = jax.jit(functools.partial(upd, learner, num_skel=num_skel))
        texts[fused] = update.lower(params, st.opt, fb, lb, key).compile().as_text()
        outs[fused] = update(params, st.opt, fb, lb, key)
    names = [i.op_name for instrs in parse_hlo(texts[True])[0].values() for i in instrs]
    scopes, unfused, steps_per_epoch = _FUSED_SCOPES[method, option]
    for scope in scopes + ("nodes8", "nodes16"):  # and a tiled copy of the steps per bucket
        assert any(in_scope(n, scope) and in_scope(n, "fused_kernel") for n in names), scope
    for scope in unfused:
        assert not any(in_scope(n, scope) and in_scope(n, "fused_kernel") for n in names), scope
    assert "fused_kernel" not in texts[False]
    if method == "sppo":
        on = dataclasses.replace(tr.learner, config=tr.config.replace(**{option: True}, node_buckets=(8, 16)))
        _, branch = _leader_buckets(on, lb.pad_one(), 0, num_skel, (8, 16, 29))
        assert int(branch(_valid_first_perm(jax.random.PRNGKey(0), lb.mask))[1]) < 2  # on tiles, not padded (29)

    def split(tree):
        flat = [(jax.tree_util.keystr(p), v) for p, v in jax.tree_util.tree_flatten_with_path(tree)[0]]
        is_kb = [("'key'" in p and "bias" in p) for p, _ in flat]
        return [v for (_, v), k in zip(flat, is_kb) if not k], [v for (_, v), k in zip(flat, is_kb) if k]

    (got, got_kb), (want, want_kb), (init, _) = split(outs[True][0]), split(outs[False][0]), split(params)
    steps = tr.config.num_epochs * steps_per_epoch(lb, fb)
    bound = 2 * steps * max(tr.config.policy_lr, tr.config.critic_lr) * 1.01
    for a, b, p in zip(got, want, init):
        a, b, p = (np.asarray(x, np.float64) for x in (a, b, p))
        assert np.linalg.norm(a - b) <= 1e-3 * np.linalg.norm(b - p), a.shape
        assert np.max(np.abs(a - b)) <= bound
    for a, b in zip(got_kb, want_kb):
        assert float(jnp.max(jnp.abs(a - b))) <= bound
    fused_met = {k: v for k, v in outs[True][2].items() if not k.endswith("tokens_per_state")}  # buckets on only
    chex.assert_trees_all_close(fused_met, outs[False][2], rtol=1e-4, atol=1e-6)
