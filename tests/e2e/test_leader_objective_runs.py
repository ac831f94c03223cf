"""The leader-only objective terms in MJX and in training: the manufacturability cost is c x (bodies, mass) of the
design, the torque cap clips every joint's applied torque in the physics, and the terms reach the leader's design
return and the evaluation's keys, never the follower's batch."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import envs_mjx
import morphologies as M
from envs_mjx.types import ATTRIBUTE, CONTROL


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def _concrete(env, morph):
    """MuJoCo's own compile of the design's MJCF: (total mass, gear per node), independent of the padded fields."""
    body = M.ConcreteBody(env.template, jax.device_get(morph))
    gear = np.zeros(env.num_nodes)
    for i in np.flatnonzero(np.asarray(morph.exists))[1:]:
        gear[i] = body.model.actuator_gear[body.actuator[i], 0]
    return float(np.sum(body.model.body_mass)), gear


def test_mjx_terms_and_cap_equal_the_hand_computed_quantities():
    c_m, c_t, tau = 3.0, 0.1, 50.0
    env = envs_mjx.make(
        "glider-regular", max_control_steps=4, manufacturing_weight=c_m, torque_limit=tau, torque_penalty_weight=c_t
    )
    step = jax.jit(env.step)
    s = env.reset(jax.random.PRNGKey(0))
    a = env.zero_action()
    while int(s.stage) != CONTROL:
        was_attr = int(s.stage) == ATTRIBUTE
        s = step(s, a)
        if not was_attr:
            assert float(s.metrics["complexity"]) == 0.0 and float(s.metrics["material"]) == 0.0
    mass, gear = _concrete(env, s.morph)
    n = int(np.sum(np.asarray(s.morph.exists)))
    assert float(s.metrics["complexity"]) == -c_m * n
    assert float(s.metrics["material"]) == pytest.approx(-c_m * mass, rel=1e-10)
    assert float(s.reward) == 0.0 and float(s.metrics["torque_violation"]) == 0.0

    ctrl = jnp.asarray(np.random.default_rng(0).normal(size=env.num_nodes) * 2.0)
    s1 = step(s, a.replace(control=ctrl))
    ex = np.flatnonzero(np.asarray(s.morph.exists))[1:]
    torque = np.asarray(s1.data.qfrc_actuator)[env.pm.dof[ex]]
    asked = gear[ex] * np.clip(np.asarray(ctrl)[ex], -1.0, 1.0)
    assert np.any(np.abs(asked) > tau)
    np.testing.assert_allclose(torque, np.clip(asked, -tau, tau), rtol=1e-10, atol=1e-10)
    want = -c_t * np.sum(np.maximum(np.abs(asked) - tau, 0.0))
    assert float(s1.metrics["torque_violation"]) == pytest.approx(want, rel=1e-10)
    assert float(s1.metrics["complexity"]) == 0.0
    assert float(s1.reward) == float(s1.metrics["forward"])  # the reward holds no leader-only term


def test_the_terms_reach_the_leaders_return_and_the_evaluation_not_the_follower(tiny_config):
    from sppo_jax import episodes
    from sppo_jax.train import make_train, update_keys

    c = 2.0
    cfg = tiny_config(
        episode_mode="reference",
        num_envs=4,
        min_batch_size=40,
        eval_envs=2,
        env={"max_control_steps": 4, "manufacturing_weight": c},
    )
    tr = make_train(cfg)
    st = tr.init(jax.random.PRNGKey(0))
    keys = update_keys(st.rng, st.update)

    @jax.jit
    def batches_of(st):
        carry, traj = tr._collect(st, keys["reset"], keys["action"])
        fb, lb = tr.learner_batches(st, carry, traj, keys["planner"])[:2]
        fb_off = tr.learner_batches(st, carry, traj.replace(leader_reward=None), keys["planner"])[0]

        def table(leader):
            return episodes.complete_episodes(
                traj.obs.stage,
                traj.done,
                traj.valid,
                traj.reward,
                traj.raw_reward,
                traj.obs.node_mask,
                keys["planner"],
                num_design=tr.num_design,
                capacity=tr.leader_capacity,
                num_samples=tr.num_samples,
                max_control_steps=4,
                leader_reward=leader,
            )

        return traj, fb, fb_off, table(traj.leader_reward), table(None)

    traj, fb_on, fb_off, ep_on, ep_off = jax.device_get(batches_of(st))
    # the follower's batch: bit for bit the one without the terms
    for x, y in zip(jax.tree.leaves(fb_on), jax.tree.leaves(fb_off)):
        np.testing.assert_array_equal(x, y)
    # the design return: the control return plus -c (bodies + mass) of the design, given at its attribute step
    ok = np.asarray(ep_on.valid)
    assert ok.sum() >= 2
    flat = jax.tree.map(lambda x: x.reshape((-1,) + x.shape[2:]), traj.obs)
    for e in np.flatnonzero(ok):
        first = int(ep_on.design_idx[e, -1]) + cfg.num_envs  # the design as the first control step shows it
        o = jax.tree.map(lambda x: x[first], flat)
        assert int(o.stage) == CONTROL
        morph = M.initial_morphology(tr.env.template).replace(exists=o.node_mask, theta=o.nodes[:, -5:])
        mass, _ = _concrete(tr.env, morph)
        want = -c * (int(ep_on.num_bodies[e]) + mass)
        assert ep_on.ret[e] - ep_off.ret[e] == pytest.approx(want, rel=1e-9)
    np.testing.assert_array_equal(ep_on.raw_ret, ep_off.raw_ret)

    ev = jax.device_get(jax.jit(lambda s: tr.evaluate(s)[0])(st))
    assert ev["eval/return_complexity"] == -c * ev["eval/num_bodies"]  # one deterministic design in every env
    assert ev["eval/return_material"] == pytest.approx(-c * ev["eval/total_mass"], rel=1e-6)
    parts = ev["eval/return_complexity"] + ev["eval/return_material"]
    assert ev["eval/leader_return"] == pytest.approx(ev["eval/episode_return"] + parts, rel=1e-9)
