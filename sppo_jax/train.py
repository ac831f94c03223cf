"""The jitted training loop: `make_train(config) -> Trainer` with `init(key)`, `update(state)` (one iteration:
rollout -> normalisers, values, advantages -> sppo/bodygen update) and `evaluate(state, key)`.

`Trainer.train_chunk` scans `updates_per_chunk` iterations in one XLA program; the host logs, evaluates and
checkpoints between chunks (Brax/PureJaxRL style). Seeds are a `jax.vmap` over the state (`Trainer.init_seeds`,
`Trainer.train_chunk_seeds`).
"""

from __future__ import annotations

import collections
import dataclasses
import functools
import json

import jax
import jax.numpy as jnp
from flax import struct
from jax.flatten_util import ravel_pytree

import envs_mjx
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON
from sppo_jax import networks as nets
from sppo_jax.advantages import RunningNorm, gae, standardize
from sppo_jax.config import TrainConfig
from sppo_jax.rollout import RolloutCarry, Transition, empty_record, unroll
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
    def unroll_length(self) -> int:
        return self.max_episode_steps if self.config.episode_mode == "complete" else self.config.unroll_length

    @property
    def num_samples(self) -> int:
        return self.config.follower_samples * self.config.num_epochs

    @property
    def transitions_per_update(self) -> int:
        return self.config.num_envs * self.unroll_length

    # ----------------------------------------------------------------------------------------- init

    def _fresh_carry(self, key) -> RolloutCarry:
        b = self.config.num_envs
        states = jax.vmap(self.env.reset)(jax.random.split(key, b))
        one = jax.tree.map(lambda x: x[0], states.obs)
        rec = empty_record(one, states.obs.nodes[0, :, 0], self.num_design, self.num_samples)
        recs = jax.tree.map(lambda x: jnp.broadcast_to(x, (b,) + x.shape), rec)
        k = self.unroll_length // (self.max_episode_steps) + 1
        trunc = jax.tree.map(lambda x: jnp.zeros((b, k) + x.shape, x.dtype), one)
        return RolloutCarry(env_state=states, record=recs, finished=recs, alive=jnp.ones((b,), bool),
                            trunc_obs=trunc, trunc_count=jnp.zeros((b,), jnp.int32), dropped=jnp.zeros((), jnp.int32))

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
        cfg, env = self.config, self.env
        net = self.learner.networks
        rng, k_reset, k_roll, k_upd = jax.random.split(state.rng, 4)
        carry = state.carry
        complete = cfg.episode_mode == "complete"
        if complete:  # every update: one whole on-policy episode per env from the initial body
            carry = self._fresh_carry(k_reset)
        carry = carry.replace(trunc_count=jnp.zeros_like(carry.trunc_count), dropped=jnp.zeros_like(carry.dropped),
                              finished=carry.finished.replace(valid=jnp.zeros_like(carry.finished.valid)))
        t_len, b = self.unroll_length, cfg.num_envs
        with jax.named_scope("rollout"):  # scope names label the device profile (sppo bench --parts profile)
            carry, tr = unroll(env, net, state.leader, state.follower, state.obs_norm, carry, k_roll, t_len,
                               cfg.reward_shift, cfg.obs_clip, complete)

        # 1. observation normaliser: all node rows of all states of this batch (spec §2, §5.4)
        rows = tr.obs.nodes.reshape(-1, tr.obs.nodes.shape[-1])
        row_mask = (tr.obs.node_mask & tr.valid[..., None]).reshape(-1)
        obs_norm = state.obs_norm.update(rows, row_mask)
        nobs = self._norm_obs(obs_norm, tr.obs)

        # 2. control values (normalised units -> x sigma_C), bootstraps at truncations and at the unroll end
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

        # 3. fill the reservoir advantages that point into this batch
        flat_adv = adv_std.reshape(-1)

        def fill(rec):
            src = rec.sample_src
            new = jnp.where(src >= 0, flat_adv[jnp.maximum(src, 0)], rec.sample_adv)
            return rec.replace(sample_adv=new, sample_src=-jnp.ones_like(src))

        carry = carry.replace(record=fill(carry.record), finished=fill(carry.finished))

        # 4. the leader batch: finished episodes, design return = undiscounted episode return (spec §5 step 4)
        fin = carry.finished
        e_cap = cfg.leader_capacity
        order = jnp.argsort(~fin.valid, stable=True)[:e_cap]  # valid first
        pick = lambda x: x[order]  # noqa: E731
        ep = jax.tree.map(pick, fin)
        ep_mask = ep.valid
        t_d = self.num_design
        num_skel = env.config.num_skeleton_steps
        d_obs = self._norm_obs(obs_norm, ep.design_obs)
        sig_d = state.design_ret_norm.scale()[0]
        v_d = self._design_values(state.critic, d_obs, num_skel) * sig_d  # [E, T_d]
        g = jnp.broadcast_to(ep.ret[:, None], (e_cap, t_d))
        d_mask = jnp.broadcast_to(ep_mask[:, None], (e_cap, t_d))
        design_ret_norm = state.design_ret_norm.update(g.reshape(-1, 1), d_mask.reshape(-1))
        d_adv = standardize(g - v_d, d_mask)
        d_tgt = g / design_ret_norm.scale()[0]

        # 5. "old" log-probs after the normaliser update (spec §7.1)
        lp_d = self._design_logp(state.leader, d_obs, ep.design_action, num_skel)
        s_obs = self._norm_obs(obs_norm, ep.sample_obs)
        lp_s = self._control_logp(state.follower, s_obs, ep.sample_control)
        flat = lambda x: x.reshape((-1,) + x.shape[2:])  # noqa: E731
        f_obs = jax.tree.map(flat, nobs)
        lp_c = self._control_logp(state.follower, f_obs, flat(tr.control))

        fb = FollowerBatch(obs=f_obs, control=flat(tr.control), old_logp=lp_c, adv=flat(adv_std),
                           target=flat(tgt_c), mask=flat(is_ctrl))
        lb = LeaderBatch(design_obs=d_obs, design_action=ep.design_action, design_old_logp=lp_d,
                         design_adv=d_adv, design_target=d_tgt, sample_obs=s_obs, sample_control=ep.sample_control,
                         sample_old_logp=lp_s, sample_adv=ep.sample_adv, mask=ep_mask)
        params = (state.leader, state.follower, state.critic)
        upd = bodygen_update if cfg.method == "bodygen" else sppo_update
        with jax.named_scope("learn"):
            (leader, follower, critic), opt, umet = upd(self.learner, params, state.opt, fb, lb, k_upd, num_skel)

        n_ep = jnp.sum(ep_mask)
        mean_ep = lambda x: jnp.sum(jnp.where(ep_mask, x, 0.0)) / jnp.maximum(n_ep, 1)  # noqa: E731
        metrics = {
            **{f"update/{k}": v for k, v in umet.items()},
            "train/episode_return": jnp.where(n_ep > 0, mean_ep(ep.raw_ret), jnp.nan),
            "train/episode_length": jnp.where(n_ep > 0, mean_ep(ep.length.astype(jnp.float32)), jnp.nan),
            "train/episodes": n_ep.astype(jnp.float32),
            "train/episodes_dropped": carry.dropped.astype(jnp.float32),
            "train/step_reward": jnp.sum(jnp.where(tr.valid, tr.raw_reward, 0.0)) / jnp.maximum(jnp.sum(tr.valid), 1),
            "design/num_bodies": jnp.where(n_ep > 0, mean_ep(ep.num_bodies.astype(jnp.float32)), jnp.nan),
            "train/leader_staleness_kl": jnp.sum(jnp.where(d_mask, ep.design_logp - lp_d, 0.0))
            / jnp.maximum(jnp.sum(d_mask), 1),
            "train/valid_transitions": jnp.sum(tr.valid).astype(jnp.float32),
        }
        new = state.replace(leader=leader, follower=follower, critic=critic, opt=opt, obs_norm=obs_norm,
                            design_ret_norm=design_ret_norm, control_ret_norm=control_ret_norm, carry=carry, rng=rng,
                            update=state.update + 1,
                            transitions=state.transitions + jnp.asarray(t_len * b, jnp.float32))
        metrics["params_checksum"] = params_checksum(new)
        return new, metrics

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
        n = cfg.eval_envs
        ev = dataclasses.replace(self, config=cfg.replace(num_envs=n))
        carry = ev._fresh_carry(key)
        carry, tr = unroll(self.env, self.learner.networks, state.leader, state.follower, state.obs_norm, carry,
                           jax.random.fold_in(key, 1), self.max_episode_steps, cfg.reward_shift, cfg.obs_clip,
                           complete=True, deterministic=deterministic)
        fin = carry.finished
        ret = jnp.where(fin.valid, fin.raw_ret, jnp.nan)
        # the designed body: the morphology at the first control step of env 0
        first_ctrl = jnp.argmax(tr.obs.stage[:, 0] == CONTROL)
        morph_obs = jax.tree.map(lambda x: x[first_ctrl, 0], tr.obs)
        return {"eval/episode_return": jnp.nanmean(ret), "eval/episode_return_std": jnp.nanstd(ret),
                "eval/episode_length": jnp.mean(fin.length.astype(jnp.float32)),
                "eval/num_bodies": jnp.sum(morph_obs.node_mask).astype(jnp.float32)}, tr

    def design(self, state: TrainState, key):
        """The deterministic design (argmax skeleton ops, mean attribute deltas) from the initial body, without
        stepping the physics: the design stages only edit the body (spec §4)."""
        import morphologies as M

        env = self.env
        morph = M.initial_morphology(env.template)
        data = env._design_data(reset=True)
        for t in range(self.num_design):
            stage = jnp.asarray(SKELETON if t < self.num_design - 1 else ATTRIBUTE, jnp.int32)
            obs = env._observe(morph, data.qpos, data.qvel, stage)
            batched = jax.tree.map(lambda x: x[None], self._norm_obs(state.obs_norm, obs))
            action, _ = nets.sample_actions(self.learner.networks, state.leader, None, batched, key,
                                            deterministic=True, stages=(SKELETON, ATTRIBUTE))
            action = jax.tree.map(lambda x: x[0], action)
            if t < self.num_design - 1:
                morph = M.apply_skeleton(env.template, morph, action.skeleton)
                data = env._design_data(reset=False)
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


