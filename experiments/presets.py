"""Presets: batch/physics settings (smoke, paper, gpu, fast) and one sweep per paper experiment.

A *preset* is a set of `TrainConfig` overrides. An *experiment* is a list of runs (task, method, overrides)
reproducing one table or figure of the paper; `sppo train TASK --preset NAME` uses the first, `sppo list`
shows both.
"""

from __future__ import annotations

import math
import os

PAPER_TASKS = (
    "crawler",
    "cheetah",
    "swimmer",
    "walker-hard",
    "glider-hard",
    "terraincrosser",
    "pusher",
    "stepper",
    "stepper-hard",
)

_FAST_PHYSICS = {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4}
# The GPU presets' token packing (`TrainConfig.node_buckets`, `token_layout`): a minibatch's real nodes lie in
# 32-row tiles of several designs, and minibatches whose tiles need <= 16 or <= 22 rows per state run their networks
# on those alone (a crawler design of 13 nodes takes 16); compiling the two extra copies pays off at the GPU's
# batch, not at a CPU's. On one H100 this took 1.97 s per crawler sppo update against 2.20 s for the list at
# (14, 20) (docs/performance.md).
_GPU_PACKING = {"node_buckets": (16, 22), "token_layout": "tiles"}

PRESETS = {
    "smoke": (
        "minutes on a laptop CPU: 8 envs, 100-step episodes, Euler physics, 10 small updates, larger steps",
        dict(
            num_envs=8,
            unroll_length=64,
            episode_mode="lagged",
            num_updates=10,
            num_epochs=2,
            minibatch_size=256,
            leader_episodes_per_minibatch=8,
            eval_envs=2,
            eval_interval=5,
            policy_lr=1e-3,
            critic_lr=1e-3,  # 512-transition batches: larger steps so a few updates show learning
            env={"max_control_steps": 100},
            physics=dict(_FAST_PHYSICS),
        ),
    ),
    "sanity": (
        "the leader's CPU feedback loop (task known-optimum): reference sampler, 16 envs, >= 512 transitions per "
        "update, 40 updates, a larger leader step",
        dict(
            episode_mode="reference",
            num_envs=16,
            min_batch_size=512,
            num_updates=40,
            num_epochs=10,
            minibatch_size=128,
            leader_episodes_per_minibatch=32,
            eval_envs=4,
            eval_interval=5,
            policy_lr=2e-4,
            critic_lr=1e-3,
        ),
    ),
    "paper": (
        "the paper's batch: the reference sampler, 64 envs collecting >= 50,000 transitions of whole on-policy "
        "episodes per update, 1000 updates, RK4 physics",
        dict(
            **_GPU_PACKING,
            episode_mode="reference",
            num_envs=64,
            min_batch_size=50_000,
            num_updates=1000,
            eval_interval=10,
        ),
    ),
    "gpu": (
        "one GPU: the paper's batch (reference sampler, 64 envs per seed), updates in chunks of 10; fill the GPU "
        "with vmapped seeds (--seeds 0-6)",
        dict(
            **_GPU_PACKING,
            episode_mode="reference",
            num_envs=64,
            min_batch_size=50_000,
            num_updates=1000,
            updates_per_chunk=10,
            eval_interval=10,
            eval_envs=16,
        ),
    ),
    "fast": (
        "the gpu preset with fast physics (Euler, 4 solver iterations)",
        dict(
            **_GPU_PACKING,
            episode_mode="reference",
            num_envs=64,
            min_batch_size=50_000,
            num_updates=1000,
            updates_per_chunk=10,
            eval_interval=10,
            eval_envs=16,
            physics=dict(_FAST_PHYSICS),
        ),
    ),
    "fast-lagged": (
        "lagged records, 2048 envs x 25 steps (~51k transitions per update), fast physics: a stale, length-mixed "
        "leader batch (docs/batch-layouts.md), kept for comparison",
        dict(
            **_GPU_PACKING,
            episode_mode="lagged",
            num_envs=2048,
            unroll_length=25,
            num_updates=1000,
            updates_per_chunk=10,
            eval_interval=10,
            eval_envs=16,
            physics=dict(_FAST_PHYSICS),
        ),
    ),
    "fast-lagged-is": (
        "fast-lagged with the leader's data reweighted to the current leader (truncated importance weights)",
        dict(
            **_GPU_PACKING,
            episode_mode="lagged-is",
            num_envs=2048,
            unroll_length=25,
            num_updates=1000,
            updates_per_chunk=10,
            eval_interval=10,
            eval_envs=16,
            physics=dict(_FAST_PHYSICS),
        ),
    ),
}

