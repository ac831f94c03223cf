"""The reference sampler (episode_mode="reference"): its batch holds only complete episodes sampled by the current
policy from the initial body, at least ``min_batch_size`` transitions, and idle slots take part in nothing; the
episode table and the planner's follower samples against a per-env reference (docs/batch-layouts.md)."""

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import CONTROL, SKELETON
from sppo_jax import episodes
from sppo_jax import networks as nets
from sppo_jax.config import TrainConfig

pytestmark = pytest.mark.xdist_group("reference-sampler")  # one worker compiles the sanity trainer once


def _stream(rng, b, t_len, t_d, n_samples):
    """A [T, B] batch as the reference sampler leaves it: per env whole episodes (t_d design steps, 1..30 control
    steps, done at the last), sometimes an unfinished run at the end (valid, no done), then idle steps."""
    stage = np.full((t_len, b), CONTROL)
    done = np.zeros((t_len, b), bool)
    valid = np.zeros((t_len, b), bool)
    reward = rng.normal(size=(t_len, b))
    episodes_ref = []  # (env, start t, control length)
    for e in range(b):
        t = 0
        while True:
            length = int(rng.integers(1, 30))
            if t + t_d + length > t_len:
                break
            stage[t:t + t_d, e] = SKELETON
            valid[t:t + t_d + length, e] = True
            done[t + t_d + length - 1, e] = True
            episodes_ref.append((e, t, length))
            t += t_d + length
            if rng.random() < 0.15:
                break
        if rng.random() < 0.5 and t + t_d + 1 < t_len:  # an unfinished episode: no done, must be left out
            stage[t:t + t_d, e] = SKELETON
            valid[t:t + t_d + 1, e] = True
    return stage, done, valid, reward, episodes_ref


def test_complete_episodes_against_a_per_env_reference():
    rng = np.random.default_rng(0)
    b, t_len, t_d, n_samples = 5, 120, 3, 12
    stage, done, valid, reward, ref = _stream(rng, b, t_len, t_d, n_samples)
    node_mask = np.zeros((t_len, b, 4), bool)
    node_mask[..., 0] = True
    node_mask[..., 1] = rng.random((t_len, b)) < 0.5
    cap = 200
    ep = episodes.complete_episodes(jnp.asarray(stage), jnp.asarray(done), jnp.asarray(valid), jnp.asarray(reward),
                                    jnp.asarray(2 * reward), jnp.asarray(node_mask), jax.random.PRNGKey(1),
                                    num_design=t_d, capacity=cap, num_samples=n_samples, max_control_steps=30)
    ep = jax.tree.map(np.asarray, ep)
    ref.sort()  # env after env, in time order: the table's slot order
    assert int(ep.valid.sum()) == len(ref) and ep.valid[:len(ref)].all() and not ep.valid[len(ref):].any()
    flat_reward = reward.reshape(-1)
    for slot, (e, t0, length) in enumerate(ref):
        np.testing.assert_array_equal(ep.design_idx[slot], (t0 + np.arange(t_d)) * b + e)
        assert ep.length[slot] == length
        ctrl = (t0 + t_d + np.arange(length)) * b + e
        np.testing.assert_allclose(ep.ret[slot], flat_reward[ctrl].sum(), rtol=1e-5)
        np.testing.assert_allclose(ep.raw_ret[slot], 2 * flat_reward[ctrl].sum(), rtol=1e-5)
        assert ep.num_bodies[slot] == node_mask[t0 + t_d - 1, e].sum()
        samples = ep.sample_idx[slot]
        assert set(samples.tolist()) <= set(ctrl.tolist()), "follower samples come from the episode's control steps"
        if length >= n_samples:
            assert len(set(samples.tolist())) == n_samples, "distinct when the episode has enough control steps"


def test_planner_draws_uniform_subsets_in_uniform_order():
    """The distinct draws (episodes with >= S control steps): every control step equally likely, and every
    position of the S columns equally likely to hold any step (so each epoch's block of m is a uniform sample)."""
    length = jnp.full((4000,), 10, jnp.int32)
    off = np.asarray(episodes._planner_offsets(jax.random.PRNGKey(3), length, 4, 20))
    assert ((off >= 0) & (off < 10)).all() and all(len(set(r)) == 4 for r in off[:200])
    for col in range(4):
        freq = np.bincount(off[:, col], minlength=10) / len(off)
        assert np.abs(freq - 0.1).max() < 0.02, (col, freq)


