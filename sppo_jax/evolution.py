"""The evolutionary baselines NGE and ESS: population-based design search in one padded, vmapped MJX batch
(docs/algorithm.md, the evolutionary baselines, NGE and ESS).

A population of P candidate designs (`morphologies.Morphology` stacked on a leading P axis), each a fixed body
with its own controller (a GNN control policy and control critic, `sppo_jax.gnn`, parameters, Adam states and
normalisers stacked on P). A generation (`Evolution.generation`, one jitted program):

1. train: ``updates_per_generation`` follower-PPO updates of every candidate at once, each on ``num_envs`` envs x
   ``unroll_length`` control steps of its own body (P x E envs, vmapped over P); episodes start in the control
   stage with the candidate's body (`envs_mjx.CoDesignEnv.reset_to`), the design stages skipped;
2. score: fitness = the mean deterministic return of ``eval_envs`` episodes of each candidate;
3. select: the worst round(elimination_rate x P) are replaced by mutated children of uniformly drawn survivors
   (`mutate`: one skeleton edit -- add a limb, remove a leaf limb or none -- and a Gaussian perturbation of the
   design vector, through `morphologies.apply_skeleton` / `apply_attributes`, so every child is a valid body);
   survivors keep their slots (elitism).

NGE (Wang et al. 2019) children inherit their parent's controller (the GNN shares its weights over nodes, so it
runs on the edited body) and keep training it; ESS trains every candidate's controller from scratch each
generation.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
from flax import struct

import envs_mjx
import morphologies as M
from envs_mjx.env import _select
from envs_mjx.types import CONTROL
from sppo_jax import batches, gnn
from sppo_jax import networks as nets
from sppo_jax.advantages import RunningNorm
from sppo_jax.config import TrainConfig
from sppo_jax.losses import tree_where
from sppo_jax.rollout import RolloutCarry, unroll
from sppo_jax.train import as_key, checksum
from sppo_jax.updates import Learner, _follower_minibatch, _valid_first_perm

SKELETON_MUTATIONS = (1.0 / 3, 1.0 / 3, 1.0 / 3)  # probabilities of: no skeleton edit, add a limb, remove a limb


@struct.dataclass
class Controllers:
    """One controller per candidate, every leaf stacked on a leading P axis."""

    follower: dict  # {"control": GNN policy}
    critic: dict  # {"control": GNN critic}
    opt: dict  # {"follower", "control_critic"} Adam states
    obs_norm: RunningNorm
    ret_norm: RunningNorm


@struct.dataclass
class PopulationState:
    morph: M.Morphology  # [P] the candidates' bodies
    ctrl: Controllers  # [P]
    fitness: jax.Array  # [P] the last generation's fitness (-inf before the first)
    rng: jax.Array  # typed key, the root of every generation's keys
    update: jax.Array  # generations done
    transitions: jax.Array  # env steps collected (float)


class FixedBodyEnv:
    """``env`` with every episode in the control stage of the state's own body: ``step`` auto-resets to that
    body (`CoDesignEnv.reset_to`), not to the task's initial design."""

    leader_term_names = ()  # a fixed body has no leader

    def __init__(self, env: envs_mjx.CoDesignEnv):
        self.env = env

    def reset(self, key, morph: M.Morphology):
        return self.env.reset_to(key, morph)

    def step(self, state, action):
        s = self.env.step(state, action)
        fresh = self.env.reset_to(jax.random.fold_in(s.rng, 1), state.morph)
        fresh = fresh.replace(
            final_obs=s.final_obs,
            reward=s.reward,
            done=s.done,
            terminated=s.terminated,
            truncated=s.truncated,
            metrics=s.metrics,
            rng=s.rng,
        )
        return _select(s.done, fresh, s.replace(morph=state.morph))


