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
import morphologies as M
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON
from sppo_jax import batches, episodes
from sppo_jax import networks as nets
from sppo_jax.advantages import RunningNorm
from sppo_jax.config import EVOLUTION_METHODS, JOINT_PPO_METHODS, ConfigError, TrainConfig
from sppo_jax.rollout import RolloutCarry, empty_record, unroll
from sppo_jax.updates import Learner, bodygen_update, sppo_update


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
    rng: jax.Array  # typed key: the root of the run's key streams (`update_keys`), fixed for the whole run
    update: jax.Array  # iterations done
    transitions: jax.Array  # env steps collected (float: may exceed int32)


KEY_PURPOSES = ("reset", "action", "planner", "shuffle", "eval", "design")


def as_key(key) -> jax.Array:
    """A typed PRNG key (`jax.random.key`); raw uint32 key data (`jax.random.PRNGKey`, a checkpoint) is wrapped."""
    key = jnp.asarray(key) if not isinstance(key, jax.Array) else key
    return key if jnp.issubdtype(key.dtype, jax.dtypes.prng_key) else jax.random.wrap_key_data(key)


def update_keys(rng, update) -> dict:
    """The keys of update number ``update``, one per purpose of `KEY_PURPOSES`: the training envs' resets, the
    rollout's action sampling, the leader's follower-sample planner, the minibatch shuffles, the evaluation after
    the update and the design read-out. Each purpose has its own stream, one key of a single split of the run's
    root ``rng``, folded with the update index; no stream key is ever split as well as folded, so no two purposes
    or updates share a key (`jax.random.fold_in(k, i)` equals `jax.random.split(k, n)[i]`)."""
    streams = jax.random.split(as_key(rng), len(KEY_PURPOSES))
    return {p: jax.random.fold_in(streams[i], update) for i, p in enumerate(KEY_PURPOSES)}


def checksum(tree) -> jax.Array:
    """A scalar fingerprint of a parameter pytree (sum of |p| weighted by position in the flattened parameters),
    for run comparison. One fused reduction, not one per parameter array."""
    flat = ravel_pytree(tree)[0].astype(jnp.float32)
    return jnp.sum(jnp.abs(flat) * (1.0 + (jnp.arange(flat.shape[0]) % 7) / 7.0))


