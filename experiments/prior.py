"""A new run's morphology prior (``TrainConfig.morph_prior``; docs/cli.md, morphology priors): which run and seed
it comes from, checked before anything trains, and its parameters put into the run's initial state
(`sppo_jax.prior`).

What the reference's ``morph_prior`` does (docs/algorithm.md, morphology priors): the leader networks and the design
critics come from the prior's checkpoint; the control policy and critic, the observation normaliser, the optimiser
states, the return normalisers, the counters and the key are the new run's own, as in a run without a prior of the
same seed. Where the reference is silent: the prior's parameters are those of its latest learner file; of several
seeds, every seed of the new run takes the one of ``morph_prior_seed``, by default the prior's seed with the best
final evaluation.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from experiments.rundir import RunDir, RunError

# methods whose runs can start from each other's priors: the Stackelberg leader and its lambda = inf limit, and BodyGen
METHOD_FAMILIES = {"sppo": "sppo", "ppo-decoupled": "sppo", "bodygen": "bodygen"}


@dataclasses.dataclass(frozen=True)
class Prior:
    """The run and seed a prior comes from, and how the seed was chosen."""

    run: str
    task: str
    method: str
    seeds: list
    seed: int
    update: int
    chosen_by: str

    @property
    def seed_index(self) -> int:
        return self.seeds.index(self.seed)

    def record(self, mapped: list) -> dict:
        """``morph_prior`` of the new run's config.json: the prior's run, task, method, seed, update, and the
        parameters whose rows were mapped column by column (`sppo_jax.prior.transplant`)."""
        return {**dataclasses.asdict(self), "run": os.path.abspath(self.run), "mapped": mapped}


def best_seed(rows: list, seeds: list) -> tuple[int, str]:
    """(seed, how it was chosen): the seed whose last logged evaluation return is highest (the first of equals);
    the first seed where no evaluation was logged."""
    last = {}
    for r in rows:
        if r.get("eval/episode_return") is not None and np.isfinite(r["eval/episode_return"]):
            last[r.get("seed", 0)] = r["eval/episode_return"]
    ranked = [s for s in seeds if s in last]
    if not ranked:
        return seeds[0], "first seed (no evaluation logged)"
    return max(ranked, key=lambda s: last[s]), "best final evaluation"


def resolve(config, run_dir: str) -> Prior:
    """The prior of ``config`` (a new run into ``run_dir``), checked: a run directory with a learner file, not the
    new run's own, of the same method family, holding the seed asked for. One-line `RunError` otherwise."""
    from sppo_jax import checkpoint as ckpt

    path = config.morph_prior
    rd = RunDir(path)
    try:
        meta = rd.read_config()
    except RunError as e:
        raise RunError(f"morph_prior: {e}") from None
    if os.path.abspath(path) == os.path.abspath(run_dir):
        raise RunError(f"morph_prior {path} is the new run's own directory")
    method, fam = meta.get("method"), METHOD_FAMILIES[config.method]
    if METHOD_FAMILIES.get(method) != fam:
        valid = ", ".join(m for m, f in METHOD_FAMILIES.items() if f == fam)
        raise RunError(
            f"morph_prior {path} was trained with {method!r}; a {config.method} run needs a prior of {valid}"
        )
    if not os.path.exists(rd.learner_path):
        raise RunError(f"morph_prior {path} has no learner.npz (the parameters a prior starts from)")
    try:
        update = int(ckpt.read_learner_meta(rd.learner_path)["update"])
    except (ckpt.CheckpointError, KeyError, TypeError, ValueError) as e:
        raise RunError(f"morph_prior {rd.learner_path} is unreadable ({e})") from None
    seeds = list(meta.get("seeds") or [0])
    if config.morph_prior_seed is None:
        seed, how = best_seed(rd.read_metrics(), seeds)
    elif config.morph_prior_seed in seeds:
        seed, how = config.morph_prior_seed, "morph_prior_seed"
    else:
        raise RunError(f"morph_prior_seed {config.morph_prior_seed} is not a seed of {path}; its seeds: {seeds}")
    return Prior(path, meta.get("task"), method, seeds, seed, update, how)


def prior_params(prior: Prior) -> dict:
    """{tree path: array} of the prior seed's leader and critic parameters, from its learner file."""
    from sppo_jax import checkpoint as ckpt

    arrays, _ = ckpt.read_learner(RunDir(prior.run).learner_path)
    return {k: a[prior.seed_index] for k, a in arrays.items() if k.startswith(("['leader']", "['critic']"))}


def apply(trainer, state, prior: Prior) -> tuple:
    """The seed-stacked initial ``state`` of a new run with the prior's leader networks and design critics in every
    seed, and optimiser states fresh for them. Returns (state, the config.json record, `Prior.record`)."""
    import jax
    import jax.numpy as jnp

    from envs_mjx.tasks import TASK_CONFIGS
    from sppo_jax import prior as sp

    params = prior_params(prior)
    src = (sp.spec_of_params(params), TASK_CONFIGS[prior.task].body if prior.task in TASK_CONFIGS else None)
    dst = (trainer.env.obs_spec, trainer.env.config.body)
    one = jax.tree.map(lambda x: np.asarray(x[0]), {"leader": state.leader, "critic": state.critic})
    try:
        new, mapped = sp.transplant(one, params, src, dst)
    except sp.PriorError as e:
        raise RunError(
            f"morph_prior {prior.run} ({prior.task}) does not fit a {trainer.config.task} run: {e}"
        ) from None
    n = np.asarray(state.update).shape[0]
    stack = lambda t: jax.tree.map(lambda x: jnp.broadcast_to(jnp.asarray(x)[None], (n,) + x.shape), t)
    leader, critic = (
        stack(new["leader"]),
        {**state.critic, **stack({k: new["critic"][k] for k in ("skeleton", "attribute")})},
    )
    opt = jax.jit(jax.vmap(trainer.learner.init_opt_states))(leader, state.follower, critic)
    return state.replace(leader=leader, critic=critic, opt=opt), prior.record(mapped)