# The power experiment's control-cost weights w of the reward (docs/environments.md, rewards; the paper's Equation
# velocity_reward_3d): the main runs' 1e-4 and the appendix's sweep (Table control-effort).
POWER_WEIGHTS = (1e-4, 1e-3, 1e-2, 1e-1)
# The manufacturability and torque-limit experiments (the paper's appendix, Tables complexity-material and torque;
# docs/environments.md, leader-objective terms): the leader's cost coefficients c, and the torque cap tau_max (N m).
MANUFACTURING_WEIGHTS = (0.0, 1.0, 10.0)
TORQUE_LIMIT = 50.0
TORQUE_PENALTY_WEIGHTS = (0.01, 0.1)

# The main table's methods, and Transform2Act's settings that differ from ours on a task it shares with the
# paper (its design_opt/cfg/gap.yml, the terrain task: gamma 0.999; docs/algorithm.md, the Transform2Act baseline)
MAIN_TABLE_METHODS = ("sppo", "bodygen", "transform2act", "nge", "ess")
TRANSFORM2ACT_TASK_SETTINGS = {"terraincrosser": {"gamma": 0.999}}

# The evolutionary baselines' budget in the main table (docs/algorithm.md, the evolutionary baselines): NGE's 125
# generations of a population of 20 with elimination rate 0.15 (the paper's appendix), the paper's 50M transitions
# shared out: 50M / 125 generations / 20 candidates = 20k control transitions per candidate and generation, here 5
# PPO updates x 32 envs x 128 steps = 20,480 (51.2M in all; the fitness episodes, eval_envs per candidate and
# generation, come on top). ESS, for which the paper gives no settings, gets the same population and budget.
EVOLUTION_SETTINGS = dict(
    population=20,
    num_updates=125,
    elimination_rate=0.15,
    updates_per_generation=5,
    num_envs=32,
    unroll_length=128,
    episode_mode="lagged",
    eval_envs=8,
)
PRESETS["evo-sanity"] = (
    "the evolutionary baselines' CPU check (task known-optimum): 6 bodies x 2 envs, 4 generations of one small "
    "PPO update each, half the population replaced per generation",
    dict(
        population=6,
        num_updates=4,
        elimination_rate=0.5,
        mutation_std=0.3,
        updates_per_generation=1,
        num_envs=2,
        unroll_length=32,
        episode_mode="lagged",
        num_epochs=1,
        minibatch_size=16,
        eval_envs=2,
        policy_lr=1e-3,
        critic_lr=1e-3,
    ),
)


def main_table_overrides(task: str, method: str) -> dict:
    """A main-table run's overrides: Transform2Act's task settings, the evolutionary baselines' budget."""
    if method == "transform2act":
        return TRANSFORM2ACT_TASK_SETTINGS.get(task, {})
    return dict(EVOLUTION_SETTINGS) if method in ("nge", "ess") else {}


# The morph-prior experiment's target task (the paper's Table morph-prior: a Crawler prior, then the Pusher).
MORPH_PRIOR_TARGET = "pusher"

# The payload experiment (appendix, payload constraint, Table payload): training with a payload on the root uniform
# in PAYLOAD_TRAIN kg per episode; its evaluation at each of PAYLOAD_LEVELS kg is `sppo eval RUN --disturb payload=..`.
PAYLOAD_TRAIN = (0.0, 0.6)
PAYLOAD_LEVELS = (0.2, 0.4, 0.6)

