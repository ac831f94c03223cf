"""The reference sampler (episode_mode="reference"): its batch holds only complete episodes sampled by the current
policy from the initial body, at least ``min_batch_size`` transitions, and idle slots take part in nothing; the
episode table and the planner's follower samples against a per-env reference (docs/batch-layouts.md)."""

import jax
import jax.numpy as jnp
import numpy as np

from envs_mjx.types import CONTROL, SKELETON
from sppo_jax import episodes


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
            stage[t : t + t_d, e] = SKELETON
            valid[t : t + t_d + length, e] = True
            done[t + t_d + length - 1, e] = True
            episodes_ref.append((e, t, length))
            t += t_d + length
            if rng.random() < 0.15:
                break
        if rng.random() < 0.5 and t + t_d + 1 < t_len:  # an unfinished episode: no done, must be left out
            stage[t : t + t_d, e] = SKELETON
            valid[t : t + t_d + 1, e] = True
    return stage, done, valid, reward, episodes_ref


def test_complete_episodes_against_a_per_env_reference():
    rng = np.random.default_rng(0)
    b, t_len, t_d, n_samples = 5, 120, 3, 12
    stage, done, valid, reward, ref = _stream(rng, b, t_len, t_d, n_samples)
    node_mask = np.zeros((t_len, b, 4), bool)
    node_mask[..., 0] = True
    node_mask[..., 1] = rng.random((t_len, b)) < 0.5
    cap = 200
    ep = episodes.complete_episodes(
        jnp.asarray(stage),
        jnp.asarray(done),
        jnp.asarray(valid),
        jnp.asarray(reward),
        jnp.asarray(2 * reward),
        jnp.asarray(node_mask),
        jax.random.PRNGKey(1),
        num_design=t_d,
        capacity=cap,
        num_samples=n_samples,
        max_control_steps=30,
    )
    ep = jax.tree.map(np.asarray, ep)
    ref.sort()  # env after env, in time order: the table's slot order
    assert int(ep.valid.sum()) == len(ref) and ep.valid[: len(ref)].all() and not ep.valid[len(ref) :].any()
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


def test_episode_records_keep_the_update_that_sampled_their_design():
    """Lagged records: ``born`` is the update running the policy at the episode's first design step, and the
    leader's age of a finished episode is the update count minus it."""
    from envs_mjx.types import ATTRIBUTE, Action, Observation
    from sppo_jax.rollout import empty_record, record_step

    n = 3
    obs = lambda stage: Observation(
        nodes=jnp.zeros((n, 2)),
        node_mask=jnp.ones(n, bool),  # noqa: E731
        body_index=jnp.zeros(n, jnp.int32),
        stage=jnp.asarray(stage, jnp.int32),
    )
    za = Action(skeleton=jnp.zeros(n, jnp.int32), attributes=jnp.zeros((n, 5)), control=jnp.zeros(n))
    rec = empty_record(obs(SKELETON), jnp.zeros(n), 2, 4)
    one = jnp.asarray(1.0)
    for update, stage in ((7, SKELETON), (8, ATTRIBUTE), (8, CONTROL), (9, CONTROL)):
        rec = record_step(
            rec, obs(stage), za, one, one, one, jnp.asarray(0), jax.random.PRNGKey(update), 2, jnp.asarray(update)
        )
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
    ep = LeaderEpisodes(
        design_obs=None,
        design_action=None,
        behaviour_logp=jnp.full((e, t_d), -1.0),
        ret=zeros,
        raw_ret=zeros,
        length=jnp.full((e,), 3),
        num_bodies=jnp.full((e,), 4),
        age=age,
        valid=valid,
        samples=None,
        sample_idx=None,
    )
    weight = jnp.asarray([1.0, 1.0, 0.5, 0.5, 0.0, 0.0])
    m = {k: float(v) for k, v in leader_metrics(ep, valid, d_adv, d_mask, jnp.full((e, t_d), -1.5), weight).items()}
    assert m["leader/episodes"] == 5 and m["leader/design_transitions"] == 10
    assert m["leader/age_mean"] == 2.0 and m["leader/age_max"] == 4.0
    np.testing.assert_allclose(m["leader/age_adv_corr"], 1.0, rtol=1e-6)
    np.testing.assert_allclose(m["leader/staleness_kl"], 0.5, rtol=1e-6)  # mean(behaviour - now)
    np.testing.assert_allclose(m["leader/is_weight_mean"], 3.0 / 5, rtol=1e-6)
    np.testing.assert_allclose(m["leader/is_ess_fraction"], 3.0**2 / 2.5 / 5, rtol=1e-6)
    same_age = leader_metrics(ep.replace(age=jnp.zeros_like(age)), valid, d_adv, d_mask, d_adv, weight)
    assert np.isnan(float(same_age["leader/age_adv_corr"])), "undefined when every design has the same age"
