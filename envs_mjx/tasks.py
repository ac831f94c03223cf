"""Task definitions: observation features, rewards, terminations and resets per task (docs/environments.md).

Every function is written over an array module ``xp`` (jax.numpy inside the MJX env, numpy in the CPU MuJoCo
reference path) and over the *padded* qpos/qvel layout, so both paths share one implementation.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from morphologies import worlds
from morphologies.fields import PaddedModel
from morphologies.template import Template

QVEL_CLIP = 10.0


@dataclasses.dataclass(frozen=True)
class TaskConfig:
    """Everything about a task beyond its body template; every field is overridable through ``make``.

    The defaults are the reference's (docs/environments.md, the tasks).
    """

    name: str
    template: str  # morphologies template name
    body: str  # "hopper" | "walker" | "gap" | "swimmer" | "ant" | "stair" | "pusher": features/reward family
    num_skeleton_steps: int = 5  # T^stru; the leader-horizon ablation varies it
    max_control_steps: int = 1000
    ctrl_cost_weight: float = 0.0  # 1e-4 for the 3-D tasks and the swimmer
    reset_noise: float = 0.005
    min_height: float = -np.inf  # terminate when root z <= min_height
    max_height: float = np.inf  # ... or root z >= max_height
    max_angle: float = np.inf  # degrees: |pitch| (planar) or tilt (3-D) >= max_angle terminates
    init_height: float | None = None  # ant family: root z set to this at reset and at the execution start
    lift_until_free: bool = False  # terraincrosser: raise the robot until it has no ground contact
    lateral_weight: float = 0.1  # pusher
    proximity_weight: float = 1.0  # pusher
    control_log_std: float = 0.0  # initial control log-std of the follower policy (task yml)
    # Payload and disturbances (docs/environments.md, payload and disturbances), off by default; the reference code
    # has none of them. A payload mass (lo, hi) in kg at the root body's origin, uniform per episode; a force of
    # disturb_force N on the root at every control step, in a random horizontal direction; every geom's friction
    # scaled by a factor uniform in [1 - friction_noise, 1 + friction_noise] per episode.
    payload_mass: tuple | None = None
    disturb_force: float = 0.0
    friction_noise: float = 0.0
    # leader-only objective terms and the torque cap (docs/environments.md, leader-objective terms); off by default
    manufacturing_weight: float = 0.0  # c: -c (bodies + total mass) of the design, once per episode
    torque_limit: float = np.inf  # tau_max (N m): every joint's |gear x ctrl| capped in the physics
    torque_penalty_weight: float = 0.0  # c: -c x the torque asked beyond tau_max, per control step

    @property
    def termination_enabled(self) -> bool:
        return bool(np.isfinite(self.min_height) or np.isfinite(self.max_height) or np.isfinite(self.max_angle))


def _registry() -> dict:
    hopper = dict(body="hopper", min_height=0.7, max_height=2.0, max_angle=20.0)
    walker = dict(body="walker", min_height=0.7, max_height=2.0, max_angle=60.0)
    ant = dict(ctrl_cost_weight=1e-4, reset_noise=0.1, init_height=0.4, control_log_std=-0.5)
    tasks = {
        "known-optimum": dict(
            template="known-optimum", body="optimum", max_control_steps=20, ctrl_cost_weight=1e-3, reset_noise=0.1
        ),
        "cheetah": dict(template="cheetah", **hopper),
        "crawler": dict(template="crawler", body="ant", min_height=0.0, max_height=2.0, max_angle=60.0, **ant),
        "swimmer": dict(template="swimmer", body="swimmer", ctrl_cost_weight=1e-4, reset_noise=0.1),
        "terraincrosser": dict(
            template="terraincrosser",
            body="gap",
            min_height=0.7,
            max_height=2.0,
            max_angle=20.0,
            lift_until_free=True,
            control_log_std=-0.5,
        ),
        "stepper": dict(template="stepper", body="stair", min_height=0.0, max_angle=90.0, **ant),
        "stepper-hard": dict(template="stepper-hard", body="stair", min_height=0.0, max_angle=90.0, **ant),
        "pusher": dict(template="pusher", body="pusher", min_height=0.0, max_height=2.0, max_angle=60.0, **ant),
    }
    for level in ("regular", "medium", "hard"):
        tasks[f"glider-{level}"] = dict(template=f"glider-{level}", **walker)
        tasks[f"walker-{level}"] = dict(template=f"walker-{level}", **walker)
    return {k: TaskConfig(name=k, **v) for k, v in tasks.items()}


TASK_CONFIGS = _registry()


def robustness_error(payload_mass, disturb_force, friction_noise) -> str | None:
    """The one-line error of invalid payload / disturbance options (`TaskConfig`), None when valid: a payload is
    two finite masses 0 <= lo <= hi (kg), a force magnitude is >= 0 and finite (N), a friction noise X is in [0, 1]
    (the factor 1 +- X stays >= 0)."""
    if payload_mass is not None:
        ok = len(payload_mass) == 2 and all(np.isfinite(payload_mass)) and 0.0 <= payload_mass[0] <= payload_mass[1]
        if not ok:
            return f"payload_mass must be two finite masses (lo, hi) with 0 <= lo <= hi kg (got {payload_mass})"
    if disturb_force is not None and not 0.0 <= disturb_force < np.inf:
        return f"disturb_force must be >= 0 and finite newtons (got {disturb_force})"
    if friction_noise is not None and not 0.0 <= friction_noise <= 1.0:
        return f"friction_noise must be in [0, 1] (got {friction_noise})"
    return None


SIM_DIMS = {"hopper": 5, "walker": 5, "gap": 6, "swimmer": 4, "optimum": 4, "ant": 13, "stair": 13, "pusher": 17}

# What each sim column of the ant family holds (docs/environments.md, observations): the root's height, orientation and
# free-joint velocity, the pusher's cube offset, and a non-root node's hinge angle and velocity (zero on the root).
# Columns of equal name mean the same in two bodies, which lets a morphology prior move between them
# (`sppo_jax.prior`).
_ANT_ROOT = ("height", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz")
SIM_COLUMNS = {
    "ant": _ANT_ROOT + ("joint_angle", "joint_velocity"),
    "stair": _ANT_ROOT + ("joint_angle", "joint_velocity"),
    "pusher": _ANT_ROOT + ("cube_dx", "cube_dy", "cube_dz", "zero", "joint_angle", "joint_velocity"),
}


# ------------------------------------------------------------------------------------------ known optimum
# A co-design task whose best design is known in closed form, for checking that a design learner learns
# (docs/batch-layouts.md). Its one design parameter is u = sin(theta * pi / 2) in [-1, 1] of limb L1's capsule
# size (physical size lo + (u + 1)(hi - lo) / 2, lo/hi the size bounds). The body lives L(u) = L_max (1 - u) / 2
# control steps (L_max = max_control_steps; the episode ends after step ceil(L), at least 1) and earns 1 + u per
# step of life (the last step its fraction of it): a trap in which designs that live longer earn less per step.
# The return is (1 + u) L(u) = L_max (1 - u^2) / 2, largest at u = 0, a size halfway between the bounds. The
# skeleton, the other attributes and the controls (beyond a small control cost) do not matter.
OPTIMUM_NODE, OPTIMUM_ATTR = 1, 3  # limb L1, the "size" column of the design vector


def optimum_design_value(xp, theta):
    """u in [-1, 1]: the sin-mapped design parameter of the known-optimum task."""
    return xp.sin(theta[OPTIMUM_NODE, OPTIMUM_ATTR] * (np.pi / 2))


def optimum_lifetime(cfg: TaskConfig, u):
    """L(u): the control steps a known-optimum body lives (a real number; its last step counts in part)."""
    return cfg.max_control_steps * (1.0 - u) / 2.0


def optimum_return(cfg: TaskConfig, u):
    """The episode return of design u without control cost: the objective the leader should maximise."""
    return (1.0 + u) * optimum_lifetime(cfg, np.asarray(u, np.float64))


def root_position(xp, cfg: TaskConfig, qpos):
    """World (x, y, z) of the root body origin (what the reference's get_body_com returns)."""
    if cfg.body in ("ant", "stair", "pusher"):
        return qpos[0:3]
    if cfg.body in ("swimmer", "optimum"):
        return xp.stack([qpos[0], qpos[1], xp.zeros_like(qpos[0])])
    return xp.stack([qpos[0], xp.zeros_like(qpos[0]), qpos[1]])  # planar xz: qpos[1] is absolute z


def tilt_degrees(xp, quat):
    """Angle between the body z-axis and world z: arccos(1 - 2(qx^2 + qy^2)) of the normalised quaternion."""
    q = quat / xp.sqrt(xp.sum(quat**2))
    return xp.degrees(xp.arccos(xp.clip(1.0 - 2.0 * (q[1] ** 2 + q[2] ** 2), -1.0, 1.0)))


# -------------------------------------------------------------------------------------------- observations


def sim_features(xp, cfg: TaskConfig, template: Template, pm: PaddedModel, qpos, qvel):
    """float [N, sim_dim]: the per-node simulation features (docs/environments.md, observations; qvel clipped)."""
    n = template.num_nodes
    v = xp.clip(qvel, -QVEL_CLIP, QVEL_CLIP)
    hinge_q = qpos[np.maximum(pm.qpos, 0)] * (pm.qpos >= 0)
    hinge_v = v[np.maximum(pm.dof, 0)] * (pm.dof >= 0)
    is_root = np.arange(n) == 0
    z = xp.zeros((n,), qpos.dtype)
    b = cfg.body
    if b in ("hopper", "walker", "gap"):
        root = xp.stack([qpos[2], qpos[1], v[2], v[1], v[0]])
        other = xp.stack([hinge_q, z, hinge_v, z, z], axis=1)
        feats = xp.where(is_root[:, None], root[None, :], other)
        if b == "gap":
            x = qpos[0] / 3.2
            phase = x - xp.trunc(x)
            feats = xp.concatenate([xp.full((n, 1), phase, qpos.dtype), feats], axis=1)
        return feats
    if b in ("swimmer", "optimum"):
        root = xp.stack([qpos[2], v[2], v[1], v[0]])
        other = xp.stack([hinge_q, hinge_v, z, z], axis=1)
        return xp.where(is_root[:, None], root[None, :], other)
    # ant family: root [height, quat(4), qvel[0:6], extras..., 0, 0]; others [0..., angle, velocity]
    height = qpos[2]
    if b == "stair":
        ground = worlds.terrain_height(xp, template.world, qpos[0], qpos[1])
        height = qpos[2] - ground
        height = xp.where((height < 0) & (height > -1e-6), 0.0, height)
    parts = [height[None], qpos[3:7], v[0:6]]
    if b == "pusher":
        cube = cube_position(xp, pm, qpos)
        parts.append(cube - qpos[0:3])
        parts.append(xp.zeros((3,), qpos.dtype))
    else:
        parts.append(xp.zeros((2,), qpos.dtype))
    root = xp.concatenate(parts)
    d = root.shape[0]
    other = xp.concatenate([xp.zeros((n, d - 2), qpos.dtype), hinge_q[:, None], hinge_v[:, None]], axis=1)
    return xp.where(is_root[:, None], root[None, :], other)


def cube_position(xp, pm: PaddedModel, qpos):
    """The pusher cube's body frame origin (slide_x, slide_y, 0) (docs/environments.md, the Pusher)."""
    a = pm.cube_qpos
    return xp.stack([qpos[a[0]], qpos[a[1]], xp.zeros_like(qpos[a[0]])])


# ---------------------------------------------------------------------------------- reward and termination


def reward_terms(
    xp,
    cfg: TaskConfig,
    pm: PaddedModel,
    dt: float,
    qpos_before,
    qpos_after,
    ctrl,
    ctrl_mask,
    theta=None,
    control_step=None,
):
    """Per-term execution reward (docs/environments.md, rewards; terminations); returns (total, dict of terms).
    ``theta`` [N, 5] (the body's design vector) and ``control_step`` (control steps taken, this one included) are
    read by the known-optimum task only."""
    p0 = root_position(xp, cfg, qpos_before)
    p1 = root_position(xp, cfg, qpos_after)
    terms = {}
    nact = xp.maximum(xp.sum(ctrl_mask), 1)
    ctrl_cost = -cfg.ctrl_cost_weight * xp.sum(xp.where(ctrl_mask, ctrl**2, 0.0)) / nact
    if cfg.body == "pusher":
        c0 = cube_position(xp, pm, qpos_before)
        c1 = cube_position(xp, pm, qpos_after)
        terms["cube_forward"] = (c1[0] - c0[0]) / dt
        terms["cube_lateral"] = -cfg.lateral_weight * xp.abs(c1[1] - c0[1]) / dt
        terms["proximity"] = cfg.proximity_weight / (1.0 + xp.sqrt(xp.sum((c1 - p1) ** 2)))
    elif cfg.body == "optimum":
        terms["design"] = xp.zeros(())
        if theta is not None:
            u = optimum_design_value(xp, theta)
            alive = xp.clip(optimum_lifetime(cfg, u) - (control_step - 1), 0.0, 1.0)
            terms["design"] = (1.0 + u) * alive
    else:
        terms["forward"] = (p1[0] - p0[0]) / dt
    if cfg.ctrl_cost_weight:
        terms["ctrl_cost"] = ctrl_cost
    total = sum(terms.values())
    return total, terms


def is_terminated(xp, cfg: TaskConfig, qpos, qvel, theta=None, control_step=None):
    """Physical failure after the step (docs/environments.md, rewards; terminations), or a non-finite state; for
    the known-optimum task, the end of the body's lifetime (``control_step``: control steps taken, this one
    included)."""
    bad = ~(xp.all(xp.isfinite(qpos)) & xp.all(xp.isfinite(qvel)))
    if cfg.body in ("ant", "stair", "pusher"):
        z = qpos[2]
        angle = tilt_degrees(xp, qpos[3:7])
    elif cfg.body == "swimmer":
        return bad
    elif cfg.body == "optimum":
        return bad | (control_step >= optimum_lifetime(cfg, optimum_design_value(xp, theta)))
    else:
        z = qpos[1]
        angle = xp.abs(xp.degrees(qpos[2]))
    fail = (z <= cfg.min_height) | (z >= cfg.max_height) | (angle >= cfg.max_angle)
    return bad | fail


# ------------------------------------------------------------------------------- leader-objective terms
# Terms of the leader's objective only (docs/environments.md, leader-objective terms): they enter the design return
# of the episode (its value targets and design advantages), never the follower's control reward or its GAE.
MANUFACTURING_TERMS = ("complexity", "material")
TORQUE_TERM = "torque_violation"


def leader_term_names(cfg: TaskConfig) -> tuple:
    """The leader-only terms a task config turns on, in order: none by default."""
    names = MANUFACTURING_TERMS if cfg.manufacturing_weight else ()
    return names + ((TORQUE_TERM,) if cfg.torque_penalty_weight else ())


def manufacturing_terms(cfg: TaskConfig, num_bodies, total_mass) -> dict:
    """The manufacturability cost of a design, given once per episode: structural complexity -c x (number of
    bodies, the root included) and material cost -c x (total mass in kg) (the paper's appendix, manufacturability
    constraint)."""
    c = cfg.manufacturing_weight
    return {"complexity": -c * num_bodies, "material": -c * total_mass}


def capped_control(xp, cfg: TaskConfig, ctrl, gear):
    """The control with every joint's torque |gear x clip(ctrl, -1, 1)| capped at ``torque_limit``: the control
    clipped to +-min(1, tau_max / gear), which makes the motor's force exactly clip(gear x clip(ctrl), +-tau_max),
    what MuJoCo's actuator force range would apply (docs/environments.md, leader-objective terms)."""
    tau = cfg.torque_limit
    bound = xp.where(gear > tau, tau / xp.maximum(gear, 1e-12), 1.0)
    return xp.clip(ctrl, -bound, bound)


def torque_violation(xp, cfg: TaskConfig, ctrl, gear):
    """-c x sum over the joints of max(0, |gear x clip(ctrl, -1, 1)| - tau_max): the torque the policy asked for
    beyond the cap in one control step (absent nodes have gear 0 and ask for none)."""
    asked = xp.abs(gear * xp.clip(ctrl, -1.0, 1.0))
    return -cfg.torque_penalty_weight * xp.sum(xp.maximum(asked - cfg.torque_limit, 0.0))


def check_leader_options(cfg: TaskConfig, where: str = "") -> None:
    """ValueError (one line) for a bad manufacturing weight, torque limit or torque penalty weight."""
    for k in ("manufacturing_weight", "torque_penalty_weight"):
        if not 0 <= getattr(cfg, k) < np.inf:
            raise ValueError(f"{where}{k} must be >= 0 and finite (got {getattr(cfg, k)})")
    if not cfg.torque_limit > 0:
        raise ValueError(f"{where}torque_limit must be > 0 N m, or inf for no cap (got {cfg.torque_limit})")
    if cfg.torque_penalty_weight and not np.isfinite(cfg.torque_limit):
        raise ValueError(f"{where}torque_penalty_weight needs a finite {where}torque_limit (the cap it penalises)")


LIFT_STEP = 0.05  # m per lift of TerrainCrosser's execution start
MAX_LIFTS = 80


def lift_until_free(xp, qpos, touching, step: float = LIFT_STEP, max_lifts: int = MAX_LIFTS):
    """TerrainCrosser's execution start (docs/environments.md, resets): raise the planar root (``qpos[1]``, its
    height) by ``step`` while ``touching(qpos)`` says a robot geom is within contact margin of the ground, at most
    ``max_lifts`` times. With numpy a Python loop over a copy; with jax.numpy a traceable ``lax.while_loop``."""
    if xp is np:
        qpos = np.array(qpos, np.float64)
        for _ in range(max_lifts):
            if not touching(qpos):
                break
            qpos[1] += step
        return qpos
    import jax

    def cond(carry):
        q, k = carry
        return (k < max_lifts) & touching(q)

    def body(carry):
        q, k = carry
        return q.at[1].add(step), k + 1

    return jax.lax.while_loop(cond, body, (qpos, 0))[0]