# Paper experiments: (description, [(task, method, overrides), ...]); "{task}" runs use the task given on the
# command line (default: the paper's task for that figure).
EXPERIMENTS = {
    "main-table": (
        "Table 1: 9 tasks x {sppo, bodygen, transform2act, nge, ess}, 7 seeds",
        [(t, m, main_table_overrides(t, m)) for t in PAPER_TASKS for m in MAIN_TABLE_METHODS],
    ),
    "lambda-sweep": (
        "Fisher damping lambda in {0, 0.5, 1, 5, 10, inf} (inf = decoupled PPO)",
        [
            ("{task}", "sppo" if not math.isinf(lam) else "ppo-decoupled", {"damping": lam})
            for lam in (0.0, 0.5, 1.0, 5.0, 10.0, math.inf)
        ],
    ),
    "clip-sweep": (
        "PPO clip epsilon in {0.1, 0.2, 0.4, 0.6, 0.8, none} on stepper",
        [("stepper", "sppo", {"clip": c}) for c in (0.1, 0.2, 0.4, 0.6, 0.8, None)],
    ),
    "fisher": (
        "curvature: Fisher vs Fisher-corrected vs analytic Hessian",
        [("{task}", "sppo", {"curvature": c}) for c in ("fisher", "fisher_correct", "analytic")],
    ),
    "horizon": (
        "leader horizon T (skeleton steps) in {3, 5, 7, 9, 11}",
        [("{task}", "sppo", {"env": {"num_skeleton_steps": t}}) for t in (3, 5, 7, 9, 11)],
    ),
    "sid-only": ("SID only: the Stackelberg gradient without PPO clipping", [("{task}", "sppo", {"clip": None})]),
    "power": (
        "power constraint (appendix, Table control-effort): control-cost weight w of the reward in "
        "{1e-4, 1e-3, 1e-2, 1e-1} x {sppo, bodygen}, 7 seeds",
        [("{task}", m, {"env": {"ctrl_cost_weight": w}}) for w in POWER_WEIGHTS for m in ("sppo", "bodygen")],
    ),
    "manufacturability": (
        "manufacturability constraint (appendix, Table complexity-material): leader cost c x (bodies + total mass), "
        "c in {0, 1, 10} x {sppo, bodygen}, 7 seeds",
        [
            ("{task}", m, {"env": {"manufacturing_weight": c}})
            for c in MANUFACTURING_WEIGHTS
            for m in ("sppo", "bodygen")
        ],
    ),
    "torque-limit": (
        "torque limits (appendix, Table torque): a 50 N m cap on every joint, leader cost c x the torque asked "
        "beyond it, c in {0.01, 0.1} x {sppo, bodygen}, 7 seeds",
        [
            ("{task}", m, {"env": {"torque_limit": TORQUE_LIMIT, "torque_penalty_weight": c}})
            for c in TORQUE_PENALTY_WEIGHTS
            for m in ("sppo", "bodygen")
        ],
    ),
    "payload": (
        "payload constraint (appendix, Table payload): {sppo, bodygen} trained with a root payload uniform in 0-0.6 kg "
        "per episode, 7 seeds; evaluate each run with `sppo eval RUN --disturb payload=0.2,0.4,0.6`",
        [("{task}", m, {"env": {"payload_mass": PAYLOAD_TRAIN}}) for m in ("sppo", "bodygen")],
    ),
    "morph-prior": (
        "morphology priors (appendix, Table morph-prior): {sppo, bodygen} on the pusher with and without a prior, "
        "each method's prior trained first on TASK (the paper's: crawler), 7 seeds",
        [("{task}", m, {}) for m in ("sppo", "bodygen")]
        + [(MORPH_PRIOR_TARGET, m, p) for p in ({}, {"morph_prior": "{task}-{method}"}) for m in ("sppo", "bodygen")],
    ),
}
# the experiments whose runs default to the paper's 7 seeds (--seeds overrides)
SEVEN_SEEDS = ("main-table", "power", "manufacturability", "torque-limit", "payload", "morph-prior")


def expand(name: str, task: str | None) -> list:
    """The runs (task, method, overrides) of experiment ``name``: "{task}" runs on ``task`` (the command line's);
    main-table keeps the runs of ``task`` alone unless it is None or "all"."""
    runs = [(task if t == "{task}" else t, m, _prior_named(extra, task, m)) for t, m, extra in EXPERIMENTS[name][1]]
    if name == "main-table" and task not in ("all", None):
        runs = [r for r in runs if r[0] == task]
    return runs


def _prior_named(extra: dict, task: str | None, method: str) -> dict:
    """``extra`` with a morph_prior of "{task}-{method}" (the prior run's directory name in the experiment,
    `experiments.cli.run_tag`) filled in."""
    if "morph_prior" not in extra:
        return extra
    return {**extra, "morph_prior": extra["morph_prior"].format(task=task, method=method)}


def prior_in(extra: dict, out_root: str) -> dict:
    """``extra`` with an experiment's morph_prior, a run directory name, under the experiment's ``out_root``."""
    if "morph_prior" not in extra:
        return extra
    return {**extra, "morph_prior": os.path.join(out_root, extra["morph_prior"])}


def describe() -> dict:
    """name -> one-line description, presets then experiments."""
    out = {k: v[0] for k, v in PRESETS.items()}
    out.update({f"experiment:{k}": v[0] for k, v in EXPERIMENTS.items()})
    return out


def preset_overrides(name: str) -> dict:
    if name not in PRESETS:
        raise KeyError(f"unknown preset {name!r}; valid: {', '.join(PRESETS)}")
    return dict(PRESETS[name][1])


ENGINE_OPTIONS = ("integrator", "solver_iterations", "ls_iterations")  # the physics options the presets set


def physics_of(name: str, trained=None) -> dict:
    """The physics overrides of preset ``name`` ({} for the presets that keep the template's own, RK4 physics).
    With ``trained`` (a run's own overrides: a `PhysicsOverrides` or a dict): those, less their engine options,
    plus the preset's; what `sppo eval --physics` evaluates a run in."""
    trained = trained.as_dict() if hasattr(trained, "as_dict") else dict(trained or {})
    kept = {k: v for k, v in trained.items() if k not in ENGINE_OPTIONS}
    return {**kept, **preset_overrides(name).get("physics", {})}