def params_checksum(state: TrainState) -> jax.Array:
    """`checksum` of all network parameters of ``state``."""
    return checksum((state.leader, state.follower, state.critic))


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
    def num_skel(self) -> int:
        return self.env.config.num_skeleton_steps

    @property
    def update_fn(self):
        """The learning phase's update of this method: `sppo_update`, or `bodygen_update` (BodyGen, Transform2Act)."""
        return bodygen_update if self.config.method in JOINT_PPO_METHODS else sppo_update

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
        return RolloutCarry(
            env_state=states,
            record=recs,
            finished=jax.tree.map(jnp.copy, recs),  # its own buffers: a jitted update donates the state
            alive=jnp.ones((b,), bool),
            count=jnp.zeros((b,), jnp.int32),
            trunc_obs=trunc,
            trunc_count=jnp.zeros((b,), jnp.int32),
            dropped=jnp.zeros((), jnp.int32),
        )

    def init(self, key) -> TrainState:
        """The state before the first update: fresh networks, optimisers and normalisers, the envs reset (lagged
        layout) and the root of the run's key streams, all from one split of ``key`` (typed or raw)."""
        k_net, k_env, k_run = jax.random.split(as_key(key), 3)
        leader, follower, critic = nets.init_params(self.learner.networks, k_net)
        d = self.env.obs_spec.feature_dim
        dtype = self.learner.networks.dtype
        return TrainState(
            leader=leader,
            follower=follower,
            critic=critic,
            opt=self.learner.init_opt_states(leader, follower, critic),
            obs_norm=RunningNorm.create(d, dtype),
            design_ret_norm=RunningNorm.create(1, dtype),
            control_ret_norm=RunningNorm.create(1, dtype),
            carry=self._fresh_carry(k_env),
            rng=k_run,
            update=jnp.zeros((), jnp.int32),
            transitions=jnp.zeros((), jnp.float32),
        )

    # ----------------------------------------------------------------------------------------- one update

    def _norm_obs(self, norm: RunningNorm, obs):
        return batches.normalize_obs(norm, obs, self.config.obs_clip)

    def update(self, state: TrainState):
        """One iteration (docs/algorithm.md, the update: order of minibatches): sample, normalise, advantages, update.
        Returns (state, metrics)."""
        keys = update_keys(state.rng, state.update)
        with jax.named_scope("rollout"):  # scope names label the device profile (tools/profile_trace.py)
            carry, tr = self._collect(state, keys["reset"], keys["action"])
        return self.learn(state, carry, tr, keys["planner"], keys["shuffle"])

    def learner_batches(self, state: TrainState, carry: RolloutCarry, tr, k_plan):
        """The rollout ``tr`` [T, B] as the learner's batches (`sppo_jax.batches`): normalisers, values and
        advantages, the follower batch and the leader batch. Returns (follower batch, leader batch, carry with its
        reservoirs filled, (obs_norm, design_ret_norm, control_ret_norm), leader metrics)."""
        cfg, net = self.config, self.learner.networks
        obs_norm = batches.update_obs_norm(state.obs_norm, tr)
        fb, control_ret_norm, adv_std = batches.follower_batch(
            cfg, net, state.follower, state.critic, obs_norm, state.control_ret_norm, carry, tr
        )
        if self.reference:
            ep = batches.reference_episodes(
                tr,
                fb,
                k_plan,
                num_design=self.num_design,
                capacity=self.leader_capacity,
                num_samples=self.num_samples,
                max_control_steps=self.env.config.max_control_steps,
            )
        else:
            carry = batches.fill_reservoirs(carry, adv_std.reshape(-1))
            ep = batches.lagged_episodes(
                net,
                state.follower,
                obs_norm,
                carry,
                state.update,
                capacity=self.leader_capacity,
                num_samples=self.num_samples,
                obs_clip=cfg.obs_clip,
            )
        lb, design_ret_norm, leader_data = batches.leader_batch(
            cfg,
            net,
            state.leader,
            state.critic,
            state.design_ret_norm,
            ep,
            num_skel=self.num_skel,
            num_samples=self.num_samples,
        )
        return fb, lb, carry, (obs_norm, design_ret_norm, control_ret_norm), leader_data

    def learn(self, state: TrainState, carry: RolloutCarry, tr, k_plan, k_shuffle):
        """Everything of an iteration after the rollout ``tr`` [T, B]: the batches (`learner_batches`), the leader
        update, the follower update, metrics. Steps with ``valid`` False take part in nothing."""
        fb, lb, carry, norms, leader_data = self.learner_batches(state, carry, tr, k_plan)
        obs_norm, design_ret_norm, control_ret_norm = norms
        with jax.named_scope("learn"):
            (leader, follower, critic), opt, umet = self.update_fn(
                self.learner, (state.leader, state.follower, state.critic), state.opt, fb, lb, k_shuffle, self.num_skel
            )
        n_valid = jnp.sum(tr.valid)
        new = state.replace(
            leader=leader,
            follower=follower,
            critic=critic,
            opt=opt,
            obs_norm=obs_norm,
            design_ret_norm=design_ret_norm,
            control_ret_norm=control_ret_norm,
            carry=carry,
            update=state.update + 1,
            transitions=state.transitions + n_valid.astype(jnp.float32),
        )
        metrics = {
            **{f"update/{k}": v for k, v in umet.items()},
            **leader_data,
            "train/episodes_dropped": carry.dropped.astype(jnp.float32),
            "train/step_reward": jnp.sum(jnp.where(tr.valid, tr.raw_reward, 0.0)) / jnp.maximum(n_valid, 1),
            "train/valid_transitions": n_valid.astype(jnp.float32),
            "train/transitions": new.transitions,
            "params_checksum": params_checksum(new),
        }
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
        carry = carry.replace(
            trunc_count=jnp.zeros_like(carry.trunc_count),
            dropped=jnp.zeros_like(carry.dropped),
            count=jnp.zeros_like(carry.count),
        )
        return unroll(
            self.env,
            self.learner.networks,
            state.leader,
            state.follower,
            state.obs_norm,
            carry,
            k_roll,
            self.unroll_length,
            cfg.reward_shift,
            cfg.obs_clip,
            share=cfg.env_share if self.reference else None,
            update=state.update,
            loop=cfg.rollout_loop if self.reference else "scan",
        )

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
        docs/performance.md). So one seed runs unbatched, and several seeds run under a named vmap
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

    def evaluate(self, state: TrainState, key=None, deterministic: bool | tuple = True, terms: bool = True):
        """Deterministic evaluation (docs/algorithm.md, evaluation): ``eval_envs`` whole episodes from the initial body
        with argmax skeleton ops, mean attribute deltas and mean controls; returns the mean execution return and the
        designed body of the first env. ``deterministic`` as in ``networks.sample_actions`` (a tuple of stage ids: only
        those stages deterministic), for diagnosing the gap to the stochastic training episodes. ``key`` defaults to the
        state's evaluation key of its update (`update_keys`); it is split into the envs' resets and the action
        sampling. With ``terms``, also each reward term's part of the return (``eval/return_<term>``, e.g. the
        crawler's ``forward`` and ``ctrl_cost``: the velocity and control-cost parts of its reward) and of each
        leader-only term (`CoDesignEnv.leader_term_names`, over all of the episode's steps), ``eval/leader_return``
        where those exist, and the design's ``eval/total_mass`` (docs/environments.md, leader-objective terms)."""
        cfg = self.config
        k_reset, k_act = jax.random.split(self._key(state, "eval", key))
        carry = self._fresh_carry(k_reset, num_envs=cfg.eval_envs, records=False)
        carry, tr = unroll(
            self.env,
            self.learner.networks,
            state.leader,
            state.follower,
            state.obs_norm,
            carry,
            k_act,
            self.max_episode_steps,
            cfg.reward_shift,
            cfg.obs_clip,
            share=1,
            deterministic=deterministic,
            loop="while",
            terms=self.env.reward_term_names + self.env.leader_term_names if terms else (),
        )
        ctrl = tr.valid & (tr.obs.stage == CONTROL)
        ret = jnp.sum(jnp.where(ctrl, tr.raw_reward, 0.0), axis=0)  # one whole episode per env
        # each reward term's part of the return, summed over the episode's steps like the return itself
        # (a leader-only term over all its steps: the manufacturability cost comes at the attribute step)
        leader = self.env.leader_term_names
        parts = {
            k: jnp.mean(jnp.sum(jnp.where(tr.valid if k in leader else ctrl, v, 0.0), axis=0))
            for k, v in (tr.terms or {}).items()
        }
        # the designed body: the morphology at the first control step of env 0
        first_ctrl = jnp.argmax(tr.obs.stage[:, 0] == CONTROL)
        morph_obs = jax.tree.map(lambda x: x[first_ctrl, 0], tr.obs)
        return {
            "eval/episode_return": jnp.mean(ret),
            "eval/episode_return_std": jnp.std(ret),
            "eval/episode_length": jnp.mean(jnp.sum(ctrl, axis=0).astype(jnp.float32)),
            "eval/num_bodies": jnp.sum(morph_obs.node_mask).astype(jnp.float32),
            "eval/total_mass": self._design_mass(morph_obs),
            **{f"eval/return_{k}": v for k, v in parts.items()},
            **self._leader_return(tr, ret),
        }, tr

    def _design_mass(self, obs) -> jax.Array:
        """kg: the total mass of the design shown in a control observation (its node mask and design columns),
        the manufacturability constraint's material cost (docs/environments.md, leader-objective terms)."""
        spec = self.env.obs_spec
        theta = obs.nodes[:, spec.feature_dim - spec.design_dim :]
        morph = M.initial_morphology(self.env.template).replace(exists=obs.node_mask, theta=theta)
        return self.env.design_mass(morph).astype(jnp.float32)

    @staticmethod
    def _leader_return(tr, ret) -> dict:
        """``eval/leader_return`` where the task has leader-only terms: the return plus those terms, what the
        leader maximises (docs/environments.md, leader-objective terms)."""
        if tr.leader_reward is None:
            return {}
        return {"eval/leader_return": jnp.mean(ret + jnp.sum(jnp.where(tr.valid, tr.leader_reward, 0.0), axis=0))}

    def _key(self, state: TrainState, purpose: str, key=None):
        """``key`` if given, else the state's key of ``purpose`` for its update count."""
        return update_keys(state.rng, state.update)[purpose] if key is None else as_key(key)

    def design(self, state: TrainState, key=None):
        """The deterministic design (argmax skeleton ops, mean attribute deltas) from the initial body, without
        stepping the physics: the design stages only edit the body (docs/algorithm.md, the episode)."""
        env = self.env
        key = self._key(state, "design", key)
        morph = M.initial_morphology(env.template)
        data = env.design_data(reset=True)
        for t in range(self.num_design):
            stage = jnp.asarray(SKELETON if t < self.num_design - 1 else ATTRIBUTE, jnp.int32)
            obs = env.observe(morph, data.qpos, data.qvel, stage)
            batched = jax.tree.map(lambda x: x[None], self._norm_obs(state.obs_norm, obs))
            action, _ = nets.sample_actions(
                self.learner.networks,
                state.leader,
                None,
                batched,
                key,
                deterministic=True,
                stages=(SKELETON, ATTRIBUTE),
            )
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

    def episode(self, state: TrainState, key=None, deterministic: bool = True):
        """One whole episode of one env (deterministic by default), recording the physics state for rendering.
        Returns per step (morphology [T], qpos after the step [T, nq], reward [T], stage of the step [T],
        done [T]); the designed body is the morphology of the first control step."""
        env = self.env
        k_reset, k_act = jax.random.split(self._key(state, "eval", key))
        s0 = env.reset(k_reset)

        def body(s, k):
            batched = jax.tree.map(lambda x: x[None], self._norm_obs(state.obs_norm, s.obs))
            action, _ = nets.sample_actions(
                self.learner.networks, state.leader, state.follower, batched, k, deterministic=deterministic
            )
            s2 = env.step(s, jax.tree.map(lambda x: x[0], action))
            return s2, (s2.data.qpos, s2.reward, s.stage, s2.done, s.morph)

        _, (qpos, rew, stage, done, morphs) = jax.lax.scan(body, s0, jax.random.split(k_act, self.max_episode_steps))
        return morphs, qpos, rew, stage, done

    @functools.cached_property
    def jit_episode(self):
        return jax.jit(self.episode, static_argnums=2)

    @functools.cached_property
    def jit_evaluate(self):
        return jax.jit(lambda s, k=None: self.evaluate(s, k)[0])

    @functools.cached_property
    def jit_evaluate_seeds(self):
        """`evaluate` over a seed-stacked state; keys [S] or None (each seed's own evaluation key)."""
        return jax.jit(jax.vmap(lambda s, k=None: self.evaluate(s, k)[0]))

    def jit_evaluate_seeds_with(self, deterministic: bool | tuple):
        """``jit_evaluate_seeds`` with another ``deterministic`` (a program per setting, kept by the trainer)."""
        cache = self.__dict__.setdefault("_evaluate_seeds_with", {})
        if deterministic not in cache:
            cache[deterministic] = jax.jit(jax.vmap(lambda s, k=None: self.evaluate(s, k, deterministic)[0]))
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
    if config.method in EVOLUTION_METHODS:  # a population search has no leader policy to train or evaluate
        raise ConfigError(
            f"method {config.method!r} is a population search without a Trainer: `sppo train` runs it "
            "(sppo_jax.evolution); sppo eval, export, render and bench do not apply"
        )
    env = envs_mjx.make(config.task, physics=config.physics.as_dict() or None, **config.env.as_dict())
    networks = _networks(config, env)
    return Trainer(config=config, env=env, learner=Learner.create(config, networks))


def _networks(config: TrainConfig, env) -> nets.Networks:
    """The method's networks: BodyGen's MoSAT for sppo, bodygen and ppo-decoupled; Transform2Act's GNNs over the
    template tree, with its own initial control log-std unless the run sets ``env.control_log_std``
    (docs/algorithm.md, the Transform2Act baseline)."""
    if config.method != "transform2act":
        return nets.make_networks(env.obs_spec, env.config.control_log_std, compute_dtype=config.compute_dtype)
    from sppo_jax import gnn

    log_std = config.env.control_log_std
    return gnn.make_networks(
        env.obs_spec, env.template.parent, gnn.CONTROL_LOG_STD_INIT if log_std is None else log_std
    )