_TRAINERS: "collections.OrderedDict[str, Trainer]" = collections.OrderedDict()
_KEEP_TRAINERS = 4  # configs whose Trainer (and traced programs) a process keeps


def _config_key(config: TrainConfig) -> str:
    return json.dumps(config.to_dict(), sort_keys=True, default=repr)


def make_train(config: TrainConfig) -> Trainer:
    """Build the env, networks and optimisers of a run (validates the config).

    An equal config (by value, as given or as the Trainer completed it: ``episode_mode="complete"`` sets
    ``unroll_length``) gives back the same Trainer, for the last few configs of the process. Its jitted programs
    are then traced once, not again for a resumed run, an evaluation after training or a re-run notebook cell:
    tracing the smoke preset's training and evaluation programs and loading them from the persistent compilation
    cache takes about a minute on a 2-core CPU."""
    config.validate()
    key = _config_key(config)
    if key not in _TRAINERS:
        trainer = _build_trainer(config)
        _TRAINERS[key] = _TRAINERS[_config_key(trainer.config)] = trainer
    trainer = _TRAINERS[key]
    for k, t in list(_TRAINERS.items()):  # this trainer's keys (one or two) become the newest
        if t is trainer:
            _TRAINERS.move_to_end(k)
    while len({id(t) for t in _TRAINERS.values()}) > _KEEP_TRAINERS:
        _TRAINERS.popitem(last=False)
    return trainer


def _build_trainer(config: TrainConfig) -> Trainer:
    env = envs_mjx.make(config.task, physics=dict(config.physics) or None, **dict(config.env))
    networks = nets.make_networks(env.obs_spec, env.config.control_log_std)
    if config.episode_mode == "complete":
        config = config.replace(unroll_length=env.config.num_skeleton_steps + 1 + env.config.max_control_steps)
    return Trainer(config=config, env=env, learner=Learner.create(config, networks))
