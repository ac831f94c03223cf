"""The jitted training loop: `make_train(config) -> Trainer` with `init(key)`, `update(state)` (one iteration:
rollout -> normalisers, values, advantages -> sppo/bodygen update) and `evaluate(state, key)`.

`Trainer.train_chunk` scans `updates_per_chunk` iterations in one XLA program; the host logs, evaluates and
checkpoints between chunks (Brax/PureJaxRL style). Seeds are a `jax.vmap` over the state (`Trainer.init_seeds`,
`Trainer.train_chunk_seeds`).
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
from flax import struct
from jax.flatten_util import ravel_pytree

import envs_mjx
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON
from sppo_jax import episodes
from sppo_jax import networks as nets
from sppo_jax.advantages import RunningNorm, gae, standardize
from sppo_jax.config import TrainConfig
from sppo_jax.rollout import RolloutCarry, empty_record, unroll
from sppo_jax.updates import (FollowerBatch, LeaderBatch, Learner, _control_logp, _design_logp, _design_values,
                              bodygen_update, sppo_update)


@struct.dataclass
class TrainState:
    leader: dict
    follower: dict
    critic: dict
    opt: dict
    obs_norm: RunningNorm
    design_ret_norm: RunningNorm
    control_ret_norm: RunningNorm
    carry: RolloutCarry
    rng: jax.Array
    update: jax.Array  # iterations done
    transitions: jax.Array  # env steps collected (float: may exceed int32)


@struct.dataclass
class LeaderEpisodes:
    """[E] episode slots for the leader, from either layout: normalised design observations, behaviour
    log-probs, returns, the update age of the design, and the follower samples as indices into ``samples``."""

    design_obs: object  # Observation [E, T_d]
    design_action: object  # Action [E, T_d]
    behaviour_logp: jax.Array  # [E, T_d] log-probs under the policy that sampled the design
    ret: jax.Array  # [E] design return (undiscounted, shifted control rewards)
    raw_ret: jax.Array
    length: jax.Array  # [E] control steps
    num_bodies: jax.Array
    age: jax.Array  # [E] updates since the design was sampled (0: by this update's policy)
    valid: jax.Array
    samples: FollowerBatch  # flat control transitions that ``sample_idx`` points into
    sample_idx: jax.Array  # [E, S]


def _flat(x):
    return x.reshape((-1,) + x.shape[2:])


def _fill_reservoirs(carry: RolloutCarry, flat_adv) -> RolloutCarry:
    """Lagged records: give every reservoir sample taken in this unroll its standardised GAE advantage."""
    def fill(rec):
        src = rec.sample_src
        new = jnp.where(src >= 0, flat_adv[jnp.maximum(src, 0)], rec.sample_adv)
        return rec.replace(sample_adv=new, sample_src=-jnp.ones_like(src))

    return carry.replace(record=fill(carry.record), finished=fill(carry.finished))


def _leader_metrics(ep: LeaderEpisodes, valid, d_adv, d_mask, lp_d, weight) -> dict:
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
        "leader/is_ess_fraction": some(w_sum ** 2 / jnp.maximum(jnp.sum(weight ** 2), 1e-30) / nf),
        "leader/staleness_kl": jnp.sum(jnp.where(d_mask, ep.behaviour_logp - lp_d, 0.0))
        / jnp.maximum(jnp.sum(d_mask), 1),
        "train/episode_return": some(mean(ep.raw_ret)),
        "train/episode_length": some(mean(ep.length.astype(f))),
        "train/episodes": n.astype(f),
        "design/num_bodies": some(mean(ep.num_bodies.astype(f))),
    }


def params_checksum(state: TrainState) -> jax.Array:
    """A scalar fingerprint of all network parameters (sum of |p| weighted by position in the flattened
    parameters), for run comparison. One fused reduction, not one per parameter array."""
    flat = ravel_pytree((state.leader, state.follower, state.critic))[0].astype(jnp.float32)
    return jnp.sum(jnp.abs(flat) * (1.0 + (jnp.arange(flat.shape[0]) % 7) / 7.0))


@dataclasses.dataclass(frozen=True)
class Trainer:
    config: TrainConfig
    env: envs_mjx.CoDesignEnv
    learner: Learner

    # ----------------------------------------------------------------------------------------- sizes

    @property
    def num_design(self) -> int:
        return self.env.config.num_skeleton_steps + 1

    @property
    def max_episode_steps(self) -> int:
        return self.num_design + self.env.config.max_control_steps

    @property
    def reference(self) -> bool:
        return self.config.episode_mode == "reference"

    @property
    def unroll_length(self) -> int:
        """Steps of one update's rollout: the reference sampler's static buffer, or the lagged unroll."""
        if self.reference:
            return episodes.buffer_length(self.config.env_share, self.max_episode_steps)
        return self.config.unroll_length

    @property
    def leader_capacity(self) -> int:
        """Episode slots of a leader batch: every episode the reference sampler can produce, or the lagged cap."""
        if self.reference:
            return episodes.capacity(self.config.env_share, self.config.num_envs, self.num_design)
        return self.config.lagged_leader_capacity

    @property
    def num_samples(self) -> int:
        return self.config.follower_samples * self.config.num_epochs

    @property
    def transitions_per_update(self) -> int:
        """Nominal transitions per update (the reference sampler collects at least this many; the metrics
        ``train/valid_transitions`` and ``train/transitions`` count the actual ones)."""
        if self.reference:
            return self.config.env_share * self.config.num_envs
        return self.config.num_envs * self.unroll_length

    # ----------------------------------------------------------------------------------------- init

    def _fresh_carry(self, key, num_envs: int | None = None, records: bool | None = None) -> RolloutCarry:
        b = num_envs or self.config.num_envs
        records = self.config.lagged if records is None else records
        states = jax.vmap(self.env.reset)(jax.random.split(key, b))
        one = jax.tree.map(lambda x: x[0], states.obs)
        recs = None
        if records:
            rec = empty_record(one, states.obs.nodes[0, :, 0], self.num_design, self.num_samples)
            recs = jax.tree.map(lambda x: jnp.broadcast_to(x, (b,) + x.shape), rec)
        k = self.unroll_length // self.max_episode_steps + 1
        trunc = jax.tree.map(lambda x: jnp.zeros((b, k) + x.shape, x.dtype), one)
        return RolloutCarry(env_state=states, record=recs, finished=recs, alive=jnp.ones((b,), bool),
                            count=jnp.zeros((b,), jnp.int32), trunc_obs=trunc, trunc_count=jnp.zeros((b,), jnp.int32),
                            dropped=jnp.zeros((), jnp.int32))

    def init(self, key) -> TrainState:
        k_net, k_env, k_run = jax.random.split(key, 3)
        leader, follower, critic = nets.init_params(self.learner.networks, k_net)
        d = self.env.obs_spec.feature_dim
        dtype = self.learner.networks.dtype
        return TrainState(
            leader=leader, follower=follower, critic=critic,
            opt=self.learner.init_opt_states(leader, follower, critic),
            obs_norm=RunningNorm.create(d, dtype), design_ret_norm=RunningNorm.create(1, dtype),
            control_ret_norm=RunningNorm.create(1, dtype), carry=self._fresh_carry(k_env), rng=k_run,
            update=jnp.zeros((), jnp.int32), transitions=jnp.zeros((), jnp.float32),
        )

    # ----------------------------------------------------------------------------------------- one update

    def _norm_obs(self, norm: RunningNorm, obs):
        return obs.replace(nodes=norm.normalize(obs.nodes, clip=self.config.obs_clip))

    def update(self, state: TrainState):
        """One iteration (spec §9.1 steps 1-2): sample, normalise, advantages, update. Returns (state, metrics)."""
        rng, k_reset, k_roll, k_learn = jax.random.split(state.rng, 4)
        with jax.named_scope("rollout"):  # scope names label the device profile (sppo bench --parts profile)
            carry, tr = self._collect(state, k_reset, k_roll)
        return self.learn(state.replace(rng=rng), carry, tr, k_learn)

    def learn(self, state: TrainState, carry: RolloutCarry, tr, key):
        """Everything of an iteration after the rollout ``tr`` [T, B]: normalisers, values, advantages, the
        leader's episodes and the sppo/bodygen update. Steps with ``valid`` False take part in nothing."""
        cfg = self.config
        k_plan, k_upd = jax.random.split(key)
        # 1. observation normaliser: all node rows of all states of this batch (spec §2, §5.4)
        rows = tr.obs.nodes.reshape(-1, tr.obs.nodes.shape[-1])
        row_mask = (tr.obs.node_mask & tr.valid[..., None]).reshape(-1)
        obs_norm = state.obs_norm.update(rows, row_mask)

        # 2. the follower batch: every control step, GAE advantages and lambda-return targets (spec §5)
        fb, control_ret_norm, adv_std = self._follower_batch(state, obs_norm, carry, tr)

        # 3. the leader's episodes with their whole returns, and the design advantages (spec §5 steps 4-6)
        if self.reference:
            ep = self._reference_episodes(tr, fb, k_plan)
        else:
            carry = _fill_reservoirs(carry, adv_std.reshape(-1))
            ep = self._lagged_episodes(state, obs_norm, carry)
        lb, design_ret_norm, lmet = self._leader_batch(state, ep)

        params = (state.leader, state.follower, state.critic)
        upd = bodygen_update if cfg.method == "bodygen" else sppo_update
        with jax.named_scope("learn"):
            (leader, follower, critic), opt, umet = upd(self.learner, params, state.opt, fb, lb, k_upd,
                                                        self.env.config.num_skeleton_steps)

        n_valid = jnp.sum(tr.valid)
        new = state.replace(leader=leader, follower=follower, critic=critic, opt=opt, obs_norm=obs_norm,
                            design_ret_norm=design_ret_norm, control_ret_norm=control_ret_norm, carry=carry,
                            update=state.update + 1, transitions=state.transitions + n_valid.astype(jnp.float32))
        metrics = {
            **{f"update/{k}": v for k, v in umet.items()}, **lmet,
            "train/episodes_dropped": carry.dropped.astype(jnp.float32),
            "train/step_reward": jnp.sum(jnp.where(tr.valid, tr.raw_reward, 0.0)) / jnp.maximum(n_valid, 1),
            "train/valid_transitions": n_valid.astype(jnp.float32),
            "train/transitions": new.transitions,
        }
        metrics["params_checksum"] = params_checksum(new)
        return new, metrics

    def _collect(self, state: TrainState, k_reset, k_roll):
        """This update's rollout. Reference sampler: every env from the initial body until its share is full;
        lagged: the envs go on from the carry for ``unroll_length`` steps."""
        cfg = self.config
        carry = state.carry
        if self.reference:
            carry = self._fresh_carry(k_reset)
        else:
            carry = carry.replace(finished=carry.finished.replace(valid=jnp.zeros_like(carry.finished.valid)))
        carry = carry.replace(trunc_count=jnp.zeros_like(carry.trunc_count), dropped=jnp.zeros_like(carry.dropped),
                              count=jnp.zeros_like(carry.count))
        return unroll(self.env, self.learner.networks, state.leader, state.follower, state.obs_norm, carry, k_roll,
                      self.unroll_length, cfg.reward_shift, cfg.obs_clip,
                      share=cfg.env_share if self.reference else None, update=state.update,
                      loop=cfg.rollout_loop if self.reference else "scan")

    def _follower_batch(self, state: TrainState, obs_norm: RunningNorm, carry: RolloutCarry, tr):
        """Control values (normalised units x sigma_C), bootstraps at truncations and at the unroll end, GAE, the
        control return normaliser and the flat follower batch. Returns (batch, control_ret_norm, adv [T, B])."""
        cfg, net = self.config, self.learner.networks
        b = tr.valid.shape[1]
        nobs = self._norm_obs(obs_norm, tr.obs)
        sig_c = state.control_ret_norm.scale()[0]
        value_fn = lambda o: nets.stage_value(net, state.critic, CONTROL, *self._graph(self._norm_obs(obs_norm, o)))
        v = nets.stage_value(net, state.critic, CONTROL, *self._graph(nobs)) * sig_c  # [T, B]
        v_trunc = value_fn(carry.trunc_obs) * sig_c  # [B, K]
        v_last = value_fn(carry.env_state.obs) * sig_c  # [B]
        is_ctrl = (tr.obs.stage == CONTROL) & tr.valid
        k_idx = jnp.clip(jnp.cumsum(tr.truncated, axis=0) - 1, 0, v_trunc.shape[1] - 1)  # which truncation
        v_at_trunc = jax.vmap(lambda kk: v_trunc[jnp.arange(b), kk])(k_idx)  # [T, B]
        next_v = jnp.concatenate([v[1:], v_last[None]], axis=0)
        next_v = jnp.where(tr.truncated, v_at_trunc, jnp.where(tr.done, 0.0, next_v))
        adv = gae(tr.reward, v, next_v, tr.terminated, tr.done, is_ctrl, cfg.gamma, cfg.gae_lambda)
        ret_c = v + adv
        control_ret_norm = state.control_ret_norm.update(ret_c.reshape(-1, 1), is_ctrl.reshape(-1))
        tgt_c = ret_c / control_ret_norm.scale()[0]
        adv_std = standardize(adv, is_ctrl)
        f_obs = jax.tree.map(_flat, nobs)
        control = _flat(tr.action.control)
        fb = FollowerBatch(obs=f_obs, control=control, old_logp=self._control_logp(state.follower, f_obs, control),
                           adv=_flat(adv_std), target=_flat(tgt_c), mask=_flat(is_ctrl))
        return fb, control_ret_norm, adv_std

    def _reference_episodes(self, tr, fb: FollowerBatch, key) -> "LeaderEpisodes":
        """The reference sampler's complete episodes; their follower samples index the follower batch itself."""
        env_cfg = self.env.config
        ep = episodes.complete_episodes(
            tr.obs.stage, tr.done, tr.valid, tr.reward, tr.raw_reward, tr.obs.node_mask, key,
            num_design=self.num_design, capacity=self.leader_capacity, num_samples=self.num_samples,
            max_control_steps=env_cfg.max_control_steps)
        take = lambda x: _flat(x)[ep.design_idx]  # noqa: E731  ([T, B, ...] batch arrays)
        return LeaderEpisodes(
            design_obs=jax.tree.map(lambda x: x[ep.design_idx], fb.obs), design_action=jax.tree.map(take, tr.action),
            behaviour_logp=take(tr.logp), ret=ep.ret, raw_ret=ep.raw_ret, length=ep.length,
            num_bodies=ep.num_bodies, age=jnp.zeros_like(ep.length), valid=ep.valid, samples=fb,
            sample_idx=ep.sample_idx)

    def _lagged_episodes(self, state: TrainState, obs_norm: RunningNorm, carry: RolloutCarry) -> "LeaderEpisodes":
        """The episodes that finished in this unroll (at most one per env), from the envs' records."""
        fin = carry.finished
        e_cap = self.leader_capacity
        ep = jax.tree.map(lambda x: x[jnp.argsort(~fin.valid, stable=True)[:e_cap]], fin)  # valid first
        s_obs = self._norm_obs(obs_norm, jax.tree.map(_flat, ep.sample_obs))
        s_control = _flat(ep.sample_control)
        n_s = self.num_samples
        samples = FollowerBatch(obs=s_obs, control=s_control,
                                old_logp=self._control_logp(state.follower, s_obs, s_control),
                                adv=_flat(ep.sample_adv), target=jnp.zeros_like(_flat(ep.sample_adv)),
                                mask=jnp.repeat(ep.valid, n_s))
        return LeaderEpisodes(
            design_obs=self._norm_obs(obs_norm, ep.design_obs), design_action=ep.design_action,
            behaviour_logp=ep.design_logp, ret=ep.ret, raw_ret=ep.raw_ret, length=ep.length,
            num_bodies=ep.num_bodies, age=state.update - ep.born, valid=ep.valid, samples=samples,
            sample_idx=jnp.arange(e_cap * n_s, dtype=jnp.int32).reshape(e_cap, n_s))

    def _leader_batch(self, state: TrainState, ep: "LeaderEpisodes"):
        """Design values, the design return normaliser, standardised design advantages (lagged-is: times the
        truncated importance weight) and the "old" log-probs after the normaliser update (spec §5, §7.1).
        Returns (LeaderBatch, design_ret_norm, metrics)."""
        cfg = self.config
        num_skel = self.env.config.num_skeleton_steps
        valid = ep.valid
        if cfg.episode_mode == "lagged-is" and cfg.leader_max_age is not None:
            valid = valid & (ep.age <= cfg.leader_max_age)
        e_cap, t_d = ep.behaviour_logp.shape
        sig_d = state.design_ret_norm.scale()[0]
        v_d = self._design_values(state.critic, ep.design_obs, num_skel) * sig_d  # [E, T_d]
        g = jnp.broadcast_to(ep.ret[:, None], (e_cap, t_d))
        d_mask = jnp.broadcast_to(valid[:, None], (e_cap, t_d))
        design_ret_norm = state.design_ret_norm.update(g.reshape(-1, 1), d_mask.reshape(-1))
        d_adv = standardize(g - v_d, d_mask)
        lp_d = self._design_logp(state.leader, ep.design_obs, ep.design_action, num_skel)
        # pi_now / pi_behaviour of the whole design (all its design steps), truncated (lagged-is)
        log_w = jnp.sum(jnp.where(d_mask, lp_d - ep.behaviour_logp, 0.0), axis=1)
        weight = jnp.minimum(cfg.leader_is_clip, jnp.exp(jnp.minimum(log_w, 30.0)))
        weight = jnp.where(valid, weight, 0.0)
        samples = ep.samples
        if cfg.episode_mode == "lagged-is":
            samples = samples.replace(adv=samples.adv * jnp.repeat(weight, self.num_samples))
            lb_adv = d_adv * weight[:, None]
        else:
            lb_adv = d_adv
        lb = LeaderBatch(design_obs=ep.design_obs, design_action=ep.design_action, design_old_logp=lp_d,
                         design_adv=lb_adv, design_target=g / design_ret_norm.scale()[0], samples=samples,
                         sample_idx=ep.sample_idx, mask=valid)
        return lb, design_ret_norm, _leader_metrics(ep, valid, d_adv, d_mask, lp_d, weight)

    def _graph(self, obs):
        return obs.nodes, obs.node_mask, obs.body_index

    def _design_values(self, critic, obs, num_skel):
        return _design_values(self.learner, critic, obs, num_skel)

    def _design_logp(self, leader, obs, action, num_skel):
        return _design_logp(self.learner, leader, obs, action, num_skel)

    def _control_logp(self, follower, obs, control):
        return _control_logp(self.learner, follower, obs, control)

    # ----------------------------------------------------------------------------------------- chunks

    def train_chunk(self, state: TrainState):
        """``updates_per_chunk`` iterations in one scan. Returns (state, metrics stacked over the chunk)."""
        return jax.lax.scan(lambda s, _: self.update(s), state, None, length=self.config.updates_per_chunk)

    @functools.cached_property
    def jit_train_chunk(self):
        return jax.jit(self.train_chunk, donate_argnums=0)

    def train_chunk_seeds(self, state: TrainState):
        """`train_chunk` over a seed-stacked state. Under a plain `jax.vmap` every `lax.cond` of the update
        (skipped leader minibatches, design-free BodyGen minibatches) turns into a select that evaluates both
        branches (the likely reason BodyGen measured 1.6x slower than SPPO per update on an H200,
        experiments/results/perf_notes.md). So one seed runs unbatched, and several seeds run under a named vmap
        axis with batch-uniform predicates (`Learner.seed_axis`): a branch runs when any seed needs it."""
        if jax.tree.leaves(state)[0].shape[0] == 1:
            out = self.train_chunk(jax.tree.map(lambda x: x[0], state))
            return jax.tree.map(lambda x: x[None], out)
        batched = dataclasses.replace(self, learner=dataclasses.replace(self.learner, seed_axis="seed"))
        return jax.vmap(batched.train_chunk, axis_name="seed")(state)

    @functools.cached_property
    def jit_train_chunk_seeds(self):
        return jax.jit(self.train_chunk_seeds, donate_argnums=0)

    def init_seeds(self, keys) -> TrainState:
        return self._jit_init_seeds(keys)

    @functools.cached_property
    def _jit_init_seeds(self):
        return jax.jit(jax.vmap(self.init))

    # ----------------------------------------------------------------------------------------- evaluation

    def evaluate(self, state: TrainState, key, deterministic: bool | tuple = True):
        """Deterministic evaluation (spec §9.3): ``eval_envs`` whole episodes from the initial body with argmax
        skeleton ops, mean attribute deltas and mean controls; returns the mean execution return and the
        designed body of the first env. ``deterministic`` as in ``networks.sample_actions`` (a tuple of stage ids:
        only those stages deterministic), for diagnosing the gap to the stochastic training episodes."""
        cfg = self.config
        carry = self._fresh_carry(key, num_envs=cfg.eval_envs, records=False)
        carry, tr = unroll(self.env, self.learner.networks, state.leader, state.follower, state.obs_norm, carry,
                           jax.random.fold_in(key, 1), self.max_episode_steps, cfg.reward_shift, cfg.obs_clip,
                           share=1, deterministic=deterministic, loop="while")
        ctrl = tr.valid & (tr.obs.stage == CONTROL)
        ret = jnp.sum(jnp.where(ctrl, tr.raw_reward, 0.0), axis=0)  # one whole episode per env
        # the designed body: the morphology at the first control step of env 0
        first_ctrl = jnp.argmax(tr.obs.stage[:, 0] == CONTROL)
        morph_obs = jax.tree.map(lambda x: x[first_ctrl, 0], tr.obs)
        return {"eval/episode_return": jnp.mean(ret), "eval/episode_return_std": jnp.std(ret),
                "eval/episode_length": jnp.mean(jnp.sum(ctrl, axis=0).astype(jnp.float32)),
                "eval/num_bodies": jnp.sum(morph_obs.node_mask).astype(jnp.float32)}, tr

    def design(self, state: TrainState, key):
        """The deterministic design (argmax skeleton ops, mean attribute deltas) from the initial body, without
        stepping the physics: the design stages only edit the body (spec §4)."""
        import morphologies as M

        env = self.env
        morph = M.initial_morphology(env.template)
        data = env.design_data(reset=True)
        for t in range(self.num_design):
            stage = jnp.asarray(SKELETON if t < self.num_design - 1 else ATTRIBUTE, jnp.int32)
            obs = env.observe(morph, data.qpos, data.qvel, stage)
            batched = jax.tree.map(lambda x: x[None], self._norm_obs(state.obs_norm, obs))
            action, _ = nets.sample_actions(self.learner.networks, state.leader, None, batched, key,
                                            deterministic=True, stages=(SKELETON, ATTRIBUTE))
            action = jax.tree.map(lambda x: x[0], action)
            if t < self.num_design - 1:
                morph = M.apply_skeleton(env.template, morph, action.skeleton)
                data = env.design_data(reset=False)
            else:
                morph = M.apply_attributes(env.template, morph, action.attributes)
        return morph

    @functools.cached_property
    def jit_design(self):
        return jax.jit(self.design)

    def episode(self, state: TrainState, key, deterministic: bool = True):
        """One whole episode of one env (deterministic by default), recording the physics state for rendering.
        Returns per step (morphology [T], qpos after the step [T, nq], reward [T], stage of the step [T],
        done [T]); the designed body is the morphology of the first control step."""
        env = self.env
        s0 = env.reset(key)

        def body(s, k):
            batched = jax.tree.map(lambda x: x[None], self._norm_obs(state.obs_norm, s.obs))
            action, _ = nets.sample_actions(self.learner.networks, state.leader, state.follower, batched, k,
                                            deterministic=deterministic)
            s2 = env.step(s, jax.tree.map(lambda x: x[0], action))
            return s2, (s2.data.qpos, s2.reward, s.stage, s2.done, s.morph)

        _, (qpos, rew, stage, done, morphs) = jax.lax.scan(body, s0, jax.random.split(key, self.max_episode_steps))
        return morphs, qpos, rew, stage, done

    @functools.cached_property
    def jit_episode(self):
        return jax.jit(self.episode, static_argnums=2)

    @functools.cached_property
    def jit_evaluate(self):
        return jax.jit(lambda s, k: self.evaluate(s, k)[0])

    @functools.cached_property
    def jit_evaluate_seeds(self):
        return jax.jit(jax.vmap(lambda s, k: self.evaluate(s, k)[0]))

    def jit_evaluate_seeds_with(self, deterministic: bool | tuple):
        """``jit_evaluate_seeds`` with another ``deterministic`` (a program per setting, kept by the trainer)."""
        cache = self.__dict__.setdefault("_evaluate_seeds_with", {})
        if deterministic not in cache:
            cache[deterministic] = jax.jit(jax.vmap(lambda s, k: self.evaluate(s, k, deterministic)[0]))
        return cache[deterministic]


_KEEP_TRAINERS = 4  # configs whose Trainer (and traced programs) a process keeps


@functools.lru_cache(maxsize=_KEEP_TRAINERS)
def make_train(config: TrainConfig) -> Trainer:
    """Build the env, networks and optimisers of a run.

    The config is hashable, so an equal config (by value) gives back the same Trainer, for the last
    `_KEEP_TRAINERS` configs of the process (`functools.lru_cache`). Its jitted programs are then traced once, not
    again for a resumed run, an evaluation after training or a re-run notebook cell: tracing the smoke preset's
    training and evaluation programs and loading them from the persistent compilation cache takes about a minute
    on a 2-core CPU."""
    return _build_trainer(config)


def _build_trainer(config: TrainConfig) -> Trainer:
    env = envs_mjx.make(config.task, physics=config.physics.as_dict() or None, **config.env.as_dict())
    networks = nets.make_networks(env.obs_spec, env.config.control_log_std)
    return Trainer(config=config, env=env, learner=Learner.create(config, networks))