def mutate(template: M.Template, morph: M.Morphology, key, std: float) -> M.Morphology:
    """A child of ``morph``: one skeleton edit (none / add a child to a random existing node / remove a random
    existing node, with `SKELETON_MUTATIONS`' probabilities; an edit the template forbids -- max depth, max
    children, non-leaf, the root's level -- leaves the skeleton as it is), then theta <- fold(theta + N(0, std^2))
    on the body's real design slots. Both go through the env's own design edits, so the child is a valid body."""
    k_kind, k_node, k_attr = jax.random.split(key, 3)
    kind = jax.random.categorical(k_kind, jnp.log(jnp.asarray(SKELETON_MUTATIONS)))
    node = jax.random.categorical(k_node, jnp.where(morph.exists, 0.0, -jnp.inf))
    ops = jnp.zeros(template.num_nodes, jnp.int32).at[node].set(kind.astype(jnp.int32))
    child = M.apply_skeleton(template, morph, ops)
    delta = std * jax.random.normal(k_attr, morph.theta.shape, morph.theta.dtype)
    return M.apply_attributes(template, child, delta)


def survivors_and_parents(fitness, key, num_eliminated: int):
    """(survives bool [P], parent int32 [P]): the ``num_eliminated`` lowest-fitness candidates are eliminated
    (ties: the later index), every other keeps its slot (its own parent); each eliminated slot gets a uniformly
    drawn survivor as parent."""
    p = fitness.shape[0]
    order = jnp.argsort(-fitness, stable=True)  # best first
    rank = jnp.zeros(p, jnp.int32).at[order].set(jnp.arange(p, dtype=jnp.int32))
    survives = rank < p - num_eliminated
    drawn = order[jax.random.randint(key, (p,), 0, p - num_eliminated)]
    return survives, jnp.where(survives, jnp.arange(p), drawn).astype(jnp.int32)


