"""The policy/critic updates of one iteration, each a pure function of (state, batch, key).

- `sppo_update` (spec/algorithm.md §7): per optimisation epoch, all leader minibatches first (whole episodes:
  their design transitions + m paired follower samples; one design-critic step and one Stackelberg leader step
  each), then the follower's PPO minibatches of 2048 control transitions (one control-critic step each).
  Separate Adam states and grad-norm clips for leader, follower, design critics and control critic (§4).
  ``damping = inf`` is the decoupled-PPO ablation (§7.7): the same loop with g = g_surr.
- `bodygen_update` (§6.2): per epoch a design-first ordering of all states, minibatches of 2048 mixing design
  and control states, one joint clipped-PPO loss, joint grad clip 40, one Adam over all policy parameters, one
  critic step over all critics -- where, as in the reference (whose per-stage sub-networks run only on the
  stages present in a minibatch, so PyTorch's Adam skips the others), a stage's sub-network takes an Adam step
  only in minibatches holding states of its stage.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import optax
from flax import struct
from jax.flatten_util import ravel_pytree

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation
from sppo_jax import networks as nets
from sppo_jax import stackelberg as sb
from sppo_jax.config import TrainConfig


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
        per_episode = {k: jax.tree.map(pad, getattr(self, k)) for k in (
            "design_obs", "design_action", "design_old_logp", "design_adv", "design_target", "sample_idx", "mask")}
        return self.replace(**per_episode)


@dataclasses.dataclass(frozen=True)
class Learner:
    """Static pieces of the update: config, networks, optimisers."""

    config: TrainConfig
    networks: Any
    policy_opt: Any  # clip 40 + Adam(5e-5)
    critic_opt: Any  # clip 40 + Adam(3e-4)
    # Name of the `jax.vmap` axis of several seeds (None: unbatched). Under vmap a `lax.cond` with a per-seed
    # predicate becomes a select that runs both branches for every seed; with the axis named, the predicates are
    # made batch-uniform (`_any_seed`) so the conds stay conds, and each seed masks its own result.
    seed_axis: str | None = None

    @classmethod
    def create(cls, config: TrainConfig, networks) -> "Learner":
        def opt(lr):
            # On one flat vector (`optax.flatten`): the same elementwise Adam and global-norm clip as per leaf,
            # but a few fused kernels per step instead of several per parameter array (~300 of them).
            return optax.flatten(optax.chain(optax.clip_by_global_norm(config.max_grad_norm), _adam(lr)))

        return cls(config, networks, opt(config.policy_lr), opt(config.critic_lr))

    def init_opt_states(self, leader, follower, critic) -> dict:
        """Optimiser states as the reference effectively has them (spec §4). BodyGen: one Adam state per stage
        sub-network (policy and critic), since PyTorch's Adam skips -- no moments, no step count -- every
        sub-network that a minibatch holds no states for (`bodygen_update`)."""
        if self.config.method == "bodygen":
            pol = {"skeleton": leader["skeleton"], "attribute": leader["attribute"], "control": follower["control"]}
            return {"policy": {k: _adam(self.config.policy_lr).init(ravel_pytree(v)[0]) for k, v in pol.items()},
                    "critic": {k: _adam(self.config.critic_lr).init(ravel_pytree(v)[0]) for k, v in critic.items()}}
        design_critic = {k: critic[k] for k in ("skeleton", "attribute")}
        return {"leader": self.policy_opt.init(leader), "follower": self.policy_opt.init(follower),
                "design_critic": self.critic_opt.init(design_critic),
                "control_critic": self.critic_opt.init({"control": critic["control"]})}


def _adam(lr):
    return optax.adam(lr, b1=0.9, b2=0.999, eps=1e-8)


def _apply(opt, grads, opt_state, params):
    updates, opt_state = opt.update(grads, opt_state, params)
    return optax.apply_updates(params, updates), opt_state


def _masked_mean(x, mask):
    return jnp.sum(jnp.where(mask, x, 0.0)) / jnp.maximum(jnp.sum(mask.astype(x.dtype)), 1.0)


def _valid_first_perm(key, mask):
    """A random permutation with the valid entries (random order) before the invalid ones."""
    u = jax.random.uniform(key, mask.shape)
    return jnp.argsort(jnp.where(mask, u, 2.0 + u))


def _any_seed(learner: Learner, pred):
    """``pred`` for every seed of the vmapped seed axis (any seed true), or ``pred`` itself when unbatched."""
    if learner.seed_axis is None:
        return pred
    return jax.lax.pmax(pred.astype(jnp.int32), learner.seed_axis) > 0


def _take(tree, idx):
    return jax.tree.map(lambda x: x[idx], tree)


def _flat2(tree):
    return jax.tree.map(lambda x: x.reshape((-1,) + x.shape[2:]), tree)


def _graph(obs):
    return obs.nodes, obs.node_mask, obs.body_index


# ---------------------------------------------------------------------------------------------- loss pieces


def _design_logp(learner: Learner, leader, obs: Observation, action: Action, num_skel: int):
    """Per-state log-probs [E, T_d] of design transitions (T_d - 1 skeleton states, then 1 attribute state)."""
    net = learner.networks
    sk = jax.tree.map(lambda x: x[:, :num_skel], obs)
    at = jax.tree.map(lambda x: x[:, num_skel:], obs)
    lp_s = nets.stage_log_prob(net, leader, SKELETON, sk, jax.tree.map(lambda x: x[:, :num_skel], action))
    lp_a = nets.stage_log_prob(net, leader, ATTRIBUTE, at, jax.tree.map(lambda x: x[:, num_skel:], action))
    return jnp.concatenate([lp_s, lp_a], axis=1)


def _design_values(learner: Learner, critic, obs: Observation, num_skel: int):
    net = learner.networks
    sk = jax.tree.map(lambda x: x[:, :num_skel], obs)
    at = jax.tree.map(lambda x: x[:, num_skel:], obs)
    return jnp.concatenate([nets.stage_value(net, critic, SKELETON, *_graph(sk)),
                            nets.stage_value(net, critic, ATTRIBUTE, *_graph(at))], axis=1)


def _control_logp(learner: Learner, follower, obs: Observation, control):
    mean, log_std = nets.control_dist(learner.networks, follower, *_graph(obs))
    return nets.gaussian_log_prob(mean, log_std, control, obs.node_mask)


# ---------------------------------------------------------------------------------------------- Stackelberg


def _leader_minibatch(learner: Learner, params, opt, lb: LeaderBatch, idx, epoch, num_skel):
    """One leader minibatch: a design-critic step, then the (implicit-gradient) leader step (spec §7.2-7.5)."""
    cfg = learner.config
    leader, follower, critic = params
    m = cfg.follower_samples
    ep_mask = lb.mask[idx]
    obs_d = _take(lb.design_obs, idx)
    act_d = _take(lb.design_action, idx)
    t_d = lb.design_old_logp.shape[1]
    d_mask = jnp.broadcast_to(ep_mask[:, None], (idx.shape[0], t_d))

    # (a) one critic step on the design states, skeleton + attribute critics only
    dcrit = {k: critic[k] for k in ("skeleton", "attribute")}

    def critic_loss(dc):
        v = _design_values(learner, dc, obs_d, num_skel)
        return _masked_mean((v - lb.design_target[idx]) ** 2, d_mask)

    vloss, g = jax.value_and_grad(critic_loss)(dcrit)
    dcrit, opt_dc = _apply(learner.critic_opt, g, opt["design_critic"], dcrit)

    # (b) the leader step with the epoch's block of m paired follower samples
    sidx = jax.lax.dynamic_slice_in_dim(lb.sample_idx[idx], epoch * m, m, axis=1)  # [E_b, m]
    obs_f = _take(lb.samples.obs, sidx)
    ctrl_f = lb.samples.control[sidx]
    f_mask = jnp.broadcast_to(ep_mask[:, None], (idx.shape[0], m))
    batch = sb.StackelbergBatch(
        leader_old_logp=lb.design_old_logp[idx], leader_adv=lb.design_adv[idx], leader_mask=d_mask,
        follower_old_logp=lb.samples.old_logp[sidx], follower_adv=lb.samples.adv[sidx], follower_mask=f_mask,
        episode_mask=ep_mask)
    flat_obs_f = _flat2(obs_f)

    def leader_logp(theta_l):
        return _design_logp(learner, theta_l, obs_d, act_d, num_skel)

    def follower_logp(theta_f):
        return _control_logp(learner, theta_f, flat_obs_f, _flat2(ctrl_f)).reshape(f_mask.shape)

    def follower_dist(theta_f):
        mean, log_std = nets.control_dist(learner.networks, theta_f, *_graph(flat_obs_f))
        node_mask = flat_obs_f.node_mask & f_mask.reshape(-1)[:, None]
        return mean, log_std, node_mask

    g_lead, sm = sb.implicit_leader_gradient(
        leader, follower, batch, leader_logp, follower_logp, follower_dist, clip=cfg.clip,
        damping=cfg.effective_damping, curvature=cfg.curvature, cg_max_iters=cfg.cg_max_iters,
        gradient_ratio_limit=-1.0 if cfg.gradient_ratio_limit is None else cfg.gradient_ratio_limit,  # <= 0: off
        s_gradient_limit=-1.0 if cfg.s_gradient_limit is None else cfg.s_gradient_limit,
        cg_rtol=cfg.cg_rtol, cg_atol=cfg.cg_atol)
    leader, opt_l = _apply(learner.policy_opt, g_lead, opt["leader"], leader)
    critic = {**critic, **dcrit}
    opt = {**opt, "leader": opt_l, "design_critic": opt_dc}
    sm = {**sm, "design_value_loss": vloss, "leader_grad_norm": optax.global_norm(g_lead)}
    return (leader, follower, critic), opt, sm


def _follower_minibatch(learner: Learner, params, opt, fb: FollowerBatch, idx):
    """One follower minibatch of control transitions: control-critic step + clipped PPO step (spec §6.1)."""
    cfg = learner.config
    leader, follower, critic = params
    obs = _take(fb.obs, idx)
    mask = fb.mask[idx]

    def critic_loss(cc):
        v = nets.stage_value(learner.networks, cc, CONTROL, *_graph(obs))
        return _masked_mean((v - fb.target[idx]) ** 2, mask)

    ccrit = {"control": critic["control"]}
    vloss, g = jax.value_and_grad(critic_loss)(ccrit)
    new_cc, opt_cc = _apply(learner.critic_opt, g, opt["control_critic"], ccrit)

    def policy_loss(f):
        lp = _control_logp(learner, f, obs, fb.control[idx])
        return sb.ppo_loss(lp, fb.old_logp[idx], fb.adv[idx], mask, cfg.clip), lp

    (ploss, lp), g = jax.value_and_grad(policy_loss, has_aux=True)(follower)
    follower, opt_f = _apply(learner.policy_opt, g, opt["follower"], follower)
    critic = {**critic, "control": new_cc["control"]}
    opt = {**opt, "follower": opt_f, "control_critic": opt_cc}
    met = {"follower_ppo_loss": ploss, "control_value_loss": vloss, "follower_grad_norm": optax.global_norm(g),
           **{f"follower_ppo_{k}": v for k, v in sb.ratio_metrics(lp, fb.old_logp[idx], mask, cfg.clip).items()}}
    return (leader, follower, critic), opt, met


def sppo_update(learner: Learner, params, opt, fb: FollowerBatch, lb: LeaderBatch, key, num_skel: int):
    """Stackelberg PPO (or decoupled PPO when damping = inf): ``num_epochs`` x (leader phase, follower phase)."""
    cfg = learner.config
    e_cap = lb.mask.shape[0]
    per = cfg.leader_episodes_per_minibatch
    n_l = max(1, math.ceil(e_cap / per))
    m_slots = fb.mask.shape[0]
    mb = min(cfg.minibatch_size, m_slots)
    n_f = max(1, m_slots // mb)
    n_valid_f = jnp.sum(fb.mask) // mb  # whole minibatches only, the remainder is dropped (spec §6.1)

    def epoch(carry, xs):
        params, opt = carry
        k, ek = xs
        k_ep, k_f = jax.random.split(ek)
        ep_perm = _valid_first_perm(k_ep, lb.mask)
        ep_perm = jnp.concatenate([ep_perm, jnp.full((n_l * per - e_cap,), e_cap, ep_perm.dtype)])
        lbp = lb.pad_one()  # pad index e_cap -> an invalid episode slot (mask False)

        def leader_step(c, j):
            idx = jax.lax.dynamic_slice_in_dim(ep_perm, j * per, per)

            @jax.named_scope("leader_minibatch")
            def step(p, o):
                return _leader_minibatch(learner, p, o, lbp, idx, k, num_skel)

            p, o, met = _run_if(learner, jnp.any(lbp.mask[idx]), step, *c)
            return (p, o), met

        (params, opt), lmet = jax.lax.scan(leader_step, (params, opt), jnp.arange(n_l))
        perm = _valid_first_perm(k_f, fb.mask)

        def follower_step(c, j):
            idx = jax.lax.dynamic_slice_in_dim(perm, j * mb, mb)

            @jax.named_scope("follower_minibatch")
            def step(p, o):
                return _follower_minibatch(learner, p, o, fb, idx)

            p, o, met = _run_if(learner, j < n_valid_f, step, *c)  # beyond the whole minibatches: skipped
            return (p, o), met

        (params, opt), fmet = jax.lax.scan(follower_step, (params, opt), jnp.arange(n_f))
        # the leader metrics of the last non-empty minibatch (spec §7.5 logging); follower: mean over active
        last = jnp.maximum(jnp.sum(jnp.any(lbp.mask[ep_perm.reshape(n_l, per)], axis=1)) - 1, 0)
        met = {k2: v[last] for k2, v in lmet.items()}
        act = (jnp.arange(n_f) < n_valid_f).astype(jnp.float32)
        met.update({k2: jnp.sum(v * act) / jnp.maximum(jnp.sum(act), 1.0) for k2, v in fmet.items()})
        return (params, opt), met

    keys = jax.random.split(key, cfg.num_epochs)
    (params, opt), met = jax.lax.scan(epoch, (params, opt), (jnp.arange(cfg.num_epochs), keys))
    met = jax.tree.map(lambda x: x[-1], met)  # the last epoch's metrics, as the reference logs them
    met["leader_episodes"] = jnp.sum(lb.mask).astype(jnp.float32)
    met["follower_minibatches"] = n_valid_f.astype(jnp.float32)
    return params, opt, met


def _run_if(learner: Learner, run, step, params, opt):
    """``step(params, opt) -> (params, opt, metrics)`` where ``run`` holds, else params and opt unchanged and zero
    metrics, as a `lax.cond`: a skipped minibatch (an empty leader minibatch, a follower or BodyGen minibatch past
    the batch's whole minibatches) costs nothing. Under the named seed axis the branch runs when any seed needs it,
    and a seed that does not keeps its parameters and optimiser state (an Adam step on zero gradients would not)."""
    def go(args):
        p2, o2, m2 = step(*args)
        if learner.seed_axis is None:
            return p2, o2, m2
        keep = lambda new, old: jax.tree.map(lambda a, b: jnp.where(run, a, b), new, old)  # noqa: E731
        return keep(p2, args[0]), keep(o2, args[1]), jax.tree.map(lambda x: jnp.where(run, x, jnp.zeros_like(x)), m2)

    def skip(args):
        return args[0], args[1], _zero_like_metrics(lambda a: step(*a)[2], args)

    return jax.lax.cond(_any_seed(learner, run), go, skip, (params, opt))


def _zero_like_metrics(fn, args):
    shapes = jax.eval_shape(fn, args)
    return jax.tree.map(lambda s: jnp.zeros(s.shape, s.dtype), shapes)


# ---------------------------------------------------------------------------------------------- BodyGen


def design_first_minibatch(dperm, cperm, d_mask, c_mask, j, mb: int):
    """Minibatch ``j`` of BodyGen's design-first order (spec §6.2): the valid design transitions (in ``dperm``
    order) followed by the valid control transitions (``cperm`` order), cut into minibatches of ``mb``.
    Returns (in_design [mb], design index [mb], control index [mb], design mask [mb], control mask [mb])."""
    n_design = jnp.sum(d_mask)
    pos = j * mb + jnp.arange(mb)
    in_d = pos < n_design
    di = dperm[jnp.clip(pos, 0, d_mask.shape[0] - 1)]
    ci = cperm[jnp.clip(pos - n_design, 0, c_mask.shape[0] - 1)]
    return in_d, di, ci, in_d & d_mask[di], ~in_d & c_mask[ci]


def _stage_adam_step(lr, max_norm, grads: dict, states: dict, params: dict, present: dict):
    """One step of BodyGen's single Adam over stage sub-networks {name: params}: the gradients clipped jointly to
    global norm ``max_norm`` (spec §6.2), then each sub-network with ``present[name]`` takes its own Adam step
    (own moments and step count); the others keep parameters and state (PyTorch Adam on `grad is None`).
    Each sub-network's Adam runs on its parameters as one flat vector (as `optax.flatten`)."""
    flat_g = {k: ravel_pytree(grads[k])[0] for k in params}
    flat_g, _ = optax.clip_by_global_norm(max_norm).update(flat_g, optax.EmptyState())
    new_p, new_s = {}, {}
    for k in params:
        flat_p, unravel = ravel_pytree(params[k])
        upd, st = _adam(lr).update(flat_g[k], states[k], flat_p)
        on = present[k]
        new_p[k] = unravel(jnp.where(on, flat_p + upd, flat_p))
        new_s[k] = jax.tree.map(lambda a, b: jnp.where(on, a, b), st, states[k])
    return new_p, new_s