@pytest.fixture(scope="module")
def sanity():
    """The `sanity` preset on the known-optimum task (cheap physics, 7-26 step episodes, >= 512 transitions per
    update), its rollout and its learning step jitted once for every test here (``learn`` after ``collect`` is
    exactly ``update``), and the state after one update (the observation normaliser is no longer the identity)."""
    from experiments import presets
    from sppo_jax.train import make_train

    tr = make_train(TrainConfig(task="known-optimum", **presets.preset_overrides("sanity")))
    collect = jax.jit(lambda s, k, loop="while": dataclasses.replace(
        tr, config=tr.config.replace(rollout_loop=loop))._collect(s, *jax.random.split(k)), static_argnums=2)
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
    for a, b in zip(jax.tree.leaves((clean.leader, clean.follower, clean.critic, clean.obs_norm)),
                    jax.tree.leaves((dirty_out.leader, dirty_out.follower, dirty_out.critic, dirty_out.obs_norm))):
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
        print(f"\n[known-optimum, reference sampler] u after updates 1..12: {np.round(us, 3).tolist()}; "
              f"deterministic return {ret:.2f} (best {tasks.optimum_return(tr.env.config, 0.0):.1f})")
    first = next((i for i, u in enumerate(us) if abs(u) <= 0.15), None)
    assert first is not None and first <= 9, us
    assert all(abs(u) <= 0.15 for u in us[first:]), us
    assert ret >= 9.5, ret


def test_episode_records_keep_the_update_that_sampled_their_design():
    """Lagged records: ``born`` is the update running the policy at the episode's first design step, and the
    leader's age of a finished episode is the update count minus it."""
    from envs_mjx.types import ATTRIBUTE, Action, Observation
    from sppo_jax.rollout import empty_record, record_step

    n = 3
    obs = lambda stage: Observation(nodes=jnp.zeros((n, 2)), node_mask=jnp.ones(n, bool),  # noqa: E731
                                    body_index=jnp.zeros(n, jnp.int32), stage=jnp.asarray(stage, jnp.int32))
    za = Action(skeleton=jnp.zeros(n, jnp.int32), attributes=jnp.zeros((n, 5)), control=jnp.zeros(n))
    rec = empty_record(obs(SKELETON), jnp.zeros(n), 2, 4)
    one = jnp.asarray(1.0)
    for update, stage in ((7, SKELETON), (8, ATTRIBUTE), (8, CONTROL), (9, CONTROL)):
        rec = record_step(rec, obs(stage), za, one, one, one, jnp.asarray(0), jax.random.PRNGKey(update), 2,
                          jnp.asarray(update))
    assert int(rec.born) == 7 and int(rec.length) == 2 and int(rec.design_count) == 2


def test_leader_metrics_age_and_its_correlation_with_the_design_advantage():
    """The leader diagnostics over the valid episodes only: ages 0-4 (a stale slot of age 9 is masked out), design
    advantages growing with age (the signature of a stale, length-selected batch) give correlation 1."""
    from sppo_jax.batches import LeaderEpisodes, leader_metrics

    e, t_d = 6, 2
    age = jnp.asarray([0, 1, 2, 3, 4, 9])
    valid = jnp.arange(e) < 5
    d_mask = jnp.broadcast_to(valid[:, None], (e, t_d))
    d_adv = jnp.where(d_mask, (2.0 * age - 3.0)[:, None], 0.0)
    zeros = jnp.zeros((e,))
    ep = LeaderEpisodes(design_obs=None, design_action=None, behaviour_logp=jnp.full((e, t_d), -1.0), ret=zeros,
                        raw_ret=zeros, length=jnp.full((e,), 3), num_bodies=jnp.full((e,), 4), age=age, valid=valid,
                        samples=None, sample_idx=None)
    weight = jnp.asarray([1.0, 1.0, 0.5, 0.5, 0.0, 0.0])
    m = {k: float(v) for k, v in leader_metrics(ep, valid, d_adv, d_mask, jnp.full((e, t_d), -1.5), weight).items()}
    assert m["leader/episodes"] == 5 and m["leader/design_transitions"] == 10
    assert m["leader/age_mean"] == 2.0 and m["leader/age_max"] == 4.0
    np.testing.assert_allclose(m["leader/age_adv_corr"], 1.0, rtol=1e-6)
    np.testing.assert_allclose(m["leader/staleness_kl"], 0.5, rtol=1e-6)  # mean(behaviour - now)
    np.testing.assert_allclose(m["leader/is_weight_mean"], 3.0 / 5, rtol=1e-6)
    np.testing.assert_allclose(m["leader/is_ess_fraction"], 3.0 ** 2 / 2.5 / 5, rtol=1e-6)
    same_age = leader_metrics(ep.replace(age=jnp.zeros_like(age)), valid, d_adv, d_mask, d_adv, weight)
    assert np.isnan(float(same_age["leader/age_adv_corr"])), "undefined when every design has the same age"
