"""Advantages, normalisers, episode records and minibatch composition against small numpy references
(spec/algorithm.md §5-6, §7.1)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation
from sppo_jax.advantages import RunningNorm, gae, standardize
from sppo_jax.rollout import empty_record, finish_record, record_step
from sppo_jax.updates import _valid_first_perm, design_first_minibatch

GAMMA, LAM = 0.995, 0.95


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def _episodes_gae(rewards, values, kinds, boot):
    """Reference: GAE within each episode, written per episode. ``kinds`` per step: 'd' design, 'c' control,
    'T' control step that terminates, 'X' control step that truncates (bootstrap value ``boot[t]``), and the
    last step of the batch bootstraps from ``boot[-1]`` unless it ends an episode."""
    t_len = len(rewards)
    adv = np.zeros(t_len)
    # split into runs of control steps that belong to one episode
    runs, cur = [], []
    for t, k in enumerate(kinds):
        if k == "d":
            if cur:
                runs.append(cur)
                cur = []
            continue
        cur.append(t)
        if k in "TX":
            runs.append(cur)
            cur = []
    if cur:
        runs.append(cur)
    for run in runs:
        last = run[-1]
        if kinds[last] == "T":
            v_end = 0.0
        elif kinds[last] == "X":
            v_end = boot[last]
        else:
            v_end = boot[-1]
        for i, t in enumerate(run):
            a = 0.0
            for j, u in enumerate(run[i:]):
                v_next = values[run[i + j + 1]] if i + j + 1 < len(run) else v_end
                delta = rewards[u] + GAMMA * v_next - values[u]
                a += (GAMMA * LAM) ** j * delta
            adv[t] = a
    return adv


def test_gae_matches_per_episode_reference():
    rng = np.random.default_rng(0)
    # env 0: end of an episode carried over from the previous batch, terminates, a new episode (design steps)
    # whose control steps run past the batch end; env 1: truncation mid-batch, then design steps and control.
    kinds = ["ccccTdddcccc", "ccXddcccccccc"[:12]]
    t_len, b = 12, 2
    r = rng.normal(size=(t_len, b))
    v = rng.normal(size=(t_len, b))
    boot = rng.normal(size=(t_len, b))  # V(final obs) at truncations; row -1 = V(obs after the batch)
    term = np.array([[k == "T" for k in ks] for ks in kinds]).T
    trunc = np.array([[k == "X" for k in ks] for ks in kinds]).T
    valid = np.array([[k != "d" for k in ks] for ks in kinds]).T
    done = term | trunc
    # next value as the trainer builds it: V(s_{t+1}), V(final obs) at truncations, 0 after termination
    next_v = np.concatenate([v[1:], boot[-1:]], axis=0)
    next_v = np.where(trunc, boot, np.where(done, 0.0, next_v))
    r = np.where(valid, r, 0.0)
    adv = np.asarray(gae(jnp.asarray(r), jnp.asarray(v), jnp.asarray(next_v), jnp.asarray(term), jnp.asarray(done),
                         jnp.asarray(valid), GAMMA, LAM))
    for e in range(b):
        want = _episodes_gae(r[:, e], v[:, e], kinds[e], boot[:, e])
        np.testing.assert_allclose(adv[:, e], want, rtol=1e-10, atol=1e-12)
    assert np.all(adv[~valid] == 0)


def test_running_norm_merges_like_one_batch():
    rng = np.random.default_rng(1)
    chunks = [rng.normal(3.0, 2.0, size=(n, 4)) for n in (7, 1, 30)]
    masks = [rng.random(len(c)) < 0.7 for c in chunks]
    masks[1][:] = True
    norm = RunningNorm.create(4, jnp.float64)
    for c, m in zip(chunks, masks):
        norm = norm.update(jnp.asarray(c), jnp.asarray(m))
    norm = norm.update(jnp.zeros((3, 4)), jnp.zeros(3, bool))  # an empty update changes nothing
    allx = np.concatenate([c[m] for c, m in zip(chunks, masks)])
    np.testing.assert_allclose(norm.mean, allx.mean(0), rtol=1e-12)
    np.testing.assert_allclose(norm.var, allx.var(0), rtol=1e-12)  # population variance, as the reference
    assert float(norm.count) == len(allx)
    y = np.asarray(norm.normalize(jnp.asarray(allx), clip=1.0))
    np.testing.assert_allclose(y, np.clip((allx - allx.mean(0)) / (allx.std(0) + 1e-8), -1, 1), rtol=1e-10)
    fresh = RunningNorm.create(4, jnp.float64)
    np.testing.assert_array_equal(fresh.normalize(jnp.asarray(allx)), allx)  # identity before any data


def test_standardize_uses_unbiased_std_over_the_mask():
    rng = np.random.default_rng(2)
    x = rng.normal(5, 3, size=(6, 5))
    m = rng.random((6, 5)) < 0.6
    y = np.asarray(standardize(jnp.asarray(x), jnp.asarray(m)))
    want = (x[m] - x[m].mean()) / x[m].std(ddof=1)
    np.testing.assert_allclose(y[m], want, rtol=1e-12)
    assert np.all(y[~m] == 0)


def _obs(stage, n=3, d=4, value=0.0):
    return Observation(nodes=jnp.full((n, d), value), node_mask=jnp.array([True, True, False]),
                       body_index=jnp.zeros((n,), jnp.int32), stage=jnp.asarray(stage, jnp.int32))


def test_episode_record_design_return_and_reservoir():
    """One env's stream: 2 skeleton steps, 1 attribute step, 9 control steps. The record keeps the design
    transitions, the undiscounted (shifted) control return, and a reservoir of distinct control samples."""
    n_design, n_samples, n = 3, 4, 3
    rec = empty_record(_obs(SKELETON), jnp.zeros((n,)), n_design, n_samples)
    stages = [SKELETON, SKELETON, ATTRIBUTE] + [CONTROL] * 9
    rewards = [0.0, 0.0, 0.0] + list(np.arange(1.0, 10.0))
    step = jax.jit(record_step, static_argnums=8)
    for t, (st, rw) in enumerate(zip(stages, rewards)):
        act = Action(skeleton=jnp.full((n,), t % 3, jnp.int32), attributes=jnp.full((n, 5), float(t)),
                     control=jnp.full((n,), float(t)))
        rec = step(rec, _obs(st, value=float(t)), act, jnp.asarray(-float(t)), jnp.asarray(rw + 0.5 * (st == CONTROL)),
                   jnp.asarray(rw), jnp.asarray(t, jnp.int32), jax.random.PRNGKey(t), n_design)
    assert int(rec.design_count) == 3 and int(rec.length) == 9
    assert float(rec.ret) == sum(rewards) + 0.5 * 9  # design return: sum of shifted control rewards
    assert float(rec.raw_ret) == sum(rewards)
    np.testing.assert_array_equal(np.asarray(rec.design_obs.stage), [SKELETON, SKELETON, ATTRIBUTE])
    np.testing.assert_array_equal(np.asarray(rec.design_logp), [0.0, -1.0, -2.0])
    assert int(rec.num_bodies) == 2
    src = np.asarray(rec.sample_src)
    assert len(set(src.tolist())) == n_samples and np.all((src >= 3) & (src <= 11)), src
    # each slot holds the transition it points to
    np.testing.assert_array_equal(np.asarray(rec.sample_logp), -src.astype(float))
    np.testing.assert_array_equal(np.asarray(rec.sample_control)[:, 0], src.astype(float))
    fin = finish_record(rec, jax.random.PRNGKey(9), n_design)
    assert bool(fin.valid)
    assert sorted(np.asarray(fin.sample_src).tolist()) == sorted(src.tolist())  # shuffled, still distinct


def test_short_episode_reservoir_draws_with_replacement():
    n_design, n_samples, n = 1, 6, 3
    rec = empty_record(_obs(ATTRIBUTE), jnp.zeros((n,)), n_design, n_samples)
    za = Action(skeleton=jnp.zeros((n,), jnp.int32), attributes=jnp.zeros((n, 5)), control=jnp.zeros((n,)))
    for t, st in enumerate([ATTRIBUTE, CONTROL, CONTROL]):
        rec = record_step(rec, _obs(st), za, jnp.asarray(0.0), jnp.asarray(1.0), jnp.asarray(1.0),
                          jnp.asarray(t, jnp.int32), jax.random.PRNGKey(t), n_design)
    fin = finish_record(rec, jax.random.PRNGKey(3), n_design)
    src = np.asarray(fin.sample_src)
    assert set(src.tolist()) <= {1, 2} and len(src) == n_samples
    assert {1, 2} <= set(src.tolist()) or fin.length < 2
    assert bool(fin.valid)
    # an episode without its design steps (it started before the record) is not valid for the leader
    rec2 = empty_record(_obs(CONTROL), jnp.zeros((n,)), n_design, n_samples)
    rec2 = record_step(rec2, _obs(CONTROL), za, jnp.asarray(0.0), jnp.asarray(1.0), jnp.asarray(1.0),
                       jnp.asarray(0, jnp.int32), jax.random.PRNGKey(0), n_design)
    assert not bool(finish_record(rec2, jax.random.PRNGKey(0), n_design).valid)


def test_bodygen_minibatches_are_design_first():
    """Valid design transitions first, then valid control transitions, cut into minibatches; the remainder
    that does not fill a minibatch is dropped (spec §6.2)."""
    rng = np.random.default_rng(4)
    d_mask = rng.random(12) < 0.5
    c_mask = rng.random(40) < 0.7
    mb = 8
    dperm = _valid_first_perm(jax.random.PRNGKey(0), jnp.asarray(d_mask))
    cperm = _valid_first_perm(jax.random.PRNGKey(1), jnp.asarray(c_mask))
    order = [("d", int(i)) for i in np.asarray(dperm)[: d_mask.sum()]] + \
            [("c", int(i)) for i in np.asarray(cperm)[: c_mask.sum()]]
    n_mb = len(order) // mb
    assert n_mb >= 2
    for j in range(n_mb):
        in_d, di, ci, dm, cm = (np.asarray(x) for x in design_first_minibatch(
            dperm, cperm, jnp.asarray(d_mask), jnp.asarray(c_mask), j, mb))
        got = [("d", int(di[k])) if dm[k] else ("c", int(ci[k])) for k in range(mb)]
        assert np.all(dm | cm)
        assert got == order[j * mb:(j + 1) * mb]
    # permutations put valid entries first, in random order
    assert set(np.asarray(dperm)[: d_mask.sum()].tolist()) == set(np.flatnonzero(d_mask).tolist())


def _tiny_learner(method, seed):
    """(trainer, state, rng, obs(shape, stage) -> random Observations) of a tiny crawler learner. The update tests
    below share this config and their batch shapes, so their compiled updates are shared through the cache."""
    from sppo_jax.config import TrainConfig
    from sppo_jax.train import make_train

    cfg = TrainConfig(task="crawler", method=method, episode_mode="lagged", num_envs=2, unroll_length=8,
                      num_epochs=2, minibatch_size=16, leader_episodes_per_minibatch=4, follower_samples=2,
                      env={"max_control_steps": 20})
    tr = make_train(cfg)
    st = tr.init(jax.random.PRNGKey(0))
    one = jax.tree.map(lambda x: x[0], st.carry.env_state.obs)
    rng = np.random.default_rng(seed)

    def obs(shape, stage):
        n = one.nodes.shape[0]
        return Observation(nodes=jnp.asarray(rng.normal(size=shape + one.nodes.shape)),
                           node_mask=jnp.broadcast_to(one.node_mask, shape + (n,)),
                           body_index=jnp.broadcast_to(one.body_index, shape + (n,)),
                           stage=jnp.full(shape, stage, jnp.int32))

    return tr, st, rng, obs


def _sample_store(obs, control, old_logp, adv):
    """LeaderBatch fields for [E, S] follower samples: a flat store of them and the indices into it."""
    from sppo_jax.batches import FollowerBatch

    e, s = old_logp.shape
    flat = lambda x: x.reshape((-1,) + x.shape[2:])  # noqa: E731
    store = FollowerBatch(obs=jax.tree.map(flat, obs), control=flat(control), old_logp=flat(old_logp), adv=flat(adv),
                          target=jnp.zeros(e * s), mask=jnp.ones(e * s, bool))
    return {"samples": store, "sample_idx": jnp.arange(e * s, dtype=jnp.int32).reshape(e, s)}


@pytest.mark.parametrize("method", ["sppo", "bodygen"])
def test_vmapped_seeds_with_uniform_conds_match_each_seed_alone(method):
    """Two seeds vmapped under the named seed axis (batch-uniform cond predicates, `Learner.seed_axis`) vs each
    seed's update run alone. Seed 1 has no finished episodes: its leader minibatch is empty (SPPO) or its
    minibatches hold no design states (BodyGen), so running the branch for seed 0 must leave seed 1 as if it had
    been skipped."""
    import dataclasses
    import functools

    from sppo_jax.batches import FollowerBatch, LeaderBatch, control_logp, design_logp
    from sppo_jax.updates import bodygen_update, sppo_update

    tr, st, rng, obs = _tiny_learner(method, seed=0)
    cfg, learner, num_skel, t_d = tr.config, tr.learner, tr.env.config.num_skeleton_steps, tr.num_design
    n = st.carry.env_state.obs.nodes.shape[1]
    m_slots, e, s = 32, 4, cfg.follower_samples * cfg.num_epochs

    def batches(has_episodes):
        f_obs, ctrl = obs((m_slots,), CONTROL), jnp.asarray(0.3 * rng.normal(size=(m_slots, n)))
        fb = FollowerBatch(obs=f_obs, control=ctrl, old_logp=control_logp(learner.networks, st.follower, f_obs, ctrl) - 0.01,
                           adv=jnp.asarray(rng.normal(size=m_slots)), target=jnp.asarray(rng.normal(size=m_slots)),
                           mask=jnp.ones(m_slots, bool))
        d_obs = obs((e, t_d), SKELETON)
        d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
        act = Action(skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
                     attributes=jnp.asarray(0.1 * rng.normal(size=(e, t_d, n, 5))), control=jnp.zeros((e, t_d, n)))
        s_obs, s_ctrl = obs((e, s), CONTROL), jnp.asarray(0.3 * rng.normal(size=(e, s, n)))
        s_lp = control_logp(learner.networks, st.follower, jax.tree.map(lambda x: x.reshape((-1,) + x.shape[2:]), s_obs),
                             s_ctrl.reshape(-1, n)).reshape(e, s)
        lb = LeaderBatch(design_obs=d_obs, design_action=act,
                         design_old_logp=design_logp(learner.networks, st.leader, d_obs, act, num_skel) + 0.01,
                         design_adv=jnp.asarray(rng.normal(size=(e, t_d))),
                         design_target=jnp.asarray(rng.normal(size=(e, t_d))),
                         **_sample_store(s_obs, s_ctrl, s_lp, jnp.asarray(rng.normal(size=(e, s)))),
                         mask=jnp.full((e,), has_episodes))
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
        got = jax.tree.map(lambda x: x[i], out)
        for a, b in zip(jax.tree.leaves(got), jax.tree.leaves(ref)):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-9, atol=1e-12)
    if method == "sppo":  # the empty leader minibatch moved nothing of seed 1's leader
        for a, b in zip(jax.tree.leaves(singles[1][0][0]), jax.tree.leaves(st.leader)):
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    changed = [not np.array_equal(a, b) for a, b in zip(jax.tree.leaves(singles[0][0][0]), jax.tree.leaves(st.leader))]
    assert any(changed), "seed 0's leader learns"


def test_bodygen_steps_only_the_stage_networks_present_in_a_minibatch():
    """BodyGen's single Adam skips a stage sub-network in minibatches without states of its stage (the reference's
    per-stage forward leaves it without a gradient). Two valid episodes (12 design states) all land in the first
    of the two active minibatches of 16, so per epoch the skeleton/attribute policies and critics take 1 Adam step
    and the control ones 2; a second update without design states leaves the design networks exactly as they
    were. Without the gating, zero-gradient Adam steps would still move them by their momentum. (Same config and
    shapes as the vmapped-seeds test above, so the compiled update is shared through the compile cache.)"""
    import functools

    from sppo_jax.batches import FollowerBatch, LeaderBatch
    from sppo_jax.updates import bodygen_update

    tr, st, rng, obs = _tiny_learner("bodygen", seed=1)
    cfg, num_skel, t_d = tr.config, tr.env.config.num_skeleton_steps, tr.num_design
    n = st.carry.env_state.obs.nodes.shape[1]
    m_slots, e, s = 32, 4, cfg.follower_samples * cfg.num_epochs

    def normal(*shape):
        return jnp.asarray(rng.normal(size=shape))

    d_obs = obs((e, t_d), SKELETON)
    d_obs = d_obs.replace(stage=d_obs.stage.at[:, num_skel:].set(ATTRIBUTE))
    act = Action(skeleton=jnp.asarray(rng.integers(0, 3, (e, t_d, n)), jnp.int32),
                 attributes=0.1 * normal(e, t_d, n, 5), control=jnp.zeros((e, t_d, n)))
    fb = FollowerBatch(obs=obs((m_slots,), CONTROL), control=0.3 * normal(m_slots, n), old_logp=normal(m_slots),
                       adv=normal(m_slots), target=normal(m_slots), mask=jnp.ones(m_slots, bool))
    lb = LeaderBatch(design_obs=d_obs, design_action=act, design_old_logp=normal(e, t_d), design_adv=normal(e, t_d),
                     design_target=normal(e, t_d),
                     **_sample_store(obs((e, s), CONTROL), normal(e, s, n), normal(e, s), normal(e, s)),
                     mask=jnp.asarray([True, True, False, False]))
    update = jax.jit(functools.partial(bodygen_update, tr.learner, num_skel=num_skel))
    (leader, follower, critic), opt, met = update((st.leader, st.follower, st.critic), st.opt, fb, lb,
                                                  jax.random.PRNGKey(2))
    assert float(met["minibatches"]) == 2
    count = lambda state: int(state[0].count)  # noqa: E731  (scale_by_adam state of the optax.adam chain)
    for group in ("policy", "critic"):
        assert count(opt[group]["skeleton"]) == 2 and count(opt[group]["attribute"]) == 2, group
        assert count(opt[group]["control"]) == 4, group
    (leader2, _, critic2), opt2, _ = update((leader, follower, critic), opt, fb.replace(adv=-fb.adv),
                                            lb.replace(mask=jnp.zeros(e, bool)), jax.random.PRNGKey(3))
    for a, b in zip(jax.tree.leaves((leader2, critic2["skeleton"], critic2["attribute"])),
                    jax.tree.leaves((leader, critic["skeleton"], critic["attribute"]))):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert count(opt2["policy"]["control"]) == 8 and count(opt2["policy"]["skeleton"]) == 2


def test_masked_mean_ignores_padding_even_when_it_holds_inf_or_nan():
    """One masked mean for every loss: the mean over the valid entries (bool or numeric mask), 0 when none is
    valid, finite whatever the padding holds, NaN when a valid entry is NaN."""
    from sppo_jax.losses import masked_mean

    x = jnp.asarray([[1.0, 3.0, jnp.nan], [jnp.inf, 2.0, 4.0]])
    mask = jnp.asarray([[True, True, False], [False, True, True]])
    assert float(masked_mean(x, mask)) == 2.5
    np.testing.assert_array_equal(np.asarray(masked_mean(x, mask, axis=1)), [2.0, 3.0])
    np.testing.assert_array_equal(np.asarray(masked_mean(x, mask.astype(x.dtype), axis=1)), [2.0, 3.0])
    assert float(masked_mean(x, jnp.zeros_like(mask))) == 0.0
    assert np.isnan(float(masked_mean(x, jnp.ones_like(mask))))
    g = jax.grad(lambda v: masked_mean(v * v, mask))(jnp.where(mask, x, 7.0))
    assert np.all(np.isfinite(np.asarray(g))) and float(jnp.sum(jnp.where(mask, 0.0, g))) == 0.0


def test_clipped_surrogate_is_the_ppo_objective_over_valid_entries():
    from sppo_jax.losses import clipped_surrogate, tree_where

    old = jnp.zeros(4)
    logp = jnp.log(jnp.asarray([0.5, 1.1, 1.5, 9.0]))
    adv = jnp.asarray([1.0, -1.0, 1.0, 5.0])
    mask = jnp.asarray([True, True, True, False])
    want = -np.mean([min(0.5, 0.8), min(-1.1, -1.1), min(1.5, 1.2)])
    np.testing.assert_allclose(float(clipped_surrogate(logp, old, adv, mask, 0.2)), want, rtol=1e-12)
    np.testing.assert_allclose(float(clipped_surrogate(logp, old, adv, mask, None)), -np.mean([0.5, -1.1, 1.5]),
                               rtol=1e-12)
    a, b = {"x": jnp.ones((2, 3)), "y": jnp.ones(2)}, {"x": jnp.zeros((2, 3)), "y": jnp.zeros(2)}
    picked = tree_where(jnp.asarray([True, False]), a, b)
    np.testing.assert_array_equal(np.asarray(picked["x"]), [[1, 1, 1], [0, 0, 0]])
    np.testing.assert_array_equal(np.asarray(picked["y"]), [1, 0])