def bodygen_update(learner: Learner, params, opt, fb: FollowerBatch, lb: LeaderBatch, key, num_skel: int):
    """The BodyGen baseline (spec §6.2): joint PPO over design-first mixed minibatches."""
    cfg = learner.config
    net = learner.networks
    e_cap, t_d = lb.design_old_logp.shape
    # flatten the design transitions: [E * T_d] with their stage
    d_obs = _flat2(lb.design_obs)
    d_act = _flat2(lb.design_action)
    d_old = lb.design_old_logp.reshape(-1)
    d_adv = lb.design_adv.reshape(-1)
    d_tgt = lb.design_target.reshape(-1)
    d_mask = jnp.repeat(lb.mask, t_d)
    n_d_slots = d_mask.shape[0]
    m_slots = fb.mask.shape[0]
    mb = min(cfg.minibatch_size, n_d_slots + m_slots)
    n_mb = max(1, (n_d_slots + m_slots) // mb)
    n_design = jnp.sum(d_mask)
    n_valid = (n_design + jnp.sum(fb.mask)) // mb

    def epoch(carry, ek):
        params, opt = carry
        kd, kc = jax.random.split(ek)
        dperm = _valid_first_perm(kd, d_mask)
        cperm = _valid_first_perm(kc, fb.mask)

        @jax.named_scope("bodygen_minibatch")
        def minibatch(j, params, o):
            leader, follower, critic = params
            in_d, di, ci, dm, cm = design_first_minibatch(dperm, cperm, d_mask, fb.mask, j, mb)
            obs_d, obs_c = _take(d_obs, di), _take(fb.obs, ci)
            has_design = jnp.any(dm)

            def design_terms(leader_p, critic_p):
                lp = jnp.zeros((mb,), net.dtype)
                v = jnp.zeros((mb,), net.dtype)
                for s in (SKELETON, ATTRIBUTE):
                    lp = jnp.where(obs_d.stage == s, nets.stage_log_prob(net, leader_p, s, obs_d, _take(d_act, di)), lp)
                    v = jnp.where(obs_d.stage == s, nets.stage_value(net, critic_p, s, *_graph(obs_d)), v)
                return lp, v

            def maybe_design(leader_p, critic_p):
                # a seed without design states here ignores the design terms (masked by dm below)
                return jax.lax.cond(_any_seed(learner, has_design), design_terms,
                                    lambda *_: (jnp.zeros((mb,), net.dtype), jnp.zeros((mb,), net.dtype)),
                                    leader_p, critic_p)

            n = jnp.maximum(jnp.sum(dm) + jnp.sum(cm), 1).astype(net.dtype)

            def policy_loss(pol):
                lead, foll = pol
                lp_d, _ = maybe_design(lead, critic)
                lp_c = _control_logp(learner, foll, obs_c, fb.control[ci])
                lp = jnp.where(dm, lp_d, lp_c)
                old = jnp.where(dm, d_old[di], fb.old_logp[ci])
                adv = jnp.where(dm, d_adv[di], fb.adv[ci])
                mask = dm | cm
                r = sb.ratio(lp, old, mask)  # exp with a float32 overflow guard
                surr = r * adv
                if cfg.clip is not None:
                    surr = jnp.minimum(surr, jnp.clip(r, 1 - cfg.clip, 1 + cfg.clip) * adv)
                return -jnp.sum(jnp.where(mask, surr, 0.0)) / n, (lp, old, mask)

            def critic_loss(cr):
                _, v_d = maybe_design(leader, cr)
                v_c = nets.stage_value(net, cr, CONTROL, *_graph(obs_c))
                v = jnp.where(dm, v_d, v_c)
                tgt = jnp.where(dm, d_tgt[di], fb.target[ci])
                return jnp.sum(jnp.where(dm | cm, (v - tgt) ** 2, 0.0)) / n

            vloss, gc = jax.value_and_grad(critic_loss)(critic)
            (ploss, (lp, old, mask)), gp = jax.value_and_grad(policy_loss, has_aux=True)((leader, follower))
            # Stage sub-networks without states in this minibatch take no step at all (the reference runs only
            # the sub-networks of the stages present, so the others get no gradient and Adam skips them); their
            # gradients are exactly 0 here, so the joint clip over all equals the clip over those present.
            present = {"skeleton": jnp.any(dm & (obs_d.stage == SKELETON)),
                       "attribute": jnp.any(dm & (obs_d.stage == ATTRIBUTE)), "control": jnp.any(cm)}
            pol = {"skeleton": leader["skeleton"], "attribute": leader["attribute"], "control": follower["control"]}
            g_pol = {"skeleton": gp[0]["skeleton"], "attribute": gp[0]["attribute"], "control": gp[1]["control"]}
            new_pol, o_p = _stage_adam_step(cfg.policy_lr, cfg.max_grad_norm, g_pol, o["policy"], pol, present)
            new_critic, o_c = _stage_adam_step(cfg.critic_lr, cfg.max_grad_norm, gc, o["critic"], critic, present)
            new_leader = {"skeleton": new_pol["skeleton"], "attribute": new_pol["attribute"]}
            params = (new_leader, {"control": new_pol["control"]}, new_critic)
            o = {"policy": o_p, "critic": o_c}
            met = {"bodygen_ppo_loss": ploss, "value_loss": vloss, "policy_grad_norm": optax.global_norm(gp),
                   **{f"ppo_{k}": v for k, v in sb.ratio_metrics(lp, old, mask, cfg.clip).items()},
                   "design_in_minibatch": jnp.sum(dm).astype(net.dtype)}
            return params, o, met

        def step(c, j):  # beyond the whole minibatches: skipped
            p, o, met = _run_if(learner, j < n_valid, lambda p, o: minibatch(j, p, o), *c)
            return (p, o), met

        (params, opt), met = jax.lax.scan(step, (params, opt), jnp.arange(n_mb))
        act = (jnp.arange(n_mb) < n_valid).astype(jnp.float32)
        met = {k: jnp.sum(v * act) / jnp.maximum(jnp.sum(act), 1.0) for k, v in met.items()}
        return (params, opt), met

    keys = jax.random.split(key, cfg.num_epochs)
    (params, opt), met = jax.lax.scan(epoch, (params, opt), keys)
    met = jax.tree.map(lambda x: x[-1], met)
    met["leader_episodes"] = jnp.sum(lb.mask).astype(jnp.float32)
    met["minibatches"] = n_valid.astype(jnp.float32)
    return params, opt, met
