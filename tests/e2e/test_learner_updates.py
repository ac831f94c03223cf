"""Whole learner updates on small crawler batches: vmapped seeds against each seed alone, and BodyGen steps only
the stage networks present in a minibatch (docs/algorithm.md, the BodyGen baseline update)."""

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


def _tiny_learner(tiny_config, method, seed):
    """(trainer, state, rng, obs(shape, stage) -> random Observations) of a tiny crawler learner. The update tests
    below share this config and their batch shapes, so their compiled updates are shared through the cache."""
    from sppo_jax.train import make_train

    tr = make_train(
        tiny_config(
            task="crawler",
            method=method,
            num_envs=2,
            unroll_length=8,
            num_epochs=2,
            minibatch_size=16,
            env={"max_control_steps": 20},
        )
    )
    st = tr.init(jax.random.PRNGKey(0))
    one = jax.tree.map(lambda x: x[0], st.carry.env_state.obs)
    rng = np.random.default_rng(seed)

    def obs(shape, stage):
        n = one.nodes.shape[0]
        return Observation(
            nodes=jnp.asarray(rng.normal(size=shape + one.nodes.shape)),
            node_mask=jnp.broadcast_to(one.node_mask, shape + (n,)),
            body_index=jnp.broadcast_to(one.body_index, shape + (n,)),
            stage=jnp.full(shape, stage, jnp.int32),
        )

    return tr, st, rng, obs


def _sample_store(obs, control, old_logp, adv):
    """LeaderBatch fields for [E, S] follower samples: a flat store of them and the indices into it."""
    from sppo_jax.batches import FollowerBatch

    e, s = old_logp.shape
    flat = lambda x: x.reshape((-1,) + x.shape[2:])  # noqa: E731
    store = FollowerBatch(
        obs=jax.tree.map(flat, obs),
        control=flat(control),
        old_logp=flat(old_logp),
        adv=flat(adv),
        target=jnp.zeros(e * s),
        mask=jnp.ones(e * s, bool),
    )
    return {"samples": store, "sample_idx": jnp.arange(e * s, dtype=jnp.int32).reshape(e, s)}


@pytest.mark.parametrize("method", ["sppo", "bodygen"])
def test_vmapped_seeds_with_uniform_conds_match_each_seed_alone(tiny_config, method):
    """Two seeds vmapped under the named seed axis (batch-uniform cond predicates, `Learner.seed_axis`) vs each
    seed's update run alone. Seed 1 has no finished episodes: its leader minibatch is empty (SPPO) or its
    minibatches hold no design states (BodyGen), so running the branch for seed 0 must leave seed 1 as if it had
    been skipped."""
    import dataclasses
    import functools

    from sppo_jax.batches import FollowerBatch, LeaderBatch, control_logp, design_logp
    from sppo_jax.updates import bodygen_update, sppo_update

    tr, st, rng, obs = _tiny_learner(tiny_config, method, seed=0)
    cfg, learner, num_skel, t_d = tr.config, tr.learner, tr.env.config.num_skeleton_steps, tr.num_design
    n = st.carry.env_state.obs.nodes.shape[1]
    m_slots, e, s = 32, 4, cfg.follower_samples * cfg.num_epochs

    def batches(has_episodes):
        f_obs, ctrl = obs((m_slots,), CONTROL), jnp.asarray(0.3 * rng.normal(size=(m_slots, n)))
        fb = FollowerBatch(
            obs=f_obs,
            control=ctrl,
            old_logp=control_logp(learner.networks, st.follower, f_obs, ctrl) - 0.01,
            adv=jnp.asarray(rng.normal(size=m_slots)),
            target=jnp.asarray(rng.normal(size=m_slots)),
            mask=jnp.ones(m_slots, bool),
        )
        d_obs = obs((e, t_d), SKELETON)
        d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
        act = Action(
            skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
            attributes=jnp.asarray(0.1 * rng.normal(size=(e, t_d, n, 5))),
            control=jnp.zeros((e, t_d, n)),
        )
        s_obs, s_ctrl = obs((e, s), CONTROL), jnp.asarray(0.3 * rng.normal(size=(e, s, n)))
        s_lp = control_logp(
            learner.networks,
            st.follower,
            jax.tree.map(lambda x: x.reshape((-1,) + x.shape[2:]), s_obs),
            s_ctrl.reshape(-1, n),
        ).reshape(e, s)
        lb = LeaderBatch(
            design_obs=d_obs,
            design_action=act,
            design_old_logp=design_logp(learner.networks, st.leader, d_obs, act, num_skel) + 0.01,
            design_adv=jnp.asarray(rng.normal(size=(e, t_d))),
            design_target=jnp.asarray(rng.normal(size=(e, t_d))),
            **_sample_store(s_obs, s_ctrl, s_lp, jnp.asarray(rng.normal(size=(e, s)))),
            mask=jnp.full((e,), has_episodes),
        )
        return fb, lb

    upd = bodygen_update if method == "bodygen" else sppo_update
    params = (st.leader, st.follower, st.critic)
    data = [batches(True), batches(False)]
    keys = jax.random.split(jax.random.PRNGKey(1), 2)
    alone = jax.jit(functools.partial(upd, learner, num_skel=num_skel))
    singles = [alone(params, st.opt, fb, lb, k)[:2] for (fb, lb), k in zip(data, keys)]
    named = dataclasses.replace(learner, seed_axis="seed")
    both = jax.jit(jax.vmap(lambda fb, lb, k: upd(named, params, st.opt, fb, lb, k, num_skel)[:2], axis_name="seed"))
    stack = lambda *xs: jax.tree.map(lambda *a: jnp.stack(a), *xs)  # noqa: E731
    out = both(stack(*[d[0] for d in data]), stack(*[d[1] for d in data]), keys)
    for i, ref in enumerate(singles):
        chex.assert_trees_all_close(jax.tree.map(lambda x: x[i], out), ref, rtol=1e-9, atol=1e-12)
    if method == "sppo":  # the empty leader minibatch moved nothing of seed 1's leader
        chex.assert_trees_all_equal(singles[1][0][0], st.leader)
    changed = [not np.array_equal(a, b) for a, b in zip(jax.tree.leaves(singles[0][0][0]), jax.tree.leaves(st.leader))]
    assert any(changed), "seed 0's leader learns"


