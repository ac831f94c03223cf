"""Advantages, normalisers, episode records and minibatch composition against small numpy references
(docs/algorithm.md: advantages and returns, observation normaliser, the update: order of minibatches)."""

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
    adv = np.asarray(
        gae(
            jnp.asarray(r),
            jnp.asarray(v),
            jnp.asarray(next_v),
            jnp.asarray(term),
            jnp.asarray(done),
            jnp.asarray(valid),
            GAMMA,
            LAM,
        )
    )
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
    return Observation(
        nodes=jnp.full((n, d), value),
        node_mask=jnp.array([True, True, False]),
        body_index=jnp.zeros((n,), jnp.int32),
        stage=jnp.asarray(stage, jnp.int32),
    )


def test_episode_record_design_return_and_reservoir():
    """One env's stream: 2 skeleton steps, 1 attribute step, 9 control steps. The record keeps the design
    transitions, the undiscounted (shifted) control return, and a reservoir of distinct control samples."""
    n_design, n_samples, n = 3, 4, 3
    rec = empty_record(_obs(SKELETON), jnp.zeros((n,)), n_design, n_samples)
    stages = [SKELETON, SKELETON, ATTRIBUTE] + [CONTROL] * 9
    rewards = [0.0, 0.0, 0.0] + list(np.arange(1.0, 10.0))
    step = jax.jit(record_step, static_argnums=8)
    for t, (st, rw) in enumerate(zip(stages, rewards)):
        act = Action(
            skeleton=jnp.full((n,), t % 3, jnp.int32),
            attributes=jnp.full((n, 5), float(t)),
            control=jnp.full((n,), float(t)),
        )
        rec = step(
            rec,
            _obs(st, value=float(t)),
            act,
            jnp.asarray(-float(t)),
            jnp.asarray(rw + 0.5 * (st == CONTROL)),
            jnp.asarray(rw),
            jnp.asarray(t, jnp.int32),
            jax.random.PRNGKey(t),
            n_design,
        )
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
        rec = record_step(
            rec,
            _obs(st),
            za,
            jnp.asarray(0.0),
            jnp.asarray(1.0),
            jnp.asarray(1.0),
            jnp.asarray(t, jnp.int32),
            jax.random.PRNGKey(t),
            n_design,
        )
    fin = finish_record(rec, jax.random.PRNGKey(3), n_design)
    src = np.asarray(fin.sample_src)
    assert set(src.tolist()) <= {1, 2} and len(src) == n_samples
    assert {1, 2} <= set(src.tolist()) or fin.length < 2
    assert bool(fin.valid)
    # an episode without its design steps (it started before the record) is not valid for the leader
    rec2 = empty_record(_obs(CONTROL), jnp.zeros((n,)), n_design, n_samples)
    rec2 = record_step(
        rec2,
        _obs(CONTROL),
        za,
        jnp.asarray(0.0),
        jnp.asarray(1.0),
        jnp.asarray(1.0),
        jnp.asarray(0, jnp.int32),
        jax.random.PRNGKey(0),
        n_design,
    )
    assert not bool(finish_record(rec2, jax.random.PRNGKey(0), n_design).valid)


def test_bodygen_minibatches_are_design_first():
    """Valid design transitions first, then valid control transitions, cut into minibatches; the remainder
    that does not fill a minibatch is dropped (docs/algorithm.md, the BodyGen baseline update)."""
    rng = np.random.default_rng(4)
    d_mask = rng.random(12) < 0.5
    c_mask = rng.random(40) < 0.7
    mb = 8
    dperm = _valid_first_perm(jax.random.PRNGKey(0), jnp.asarray(d_mask))
    cperm = _valid_first_perm(jax.random.PRNGKey(1), jnp.asarray(c_mask))
    order = [("d", int(i)) for i in np.asarray(dperm)[: d_mask.sum()]] + [
        ("c", int(i)) for i in np.asarray(cperm)[: c_mask.sum()]
    ]
    n_mb = len(order) // mb
    assert n_mb >= 2
    for j in range(n_mb):
        in_d, di, ci, dm, cm = (
            np.asarray(x) for x in design_first_minibatch(dperm, cperm, jnp.asarray(d_mask), jnp.asarray(c_mask), j, mb)
        )
        got = [("d", int(di[k])) if dm[k] else ("c", int(ci[k])) for k in range(mb)]
        assert np.all(dm | cm)
        assert got == order[j * mb : (j + 1) * mb]
    # permutations put valid entries first, in random order
    assert set(np.asarray(dperm)[: d_mask.sum()].tolist()) == set(np.flatnonzero(d_mask).tolist())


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
    np.testing.assert_allclose(
        float(clipped_surrogate(logp, old, adv, mask, None)), -np.mean([0.5, -1.1, 1.5]), rtol=1e-12
    )
    a, b = {"x": jnp.ones((2, 3)), "y": jnp.ones(2)}, {"x": jnp.zeros((2, 3)), "y": jnp.zeros(2)}
    picked = tree_where(jnp.asarray([True, False]), a, b)
    np.testing.assert_array_equal(np.asarray(picked["x"]), [[1, 1, 1], [0, 0, 0]])
    np.testing.assert_array_equal(np.asarray(picked["y"]), [1, 0])


