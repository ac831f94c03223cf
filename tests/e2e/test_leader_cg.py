"""The leader step's follower side on the tiny crawler learner: one shared linearisation of the control network
equals the two-linearisation path, and the CG warm start carried through the leader scan works under the vmapped
seed axis (docs/algorithm.md, the leader's CG solve)."""

import dataclasses
import functools

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def _learner_and_batches(tiny_config, rng, **overrides):
    """(trainer, state, batches(mask) -> (FollowerBatch, LeaderBatch)) for a tiny crawler learner: random
    observations of its body, behaviour log-probs a little off the current policies so ratios leave 1."""
    from sppo_jax.batches import FollowerBatch, LeaderBatch, control_logp, design_logp
    from sppo_jax.train import make_train

    cfg = dict(num_envs=2, unroll_length=8, num_epochs=2, minibatch_size=16, env={"max_control_steps": 20})
    tr = make_train(tiny_config(task="crawler", **{**cfg, **overrides}))
    st = tr.init(jax.random.PRNGKey(0))
    net, num_skel, t_d = tr.learner.networks, tr.env.config.num_skeleton_steps, tr.num_design
    one = jax.tree.map(lambda x: x[0], st.carry.env_state.obs)
    n = one.nodes.shape[0]
    e, s = 4, tr.config.follower_samples * tr.config.num_epochs

    def obs(shape, stage):
        return Observation(
            nodes=jnp.asarray(rng.normal(size=shape + one.nodes.shape)),
            node_mask=jnp.broadcast_to(one.node_mask, shape + (n,)),
            body_index=jnp.broadcast_to(one.body_index, shape + (n,)),
            stage=jnp.full(shape, stage, jnp.int32),
        )

    def follower_batch(shape):
        o, ctrl = obs(shape, CONTROL), jnp.asarray(0.3 * rng.normal(size=shape + (n,)))
        flat = jax.tree.map(lambda x: x.reshape((-1,) + x.shape[len(shape) :]), (o, ctrl))
        old = control_logp(net, st.follower, *flat).reshape(shape) - 0.05 * jnp.asarray(rng.normal(size=shape))
        adv, target = (jnp.asarray(rng.normal(size=shape)) for _ in range(2))
        return FollowerBatch(
            *flat, old.reshape(-1), adv.reshape(-1), target.reshape(-1), jnp.ones(flat[1].shape[0], bool)
        )

    def batches(mask):
        d_obs = obs((e, t_d), SKELETON)
        d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
        act = Action(
            skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
            attributes=jnp.asarray(0.1 * rng.normal(size=(e, t_d, n, 5))),
            control=jnp.zeros((e, t_d, n)),
        )
        old_d = design_logp(net, st.leader, d_obs, act, num_skel) + 0.05 * jnp.asarray(rng.normal(size=(e, t_d)))
        lb = LeaderBatch(
            design_obs=d_obs,
            design_action=act,
            design_old_logp=old_d,
            design_adv=jnp.asarray(rng.normal(size=(e, t_d))),
            design_target=jnp.asarray(rng.normal(size=(e, t_d))),
            samples=follower_batch((e, s)),
            sample_idx=jnp.arange(e * s, dtype=jnp.int32).reshape(e, s),
            mask=jnp.asarray(mask),
        )
        return follower_batch((32,)), lb

    return tr, st, batches


def test_shared_linearisation_leader_minibatch_equals_two_linearisations(tiny_config):
    """One real leader minibatch (design-critic step, Stackelberg step, Adam): parameters, optimiser states and
    every metric agree with the path that linearises the control network twice, to float rounding."""
    from sppo_jax.updates import _leader_minibatch

    tr, st, batches = _learner_and_batches(tiny_config, np.random.default_rng(0))
    _, lb = batches([True, True, True, False])
    lb = lb.pad_one()
    num_skel = tr.env.config.num_skeleton_steps

    @functools.partial(jax.jit, static_argnames="shared")
    def step(params, opt, lb, *, shared):
        idx = jnp.asarray([2, 0, 4, 1])  # 4 = the padding slot
        return _leader_minibatch(tr.learner, params, opt, lb, idx, 1, num_skel, shared_linearisation=shared)

    params = (st.leader, st.follower, st.critic)
    two = step(params, st.opt, lb, shared=False)
    one = step(params, st.opt, lb, shared=True)
    assert int(two[2]["cg_iterations"]) >= 2 and float(two[2]["g_delta_norm"]) > 0
    chex.assert_trees_all_close(one, two, rtol=1e-9, atol=1e-13)


def test_cg_warm_start_through_the_leader_scan_under_the_seed_axis(tiny_config):
    """Two leader minibatches per epoch, the second warm-started from the first's s. Two seeds vmapped under the
    named seed axis match each seed alone; seed 1's second minibatch is empty, so its carried s must survive the
    branch run for seed 0. The warm start changes CG's path (not bit-equal to the cold start) but not where it
    goes: the leader moves to within CG's tolerance of the cold-start update."""
    from sppo_jax.updates import sppo_update

    rng = np.random.default_rng(1)
    tr, st, batches = _learner_and_batches(tiny_config, rng, leader_episodes_per_minibatch=2, cg_warm_start=True)
    learner, num_skel = tr.learner, tr.env.config.num_skeleton_steps
    data = [batches([True] * 4), batches([True, True, False, False])]
    keys = jax.random.split(jax.random.PRNGKey(1), 2)
    params = (st.leader, st.follower, st.critic)

    def update(learner, fb, lb, key):
        return sppo_update(learner, params, st.opt, fb, lb, key, num_skel)[:2]

    alone = jax.jit(functools.partial(update, learner))
    singles = [alone(fb, lb, k) for (fb, lb), k in zip(data, keys)]
    named = dataclasses.replace(learner, seed_axis="seed")
    both = jax.jit(jax.vmap(functools.partial(update, named), axis_name="seed"))
    stack = lambda *xs: jax.tree.map(lambda *a: jnp.stack(a), *xs)  # noqa: E731
    out = both(stack(*[d[0] for d in data]), stack(*[d[1] for d in data]), keys)
    for i, ref in enumerate(singles):
        chex.assert_trees_all_close(jax.tree.map(lambda x: x[i], out), ref, rtol=1e-9, atol=1e-12)
    assert "cg_x0" not in singles[0][1]  # the carry lives in the leader scan only

    cold = dataclasses.replace(learner, config=learner.config.replace(cg_warm_start=False))
    leader_cold = jax.jit(functools.partial(update, cold))(*data[0], keys[0])[0][0]
    flat = lambda t: jax.flatten_util.ravel_pytree(t)[0]  # noqa: E731
    warm_step, cold_step = flat(singles[0][0][0]) - flat(st.leader), flat(leader_cold) - flat(st.leader)
    assert not np.array_equal(warm_step, cold_step)
    assert float(jnp.linalg.norm(warm_step - cold_step)) < 0.05 * float(jnp.linalg.norm(cold_step))