@dataclasses.dataclass(frozen=True)
class Evolution:
    """The population engine of one run: its env, GNN controllers and follower-PPO learner (`make_evolution`)."""

    config: TrainConfig
    env: envs_mjx.CoDesignEnv
    learner: Learner

    @property
    def inherit(self) -> bool:
        """Whether children keep their parent's controller (NGE) or every generation trains afresh (ESS)."""
        return self.config.method == "nge"

    @property
    def num_eliminated(self) -> int:
        return round(self.config.elimination_rate * self.config.population)

    @property
    def transitions_per_generation(self) -> int:
        c = self.config
        return c.population * c.updates_per_generation * c.num_envs * c.unroll_length

    @functools.cached_property
    def fixed_env(self) -> FixedBodyEnv:
        return FixedBodyEnv(self.env)

    # ----------------------------------------------------------------------------------------- init

    def init_controller(self, key) -> Controllers:
        """One fresh controller: GNN control policy and critic at their initialisation, Adam states, normalisers."""
        _, follower, critic = nets.init_params(self.learner.networks, key)
        critic = {"control": critic["control"]}
        d, dtype = self.env.obs_spec.feature_dim, self.learner.networks.dtype
        opt = {
            "follower": self.learner.policy_opt.init(follower),
            "control_critic": self.learner.critic_opt.init(critic),
        }
        return Controllers(follower, critic, opt, RunningNorm.create(d, dtype), RunningNorm.create(1, dtype))

    def init(self, key) -> PopulationState:
        """P random valid bodies (`morphologies.random_morphology`) with fresh controllers."""
        k_body, k_ctrl, k_run = jax.random.split(as_key(key), 3)
        p = self.config.population
        morph = jax.vmap(lambda k: M.random_morphology(self.env.template, k))(jax.random.split(k_body, p))
        return PopulationState(
            morph=morph,
            ctrl=jax.vmap(self.init_controller)(jax.random.split(k_ctrl, p)),
            fitness=jnp.full((p,), -jnp.inf, jnp.float32),
            rng=k_run,
            update=jnp.zeros((), jnp.int32),
            transitions=jnp.zeros((), jnp.float32),
        )

    def fresh_carry(self, key, morph: M.Morphology, num_envs: int, num_steps: int) -> RolloutCarry:
        """``num_envs`` envs of one body at their first control state, for an unroll of ``num_steps``."""
        states = jax.vmap(lambda k: self.fixed_env.reset(k, morph))(jax.random.split(key, num_envs))
        one = jax.tree.map(lambda x: x[0], states.obs)
        k = num_steps // self.env.config.max_control_steps + 1
        return RolloutCarry(
            env_state=states,
            record=None,
            finished=None,
            alive=jnp.ones((num_envs,), bool),
            count=jnp.zeros((num_envs,), jnp.int32),
            trunc_obs=jax.tree.map(lambda x: jnp.zeros((num_envs, k) + x.shape, x.dtype), one),
            trunc_count=jnp.zeros((num_envs,), jnp.int32),
            dropped=jnp.zeros((), jnp.int32),
        )

    # ----------------------------------------------------------------------------------------- one candidate

    def ppo_update(self, ctrl: Controllers, carry: RolloutCarry, key):
        """One follower-PPO update of one candidate (docs/algorithm.md, the clipped surrogates): ``unroll_length``
        steps of its envs, normalisers, GAE, ``num_epochs`` x whole minibatches of `updates._follower_minibatch`.
        Returns (controller, carry, metrics)."""
        cfg, net = self.config, self.learner.networks
        k_roll, k_shuffle = jax.random.split(key)
        carry = carry.replace(trunc_count=jnp.zeros_like(carry.trunc_count), count=jnp.zeros_like(carry.count))
        carry, tr = unroll(
            self.fixed_env,
            net,
            None,
            ctrl.follower,
            ctrl.obs_norm,
            carry,
            k_roll,
            cfg.unroll_length,
            cfg.reward_shift,
            cfg.obs_clip,
            stages=(CONTROL,),
        )
        obs_norm = batches.update_obs_norm(ctrl.obs_norm, tr)
        fb, ret_norm, _ = batches.follower_batch(
            cfg, net, ctrl.follower, ctrl.critic, obs_norm, ctrl.ret_norm, carry, tr
        )
        (_, follower, critic), opt, met = self._ppo_epochs((None, ctrl.follower, ctrl.critic), ctrl.opt, fb, k_shuffle)
        met["step_reward"] = jnp.mean(tr.raw_reward)
        return Controllers(follower, critic, opt, obs_norm, ret_norm), carry, met

    def _ppo_epochs(self, params, opt, fb, key):
        """``num_epochs`` passes over the whole minibatches of ``fb`` (valid slots first, the remainder dropped)."""
        cfg = self.config
        m = fb.mask.shape[0]
        mb = min(cfg.minibatch_size, m)
        n_valid = jnp.sum(fb.mask) // mb

        def epoch(c, k):
            perm = _valid_first_perm(k, fb.mask)

            def step(c, j):
                idx = jax.lax.dynamic_slice_in_dim(perm, j * mb, mb)
                p, o, met = _follower_minibatch(self.learner, *c, fb, idx)
                return tree_where(j < n_valid, (p, o), c), met

            return jax.lax.scan(step, c, jnp.arange(m // mb))

        (params, opt), met = jax.lax.scan(epoch, (params, opt), jax.random.split(key, cfg.num_epochs))
        return params, opt, {k: v[-1, 0] for k, v in met.items()}

    def fitness(self, ctrl: Controllers, morph: M.Morphology, key):
        """The mean return of ``eval_envs`` deterministic episodes of one body under its controller."""
        cfg = self.config
        steps = self.env.config.max_control_steps
        k_reset, k_act = jax.random.split(key)
        carry = self.fresh_carry(k_reset, morph, cfg.eval_envs, steps)
        _, tr = unroll(
            self.fixed_env,
            self.learner.networks,
            None,
            ctrl.follower,
            ctrl.obs_norm,
            carry,
            k_act,
            steps,
            cfg.reward_shift,
            cfg.obs_clip,
            share=1,
            deterministic=True,
            stages=(CONTROL,),
        )
        return jnp.mean(jnp.sum(jnp.where(tr.valid, tr.raw_reward, 0.0), axis=0))

    # ----------------------------------------------------------------------------------------- a generation

    def train_population(self, state: PopulationState, key):
        """``updates_per_generation`` PPO updates of every candidate's controller (vmapped over P). Returns
        (controllers [P], metrics [P])."""
        cfg, p = self.config, self.config.population
        k_env, k_upd = jax.random.split(key)
        ctrl = state.ctrl
        carry = jax.vmap(lambda k, m: self.fresh_carry(k, m, cfg.num_envs, cfg.unroll_length))(
            jax.random.split(k_env, p), state.morph
        )

        def one_update(c, k):
            ctrl, carry = c
            ctrl, carry, met = jax.vmap(self.ppo_update)(ctrl, carry, jax.random.split(k, p))
            return (ctrl, carry), met

        (ctrl, _), met = jax.lax.scan(one_update, (ctrl, carry), jax.random.split(k_upd, cfg.updates_per_generation))
        return ctrl, jax.tree.map(lambda x: x[-1], met)

    def select(self, morph: M.Morphology, ctrl: Controllers, fitness, key):
        """The next population: survivors as they are, each eliminated slot a `mutate`d child of a survivor. NGE:
        children take their parent's controller, survivors keep theirs; ESS: every candidate gets a fresh
        controller, so that the next generation trains all from scratch. Returns (morph, controllers, parent [P])."""
        p = self.config.population
        k_sel, k_mut, k_fresh = jax.random.split(key, 3)
        survives, parent = survivors_and_parents(fitness, k_sel, self.num_eliminated)
        take = lambda tree: jax.tree.map(lambda x: x[parent], tree)  # noqa: E731
        children = jax.vmap(lambda m, k: mutate(self.env.template, m, k, self.config.mutation_std))(
            take(morph), jax.random.split(k_mut, p)
        )
        if self.inherit:
            ctrl = tree_where(survives, ctrl, take(ctrl))
        else:
            ctrl = jax.vmap(self.init_controller)(jax.random.split(k_fresh, p))
        return tree_where(survives, morph, children), ctrl, parent

    def generation(self, state: PopulationState):
        """One generation (module docstring): train, score, select. Returns (state, metrics of the scored
        generation: best / mean fitness, the best body's node count, transitions so far)."""
        keys = jax.random.split(jax.random.fold_in(state.rng, state.update), 3)
        ctrl, met = self.train_population(state, keys[0])
        fitness = jax.vmap(self.fitness)(ctrl, state.morph, jax.random.split(keys[1], self.config.population))
        best = jnp.argmax(fitness)
        morph, ctrl, _ = self.select(state.morph, ctrl, fitness, keys[2])
        transitions = state.transitions + float(self.transitions_per_generation)
        metrics = {
            "eval/episode_return": fitness[best],
            "eval/num_bodies": jnp.sum(state.morph.exists[best]).astype(jnp.float32),
            "evo/best_fitness": fitness[best],
            "evo/mean_fitness": jnp.mean(fitness),
            "evo/best_num_bodies": jnp.sum(state.morph.exists[best]).astype(jnp.float32),
            "train/step_reward": jnp.mean(met["step_reward"]),
            "train/transitions": transitions,
            "train/valid_transitions": jnp.asarray(self.transitions_per_generation, jnp.float32),
            "params_checksum": checksum((ctrl.follower, ctrl.critic)),
            **{f"update/{k}": jnp.mean(v) for k, v in met.items() if k != "step_reward"},
        }
        new = state.replace(morph=morph, ctrl=ctrl, fitness=fitness, update=state.update + 1, transitions=transitions)
        return new, metrics

    @functools.cached_property
    def jit_generation(self):
        return jax.jit(self.generation)

    def best_design(self, state: PopulationState) -> M.Morphology:
        """The body of the best candidate of the last scored generation (it survives selection in its slot)."""
        return jax.tree.map(lambda x: x[jnp.argmax(state.fitness)], state.morph)


@functools.lru_cache(maxsize=4)
def make_evolution(config: TrainConfig) -> Evolution:
    """The env, the GNN controllers (Transform2Act's GraphConv module at NGE's widths with NGE's tanh trunk,
    docs/algorithm.md, the evolutionary baselines) and the follower-PPO learner of an nge / ess run."""
    env = envs_mjx.make(config.task, physics=config.physics.as_dict() or None, **config.env.as_dict())
    log_std = config.env.control_log_std
    networks = gnn.make_networks(
        env.obs_spec,
        env.template.parent,
        gnn.CONTROL_LOG_STD_INIT if log_std is None else log_std,
        activation=jnp.tanh,
    )
    return Evolution(config=config, env=env, learner=Learner.create(config, networks))
