"""The phase-separated co-design environments (skeleton -> attribute -> control) in MuJoCo MJX.

Importing changes no process state; on CPU call ``sppo_jax.configure()`` before jax starts (docs/physics.md).
"""

import dataclasses
import math

import morphologies as _M
from envs_mjx import tasks as _tasks
from envs_mjx.env import CoDesignEnv
from envs_mjx.tasks import TASK_CONFIGS, TaskConfig
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec, State


def names() -> tuple:
    """The registered task names: known-optimum (the leader check of docs/batch-layouts.md), then the paper's 13."""
    return tuple(TASK_CONFIGS)


def make(name: str, physics: dict | None = None, **overrides) -> CoDesignEnv:
    """Build a task's env. ``overrides`` replace `TaskConfig` fields (e.g. ``num_skeleton_steps=7``,
    ``max_control_steps=200``, ``ctrl_cost_weight=0``); ``physics`` replaces engine options of the template
    (e.g. ``{"integrator": "Euler", "solver_iterations": 4}``)."""
    if name not in TASK_CONFIGS:
        raise KeyError(f"unknown task {name!r}; valid tasks: {', '.join(TASK_CONFIGS)}")
    valid = {f.name for f in dataclasses.fields(TaskConfig)} - {"name", "template", "body"}
    bad = set(overrides) - valid
    if bad:
        raise KeyError(f"unknown env option(s) {sorted(bad)} for task {name!r}; valid: {sorted(valid)}")
    if overrides.get("payload_mass") is not None:  # a list (JSON) as a hashable tuple
        overrides = {**overrides, "payload_mass": tuple(float(x) for x in overrides["payload_mass"])}
    config = dataclasses.replace(TASK_CONFIGS[name], **overrides)
    if config.num_skeleton_steps < 0 or config.max_control_steps < 1:
        raise ValueError("num_skeleton_steps must be >= 0 and max_control_steps >= 1")
    if not 0 <= config.ctrl_cost_weight < math.inf:
        raise ValueError(f"ctrl_cost_weight must be >= 0 and finite (got {config.ctrl_cost_weight})")
    err = _tasks.robustness_error(config.payload_mass, config.disturb_force, config.friction_noise)
    if err:
        raise ValueError(err)
    _tasks.check_leader_options(config)
    template = _M.get_template(config.template, **({"physics": physics} if physics else {}))
    return CoDesignEnv(config, template)


__all__ = [
    "ATTRIBUTE",
    "CONTROL",
    "SKELETON",
    "Action",
    "CoDesignEnv",
    "Observation",
    "ObsSpec",
    "State",
    "TaskConfig",
    "make",
    "names",
]
