"""Rollout: policy + env stepped in every env, and the two ways an update's episodes reach the leader
(docs/batch-layouts.md).

- The reference sampler (``share`` set): every env starts from the initial body and runs whole episodes with the
  current policy, back to back, until it holds ``share`` transitions, finishes the episode it is in, then idles
  (its steps are masked out, ``valid`` False). The leader's episodes are then read off the batch itself
  (`sppo_jax.episodes`).
- Lagged records (``records`` True, ``share`` None): envs run continuously with auto-reset, and every env carries
  the record of its current episode: its design transitions (observation, action, behaviour log-prob), the update
  that sampled its design, the running sum of its (shifted) control rewards -- the design return of the paper's
  BodyGen-style credit assignment -- and a reservoir of ``follower_samples x num_epochs`` of its control
  transitions (the reference's episode planner: distinct samples when the episode has enough, with replacement
  otherwise). On ``done`` the record moves to the env's "finished" slot, from which the next update takes its
  leader batch.

Both loops step with ``fold_in(key, t)``, so a `lax.while_loop` that stops once every env idles (``loop="while"``)
and a `lax.scan` over the whole static buffer (``loop="scan"``) give the same transitions.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from envs_mjx.types import CONTROL, Action, Observation
from sppo_jax import networks as nets
from sppo_jax.losses import tree_where


@struct.dataclass
class Transition:
    """One env step (time-major [T, B] when stacked). ``obs`` is the raw observation the action was taken in."""

    obs: Observation
    action: Action  # all three parts; only the stage's part is non-zero
    logp: jax.Array  # behaviour log-prob of the stage's action
    reward: jax.Array  # env reward + reward_shift in control steps (0 in design steps)
    raw_reward: jax.Array  # env reward
    done: jax.Array
    terminated: jax.Array
    truncated: jax.Array
    valid: jax.Array  # counts for this batch (False for an env that idles, reference sampler)
    terms: dict | None = None  # the env's reward terms of the step, by name (where `unroll` is asked for them)
    # the leader-only terms of the step, summed (`CoDesignEnv.leader_term_names`; None where the task has none):
    # part of the episode's design return, not of ``reward``
    leader_reward: jax.Array | None = None


@struct.dataclass
class EpisodeRecord:
    """One episode as the lagged leader update needs it (per env; [B] when stacked)."""

    design_obs: Observation  # [T_d, N, ...] raw observations of the design steps
    design_action: Action  # [T_d, ...] (skeleton ops and attribute deltas)
    design_logp: jax.Array  # [T_d] behaviour log-probs
    design_count: jax.Array  # design steps recorded
    born: jax.Array  # int32: the update whose policy sampled the design
    ret: jax.Array  # undiscounted sum of (shifted) control rewards so far
    raw_ret: jax.Array  # the same without the reward shift (logged execution return)
    length: jax.Array  # control steps so far
    sample_obs: Observation  # [S, N, ...] reservoir of control observations
    sample_control: jax.Array  # [S, N]
    sample_logp: jax.Array  # [S]
    sample_adv: jax.Array  # [S] standardised control advantage (filled after the GAE of its batch)
    sample_src: jax.Array  # [S] int32: flat index t * B + b into the current batch, -1 once filled
    num_bodies: jax.Array  # bodies of the designed robot
    valid: jax.Array  # a finished, usable episode (finished slot only)


def empty_record(
    obs: Observation, control_dim_like: jax.Array, num_design: int, num_samples: int, attr_dim: int = 5
) -> EpisodeRecord:
    """A zero record shaped after one (unbatched) observation."""

    def tile(x, k):
        return jnp.zeros((k,) + x.shape, x.dtype)

    n = obs.nodes.shape[0]
    f = control_dim_like.dtype
    zero = jnp.zeros((), f)
    return EpisodeRecord(
        design_obs=jax.tree.map(lambda x: tile(x, num_design), obs),
        design_action=Action(
            skeleton=jnp.zeros((num_design, n), jnp.int32),
            attributes=jnp.zeros((num_design, n, attr_dim), f),
            control=jnp.zeros((num_design, n), f),
        ),
        design_logp=jnp.zeros((num_design,), f),
        design_count=jnp.zeros((), jnp.int32),
        born=jnp.zeros((), jnp.int32),
        ret=zero,
        raw_ret=zero,
        length=jnp.zeros((), jnp.int32),
        sample_obs=jax.tree.map(lambda x: tile(x, num_samples), obs),
        sample_control=jnp.zeros((num_samples, n), f),
        sample_logp=jnp.zeros((num_samples,), f),
        sample_adv=jnp.zeros((num_samples,), f),
        sample_src=-jnp.ones((num_samples,), jnp.int32),
        num_bodies=jnp.zeros((), jnp.int32),
        valid=jnp.zeros((), bool),
    )


def record_step(
    rec: EpisodeRecord,
    obs: Observation,
    action: Action,
    logp,
    reward,
    raw_reward,
    src,
    key,
    num_design: int,
    update=0,
    leader_reward=None,
) -> EpisodeRecord:
    """Add one transition of this env to its current record (design step or control step); ``update`` is the
    index of the update running the policy (kept as the record's ``born`` at its first design step);
    ``leader_reward`` (None: none) joins the design return at any step (`Transition.leader_reward`)."""
    is_design = obs.stage != CONTROL
    # design transition t = design_count
    i = jnp.minimum(rec.design_count, num_design - 1)
    upd = lambda buf, x: jnp.where(is_design, buf.at[i].set(x), buf)  # noqa: E731
    design_obs = jax.tree.map(upd, rec.design_obs, obs)
    design_action = Action(
        skeleton=upd(rec.design_action.skeleton, action.skeleton),
        attributes=upd(rec.design_action.attributes, action.attributes),
        control=rec.design_action.control,
    )
    design_logp = upd(rec.design_logp, logp)
    # control transition: reservoir sampling (Algorithm R) over the episode's control steps
    s = rec.sample_logp.shape[0]
    c = rec.length
    j = jax.random.randint(key, (), 0, jnp.maximum(c + 1, 1))
    slot = jnp.where(c < s, c, j)
    take = ~is_design & (slot < s)
    put = lambda buf, x: jnp.where(take, buf.at[slot].set(x), buf)  # noqa: E731
    ret = rec.ret + jnp.where(is_design, 0.0, reward)
    if leader_reward is not None:
        ret = ret + leader_reward
    return rec.replace(
        design_obs=design_obs,
        design_action=design_action,
        design_logp=design_logp,
        design_count=rec.design_count + is_design.astype(jnp.int32),
        born=jnp.where(is_design & (rec.design_count == 0), jnp.asarray(update, jnp.int32), rec.born),
        ret=ret,
        raw_ret=rec.raw_ret + jnp.where(is_design, 0.0, raw_reward),
        length=rec.length + (~is_design).astype(jnp.int32),
        sample_obs=jax.tree.map(put, rec.sample_obs, obs),
        sample_control=put(rec.sample_control, action.control),
        sample_logp=put(rec.sample_logp, logp),
        sample_src=put(rec.sample_src, src),
        num_bodies=jnp.where(is_design, jnp.sum(obs.node_mask).astype(jnp.int32), rec.num_bodies),
    )


def finish_record(rec: EpisodeRecord, key, num_design: int) -> EpisodeRecord:
    """Close an episode: fill a short reservoir by drawing with replacement, shuffle the slots (so every
    block of m slots is a uniform sample), and mark it valid if all design steps and >= 1 control step exist."""
    s = rec.sample_logp.shape[0]
    k1, k2 = jax.random.split(key)
    filled = jnp.minimum(rec.length, s)
    draw = jax.random.randint(k1, (s,), 0, jnp.maximum(filled, 1))
    src_slot = jnp.where(jnp.arange(s) < filled, jnp.arange(s), draw)
    perm = jax.random.permutation(k2, s)
    idx = src_slot[perm]
    take = lambda x: x[idx]  # noqa: E731
    return rec.replace(
        sample_obs=jax.tree.map(take, rec.sample_obs),
        sample_control=take(rec.sample_control),
        sample_logp=take(rec.sample_logp),
        sample_adv=take(rec.sample_adv),
        sample_src=take(rec.sample_src),
        valid=(rec.design_count >= num_design) & (rec.length >= 1),
    )


@struct.dataclass
class RolloutCarry:
    env_state: object  # envs_mjx State [B]
    record: EpisodeRecord | None  # current episodes [B] (lagged records; None for the reference sampler)
    finished: EpisodeRecord | None  # last finished episode per env [B]
    alive: jax.Array  # [B] the env still collects transitions for this update
    count: jax.Array  # [B] int32 transitions the env collected in this update
    trunc_obs: Observation  # [B, K] final observations of truncated episodes in this unroll
    trunc_count: jax.Array  # [B]
    dropped: jax.Array  # finished episodes overwritten before an update could use them


def unroll(
    env,
    networks,
    leader_params,
    follower_params,
    obs_norm,
    carry: RolloutCarry,
    key,
    num_steps: int,
    reward_shift: float,
    obs_clip: float,
    share: int | None = None,
    update=0,
    deterministic=False,
    loop: str = "scan",
    terms: tuple = (),
    stages: tuple = nets.STAGES,
):
    """Run up to ``num_steps`` steps of the policy in every env (observations normalised with the frozen
    ``obs_norm``). ``share``: the reference sampler's per-env transition budget (None: envs never idle).
    ``update`` labels the designs sampled now (lagged records). ``loop="while"`` stops as soon as every env
    idles; the steps it skips stay ``valid`` False. ``terms``: the reward terms (`CoDesignEnv.reward_term_names`)
    each Transition carries, none by default. Returns (carry, Transition [num_steps, B]).

    ``stages``: the policy stages run (`networks.sample_actions`); ``(CONTROL,)`` where every env is in its
    control stage (leader_params may then be None)."""
    num_design = None if carry.record is None else carry.record.design_logp.shape[-1]
    b = carry.alive.shape[0]
    k_trunc = carry.trunc_obs.stage.shape[1]  # truncated episodes an env can finish in one unroll

    def policy(obs, k):
        nobs = obs.replace(nodes=obs_norm.normalize(obs.nodes, clip=obs_clip))
        return nets.sample_actions(
            networks, leader_params, follower_params, nobs, k, deterministic=deterministic, stages=stages
        )

    leader_terms = getattr(env, "leader_term_names", ())

    def body(c: RolloutCarry, t):
        k_act, k_rec, k_fin = jax.random.split(jax.random.fold_in(key, t), 3)
        obs = c.env_state.obs
        action, logp = policy(obs, k_act)
        state = jax.vmap(env.step)(c.env_state, action)
        leader = sum(state.metrics[k] for k in leader_terms) if leader_terms else None
        shifted = state.reward + jnp.where(obs.stage == CONTROL, reward_shift, 0.0)
        valid = c.alive
        done = state.done
        count = c.count + valid.astype(jnp.int32)
        new = c.replace(env_state=state, count=count)
        if c.record is not None:
            new = _advance_records(
                new,
                c,
                obs,
                action,
                logp,
                shifted,
                state.reward,
                done & valid,
                t * b,
                k_rec,
                k_fin,
                num_design,
                update,
                leader,
            )
        # final observations of truncated episodes, for bootstrapping
        slot = jnp.minimum(c.trunc_count, k_trunc - 1)
        put = state.truncated & valid

        written = jax.tree.map(lambda buf, x: buf.at[jnp.arange(b), slot].set(x), c.trunc_obs, state.final_obs)
        new = new.replace(
            trunc_obs=tree_where(put, written, c.trunc_obs), trunc_count=c.trunc_count + put.astype(jnp.int32)
        )
        if share is not None:  # the reference sampler: idle once the share is full and the episode is over
            new = new.replace(alive=c.alive & ~(done & (count >= share)))
        tr = Transition(
            obs=obs,
            action=action,
            logp=logp,
            reward=shifted,
            raw_reward=state.reward,
            done=done,
            terminated=state.terminated,
            truncated=state.truncated,
            valid=valid,
            terms={k: state.metrics[k] for k in terms} if terms else None,
            leader_reward=leader,
        )
        return new, tr

    if loop == "scan":
        return jax.lax.scan(body, carry, jnp.arange(num_steps))
    if loop != "while":
        raise ValueError(f"unknown loop {loop!r}; valid: scan, while")
    # The buffer starts as copies of a real (but invalid) transition, so that skipped slots hold finite values.
    shape = jax.eval_shape(body, carry, 0)[1]
    first = jax.tree.map(lambda s, x: jnp.zeros(s.shape, s.dtype), shape, shape)
    first = first.replace(obs=carry.env_state.obs)
    buf = jax.tree.map(lambda x: jnp.broadcast_to(x, (num_steps,) + x.shape), first)

    def cond(x):
        t, c, _ = x
        return (t < num_steps) & jnp.any(c.alive)

    def step(x):
        t, c, buf = x
        c, tr = body(c, t)
        return t + 1, c, jax.tree.map(lambda bf, v: bf.at[t].set(v), buf, tr)

    _, carry, buf = jax.lax.while_loop(cond, step, (jnp.zeros((), jnp.int32), carry, buf))
    return carry, buf


def _advance_records(
    new: RolloutCarry,
    c: RolloutCarry,
    obs,
    action,
    logp,
    shifted,
    raw,
    finished_now,
    src0,
    k_rec,
    k_fin,
    num_design,
    update,
    leader=None,
) -> RolloutCarry:
    """Lagged records: add this step to every env's current record; move finished ones to the finished slot."""
    b = c.alive.shape[0]
    src = (src0 + jnp.arange(b)).astype(jnp.int32)
    rec = jax.vmap(record_step, in_axes=(0, 0, 0, 0, 0, 0, 0, 0, None, None, 0 if leader is not None else None))(
        c.record, obs, action, logp, shifted, raw, src, jax.random.split(k_rec, b), num_design, update, leader
    )
    fin = jax.vmap(finish_record, in_axes=(0, 0, None))(rec, jax.random.split(k_fin, b), num_design)
    dropped = c.dropped + jnp.sum(finished_now & c.finished.valid)
    finished = tree_where(finished_now, fin, c.finished)
    fresh = jax.tree.map(lambda x: jnp.zeros_like(x), rec)
    fresh = fresh.replace(sample_src=-jnp.ones_like(rec.sample_src))
    done = new.env_state.done
    rec = tree_where(done, fresh, rec)
    return new.replace(record=rec, finished=finished, dropped=dropped)