def test_bodygen_steps_only_the_stage_networks_present_in_a_minibatch(tiny_config):
    """BodyGen's single Adam skips a stage sub-network in minibatches without states of its stage (the reference's
    per-stage forward leaves it without a gradient). Two valid episodes (12 design states) all land in the first
    of the two active minibatches of 16, so per epoch the skeleton/attribute policies and critics take 1 Adam step
    and the control ones 2; a second update without design states leaves the design networks exactly as they
    were. Without the gating, zero-gradient Adam steps would still move them by their momentum. (Same config and
    shapes as the vmapped-seeds test above, so the compiled update is shared through the compile cache.)"""
    import functools

    from sppo_jax.updates import bodygen_update

    tr, st, rng, obs = _tiny_learner(tiny_config, "bodygen", seed=1)
    num_skel = tr.env.config.num_skeleton_steps
    fb, lb = _bodygen_batches(tr, st, rng, obs)
    update = jax.jit(functools.partial(bodygen_update, tr.learner, num_skel=num_skel))
    (leader, follower, critic), opt, met = update(
        (st.leader, st.follower, st.critic), st.opt, fb, lb, jax.random.PRNGKey(2)
    )
    assert float(met["minibatches"]) == 2
    count = lambda state: int(state[0].count)  # noqa: E731  (scale_by_adam state of the optax.adam chain)
    for group in ("policy", "critic"):
        assert count(opt[group]["skeleton"]) == 2 and count(opt[group]["attribute"]) == 2, group
        assert count(opt[group]["control"]) == 4, group
    (leader2, _, critic2), opt2, _ = update(
        (leader, follower, critic),
        opt,
        fb.replace(adv=-fb.adv),
        lb.replace(mask=jnp.zeros_like(lb.mask)),
        jax.random.PRNGKey(3),
    )
    for a, b in zip(
        jax.tree.leaves((leader2, critic2["skeleton"], critic2["attribute"])),
        jax.tree.leaves((leader, critic["skeleton"], critic["attribute"])),
    ):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert count(opt2["policy"]["control"]) == 8 and count(opt2["policy"]["skeleton"]) == 2


def _cond_inside_losses_grads(learner, params, mm, design):
    """Reference for `sppo_jax.updates._bodygen_grads`: the design terms under a `lax.cond` (zeros in minibatches
    without design states) inside each differentiated loss, ``design`` ignored."""
    from sppo_jax import networks as nets
    from sppo_jax.batches import control_logp, graph
    from sppo_jax.losses import clipped_surrogate, value_loss

    net, (leader, follower, critic) = learner.networks, params

    def design_terms(lead, crit):
        obs, lp, v = mm.design_obs, jnp.zeros(mm.dm.shape), jnp.zeros(mm.dm.shape)
        for s in (SKELETON, ATTRIBUTE):
            lp = jnp.where(obs.stage == s, nets.stage_log_prob(net, lead, s, obs, mm.design_action), lp)
            v = jnp.where(obs.stage == s, nets.stage_value(net, crit, s, *graph(obs)), v)
        return lp, v

    def maybe(lead, crit):
        return jax.lax.cond(jnp.any(mm.dm), design_terms, lambda *_: (jnp.zeros(mm.dm.shape),) * 2, lead, crit)

    def critic_loss(crit):
        v = jnp.where(mm.dm, maybe(leader, crit)[1], nets.stage_value(net, crit, CONTROL, *graph(mm.control_obs)))
        return value_loss(v, mm.target, mm.dm | mm.cm)

    def policy_loss(pol):
        lp = jnp.where(mm.dm, maybe(pol[0], critic)[0], control_logp(net, pol[1], mm.control_obs, mm.control))
        mask = mm.dm | mm.cm
        return clipped_surrogate(lp, mm.old_logp, mm.adv, mask, learner.config.clip), (lp, mask)

    vloss, gc = jax.value_and_grad(critic_loss)(critic)
    (ploss, aux), gp = jax.value_and_grad(policy_loss, has_aux=True)((leader, follower))
    return vloss, gc, ploss, aux, gp


