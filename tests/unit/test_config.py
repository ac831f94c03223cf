"""TrainConfig: frozen and hashable (equal settings, equal configs), a lossless config.json round trip, old
config.json files still load, None is the one spelling of "off", and every bad value is a one-line `ConfigError`."""

import dataclasses
import json
import math

import pytest

import envs_mjx
from experiments import presets
from experiments.cli import apply_overrides
from morphologies.template import Physics
from sppo_jax.config import ConfigError, EnvOverrides, PhysicsOverrides, TrainConfig


def test_equal_settings_give_equal_hashable_configs():
    a = TrainConfig(
        env={"max_control_steps": 8}, physics={"integrator": "Euler", "geom_friction": [1, 0.5, 0.5]}, damping=10
    )
    b = TrainConfig(
        env=EnvOverrides(max_control_steps=8),
        physics=PhysicsOverrides(integrator="Euler", geom_friction=(1.0, 0.5, 0.5)),
        damping=10.0,
    )
    assert a == b and hash(a) == hash(b) and {a: 1}[b] == 1
    assert a.replace(damping=5.0) != a and a.replace(env={"max_control_steps": 9}) != a
    assert TrainConfig() == TrainConfig() and hash(TrainConfig()) == hash(TrainConfig())
    assert isinstance(a.damping, float) and a.physics.geom_friction == (1.0, 0.5, 0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.num_envs = 4
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.env.max_control_steps = 4


def test_overrides_name_every_task_and_physics_field():
    """The typed overrides follow the env's own dataclasses: every overridable field, nothing else."""
    task = {f.name for f in dataclasses.fields(envs_mjx.TaskConfig)} - {"name", "template", "body"}
    assert {f.name for f in dataclasses.fields(EnvOverrides)} == task
    assert {f.name for f in dataclasses.fields(PhysicsOverrides)} == {f.name for f in dataclasses.fields(Physics)}
    cfg = TrainConfig(env={"max_control_steps": 8}, physics={"integrator": "Euler"})
    assert cfg.env.as_dict() == {"max_control_steps": 8} and cfg.physics.as_dict() == {"integrator": "Euler"}


@pytest.mark.parametrize("preset", list(presets.PRESETS))
def test_every_preset_round_trips_through_config_json(preset):
    cfg = TrainConfig(task="crawler", **presets.preset_overrides(preset))
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg


def test_off_values_and_overrides_round_trip_through_config_json():
    cfg = TrainConfig(
        method="ppo-decoupled",
        damping=math.inf,
        clip=None,
        eval_interval=None,
        episode_mode="lagged",
        leader_episodes_cap=8,
        num_envs=8,
        s_gradient_limit=0.5,
        gradient_ratio_limit=None,
        env={"num_skeleton_steps": 3, "max_angle": math.inf},
        physics={"integrator": "Euler", "geom_solimp": (0.9, 0.95, 0.001)},
    )
    text = json.dumps(cfg.to_dict())
    assert '"damping": "inf"' in text and '"clip": null' in text and '"env": {"num_skeleton_steps": 3' in text
    assert TrainConfig.from_dict(json.loads(text)) == cfg


def test_every_experiment_run_is_a_valid_config():
    for _, runs in presets.EXPERIMENTS.values():
        for task, method, extra in runs:
            task = "crawler" if task == "{task}" else task
            TrainConfig(task=task, method=method, **{**presets.preset_overrides("paper"), **extra})


# config.json's "config" as written before the typed config: "off" spelt 0 and -1.0, damping as "inf"
OLD_CONFIG = {
    "task": "crawler",
    "method": "sppo",
    "seed": 0,
    "env": {},
    "physics": {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4},
    "episode_mode": "lagged",
    "num_envs": 2048,
    "unroll_length": 25,
    "num_updates": 1000,
    "updates_per_chunk": 5,
    "gamma": 0.995,
    "gae_lambda": 0.95,
    "clip": 0.2,
    "num_epochs": 10,
    "minibatch_size": 2048,
    "policy_lr": 5e-05,
    "critic_lr": 0.0003,
    "max_grad_norm": 40.0,
    "reward_shift": 0.0,
    "obs_clip": 10.0,
    "follower_samples": 6,
    "leader_episodes_per_minibatch": 342,
    "leader_episodes_cap": 0,
    "damping": 5.0,
    "cg_max_iters": 20,
    "cg_rtol": 0.001,
    "cg_atol": 1e-08,
    "gradient_ratio_limit": 1.0,
    "s_gradient_limit": -1.0,
    "curvature": "fisher",
    "eval_envs": 16,
    "eval_interval": 10,
}


def test_an_old_config_json_loads_with_none_for_off():
    cfg = TrainConfig.from_dict(json.loads(json.dumps(OLD_CONFIG)))
    assert cfg.leader_episodes_cap is None and cfg.s_gradient_limit is None and cfg.gradient_ratio_limit == 1.0
    assert cfg.lagged_leader_capacity == min(2048, 3 * 342)
    assert cfg.physics == PhysicsOverrides(integrator="Euler", solver_iterations=4, ls_iterations=4)
    assert cfg.env == EnvOverrides() and cfg.eval_interval == 10
    older = TrainConfig.from_dict(
        {
            **OLD_CONFIG,
            "eval_interval": 0,
            "gradient_ratio_limit": -1.0,
            "damping": "inf",
            "method": "ppo-decoupled",
            "env": {"max_control_steps": 200},
        }
    )
    assert older.eval_interval is None and older.gradient_ratio_limit is None and math.isinf(older.damping)
    assert older.env.max_control_steps == 200
    complete = TrainConfig.from_dict({"task": "crawler", "episode_mode": "complete", "num_envs": 16})
    assert complete.episode_mode == "reference" and complete.env_share == 1
    with pytest.raises(ConfigError, match="unknown config key"):
        TrainConfig.from_dict({**OLD_CONFIG, "learning_rate": 1.0})


def test_set_overrides_reach_the_typed_config():
    d = apply_overrides(
        presets.preset_overrides("smoke"),
        ["env.max_control_steps=200", "physics.integrator=RK4", "eval_interval=none", "lambda=inf", "clip=none"],
    )
    cfg = TrainConfig(task="crawler", **d)
    assert cfg.env.max_control_steps == 200 and cfg.physics.integrator == "RK4"
    assert cfg.physics.solver_iterations == 4  # the preset's other physics stay
    assert cfg.eval_interval is None and math.isinf(cfg.damping) and cfg.clip is None
    assert presets.physics_of("paper", cfg.physics) == {} and presets.physics_of("fast", {"floor_z": 1.0}) == {
        "floor_z": 1.0,
        "integrator": "Euler",
        "solver_iterations": 4,
        "ls_iterations": 4,
    }


@pytest.mark.parametrize(
    "kw, message",
    [
        (dict(task="nosuchtask"), "unknown task 'nosuchtask'; valid tasks: known-optimum"),
        (dict(method="ppo2"), "unknown method 'ppo2'; valid: sppo, bodygen, ppo-decoupled, transform2act"),
        (dict(episode_mode="complete"), "unknown episode_mode 'complete'; valid: reference, lagged, lagged-is"),
        (dict(rollout_loop="for"), "unknown rollout_loop 'for'; valid: while, scan"),
        (dict(curvature="hessian"), "unknown curvature 'hessian'; valid: fisher, fisher_correct, analytic"),
        (dict(num_envs=0), "num_envs must be >= 1 (got 0)"),
        (dict(num_envs=4.0), "num_envs must be an integer (got 4.0)"),
        (dict(num_envs=True), "num_envs must be an integer (got True)"),
        (dict(num_envs=None), "num_envs must be an integer, not none"),
        (dict(eval_envs=0), "eval_envs must be >= 1 (got 0)"),
        (dict(cg_max_iters=0), "cg_max_iters must be >= 1"),
        (dict(gamma=1.5), "gamma must lie in [0, 1] (got 1.5)"),
        (dict(gae_lambda=-0.1), "gae_lambda must lie in [0, 1]"),
        (dict(clip=0), "clip must be > 0 and finite, or none: no PPO clipping (got 0.0)"),
        (dict(clip=math.inf), "clip must be > 0 and finite, or none"),
        (dict(clip="none"), "clip must be a number or none (got 'none')"),
        (dict(damping=-1), "damping (lambda) must be >= 0, inf for no Stackelberg term (got -1.0)"),
        (dict(damping=None), "damping must be a number, not none"),
        (dict(policy_lr=0), "policy_lr must be > 0 (got 0.0)"),
        (dict(obs_clip=-1), "obs_clip must be > 0"),
        (dict(cg_atol=-1), "cg_atol must be >= 0"),
        (dict(fused_blocks=True, compute_dtype="bfloat16"), "fused_blocks runs float32 kernels: use compute_dtype"),
        (dict(fused_blocks=True, method="transform2act"), "fused_blocks fuses the transformer blocks"),
        (dict(fused_tile_rows=48), "fused_tile_rows must be one of 32, 64, 128 (got 48)"),
        (dict(token_layout="grid"), "unknown token_layout 'grid'; valid: list, tiles"),
        (dict(fused_jvp=True, method="bodygen"), "fused_jvp fuses the leader's CG solve: method 'bodygen' has none"),
        (dict(fused_jvp=True, curvature="analytic"), "fused_jvp fuses the Gauss-Newton Fisher's J u: use curvature"),
        (dict(fused_jvp=True, compute_dtype="bfloat16"), "fused_jvp runs float32 kernels: use compute_dtype"),
        (dict(fused_blocks=True, method="nge"), "fused_blocks fuses the transformer blocks: method 'nge' has GNNs"),
        (dict(reward_shift=math.nan), "reward_shift must be finite (got nan)"),
        (dict(eval_interval=0), "eval_interval must be an integer >= 1, or none: never evaluate (got 0)"),
        (dict(leader_max_age=-1), "leader_max_age must be an integer >= 0, or none: no age cap (got -1)"),
        (
            dict(episode_mode="lagged", num_envs=8, leader_episodes_cap=0),
            "leader_episodes_cap must be an integer >= 1, or none: min(num_envs, 3 leader minibatches) (got 0)",
        ),
        (dict(s_gradient_limit=-1.0), "s_gradient_limit must be > 0 and finite, or none: no clamp (got -1.0)"),
        (dict(gradient_ratio_limit=0), "gradient_ratio_limit must be > 0 and finite, or none: no ratio cap (got 0.0)"),
        (dict(leader_episodes_cap=4), "leader_episodes_cap applies to the lagged modes only"),
        (
            dict(episode_mode="lagged", num_envs=8, leader_episodes_cap=64),
            "leader_episodes_cap (64) must be <= num_envs (8)",
        ),
        (dict(num_updates=25, updates_per_chunk=10), "num_updates (25) must be a multiple of updates_per_chunk (10)"),
        (dict(env={"max_control_steps": 0}), "env.max_control_steps must be a positive integer (got 0)"),
        (dict(env={"max_control_steps": 2.5}), "env.max_control_steps must be an integer or none (got 2.5)"),
        (dict(env={"num_skeleton_steps": -1}), "env.num_skeleton_steps must be a non-negative integer (got -1)"),
        (dict(env={"reset_noise": -0.1}), "env.reset_noise must be >= 0"),
        (dict(env={"lift_until_free": 1}), "env.lift_until_free must be a boolean (true or false) or none (got 1)"),
        (dict(env={"gravity": 1}), "unknown env option(s) ['gravity']; valid: num_skeleton_steps"),
        (dict(env=[1]), "env must be a mapping of env options"),
        (dict(physics={"gravity": 1}), "unknown physics option(s) ['gravity']; valid: integrator"),
        (dict(physics={"integrator": "rk5"}), "unknown physics.integrator 'rk5'; valid: Euler, RK4, implicit"),
        (dict(physics={"floor": "ice"}), "unknown physics.floor 'ice'; valid: plane, none, terrain"),
        (dict(physics={"solver_iterations": 0}), "physics.solver_iterations must be an integer >= 1 (got 0)"),
        (dict(physics={"timestep": 0}), "physics.timestep must be > 0"),
        (dict(physics={"geom_friction": "high"}), "physics.geom_friction must be a list of numbers or none"),
    ],
)
def test_each_bad_value_is_a_one_line_error(kw, message):
    with pytest.raises(ConfigError) as e:
        TrainConfig(**kw)
    assert message in str(e.value) and len(str(e.value).splitlines()) == 1, str(e.value)
    with pytest.raises(ConfigError):  # replace validates too
        TrainConfig().replace(**kw)
