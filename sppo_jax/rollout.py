"""Rollout: a `lax.scan` of policy + env over ``unroll_length`` steps for ``num_envs`` envs, and the per-env
episode records that hand whole episodes to the leader (DESIGN.md "Episodes that outlive a batch").

Every env carries the record of its current episode: its design transitions (observation, action, behaviour
log-prob; num_skeleton_steps + 1 of them), the running sum of its (shifted) control rewards -- the design
return of spec/algorithm.md §5 step 4 -- and a reservoir of ``follower_samples x num_epochs`` of its control
transitions (the reference's episode planner, §7.1: distinct samples when the episode has enough, with
replacement otherwise). On ``done`` the record moves to the env's "finished" slot, from which the next update
takes its leader batch. Control transitions of the unroll form the follower batch.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from envs_mjx.types import CONTROL, Action, Observation
from sppo_jax import networks as nets


@struct.dataclass
class Transition:
    """One env step (time-major [T, B] when stacked). ``obs`` is the raw observation the action was taken in."""

    obs: Observation
    control: jax.Array  # float [N], the control action (zeros in design steps)
    logp: jax.Array  # behaviour log-prob of the stage's action
    reward: jax.Array  # env reward + reward_shift in control steps (0 in design steps)
    raw_reward: jax.Array  # env reward
    done: jax.Array
    terminated: jax.Array
    truncated: jax.Array
    valid: jax.Array  # counts for this batch (False for idle envs in "complete" mode)


@struct.dataclass
class EpisodeRecord:
    """One episode as the leader update needs it (per env; [B] when stacked)."""

    design_obs: Observation  # [T_d, N, ...] raw observations of the design steps
    design_action: Action  # [T_d, ...] (skeleton ops and attribute deltas)
    design_logp: jax.Array  # [T_d] behaviour log-probs
    design_count: jax.Array  # design steps recorded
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


def empty_record(obs: Observation, control_dim_like: jax.Array, num_design: int, num_samples: int,
                 attr_dim: int = 5) -> EpisodeRecord:
    """A zero record shaped after one (unbatched) observation."""
    def tile(x, k):
        return jnp.zeros((k,) + x.shape, x.dtype)

    n = obs.nodes.shape[0]
    f = control_dim_like.dtype
    zero = jnp.zeros((), f)
    return EpisodeRecord(
        design_obs=jax.tree.map(lambda x: tile(x, num_design), obs),
        design_action=Action(skeleton=jnp.zeros((num_design, n), jnp.int32),
                             attributes=jnp.zeros((num_design, n, attr_dim), f),
                             control=jnp.zeros((num_design, n), f)),
        design_logp=jnp.zeros((num_design,), f),
        design_count=jnp.zeros((), jnp.int32),
        ret=zero, raw_ret=zero, length=jnp.zeros((), jnp.int32),
        sample_obs=jax.tree.map(lambda x: tile(x, num_samples), obs),
        sample_control=jnp.zeros((num_samples, n), f),
        sample_logp=jnp.zeros((num_samples,), f),
        sample_adv=jnp.zeros((num_samples,), f),
        sample_src=-jnp.ones((num_samples,), jnp.int32),
        num_bodies=jnp.zeros((), jnp.int32),
        valid=jnp.zeros((), bool),
    )


def record_step(rec: EpisodeRecord, obs: Observation, action: Action, logp, reward, raw_reward, src, key,
                num_design: int) -> EpisodeRecord:
    """Add one transition of this env to its current record (design step or control step)."""
    is_design = obs.stage != CONTROL
    # design transition t = design_count
    i = jnp.minimum(rec.design_count, num_design - 1)
    upd = lambda buf, x: jnp.where(is_design, buf.at[i].set(x), buf)  # noqa: E731
    design_obs = jax.tree.map(upd, rec.design_obs, obs)
    design_action = Action(skeleton=upd(rec.design_action.skeleton, action.skeleton),
                           attributes=upd(rec.design_action.attributes, action.attributes),
                           control=rec.design_action.control)
    design_logp = upd(rec.design_logp, logp)
    # control transition: reservoir sampling (Algorithm R) over the episode's control steps
    s = rec.sample_logp.shape[0]
    c = rec.length
    j = jax.random.randint(key, (), 0, jnp.maximum(c + 1, 1))
    slot = jnp.where(c < s, c, j)
    take = ~is_design & (slot < s)
    put = lambda buf, x: jnp.where(take, buf.at[slot].set(x), buf)  # noqa: E731
    return rec.replace(
        design_obs=design_obs, design_action=design_action, design_logp=design_logp,
        design_count=rec.design_count + is_design.astype(jnp.int32),
        ret=rec.ret + jnp.where(is_design, 0.0, reward),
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
    record: EpisodeRecord  # current episodes [B]
    finished: EpisodeRecord  # last finished episode per env [B]
    alive: jax.Array  # [B] ("complete" mode: the env's first episode is still running)
    trunc_obs: Observation  # [B, K] final observations of truncated episodes in this unroll
    trunc_count: jax.Array  # [B]
    dropped: jax.Array  # finished episodes overwritten before an update could use them


def unroll(env, networks, leader_params, follower_params, obs_norm, carry: RolloutCarry, key, num_steps: int,
           reward_shift: float, obs_clip: float, complete: bool, deterministic: bool = False):
    """Run ``num_steps`` steps of the stochastic policy in every env (observations normalised with the frozen
    ``obs_norm``). Returns (carry, Transition [T, B])."""
    num_design = carry.record.design_logp.shape[-1]
    b = carry.alive.shape[0]
    k_trunc = carry.trunc_obs.stage.shape[1]  # truncated episodes an env can finish in one unroll

    def policy(obs, k):
        nobs = obs.replace(nodes=obs_norm.normalize(obs.nodes, clip=obs_clip))
        return nets.sample_actions(networks, leader_params, follower_params, nobs, k, deterministic=deterministic)

    def body(c: RolloutCarry, xs):
        t, k = xs
        k_act, k_rec, k_fin = jax.random.split(k, 3)
        obs = c.env_state.obs
        action, logp = policy(obs, k_act)
        state = jax.vmap(env.step)(c.env_state, action)
        shifted = state.reward + jnp.where(obs.stage == CONTROL, reward_shift, 0.0)
        src = (t * b + jnp.arange(b)).astype(jnp.int32)
        valid = c.alive
        rec = jax.vmap(record_step, in_axes=(0, 0, 0, 0, 0, 0, 0, 0, None))(
            c.record, obs, action, logp, shifted, state.reward, src, jax.random.split(k_rec, b), num_design)
        done = state.done
        fin = jax.vmap(finish_record, in_axes=(0, 0, None))(rec, jax.random.split(k_fin, b), num_design)
        use = done & valid
        dropped = c.dropped + jnp.sum(use & c.finished.valid)
        finished = jax.tree.map(lambda n, o: jnp.where(_bcast(use, n), n, o), fin, c.finished)
        fresh = jax.tree.map(lambda x: jnp.zeros_like(x), rec)
        fresh = fresh.replace(sample_src=-jnp.ones_like(rec.sample_src))
        rec = jax.tree.map(lambda n, o: jnp.where(_bcast(done, n), n, o), fresh, rec)
        # final observations of truncated episodes, for bootstrapping
        slot = jnp.minimum(c.trunc_count, k_trunc - 1)
        put = state.truncated & valid

        def write(buf, x):
            return jnp.where(_bcast(put, buf), buf.at[jnp.arange(b), slot].set(x), buf)

        trunc_obs = jax.tree.map(write, c.trunc_obs, state.final_obs)
        trunc_count = c.trunc_count + put.astype(jnp.int32)
        alive = c.alive & ~done if complete else c.alive
        tr = Transition(obs=obs, control=action.control, logp=logp, reward=shifted, raw_reward=state.reward,
                        done=done, terminated=state.terminated, truncated=state.truncated, valid=valid)
        new = RolloutCarry(env_state=state, record=rec, finished=finished, alive=alive, trunc_obs=trunc_obs,
                           trunc_count=trunc_count, dropped=dropped)
        return new, tr

    keys = jax.random.split(key, num_steps)
    return jax.lax.scan(body, carry, (jnp.arange(num_steps), keys))


def _bcast(mask, x):
    return mask.reshape(mask.shape + (1,) * (x.ndim - mask.ndim))