def test_run_if_picks_a_grid_step_and_under_the_seed_axis_each_axis_largest():
    """`_run_if` with a 2 x 3 grid of steps (episode x token buckets) runs the step at ``branch``, or skips with
    unchanged params and zero metrics; under the named seed axis every seed runs the step at each axis's largest
    index over the running seeds (seed 0 at (0, 2), seed 1 at (1, 0): both at (1, 2)), and a seed that does not run
    keeps its params."""
    import dataclasses

    from sppo_jax.updates import Learner, _run_if

    def step(e, k):
        return lambda p, o: (p + 10 * e + k, o, {"ran": jnp.float32(1.0)})

    grid = [[step(e, k) for k in range(3)] for e in range(2)]
    learner = Learner(config=None, networks=None, policy_opt=None, critic_opt=None)
    p, o, met = _run_if(learner, jnp.bool_(True), grid, jnp.float32(0.0), (), (jnp.int32(1), jnp.int32(2)))
    assert float(p) == 12.0 and float(met["ran"]) == 1.0
    p, o, met = _run_if(learner, jnp.bool_(False), grid, jnp.float32(0.0), (), (jnp.int32(1), jnp.int32(2)))
    assert float(p) == 0.0 and float(met["ran"]) == 0.0

    seeds = dataclasses.replace(learner, seed_axis="seed")

    def one(run, e, k):
        return _run_if(seeds, run, grid, jnp.float32(0.0), (), (e, k))[0]

    out = jax.vmap(one, axis_name="seed")(jnp.array([True, True, False]), jnp.array([0, 1, 1]), jnp.array([2, 0, 2]))
    np.testing.assert_array_equal(out, [12.0, 12.0, 0.0])
    # a seed that does not run takes no part in the largest index
    out = jax.vmap(one, axis_name="seed")(jnp.array([True, False]), jnp.array([0, 1]), jnp.array([1, 2]))
    np.testing.assert_array_equal(out, [1.0, 0.0])


def test_optimiser_steps_on_the_flat_vector_equal_the_per_leaf_steps():
    """`_apply` (one update of the parameters as a flat vector) gives the per-leaf `optax.apply_updates` result bit
    for bit, and `_on_flat` runs a step on the scans' flat parameter vector as the step on the pytree."""
    import optax
    from jax.flatten_util import ravel_pytree

    from sppo_jax.updates import _apply, _on_flat

    rng = np.random.default_rng(0)
    params = {
        "a": jnp.asarray(rng.normal(size=(3, 4)), jnp.float32),
        "b": {"c": jnp.asarray(rng.normal(size=5), jnp.float32)},
    }
    grads = jax.tree.map(lambda x: jnp.asarray(rng.normal(size=x.shape), jnp.float32) * 30.0, params)
    opt = optax.flatten(optax.chain(optax.clip_by_global_norm(40.0), optax.adam(1e-2)))
    state = opt.init(params)
    for _ in range(3):
        updates, ref_state = opt.update(grads, state, params)
        ref = optax.apply_updates(params, updates)
        got, got_state = _apply(opt, grads, state, params)
        for x, y in zip(jax.tree.leaves((got, got_state)), jax.tree.leaves((ref, ref_state))):
            np.testing.assert_array_equal(x, y)
        params, state = got, got_state

    def step(p, o):
        return jax.tree.map(lambda x: 2.0 * x + 1.0, p), o + 1, {"m": p["b"]["c"][0]}

    flat, unravel = ravel_pytree(params)
    f2, o2, met = _on_flat(step, unravel)(flat, 0)
    p2, _, ref_met = step(params, 0)
    np.testing.assert_array_equal(f2, ravel_pytree(p2)[0])
    assert o2 == 1 and float(met["m"]) == float(ref_met["m"])
    assert len(_on_flat([[step, step]], unravel)[0]) == 2  # a grid of steps keeps its shape
