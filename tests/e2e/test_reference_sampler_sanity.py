"""The reference sampler (episode_mode="reference"): its batch holds only complete episodes sampled by the current
policy from the initial body, at least ``min_batch_size`` transitions, and idle slots take part in nothing; the
episode table and the planner's follower samples against a per-env reference (docs/batch-layouts.md)."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import SKELETON
from sppo_jax import networks as nets
from sppo_jax.config import TrainConfig

pytestmark = pytest.mark.xdist_group("reference-sampler")  # one worker compiles the sanity trainer once


@pytest.fixture(scope="module")
def sanity():
    """The `sanity` preset on the known-optimum task (cheap physics, 7-26 step episodes, >= 512 transitions per
    update), its rollout and its learning step jitted once for every test here (``learn`` after ``collect`` is
    exactly ``update``), and the state after one update (the observation normaliser is no longer the identity)."""
    from experiments import presets
    from sppo_jax.train import make_train

    tr = make_train(TrainConfig(task="known-optimum", **presets.preset_overrides("sanity")))
    collect = jax.jit(
        lambda s, k, loop="while": dataclasses.replace(tr, config=tr.config.replace(rollout_loop=loop))._collect(
            s, *jax.random.split(k)
        ),
        static_argnums=2,
    )
    learn = jax.jit(tr.learn)

    def update(s, k):
        k_roll, k_learn = jax.random.split(k)
        carry, batch = collect(s, k_roll)
        return learn(s, carry, batch, *jax.random.split(k_learn))

    st, _ = update(tr.init(jax.random.PRNGKey(0)), jax.random.PRNGKey(1))
    return tr, st, collect, learn, update


def test_reference_batch_holds_complete_on_policy_episodes_from_the_initial_body(sanity):
    tr, st, collect, _, _ = sanity
    carry, tr_w = collect(st, jax.random.PRNGKey(5))
    b, share = tr.config.num_envs, tr.config.env_share
    valid, done, stage = (np.asarray(x) for x in (tr_w.valid, tr_w.done, tr_w.obs.stage))
    assert valid.sum() >= tr.config.min_batch_size
    initial = np.asarray(tr.env.template.initial)
    for e in range(b):
        n = int(valid[:, e].sum())
        assert valid[:n, e].all() and not valid[n:, e].any(), "an env collects, then idles"
        assert done[n - 1, e], "... after finishing the episode it is in"
        ends = np.flatnonzero(done[:n, e])
        assert n >= share and (len(ends) == 1 or ends[-2] + 1 < share), "it starts episodes only below its share"
        for t0 in np.concatenate([[0], ends[:-1] + 1]):  # every episode starts at the initial body
            assert stage[t0, e] == SKELETON
            np.testing.assert_array_equal(np.asarray(tr_w.obs.node_mask[t0, e]), initial)
    # every design was sampled by the current leader: its behaviour log-prob is this leader's, with the
    # normaliser the rollout used
    obs = tr_w.obs.replace(nodes=st.obs_norm.normalize(tr_w.obs.nodes, clip=tr.config.obs_clip))
    logits = nets.skeleton_logits(tr.learner.networks, st.leader, obs.nodes, obs.node_mask, obs.body_index)
    lp = np.asarray(nets.skeleton_log_prob(logits, tr_w.action.skeleton, obs.node_mask))
    skel = (stage == SKELETON) & valid
    np.testing.assert_allclose(lp[skel], np.asarray(tr_w.logp)[skel], rtol=1e-4, atol=1e-4)


def test_while_and_scan_loops_give_the_same_batch(sanity):
    _, st, collect, _, _ = sanity
    (_, tr_w), (_, tr_s) = collect(st, jax.random.PRNGKey(5)), collect(st, jax.random.PRNGKey(5), "scan")
    valid = np.asarray(tr_w.valid)
    np.testing.assert_array_equal(valid, np.asarray(tr_s.valid))
    for a, b in zip(jax.tree.leaves(tr_w), jax.tree.leaves(tr_s)):
        np.testing.assert_array_equal(np.asarray(a)[valid], np.asarray(b)[valid])


def test_idle_slots_take_part_in_nothing(sanity):
    """Filling every idle slot of a batch with (finite) garbage leaves the update exactly as it was."""
    _, st, collect, learn, _ = sanity
    carry, batch = collect(st, jax.random.PRNGKey(6))
    rng = np.random.default_rng(0)
    idle = ~np.asarray(batch.valid)
    assert idle.sum() > 0

    def garbage(x):
        x = np.asarray(x)
        if x.dtype == bool:
            junk = rng.random(x.shape) < 0.5
        elif np.issubdtype(x.dtype, np.integer):
            junk = rng.integers(0, 3, x.shape).astype(x.dtype)
        else:
            junk = (1e3 * rng.normal(size=x.shape)).astype(x.dtype)
        m = idle.reshape(idle.shape + (1,) * (x.ndim - 2))
        return jnp.asarray(np.where(m, junk, x))

    dirty = jax.tree.map(garbage, batch).replace(valid=batch.valid)
    keys = jax.random.split(jax.random.key(9))
    (clean, m_clean), (dirty_out, _) = learn(st, carry, batch, *keys), learn(st, carry, dirty, *keys)
    for a, b in zip(
        jax.tree.leaves((clean.leader, clean.follower, clean.critic, clean.obs_norm)),
        jax.tree.leaves((dirty_out.leader, dirty_out.follower, dirty_out.critic, dirty_out.obs_norm)),
    ):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert float(m_clean["update/leader_episodes"]) > 0 and float(m_clean["leader/age_max"]) == 0.0


def test_reference_sampler_finds_the_known_optimum(sanity, capsys):
    """The leader's CPU feedback loop: from u = -0.71 (return 4.9) the deterministic design reaches the optimum
    u = 0 (return L_max / 2 = 10) within 10 updates of the sanity preset and keeps it: |u| <= 0.15 (return >= 97.7%
    of the best) from then on, and the deterministic return >= 9.5 at the end. A design learner that does not
    learn stays near u = -0.71."""
    from envs_mjx import tasks

    tr, st, _, _, update = sanity
    design = jax.jit(tr.design)
    evaluate = jax.jit(lambda s: tr.evaluate(s, jax.random.PRNGKey(3))[0]["eval/episode_return"])
    u_of = lambda s: float(np.sin(np.asarray(design(s, jax.random.PRNGKey(0)).theta)[1, 3] * np.pi / 2))  # noqa
    us = [u_of(st)]  # after the fixture's first update
    for k in range(11):
        st, m = update(st, jax.random.PRNGKey(100 + k))
        us.append(u_of(st))
    ret = float(evaluate(st))
    with capsys.disabled():
        print(
            f"\n[known-optimum, reference sampler] u after updates 1..12: {np.round(us, 3).tolist()}; "
            f"deterministic return {ret:.2f} (best {tasks.optimum_return(tr.env.config, 0.0):.1f})"
        )
    first = next((i for i, u in enumerate(us) if abs(u) <= 0.15), None)
    assert first is not None and first <= 9, us
    assert all(abs(u) <= 0.15 for u in us[first:]), us
    assert ret >= 9.5, ret
