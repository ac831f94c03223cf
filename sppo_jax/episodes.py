"""The complete episodes of a reference-sampler batch, read off the batch itself (docs/batch-layouts.md).

The reference sampler leaves a time-major [T, B] batch in which every env ran whole episodes from the initial
body and then idled. `complete_episodes` finds them with static shapes only: per env, the episodes are the runs of
valid steps that end in ``done``; each gets a slot of a fixed-capacity table (env after env, in time order) that
holds flat indices ``t * B + b`` into the batch: its design steps, and the reference's episode planner's
follower samples (the reference's ``stack_follower_steps`` m per optimisation epoch, m x epochs in all; distinct control
steps when the episode has that many, drawn with replacement otherwise). A run of valid steps that does not end
in ``done`` (a buffer too short for the sampler) is no episode and never reaches the leader.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
from flax import struct

from envs_mjx.types import CONTROL


@struct.dataclass
class Episodes:
    """[E] episode slots of one batch (``valid`` marks the used ones; indices are into the flat [T * B] batch)."""

    design_idx: jax.Array  # int32 [E, T_d] the design steps, in order
    sample_idx: jax.Array  # int32 [E, S] the planner's follower samples (S = m x epochs; block k for epoch k)
    ret: jax.Array  # [E] undiscounted sum of the (shifted) control rewards and leader-only terms: the design return
    raw_ret: jax.Array  # [E] the same without the reward shift
    length: jax.Array  # int32 [E] control steps
    num_bodies: jax.Array  # int32 [E] bodies of the designed robot
    valid: jax.Array  # bool [E] a complete episode with all design steps and >= 1 control step


def capacity(share: int, num_envs: int, num_design: int) -> int:
    """Most episodes a reference batch can hold: an env starts episodes while it holds fewer than ``share``
    transitions, and the shortest episode is ``num_design`` design steps plus one control step."""
    return num_envs * math.ceil(share / (num_design + 1))


def buffer_length(share: int, max_episode_steps: int) -> int:
    """Steps a reference batch needs: the last episode starts with at most ``share - 1`` transitions held."""
    return share - 1 + max_episode_steps


def complete_episodes(
    stage,
    done,
    valid,
    reward,
    raw_reward,
    node_mask,
    key,
    *,
    num_design: int,
    capacity: int,
    num_samples: int,
    max_control_steps: int,
    leader_reward=None,
) -> Episodes:
    """The episode table of a [T, B] batch (arrays [T, B]; ``node_mask`` [T, B, N]). ``leader_reward`` [T, B]
    (`Transition.leader_reward`; None: none) joins the design return from every step of the episode."""
    t_len, b = done.shape
    valid = valid.astype(bool)
    done = done.astype(bool) & valid
    # episode number of every step within its env; steps after the env's last done belong to no episode
    local = jnp.cumsum(done, axis=0) - done
    per_env = jnp.sum(done, axis=0)
    offset = jnp.cumsum(per_env) - per_env
    in_episode = valid & (local < per_env[None])
    gid = jnp.where(in_episode, offset[None] + local, capacity).reshape(-1)  # slot `capacity` collects the rest
    flat = jnp.arange(t_len * b, dtype=jnp.int32)

    def seg_sum(x):
        return jax.ops.segment_sum(x.reshape(-1), gid, num_segments=capacity + 1)[:capacity]

    is_ctrl = (stage == CONTROL) & in_episode
    start = jax.ops.segment_min(flat, gid, num_segments=capacity + 1)[:capacity]
    n_design = seg_sum((~is_ctrl & in_episode).astype(jnp.int32))
    length = seg_sum(is_ctrl.astype(jnp.int32))
    ret = seg_sum(jnp.where(is_ctrl, reward, 0.0))
    raw_ret = seg_sum(jnp.where(is_ctrl, raw_reward, 0.0))
    if leader_reward is not None:
        ret = ret + seg_sum(jnp.where(in_episode, leader_reward, 0.0))
    used = jnp.arange(capacity) < jnp.sum(per_env)
    ok = used & (n_design >= num_design) & (length >= 1)
    start = jnp.where(used, start, 0)

    # consecutive steps of one env are B apart in the flat batch
    design_idx = start[:, None] + b * jnp.arange(num_design, dtype=jnp.int32)[None]
    offsets = _planner_offsets(key, length, num_samples, max_control_steps)
    sample_idx = start[:, None] + b * (num_design + offsets)
    design_idx = jnp.where(ok[:, None], design_idx, 0)
    sample_idx = jnp.where(ok[:, None], sample_idx, 0)
    bodies = jnp.sum(node_mask.reshape(t_len * b, -1)[design_idx[:, -1]], axis=-1).astype(jnp.int32)
    return Episodes(
        design_idx=design_idx,
        sample_idx=sample_idx,
        ret=ret,
        raw_ret=raw_ret,
        length=length,
        num_bodies=jnp.where(ok, bodies, 0),
        valid=ok,
    )


def _planner_offsets(key, length, num_samples: int, max_control_steps: int):
    """int32 [E, S]: control-step offsets per episode, S distinct ones in random order where the episode has at
    least S control steps (the S largest of i.i.d. uniform keys: a uniform S-subset, uniformly ordered), else S
    draws with replacement (docs/algorithm.md, the update: order of minibatches, the reference's
    EpisodeBatchPlanner)."""
    e = length.shape[0]
    k_keys, k_draw = jax.random.split(key)
    width = max(max_control_steps, num_samples)
    keys = jax.random.uniform(k_keys, (e, width))
    keys = jnp.where(jnp.arange(width)[None] < length[:, None], keys, -1.0)
    distinct = jax.lax.top_k(keys, num_samples)[1].astype(jnp.int32)
    drawn = jax.random.randint(k_draw, (e, num_samples), 0, jnp.maximum(length, 1)[:, None], dtype=jnp.int32)
    return jnp.where((length >= num_samples)[:, None], distinct, drawn)
