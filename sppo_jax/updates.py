"""The policy/critic updates of one iteration, each a pure function of (state, batch, key).

- `sppo_update` (docs/algorithm.md, the leader's Stackelberg gradient): per optimisation epoch, all leader minibatches
  first (whole episodes: their design transitions + m paired follower samples; one design-critic step and one
  Stackelberg leader step each), then the follower's PPO minibatches of 2048 control transitions (one control-critic
  step each). Separate Adam states and grad-norm clips for leader, follower, design critics and control critic
  (docs/algorithm.md, networks). ``damping = inf`` is the decoupled-PPO ablation (docs/algorithm.md, decoupled PPO): the
  same loop with g = g_surr.
- `bodygen_update` (docs/algorithm.md, the BodyGen baseline update): per epoch a design-first ordering of all states,
  minibatches of 2048 mixing design and control states, one joint clipped-PPO loss, joint grad clip 40, one Adam over
  all policy parameters, one critic step over all critics -- where, as in the reference (whose per-stage sub-networks
  run only on the stages present in a minibatch, so PyTorch's Adam skips the others), a stage's sub-network takes an
  Adam step only in minibatches holding states of its stage.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any

import jax
import jax.numpy as jnp
import optax
from flax import struct
from jax.flatten_util import ravel_pytree

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Observation
from sppo_jax import compact as cp
from sppo_jax import networks as nets
from sppo_jax import stackelberg as sb
from sppo_jax.batches import FollowerBatch, LeaderBatch, control_logp, design_logp, design_values, graph
from sppo_jax.config import JOINT_PPO_METHODS, TrainConfig
from sppo_jax.losses import clipped_surrogate, ratio_metrics, tree_where, value_loss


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
        """Optimiser states as the reference effectively has them (docs/algorithm.md, networks). BodyGen: one Adam state
        per stage sub-network (policy and critic), since PyTorch's Adam skips -- no moments, no step count -- every
        sub-network that a minibatch holds no states for (`bodygen_update`)."""
        if self.config.method in JOINT_PPO_METHODS:
            pol = {"skeleton": leader["skeleton"], "attribute": leader["attribute"], "control": follower["control"]}
            return {
                "policy": {k: _adam(self.config.policy_lr).init(ravel_pytree(v)[0]) for k, v in pol.items()},
                "critic": {k: _adam(self.config.critic_lr).init(ravel_pytree(v)[0]) for k, v in critic.items()},
            }
        design_critic = {k: critic[k] for k in ("skeleton", "attribute")}
        return {
            "leader": self.policy_opt.init(leader),
            "follower": self.policy_opt.init(follower),
            "design_critic": self.critic_opt.init(design_critic),
            "control_critic": self.critic_opt.init({"control": critic["control"]}),
        }


def _adam(lr):
    return optax.adam(lr, b1=0.9, b2=0.999, eps=1e-8)


def _apply(opt, grads, opt_state, params):
    """One optimiser step on ``params`` as one flat vector (the optimisers are `optax.flatten`ed, so the same
    values): one fused update instead of one add per parameter leaf."""
    flat, unravel = ravel_pytree(params)
    updates, opt_state = opt.update(ravel_pytree(grads)[0], opt_state, flat)
    return unravel(flat + updates), opt_state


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


# ---------------------------------------------------------------------------------------------- Stackelberg


def _leader_minibatch(learner: Learner, params, opt, lb: LeaderBatch, idx, epoch, num_skel, shared_linearisation=True):
    """One leader minibatch: a design-critic step, then the (implicit-gradient) leader step (docs/algorithm.md, the
    update: order of minibatches).

    The control network is linearised once for v, the cross term and the Fisher (`sb.shared_follower_linearisation`;
    ``shared_linearisation=False``: once for the log-probs and once more for the Fisher, the same math). With
    ``cg_warm_start`` and ``opt["cg_x0"]`` present (the leader scan carries it), CG starts from it and the
    minibatch's solution s replaces it (docs/algorithm.md, the leader's CG solve)."""
    cfg = learner.config
    leader, follower, critic = params
    m = cfg.follower_samples
    ep_mask = lb.mask[idx]
    obs_d = _take(lb.design_obs, idx)
    act_d = _take(lb.design_action, idx)
    t_d = lb.design_old_logp.shape[1]
    d_mask = jnp.broadcast_to(ep_mask[:, None], (idx.shape[0], t_d))

    # the design critics and the leader's log-probs are differentiated in reverse mode alone (fused blocks may serve)
    reverse = _reverse_only(learner).networks

    # (a) one critic step on the design states, skeleton + attribute critics only
    dcrit = {k: critic[k] for k in ("skeleton", "attribute")}

    def critic_loss(dc):
        return value_loss(design_values(reverse, dc, obs_d, num_skel), lb.design_target[idx], d_mask)

    vloss, g = jax.value_and_grad(critic_loss)(dcrit)
    dcrit, opt_dc = _apply(learner.critic_opt, g, opt["design_critic"], dcrit)

    # (b) the leader step with the epoch's block of m paired follower samples
    sidx = jax.lax.dynamic_slice_in_dim(lb.sample_idx[idx], epoch * m, m, axis=1)  # [E_b, m]
    obs_f = _take(lb.samples.obs, sidx)
    ctrl_f = lb.samples.control[sidx]
    f_mask = jnp.broadcast_to(ep_mask[:, None], (idx.shape[0], m))
    batch = sb.StackelbergBatch(
        leader_old_logp=lb.design_old_logp[idx],
        leader_adv=lb.design_adv[idx],
        leader_mask=d_mask,
        follower_old_logp=lb.samples.old_logp[sidx],
        follower_adv=lb.samples.adv[sidx],
        follower_mask=f_mask,
        episode_mask=ep_mask,
    )
    flat_obs_f = _flat2(obs_f)

    def leader_logp(theta_l):
        return design_logp(reverse, theta_l, obs_d, act_d, num_skel)

    def follower_logp(theta_f):
        return control_logp(learner.networks, theta_f, flat_obs_f, _flat2(ctrl_f)).reshape(f_mask.shape)

    # with fused blocks (or fused_jvp) the shared Gauss-Newton linearisation takes J u from forward-mode kernels
    # and Jᵀ from `reverse` (fused kernels or XLA's blocks, `sb.linearise_dist`); other curvatures keep XLA's
    fused_fisher = (cfg.fused_blocks or cfg.fused_jvp) and cfg.curvature == "fisher" and shared_linearisation
    forward = learner.networks.fused("forward", cfg.fused_tile_rows) if fused_fisher else learner.networks

    def follower_dist(theta_f, networks=forward):
        mean, log_std = nets.control_dist(networks, theta_f, *graph(flat_obs_f))
        node_mask = flat_obs_f.node_mask & f_mask.reshape(-1)[:, None]
        return mean, log_std, node_mask

    def follower_logp_of_dist(mean, log_std):
        return nets.gaussian_log_prob(mean, log_std, _flat2(ctrl_f), flat_obs_f.node_mask).reshape(f_mask.shape)

    x0 = opt.get("cg_x0") if cfg.cg_warm_start else None
    g_lead, sm, s = sb.implicit_leader_gradient(
        leader,
        follower,
        batch,
        leader_logp,
        follower_logp,
        follower_dist,
        clip=cfg.clip,
        damping=cfg.effective_damping,
        curvature=cfg.curvature,
        cg_max_iters=cfg.cg_max_iters,
        gradient_ratio_limit=-1.0 if cfg.gradient_ratio_limit is None else cfg.gradient_ratio_limit,  # <= 0: off
        s_gradient_limit=-1.0 if cfg.s_gradient_limit is None else cfg.s_gradient_limit,
        cg_rtol=cfg.cg_rtol,
        cg_atol=cfg.cg_atol,
        follower_logp_of_dist=follower_logp_of_dist if shared_linearisation else None,
        cg_x0=x0,
        cg_preconditioner=cfg.cg_preconditioner,
        cg_probes=cfg.cg_probes,
        return_solution=True,
        follower_dist_reverse=functools.partial(follower_dist, networks=reverse) if fused_fisher else None,
    )
    leader, opt_l = _apply(learner.policy_opt, g_lead, opt["leader"], leader)
    critic = {**critic, **dcrit}
    opt = {**opt, "leader": opt_l, "design_critic": opt_dc, **({} if x0 is None else {"cg_x0": s})}
    sm = {**sm, "design_value_loss": vloss, "leader_grad_norm": sb.tree_norm(g_lead)}
    return (leader, follower, critic), opt, sm


def _follower_minibatch(learner: Learner, params, opt, fb: FollowerBatch, idx):
    """One follower minibatch of control transitions: control-critic step + clipped PPO step (docs/algorithm.md, the
    clipped surrogates)."""
    cfg = learner.config
    leader, follower, critic = params
    obs = _take(fb.obs, idx)
    mask = fb.mask[idx]

    def critic_loss(cc):
        return value_loss(nets.stage_value(learner.networks, cc, CONTROL, *graph(obs)), fb.target[idx], mask)

    ccrit = {"control": critic["control"]}
    vloss, g = jax.value_and_grad(critic_loss)(ccrit)
    new_cc, opt_cc = _apply(learner.critic_opt, g, opt["control_critic"], ccrit)

    def policy_loss(f):
        lp = control_logp(learner.networks, f, obs, fb.control[idx])
        return clipped_surrogate(lp, fb.old_logp[idx], fb.adv[idx], mask, cfg.clip), lp

    (ploss, lp), g = jax.value_and_grad(policy_loss, has_aux=True)(follower)
    follower, opt_f = _apply(learner.policy_opt, g, opt["follower"], follower)
    critic = {**critic, "control": new_cc["control"]}
    opt = {**opt, "follower": opt_f, "control_critic": opt_cc}
    met = {
        "follower_ppo_loss": ploss,
        "control_value_loss": vloss,
        "follower_grad_norm": sb.tree_norm(g),
        **{f"follower_ppo_{k}": v for k, v in ratio_metrics(lp, fb.old_logp[idx], mask, cfg.clip).items()},
    }
    return (leader, follower, critic), opt, met


def sppo_update(learner: Learner, params, opt, fb: FollowerBatch, lb: LeaderBatch, key, num_skel: int):
    """Stackelberg PPO (or decoupled PPO when damping = inf): ``num_epochs`` x (leader phase, follower phase). With
    ``node_buckets`` each minibatch's per-node layers run on its real nodes only, packed at the smallest bucket of
    tokens per state that holds them (`_leader_buckets`, `_follower_buckets`, `compact`)."""
    cfg = learner.config
    e_cap = lb.mask.shape[0]
    per = cfg.leader_episodes_per_minibatch
    n_l = max(1, math.ceil(e_cap / per))
    m_slots = fb.mask.shape[0]
    mb = min(cfg.minibatch_size, m_slots)
    n_f = max(1, m_slots // mb)
    # whole minibatches only, the remainder is dropped (docs/algorithm.md, the clipped surrogates)
    n_valid_f = jnp.sum(fb.mask) // mb
    sizes = cp.bucket_sizes(cfg.node_buckets, fb.obs.node_mask.shape[-1])

    flat, unravel = ravel_pytree(params)  # the scans carry one parameter vector (`_on_flat`)

    def epoch(carry, xs):
        flat, opt = carry
        k, ek = xs
        k_ep, k_f = jax.random.split(ek)
        ep_perm = _valid_first_perm(k_ep, lb.mask)
        ep_perm = jnp.concatenate([ep_perm, jnp.full((n_l * per - e_cap,), e_cap, ep_perm.dtype)])
        lbp = lb.pad_one()  # pad index e_cap -> an invalid episode slot (mask False)
        leader_steps, leader_branch = _leader_buckets(learner, lbp, k, num_skel, sizes)
        ep_blocks = ep_perm.reshape(n_l, per)  # each leader minibatch's episodes
        # every minibatch's bucket at once: one batched statistic per epoch instead of one per minibatch
        leader_branches = jax.vmap(leader_branch)(ep_blocks)

        def leader_step(c, xs):
            idx, branch = xs
            steps = _on_flat(leader_steps(idx), unravel)
            p, o, met = _run_if(learner, jnp.any(lbp.mask[idx]), steps, *c, branch)
            return (p, o), met

        x0 = {"cg_x0": jax.tree.map(jnp.zeros_like, unravel(flat)[1])} if cfg.cg_warm_start else {}  # CG's start
        (flat, opt), lmet = jax.lax.scan(leader_step, (flat, {**opt, **x0}), (ep_blocks, leader_branches))
        opt = {k2: v for k2, v in opt.items() if k2 != "cg_x0"}
        perm = _valid_first_perm(k_f, fb.mask)
        follower_steps, follower_branch = _follower_buckets(_reverse_only(learner), sizes, fb)
        blocks = perm[: n_f * mb].reshape(n_f, mb)  # each follower minibatch's transitions
        # every minibatch's bucket at once: one batched statistic per epoch instead of one per minibatch
        branches = jax.vmap(follower_branch)(blocks)

        def follower_step(c, xs):
            j, idx, branch = xs
            # beyond the whole minibatches: skipped
            steps = _on_flat(follower_steps(idx), unravel)
            p, o, met = _run_if(learner, j < n_valid_f, steps, *c, branch)
            return (p, o), met

        (flat, opt), fmet = jax.lax.scan(follower_step, (flat, opt), (jnp.arange(n_f), blocks, branches))
        # the leader metrics of the last non-empty minibatch (docs/algorithm.md, the leader's Stackelberg gradient);
        # follower: mean over active
        last = jnp.maximum(jnp.sum(jnp.any(lbp.mask[ep_blocks], axis=1)) - 1, 0)
        met = {k2: v[last] for k2, v in lmet.items()}
        act = (jnp.arange(n_f) < n_valid_f).astype(jnp.float32)
        met.update({k2: jnp.sum(v * act) / jnp.maximum(jnp.sum(act), 1.0) for k2, v in fmet.items()})
        return (flat, opt), met

    keys = jax.random.split(key, cfg.num_epochs)
    (flat, opt), met = jax.lax.scan(epoch, (flat, opt), (jnp.arange(cfg.num_epochs), keys))
    met = jax.tree.map(lambda x: x[-1], met)  # the last epoch's metrics, as the reference logs them
    met["leader_episodes"] = jnp.sum(lb.mask).astype(jnp.float32)
    met["follower_minibatches"] = n_valid_f.astype(jnp.float32)
    return unravel(flat), opt, met


def _on_flat(steps, unravel):
    """``steps`` (a minibatch step, or a grid of them, `_run_if`) on the parameters as one flat vector: each step
    unravels it, runs, and ravels what it returns. The scans then carry one array instead of every parameter leaf,
    so a minibatch writes its parameters back in a few kernels instead of one or more per leaf (the optimisers'
    states are flat already, `Learner.create`); the values are the same, ravelling only moves them."""
    if callable(steps):

        def run(flat, opt):
            p, o, met = steps(unravel(flat), opt)
            return ravel_pytree(p)[0], o, met

        return run
    return [_on_flat(s, unravel) for s in steps]


def _bucket_steps(learner: Learner, sizes: tuple, step, scopes: tuple = (), metric: str = "tokens_per_state") -> list:
    """One minibatch step per token bucket in ``sizes``, for `_run_if`: ``step(learner_k, params, opt)`` with the
    networks packed at ``k`` real nodes per state (`Networks.with_tokens`; in tiles where `tiled`), under the named
    scope ``nodes{k}`` (the cost model's name for a bucket, experiments/cost.py), its metrics with ``k`` as
    ``metric`` (the bucket a minibatch took: which rows per state real designs need); with one size (buckets off)
    today's step alone. Each under the named ``scopes``, outermost first."""

    def one(k):
        def run(p, o):
            if len(sizes) == 1:
                return step(learner, p, o)
            with jax.named_scope(f"nodes{k}"):
                networks = learner.networks.with_tokens(k, tiled(learner.config))
                p, o, met = step(dataclasses.replace(learner, networks=networks), p, o)
                return p, o, {**met, metric: jnp.asarray(k, jnp.float32)}

        for scope in reversed(scopes):
            run = jax.named_scope(scope)(run)
        return run

    return [one(k) for k in sizes]


def _leader_buckets(learner: Learner, lbp: LeaderBatch, epoch, num_skel: int, sizes: tuple):
    """(steps(idx), branch(idx)) of the leader minibatch of episodes ``idx`` (valid ones first) for `_run_if`: a
    grid of steps, one per episode bucket (``leader_episode_buckets`` and the full minibatch; the step on the first
    c episodes of ``idx``, under the named scope ``episodes{c}``) and token bucket in ``sizes``; and the branch: the
    smallest episode bucket holding the minibatch's valid episodes, then the smallest token bucket holding the real
    nodes of each state array its networks see on those c episodes -- the skeleton states, the attribute states and
    this epoch's paired follower samples (which the CG's Fisher reads too). Every loss of the step is a mean over
    the valid episodes, so each bucket computes the full minibatch's update. Both off: today's step, still under
    ``episodes{c}``, and no branch."""
    m = learner.config.follower_samples
    per = learner.config.leader_episodes_per_minibatch
    episodes = cp.bucket_sizes(learner.config.leader_episode_buckets, per)

    def steps(idx):
        def at(c):
            step = lambda lr, p, o: _leader_minibatch(lr, p, o, lbp, idx[:c], epoch, num_skel)  # noqa: E731
            return _bucket_steps(learner, sizes, step, ("leader_minibatch", f"episodes{c}"), "leader_tokens_per_state")

        grid = [at(c) for c in episodes]
        return grid[0][0] if len(episodes) == len(sizes) == 1 else grid

    tokens_per_state = _tokens_per_state(learner.config)

    def tokens(sub):
        design = lbp.design_obs.node_mask[sub]
        sidx = jax.lax.dynamic_slice_in_dim(lbp.sample_idx[sub], epoch * m, m, axis=1)
        samples = lbp.samples.obs.node_mask[sidx]
        return cp.bucket_index(sizes, tokens_per_state(design[:, :num_skel], design[:, num_skel:], samples))

    def branch(idx):
        if len(episodes) == len(sizes) == 1:
            return None
        e = cp.bucket_index(episodes, jnp.sum(lbp.mask[idx]))
        k = jnp.stack([tokens(idx[:c]) for c in episodes])[e] if len(sizes) > 1 else jnp.zeros((), jnp.int32)
        return e, k

    return steps, branch


def _reverse_only(learner: Learner) -> Learner:
    """``learner`` for networks that are differentiated in reverse mode alone: with ``fused_blocks`` their blocks
    as fused kernels (`Networks.fused`, with node buckets on `compact.tile_layout`'s tiles; where forward mode
    runs, as in the follower's linearisation for the leader's CG, the forward-mode twins serve instead,
    `_leader_minibatch`)."""
    if not learner.config.fused_blocks:
        return learner
    return dataclasses.replace(learner, networks=learner.networks.fused("reverse", learner.config.fused_tile_rows))


def tiled(config) -> bool:
    """Whether a minibatch's networks pack its real nodes in `compact.tile_layout`'s tiles: the "tiles" token
    layout, or any fused kernels (``fused_blocks``, ``fused_jvp``), which run on tiles, as do XLA's blocks beside
    them."""
    return config.fused_blocks or config.fused_jvp or config.token_layout == "tiles"


def _tokens_per_state(config):
    """The statistic that picks a minibatch's token bucket: the rows per state of `compact.tile_layout` when the
    networks use tiles (`tiled`), else the mean real nodes per state (`compact.tokens_per_state`)."""
    return cp.tiled_tokens_per_state if tiled(config) else cp.tokens_per_state


def _follower_buckets(learner: Learner, sizes: tuple, fb: FollowerBatch):
    """(steps(idx), branch(idx)) of the follower minibatch of transitions ``idx`` for `_run_if`, as
    `_leader_buckets`: one step per token bucket, and the smallest bucket holding the minibatch's real nodes (a
    tuple of one index). One bucket (off): today's step, and no branch (None)."""

    def steps(idx):
        step = lambda lr, p, o: _follower_minibatch(lr, p, o, fb, idx)  # noqa: E731
        return _bucket_steps(learner, sizes, step, ("follower_minibatch",), "follower_tokens_per_state")

    if len(sizes) == 1:
        return lambda idx: steps(idx)[0], lambda idx: None
    tokens = _tokens_per_state(learner.config)
    return steps, lambda idx: (cp.bucket_index(sizes, tokens(fb.obs.node_mask[idx])),)


def _grid(steps, depth: int):
    """(steps in row-major order, grid shape) of a nested list of steps ``depth`` deep."""
    if depth == 0:
        return [steps], ()
    rows = [_grid(s, depth - 1) for s in steps]
    return [f for flat, _ in rows for f in flat], (len(steps), *rows[0][1])


def _run_if(learner: Learner, run, step, params, opt, branch=None):
    """``step(params, opt) -> (params, opt, metrics)`` where ``run`` holds, else params and opt unchanged and zero
    metrics, as a `lax.cond`: a skipped minibatch (an empty leader minibatch, a follower or BodyGen minibatch past
    the batch's whole minibatches) costs nothing. Under the named seed axis the branch runs when any seed needs it,
    and a seed that does not keeps its parameters and optimiser state (an Adam step on zero gradients would not).

    ``step`` may be a grid of steps (nested lists, one level per bucket axis: episodes, tokens), of which
    ``branch`` (one index per axis) picks one, all in one `lax.switch` with the skip; under the seed axis each
    axis's index is the largest over the running seeds, so the switch stays a switch and every running seed's
    minibatch fits."""

    def go(one):
        def run_one(args):
            p2, o2, m2 = one(*args)
            if learner.seed_axis is None:
                return p2, o2, m2
            return tree_where(run, (p2, o2, m2), (*args, jax.tree.map(jnp.zeros_like, m2)))

        return run_one

    if branch is None:
        return jax.lax.cond(_any_seed(learner, run), go(step), _skipped(step), (params, opt))
    steps, shape = _grid(step, len(branch))
    index = jnp.where(run, jnp.stack([jnp.asarray(b, jnp.int32) for b in branch]), 0)
    if learner.seed_axis is not None:
        index = jax.lax.pmax(index, learner.seed_axis)
    strides = [math.prod(shape[i + 1 :]) for i in range(len(shape))]
    flat = sum(index[i] * s for i, s in enumerate(strides))
    branches = [_skipped(steps[-1]), *map(go, steps)]
    return jax.lax.switch(jnp.where(_any_seed(learner, run), flat + 1, 0), branches, (params, opt))


def _skipped(step):
    """`_run_if`'s skip branch: ``(params, opt)`` unchanged and zero metrics shaped as ``step``'s."""

    def skip(args):
        shapes = jax.eval_shape(lambda a: step(*a)[2], args)
        return (*args, jax.tree.map(lambda s: jnp.zeros(s.shape, s.dtype), shapes))

    return skip


# ---------------------------------------------------------------------------------------------- BodyGen


def _stage_adam_step(lr, max_norm, grads: dict, states: dict, params: dict, present: dict):
    """One step of BodyGen's single Adam over stage sub-networks {name: params}: the gradients clipped jointly to
    global norm ``max_norm`` (docs/algorithm.md, the BodyGen baseline update), then each sub-network with
    ``present[name]`` takes its own Adam step (own moments and step count); the others keep parameters and state
    (PyTorch Adam on `grad is None`). Each sub-network's Adam runs on its parameters as one flat vector (as
    `optax.flatten`)."""
    flat_g = {k: ravel_pytree(grads[k])[0] for k in params}
    flat_g, _ = optax.clip_by_global_norm(max_norm).update(flat_g, optax.EmptyState())
    new_p, new_s = {}, {}
    for k in params:
        flat_p, unravel = ravel_pytree(params[k])
        upd, st = _adam(lr).update(flat_g[k], states[k], flat_p)
        on = present[k]
        new_p[k] = unravel(jnp.where(on, flat_p + upd, flat_p))
        new_s[k] = tree_where(on, st, states[k])
    return new_p, new_s


@struct.dataclass
class DesignTransitions:
    """The leader batch's design transitions, flat [E * T_d] (BodyGen mixes them with the control ones)."""

    obs: Observation
    action: object  # Action
    old_logp: jax.Array
    adv: jax.Array
    target: jax.Array
    mask: jax.Array

    @classmethod
    def of(cls, lb: LeaderBatch) -> "DesignTransitions":
        t_d = lb.design_old_logp.shape[1]
        return cls(
            obs=_flat2(lb.design_obs),
            action=_flat2(lb.design_action),
            old_logp=lb.design_old_logp.reshape(-1),
            adv=lb.design_adv.reshape(-1),
            target=lb.design_target.reshape(-1),
            mask=jnp.repeat(lb.mask, t_d),
        )


@struct.dataclass
class MixedMinibatch:
    """One BodyGen minibatch of ``mb`` slots: slot i is design transition ``di[i]`` where ``dm[i]``, control
    transition ``ci[i]`` where ``cm[i]``, padding where neither."""

    design_obs: Observation
    design_action: object
    control_obs: Observation
    control: jax.Array
    dm: jax.Array
    cm: jax.Array
    old_logp: jax.Array
    adv: jax.Array
    target: jax.Array


def design_first_minibatch(dperm, cperm, d_mask, c_mask, j, mb: int):
    """Minibatch ``j`` of BodyGen's design-first order (docs/algorithm.md, the BodyGen baseline): the valid design
    transitions (in ``dperm`` order) followed by the valid control transitions (``cperm`` order), cut into
    minibatches of ``mb``. Returns (in_design [mb], design index [mb], control index [mb], design mask [mb],
    control mask [mb])."""
    n_design = jnp.sum(d_mask)
    pos = j * mb + jnp.arange(mb)
    in_d = pos < n_design
    di = dperm[jnp.clip(pos, 0, d_mask.shape[0] - 1)]
    ci = cperm[jnp.clip(pos - n_design, 0, c_mask.shape[0] - 1)]
    return in_d, di, ci, in_d & d_mask[di], ~in_d & c_mask[ci]


def _mixed_minibatch(design: DesignTransitions, fb: FollowerBatch, dperm, cperm, j, mb: int) -> MixedMinibatch:
    _, di, ci, dm, cm = design_first_minibatch(dperm, cperm, design.mask, fb.mask, j, mb)
    return MixedMinibatch(
        design_obs=_take(design.obs, di),
        design_action=_take(design.action, di),
        control_obs=_take(fb.obs, ci),
        control=fb.control[ci],
        dm=dm,
        cm=cm,
        old_logp=jnp.where(dm, design.old_logp[di], fb.old_logp[ci]),
        adv=jnp.where(dm, design.adv[di], fb.adv[ci]),
        target=jnp.where(dm, design.target[di], fb.target[ci]),
    )


def _design_logp(net, leader, mm: MixedMinibatch):
    """Per-slot design log-probs [mb], each state through its own stage's policy sub-network."""
    obs = mm.design_obs
    lp = jnp.zeros(obs.stage.shape, net.dtype)
    for s in (SKELETON, ATTRIBUTE):
        lp = jnp.where(obs.stage == s, nets.stage_log_prob(net, leader, s, obs, mm.design_action), lp)
    return lp


def _design_values(net, critic, mm: MixedMinibatch):
    """Per-slot design values [mb], each state through its own stage's critic sub-network."""
    obs = mm.design_obs
    v = jnp.zeros(obs.stage.shape, net.dtype)
    for s in (SKELETON, ATTRIBUTE):
        v = jnp.where(obs.stage == s, nets.stage_value(net, critic, s, *graph(obs)), v)
    return v


def _bodygen_policy_loss(policy, learner: Learner, mm: MixedMinibatch, design: bool):
    """BodyGen's joint clipped PPO loss over the design and control slots; ``design`` (static) False: the
    control slots only, for minibatches without design states. Returns (loss, (logp, mask))."""
    leader, follower = policy
    lp = control_logp(learner.networks, follower, mm.control_obs, mm.control)
    if design:
        lp = jnp.where(mm.dm, _design_logp(learner.networks, leader, mm), lp)
    mask = mm.dm | mm.cm
    return clipped_surrogate(lp, mm.old_logp, mm.adv, mask, learner.config.clip), (lp, mask)


def _bodygen_critic_loss(critic, learner: Learner, mm: MixedMinibatch, design: bool):
    """The joint value loss of all critics over the design and control slots (``design`` as in
    `_bodygen_policy_loss`)."""
    v = nets.stage_value(learner.networks, critic, CONTROL, *graph(mm.control_obs))
    if design:
        v = jnp.where(mm.dm, _design_values(learner.networks, critic, mm), v)
    return value_loss(v, mm.target, mm.dm | mm.cm)


def _bodygen_grads(learner: Learner, params, mm: MixedMinibatch, design: bool):
    """(value loss, critic grads, policy loss, (logp, mask), policy grads) of one minibatch; with ``design``
    False the design sub-networks get exact zero gradients."""
    leader, follower, critic = params
    vloss, gc = jax.value_and_grad(_bodygen_critic_loss)(critic, learner, mm, design)
    (ploss, aux), gp = jax.value_and_grad(_bodygen_policy_loss, has_aux=True)((leader, follower), learner, mm, design)
    return vloss, gc, ploss, aux, gp


@jax.named_scope("bodygen_minibatch")
def _bodygen_minibatch(learner: Learner, params, opt, mm: MixedMinibatch):
    """One BodyGen step: a joint critic step and a joint policy step. Stage sub-networks without states in this
    minibatch take no step at all (the reference runs only the sub-networks of the stages present, so the others
    get no gradient and Adam skips them); their gradients are exactly 0 here, so the joint clip over all equals
    the clip over those present.

    The design sub-networks run only in minibatches holding design states (any seed's, under the seed axis; a
    seed without them masks the terms by ``dm``): one `lax.cond` around both gradient computations, outside
    autodiff, because differentiating through a cond stores the residuals of both branches, and the skipped
    branch would still write the design networks' residuals as zeros (docs/performance.md, what moved it)."""
    cfg = learner.config
    leader, follower, critic = params
    with jax.named_scope("design_states"):  # the cost model's name for this cond (experiments/cost.py)
        vloss, gc, ploss, (lp, mask), gp = jax.lax.cond(
            _any_seed(learner, jnp.any(mm.dm)),
            lambda p: _bodygen_grads(learner, p, mm, design=True),
            lambda p: _bodygen_grads(learner, p, mm, design=False),
            params,
        )
    stage = mm.design_obs.stage
    present = {
        "skeleton": jnp.any(mm.dm & (stage == SKELETON)),
        "attribute": jnp.any(mm.dm & (stage == ATTRIBUTE)),
        "control": jnp.any(mm.cm),
    }
    pol = {"skeleton": leader["skeleton"], "attribute": leader["attribute"], "control": follower["control"]}
    g_pol = {"skeleton": gp[0]["skeleton"], "attribute": gp[0]["attribute"], "control": gp[1]["control"]}
    new_pol, o_p = _stage_adam_step(cfg.policy_lr, cfg.max_grad_norm, g_pol, opt["policy"], pol, present)
    new_critic, o_c = _stage_adam_step(cfg.critic_lr, cfg.max_grad_norm, gc, opt["critic"], critic, present)
    params = (
        {"skeleton": new_pol["skeleton"], "attribute": new_pol["attribute"]},
        {"control": new_pol["control"]},
        new_critic,
    )
    met = {
        "bodygen_ppo_loss": ploss,
        "value_loss": vloss,
        "policy_grad_norm": sb.tree_norm(gp),
        **{f"ppo_{k}": v for k, v in ratio_metrics(lp, mm.old_logp, mask, cfg.clip).items()},
        "design_in_minibatch": jnp.sum(mm.dm).astype(learner.networks.dtype),
    }
    return params, {"policy": o_p, "critic": o_c}, met


def _bodygen_epoch(
    learner: Learner, design: DesignTransitions, fb: FollowerBatch, mb: int, n_mb: int, n_valid, carry, key, unravel
):
    """One optimisation epoch: fresh design and control orders, then ``n_mb`` minibatches, those past the
    batch's ``n_valid`` whole minibatches skipped. With ``node_buckets`` a minibatch's per-node layers run on its
    real nodes only (as `sppo_update`). The parameters travel as one flat vector (``unravel`` gives the pytree,
    `_on_flat`). Returns ((flat params, opt), metrics averaged over the active)."""
    kd, kc = jax.random.split(key)
    dperm = _valid_first_perm(kd, design.mask)
    cperm = _valid_first_perm(kc, fb.mask)
    learner, sizes = _reverse_only(learner), cp.bucket_sizes(learner.config.node_buckets, fb.obs.node_mask.shape[-1])
    tokens = _tokens_per_state(learner.config)

    def steps(j):
        step = lambda lr, p, o: _bodygen_minibatch(lr, p, o, _mixed_minibatch(design, fb, dperm, cperm, j, mb))  # noqa: E731
        one = _bucket_steps(learner, sizes, step)
        return one[0] if len(sizes) == 1 else one

    def branch(j):
        if len(sizes) == 1:
            return None
        _, di, ci, _, _ = design_first_minibatch(dperm, cperm, design.mask, fb.mask, j, mb)
        return (cp.bucket_index(sizes, tokens(design.obs.node_mask[di], fb.obs.node_mask[ci])),)

    branches = jax.vmap(branch)(jnp.arange(n_mb))  # every minibatch's bucket in one batched statistic

    def step(c, xs):
        j, b = xs
        p, o, met = _run_if(learner, j < n_valid, _on_flat(steps(j), unravel), *c, b)
        return (p, o), met

    carry, met = jax.lax.scan(step, carry, (jnp.arange(n_mb), branches))
    act = (jnp.arange(n_mb) < n_valid).astype(jnp.float32)
    return carry, {k: jnp.sum(v * act) / jnp.maximum(jnp.sum(act), 1.0) for k, v in met.items()}


def bodygen_update(learner: Learner, params, opt, fb: FollowerBatch, lb: LeaderBatch, key, num_skel: int):
    """The BodyGen baseline (docs/algorithm.md, the BodyGen baseline): joint PPO over design-first mixed
    minibatches, ``num_epochs`` epochs. Returns (params, opt, the last epoch's metrics)."""
    cfg = learner.config
    design = DesignTransitions.of(lb)
    n_slots = design.mask.shape[0] + fb.mask.shape[0]
    mb = min(cfg.minibatch_size, n_slots)
    n_mb = max(1, n_slots // mb)
    n_valid = (jnp.sum(design.mask) + jnp.sum(fb.mask)) // mb

    flat, unravel = ravel_pytree(params)

    def epoch(carry, k):
        return _bodygen_epoch(learner, design, fb, mb, n_mb, n_valid, carry, k, unravel)

    (flat, opt), met = jax.lax.scan(epoch, (flat, opt), jax.random.split(key, cfg.num_epochs))
    met = jax.tree.map(lambda x: x[-1], met)
    met["leader_episodes"] = jnp.sum(lb.mask).astype(jnp.float32)
    met["minibatches"] = n_valid.astype(jnp.float32)
    return unravel(flat), opt, met
