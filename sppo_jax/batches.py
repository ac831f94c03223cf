"""From one update's rollout to the learner's batches, as pure functions (docs/algorithm.md, advantages and
normalisers; docs/batch-layouts.md).

- `update_obs_norm`: the shared observation normaliser over every node row of the batch.
- `follower_batch`: control values, bootstraps, GAE advantages and lambda-return targets of every control step.
- `reference_episodes` / `lagged_episodes`: the leader's episodes of either batch layout, as `LeaderEpisodes`.
- `leader_batch`: design values, the design return normaliser, standardised design advantages (times the
  truncated importance weight under ``lagged-is``) and the leader's data statistics.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation
from sppo_jax import episodes
from sppo_jax import networks as nets
from sppo_jax.advantages import RunningNorm, gae, standardize
from sppo_jax.rollout import RolloutCarry, Transition


@struct.dataclass
class FollowerBatch:
    """Flat [M] control-transition slots of the unroll (normalised observations)."""

    obs: Observation
    control: jax.Array  # [M, N]
    old_logp: jax.Array
    adv: jax.Array  # standardised
    target: jax.Array  # normalised return (control critic target)
    mask: jax.Array


@struct.dataclass
class LeaderBatch:
    """[E] finished episodes: T_d design transitions each and S = m x epochs follower samples, given as indices
    into ``samples`` (the follower batch itself for the reference sampler, the records' reservoirs when lagged)."""

    design_obs: Observation  # [E, T_d]
    design_action: Action  # [E, T_d]
    design_old_logp: jax.Array  # [E, T_d]
    design_adv: jax.Array  # [E, T_d] standardised
    design_target: jax.Array  # [E, T_d] normalised design return
    samples: FollowerBatch  # [M] control transitions
    sample_idx: jax.Array  # [E, S] int32 into ``samples``; block k of m columns for optimisation epoch k
    mask: jax.Array  # [E]

    def pad_one(self) -> "LeaderBatch":
        """One more (invalid) episode slot at index E, for minibatches that run past the last episode; the
        sample store is shared, not copied."""
        pad = lambda x: jnp.concatenate([x, jnp.zeros_like(x[:1])])  # noqa: E731
        per_episode = {
            k: jax.tree.map(pad, getattr(self, k))
            for k in (
                "design_obs",
                "design_action",
                "design_old_logp",
                "design_adv",
                "design_target",
                "sample_idx",
                "mask",
            )
        }
        return self.replace(**per_episode)


@struct.dataclass
class LeaderEpisodes:
    """[E] episode slots for the leader, from either layout: normalised design observations, behaviour
    log-probs, returns, the update age of the design, and the follower samples as indices into ``samples``."""

    design_obs: object  # Observation [E, T_d]
    design_action: object  # Action [E, T_d]
    behaviour_logp: jax.Array  # [E, T_d] log-probs under the policy that sampled the design
    ret: jax.Array  # [E] design return (undiscounted, shifted control rewards and the leader-only terms)
    raw_ret: jax.Array
    length: jax.Array  # [E] control steps
    num_bodies: jax.Array
    age: jax.Array  # [E] updates since the design was sampled (0: by this update's policy)
    valid: jax.Array
    samples: FollowerBatch  # flat control transitions that ``sample_idx`` points into
    sample_idx: jax.Array  # [E, S]


# ---------------------------------------------------------------------------------------------- network terms


def graph(obs: Observation):
    """The (nodes, node_mask, body_index) arguments of the graph networks."""
    return obs.nodes, obs.node_mask, obs.body_index


def flat(x):
    """[T, B, ...] -> [T * B, ...] (time-major: flat index t * B + b)."""
    return x.reshape((-1,) + x.shape[2:])


def design_logp(net, leader, obs: Observation, action: Action, num_skel: int):
    """Per-state log-probs [E, T_d] of design transitions (T_d - 1 skeleton states, then 1 attribute state)."""
    sk = jax.tree.map(lambda x: x[:, :num_skel], obs)
    at = jax.tree.map(lambda x: x[:, num_skel:], obs)
    lp_s = nets.stage_log_prob(net, leader, SKELETON, sk, jax.tree.map(lambda x: x[:, :num_skel], action))
    lp_a = nets.stage_log_prob(net, leader, ATTRIBUTE, at, jax.tree.map(lambda x: x[:, num_skel:], action))
    return jnp.concatenate([lp_s, lp_a], axis=1)


def design_values(net, critic, obs: Observation, num_skel: int):
    """Design critic values [E, T_d] (skeleton critic, then the attribute critic), in normalised units."""
    sk = jax.tree.map(lambda x: x[:, :num_skel], obs)
    at = jax.tree.map(lambda x: x[:, num_skel:], obs)
    return jnp.concatenate(
        [nets.stage_value(net, critic, SKELETON, *graph(sk)), nets.stage_value(net, critic, ATTRIBUTE, *graph(at))],
        axis=1,
    )


def control_logp(net, follower, obs: Observation, control):
    """Log-probs of controls under the follower's Gaussian, summed over the real nodes."""
    mean, log_std = nets.control_dist(net, follower, *graph(obs))
    return nets.gaussian_log_prob(mean, log_std, control, obs.node_mask)


def normalize_obs(norm: RunningNorm, obs: Observation, clip: float) -> Observation:
    return obs.replace(nodes=norm.normalize(obs.nodes, clip=clip))


# ---------------------------------------------------------------------------------------------- the batches


def update_obs_norm(norm: RunningNorm, tr: Transition) -> RunningNorm:
    """The observation normaliser after this batch: all real node rows of all valid states."""
    rows = tr.obs.nodes.reshape(-1, tr.obs.nodes.shape[-1])
    row_mask = (tr.obs.node_mask & tr.valid[..., None]).reshape(-1)
    return norm.update(rows, row_mask)


def follower_batch(
    cfg,
    net,
    follower,
    critic,
    obs_norm: RunningNorm,
    control_ret_norm: RunningNorm,
    carry: RolloutCarry,
    tr: Transition,
):
    """Control values (normalised units x sigma_C), bootstraps at truncations and at the unroll end, GAE, the
    control return normaliser and the flat follower batch (docs/algorithm.md, advantages and returns).
    Returns (batch, updated control_ret_norm, standardised advantages [T, B])."""
    b = tr.valid.shape[1]
    nobs = normalize_obs(obs_norm, tr.obs, cfg.obs_clip)
    sig_c = control_ret_norm.scale()[0]

    def value(o):
        return nets.stage_value(net, critic, CONTROL, *graph(normalize_obs(obs_norm, o, cfg.obs_clip)))

    v = nets.stage_value(net, critic, CONTROL, *graph(nobs)) * sig_c  # [T, B]
    v_trunc = value(carry.trunc_obs) * sig_c  # [B, K]
    v_last = value(carry.env_state.obs) * sig_c  # [B]
    is_ctrl = (tr.obs.stage == CONTROL) & tr.valid
    k_idx = jnp.clip(jnp.cumsum(tr.truncated, axis=0) - 1, 0, v_trunc.shape[1] - 1)  # which truncation
    v_at_trunc = jax.vmap(lambda kk: v_trunc[jnp.arange(b), kk])(k_idx)  # [T, B]
    next_v = jnp.concatenate([v[1:], v_last[None]], axis=0)
    next_v = jnp.where(tr.truncated, v_at_trunc, jnp.where(tr.done, 0.0, next_v))
    adv = gae(tr.reward, v, next_v, tr.terminated, tr.done, is_ctrl, cfg.gamma, cfg.gae_lambda)
    ret_c = v + adv
    control_ret_norm = control_ret_norm.update(ret_c.reshape(-1, 1), is_ctrl.reshape(-1))
    adv_std = standardize(adv, is_ctrl)
    f_obs = jax.tree.map(flat, nobs)
    control = flat(tr.action.control)
    fb = FollowerBatch(
        obs=f_obs,
        control=control,
        old_logp=control_logp(net, follower, f_obs, control),
        adv=flat(adv_std),
        target=flat(ret_c / control_ret_norm.scale()[0]),
        mask=flat(is_ctrl),
    )
    return fb, control_ret_norm, adv_std


def reference_episodes(
    tr: Transition, fb: FollowerBatch, key, *, num_design: int, capacity: int, num_samples: int, max_control_steps: int
) -> LeaderEpisodes:
    """The reference sampler's complete episodes; their follower samples index the follower batch itself."""
    ep = episodes.complete_episodes(
        tr.obs.stage,
        tr.done,
        tr.valid,
        tr.reward,
        tr.raw_reward,
        tr.obs.node_mask,
        key,
        num_design=num_design,
        capacity=capacity,
        num_samples=num_samples,
        max_control_steps=max_control_steps,
        leader_reward=tr.leader_reward,
    )
    take = lambda x: flat(x)[ep.design_idx]  # noqa: E731  ([T, B, ...] batch arrays)
    return LeaderEpisodes(
        design_obs=jax.tree.map(lambda x: x[ep.design_idx], fb.obs),
        design_action=jax.tree.map(take, tr.action),
        behaviour_logp=take(tr.logp),
        ret=ep.ret,
        raw_ret=ep.raw_ret,
        length=ep.length,
        num_bodies=ep.num_bodies,
        age=jnp.zeros_like(ep.length),
        valid=ep.valid,
        samples=fb,
        sample_idx=ep.sample_idx,
    )


def fill_reservoirs(carry: RolloutCarry, flat_adv) -> RolloutCarry:
    """Lagged records: give every reservoir sample taken in this unroll its standardised GAE advantage."""

    def fill(rec):
        src = rec.sample_src
        new = jnp.where(src >= 0, flat_adv[jnp.maximum(src, 0)], rec.sample_adv)
        return rec.replace(sample_adv=new, sample_src=-jnp.ones_like(src))

    return carry.replace(record=fill(carry.record), finished=fill(carry.finished))


def lagged_episodes(
    net,
    follower,
    obs_norm: RunningNorm,
    carry: RolloutCarry,
    update,
    *,
    capacity: int,
    num_samples: int,
    obs_clip: float,
) -> LeaderEpisodes:
    """The episodes that finished in this unroll (at most one per env), from the envs' records, valid first."""
    fin = carry.finished
    ep = jax.tree.map(lambda x: x[jnp.argsort(~fin.valid, stable=True)[:capacity]], fin)
    s_obs = normalize_obs(obs_norm, jax.tree.map(flat, ep.sample_obs), obs_clip)
    s_control = flat(ep.sample_control)
    samples = FollowerBatch(
        obs=s_obs,
        control=s_control,
        old_logp=control_logp(net, follower, s_obs, s_control),
        adv=flat(ep.sample_adv),
        target=jnp.zeros_like(flat(ep.sample_adv)),
        mask=jnp.repeat(ep.valid, num_samples),
    )
    return LeaderEpisodes(
        design_obs=normalize_obs(obs_norm, ep.design_obs, obs_clip),
        design_action=ep.design_action,
        behaviour_logp=ep.design_logp,
        ret=ep.ret,
        raw_ret=ep.raw_ret,
        length=ep.length,
        num_bodies=ep.num_bodies,
        age=update - ep.born,
        valid=ep.valid,
        samples=samples,
        sample_idx=jnp.arange(capacity * num_samples, dtype=jnp.int32).reshape(capacity, num_samples),
    )


def leader_batch(
    cfg, net, leader, critic, design_ret_norm: RunningNorm, ep: LeaderEpisodes, *, num_skel: int, num_samples: int
):
    """Design values, the design return normaliser, standardised design advantages (``lagged-is``: times the
    truncated importance weight) and the "old" log-probs after the normaliser update (docs/algorithm.md,
    advantages and normalisers; docs/batch-layouts.md). Returns (LeaderBatch, design_ret_norm, metrics)."""
    valid = ep.valid
    if cfg.episode_mode == "lagged-is" and cfg.leader_max_age is not None:
        valid = valid & (ep.age <= cfg.leader_max_age)
    e_cap, t_d = ep.behaviour_logp.shape
    v_d = design_values(net, critic, ep.design_obs, num_skel) * design_ret_norm.scale()[0]  # [E, T_d]
    g = jnp.broadcast_to(ep.ret[:, None], (e_cap, t_d))
    d_mask = jnp.broadcast_to(valid[:, None], (e_cap, t_d))
    design_ret_norm = design_ret_norm.update(g.reshape(-1, 1), d_mask.reshape(-1))
    d_adv = standardize(g - v_d, d_mask)
    lp_d = design_logp(net, leader, ep.design_obs, ep.design_action, num_skel)
    # pi_now / pi_behaviour of the whole design (all its design steps), truncated (lagged-is)
    log_w = jnp.sum(jnp.where(d_mask, lp_d - ep.behaviour_logp, 0.0), axis=1)
    weight = jnp.minimum(cfg.leader_is_clip, jnp.exp(jnp.minimum(log_w, 30.0)))
    weight = jnp.where(valid, weight, 0.0)
    samples, lb_adv = ep.samples, d_adv
    if cfg.episode_mode == "lagged-is":
        samples = samples.replace(adv=samples.adv * jnp.repeat(weight, num_samples))
        lb_adv = d_adv * weight[:, None]
    lb = LeaderBatch(
        design_obs=ep.design_obs,
        design_action=ep.design_action,
        design_old_logp=lp_d,
        design_adv=lb_adv,
        design_target=g / design_ret_norm.scale()[0],
        samples=samples,
        sample_idx=ep.sample_idx,
        mask=valid,
    )
    return lb, design_ret_norm, leader_metrics(ep, valid, d_adv, d_mask, lp_d, weight)


def leader_metrics(ep: LeaderEpisodes, valid, d_adv, d_mask, lp_d, weight) -> dict:
    """Per-update statistics of the leader's data (docs/batch-layouts.md): how many episodes and design
    transitions, how old their designs are and whether age and design advantage go together (the signature of a
    length-selected, stale batch), and the importance weights a lagged batch would need."""
    n = jnp.sum(valid)
    f = d_adv.dtype
    nf = jnp.maximum(n, 1).astype(f)
    mean = lambda x: jnp.sum(jnp.where(valid, x, 0.0)) / nf  # noqa: E731
    nan = jnp.asarray(jnp.nan, f)
    some = lambda x: jnp.where(n > 0, x, nan)  # noqa: E731
    age = ep.age.astype(f)
    adv_e = jnp.sum(jnp.where(d_mask, d_adv, 0.0), axis=1) / jnp.maximum(jnp.sum(d_mask, axis=1), 1)
    da, dv = age - mean(age), adv_e - mean(adv_e)
    cov, var_a, var_v = mean(da * dv), mean(da * da), mean(dv * dv)
    corr = jnp.where((var_a > 0) & (var_v > 0), cov / jnp.sqrt(jnp.maximum(var_a * var_v, 1e-30)), nan)
    w_sum = jnp.sum(weight)
    return {
        "leader/episodes": n.astype(f),
        "leader/design_transitions": jnp.sum(d_mask).astype(f),
        "leader/age_mean": some(mean(age)),
        "leader/age_max": some(jnp.max(jnp.where(valid, age, 0.0))),
        "leader/age_adv_corr": corr,
        "leader/is_weight_mean": some(mean(weight)),
        "leader/is_ess_fraction": some(w_sum**2 / jnp.maximum(jnp.sum(weight**2), 1e-30) / nf),
        "leader/staleness_kl": jnp.sum(jnp.where(d_mask, ep.behaviour_logp - lp_d, 0.0))
        / jnp.maximum(jnp.sum(d_mask), 1),
        "train/episode_return": some(mean(ep.raw_ret)),
        "train/episode_length": some(mean(ep.length.astype(f))),
        "train/episodes": n.astype(f),
        "design/num_bodies": some(mean(ep.num_bodies.astype(f))),
    }