def _bodygen_batches(tr, st, rng, obs):
    """A follower batch of 32 control states and a leader batch of 4 episode slots, 2 of them valid: with
    minibatches of 16, the first holds the 12 design states and 4 control states, the second control states only."""
    from sppo_jax.batches import FollowerBatch, LeaderBatch

    cfg, num_skel, t_d = tr.config, tr.env.config.num_skeleton_steps, tr.num_design
    n = st.carry.env_state.obs.nodes.shape[1]
    m_slots, e, s = 32, 4, cfg.follower_samples * cfg.num_epochs

    def normal(*shape):
        return jnp.asarray(rng.normal(size=shape))

    d_obs = obs((e, t_d), SKELETON)
    d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
    act = Action(
        skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
        attributes=0.1 * normal(e, t_d, n, 5),
        control=jnp.zeros((e, t_d, n)),
    )
    fb = FollowerBatch(
        obs=obs((m_slots,), CONTROL),
        control=0.3 * normal(m_slots, n),
        old_logp=normal(m_slots),
        adv=normal(m_slots),
        target=normal(m_slots),
        mask=jnp.ones(m_slots, bool),
    )
    lb = LeaderBatch(
        design_obs=d_obs,
        design_action=act,
        design_old_logp=normal(e, t_d),
        design_adv=normal(e, t_d),
        design_target=normal(e, t_d),
        **_sample_store(obs((e, s), CONTROL), normal(e, s, n), normal(e, s), normal(e, s)),
        mask=jnp.asarray([True, True, False, False]),
    )
    return fb, lb


def test_bodygen_design_cond_outside_autodiff_matches_cond_inside_losses(tiny_config, monkeypatch):
    """BodyGen's design-stage cond around the whole gradient computation (`_bodygen_minibatch`) against the
    design terms under a cond inside the differentiated losses: the same parameters, optimiser states and
    metrics after one minibatch with design states, one without, and one whole update (whose two minibatches are
    those two kinds)."""
    import functools

    from sppo_jax import updates
    from sppo_jax.updates import DesignTransitions, _mixed_minibatch, _valid_first_perm

    tr, st, rng, obs = _tiny_learner(tiny_config, "bodygen", seed=2)
    fb, lb = _bodygen_batches(tr, st, rng, obs)
    learner, params, num_skel = tr.learner, (st.leader, st.follower, st.critic), tr.env.config.num_skeleton_steps
    design = DesignTransitions.of(lb)
    kd, kc = jax.random.split(jax.random.PRNGKey(4))
    dperm, cperm = _valid_first_perm(kd, design.mask), _valid_first_perm(kc, fb.mask)
    mms = [_mixed_minibatch(design, fb, dperm, cperm, j, 16) for j in (0, 1)]
    assert int(jnp.sum(mms[0].dm)) == 12 and not bool(jnp.any(mms[1].dm)), "one minibatch of each kind"
    key = jax.random.PRNGKey(5)

    def run():
        step = jax.jit(lambda p, o, mm: updates._bodygen_minibatch(learner, p, o, mm))
        update = jax.jit(lambda p, o, k: updates.bodygen_update(learner, p, o, fb, lb, k, num_skel))
        return [step(params, st.opt, mm) for mm in mms], update(params, st.opt, key)

    new_steps, new_update = run()
    monkeypatch.setattr(updates, "_bodygen_grads", _cond_inside_losses_grads)
    ref_steps, ref_update = run()
    close = functools.partial(chex.assert_trees_all_close, rtol=1e-12, atol=1e-14)
    for new, ref in zip(new_steps, ref_steps):
        close(new, ref)
    close(new_update, ref_update)
    moved = lambda a, b: any(not np.array_equal(x, y) for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b)))  # noqa: E731
    assert moved(new_steps[0][0][0], st.leader) and not moved(new_steps[1][0][0], st.leader)
    assert moved(new_steps[1][0][1], st.follower)
