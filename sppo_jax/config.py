"""Training configuration: every hyper-parameter of the reference (docs/algorithm.md, hyper-parameters), the batch
layout of this code base (docs/batch-layouts.md) and typed env/physics overrides; frozen, hashable, and validated
on construction.

Every optional limit or feature is off when it is ``None``; no other value means "off".
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from typing import Any

METHODS = ("sppo", "bodygen", "ppo-decoupled", "transform2act")
# the evolutionary baselines: population-based design search (`sppo_jax.evolution`; docs/algorithm.md, the
# evolutionary baselines, NGE and ESS)
EVOLUTION_METHODS = ("nge", "ess")
METHODS = METHODS + EVOLUTION_METHODS
JOINT_PPO_METHODS = ("bodygen", "transform2act")  # one PPO over all stages: `updates.bodygen_update`
EPISODE_MODES = ("reference", "lagged", "lagged-is")
ROLLOUT_LOOPS = ("while", "scan")
CURVATURES = ("fisher", "fisher_correct", "analytic")
CG_PRECONDITIONERS = ("jacobi",)
INTEGRATORS = ("Euler", "RK4", "implicit", "implicitfast")  # MuJoCo's
FLOORS = ("plane", "none", "terrain")
COMPUTE_DTYPES = ("float32", "bfloat16")  # sppo_jax.networks.COMPUTE_DTYPES
FUSED_TILE_ROWS = (32, 64, 128)  # config.fused_tile_rows
TOKEN_LAYOUTS = ("list", "tiles")  # config.token_layout


def _is_whole(x) -> bool:
    """Whether x is a whole number (8 or 8.0, not True, "8" or 8.5): what an integer field accepts from JSON."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and float(x).is_integer()


class ConfigError(ValueError):
    """An invalid configuration value (reported to CLI users as a one-line error)."""


def _bad(msg: str):
    raise ConfigError(msg)


_WHAT = {
    float: "a number",
    int: "an integer",
    bool: "a boolean (true or false)",
    str: "a string",
    tuple: "a list of numbers",
}


def _check_type(where: str, value, base: type, optional: bool):
    """One-line error unless ``value`` is a ``base`` (an int also passes for float; a bool never passes for a
    number) or, where allowed, None. Returns the value in canonical form (float for floats, tuple for tuples)."""
    if value is None:
        if optional:
            return None
        _bad(f"{where} must be {_WHAT[base]}, not none")
    if base is float and isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if base is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if (
        base is tuple
        and isinstance(value, (tuple, list))
        and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value)
    ):
        return tuple(float(x) for x in value)
    if base in (bool, str) and isinstance(value, base):
        return value
    _bad(f"{where} must be {_WHAT[base]}{' or none' if optional else ''} (got {value!r})")


@functools.lru_cache(maxsize=None)
def _field_types(cls) -> dict[str, tuple[type, bool]]:
    """name -> (base type, None allowed) from the dataclass's annotations."""
    hints = typing.get_type_hints(cls)
    out = {}
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        args = typing.get_args(tp) if isinstance(tp, types.UnionType) or typing.get_origin(tp) is typing.Union else ()
        base = next(a for a in args if a is not type(None)) if args else tp
        out[f.name] = (typing.get_origin(base) or base, type(None) in args)
    return out


class _Overrides:
    """Typed overrides of another dataclass's fields: every field defaults to None, "keep the task's own value",
    so a config names only what it changes. `as_dict` gives the set ones, the keyword arguments of the builder."""

    prefix = ""

    def __post_init__(self):
        for name, (base, _) in _field_types(type(self)).items():
            object.__setattr__(self, name, _check_type(f"{self.prefix}.{name}", getattr(self, name), base, True))
        self._check_values()

    def _check_values(self):
        pass

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if getattr(self, f.name) is not None}

    @classmethod
    def of(cls, value):
        """``value`` (an instance, a dict of option -> value, or None) as an instance; unknown options raise."""
        if isinstance(value, cls):
            return value
        if value is None:
            return cls()
        if not isinstance(value, dict):
            _bad(f"{cls.prefix} must be a mapping of {cls.prefix} options (got {value!r})")
        valid = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(value) - set(valid))
        if unknown:
            _bad(f"unknown {cls.prefix} option(s) {unknown}; valid: {', '.join(valid)}")
        return cls(**value)


@dataclasses.dataclass(frozen=True)
class EnvOverrides(_Overrides):
    """The task settings a run may replace: the fields of `envs_mjx.TaskConfig` except its identity (``name``,
    ``template``, ``body``); docs/environments.md gives each task's own values. The termination limits keep the
    env's own spelling of "no limit" (-inf / inf), since None here keeps the task's limit."""

    prefix = "env"

    num_skeleton_steps: int | None = None  # T^stru, the leader's horizon (the horizon ablation varies it)
    max_control_steps: int | None = None
    ctrl_cost_weight: float | None = None
    reset_noise: float | None = None
    min_height: float | None = None
    max_height: float | None = None
    max_angle: float | None = None
    init_height: float | None = None
    lift_until_free: bool | None = None
    lateral_weight: float | None = None
    proximity_weight: float | None = None
    control_log_std: float | None = None
    # payload and disturbances (envs_mjx.TaskConfig; docs/environments.md, payload and disturbances)
    payload_mass: tuple | None = None
    disturb_force: float | None = None
    friction_noise: float | None = None
    # the leader-only objective terms and the torque cap (docs/environments.md, leader-objective terms)
    manufacturing_weight: float | None = None
    torque_limit: float | None = None
    torque_penalty_weight: float | None = None

    def _check_values(self):
        self._check_robustness()
        if self.num_skeleton_steps is not None and self.num_skeleton_steps < 0:
            _bad(f"env.num_skeleton_steps must be a non-negative integer (got {self.num_skeleton_steps})")
        if self.max_control_steps is not None and self.max_control_steps < 1:
            _bad(f"env.max_control_steps must be a positive integer (got {self.max_control_steps})")
        for k in ("ctrl_cost_weight", "reset_noise"):
            if getattr(self, k) is not None and not 0 <= getattr(self, k) < math.inf:
                _bad(f"env.{k} must be >= 0 and finite (got {getattr(self, k)})")
        self._check_leader_options()

    def _check_leader_options(self):
        """The leader-objective options: weights >= 0 and finite, a cap > 0 (inf: none), a torque penalty only
        with a finite cap (every task's own cap is inf)."""
        for k in ("manufacturing_weight", "torque_penalty_weight"):
            if getattr(self, k) is not None and not 0 <= getattr(self, k) < math.inf:
                _bad(f"env.{k} must be >= 0 and finite (got {getattr(self, k)})")
        if self.torque_limit is not None and not self.torque_limit > 0:
            _bad(f"env.torque_limit must be > 0 N m, or inf for no cap (got {self.torque_limit})")
        if self.torque_penalty_weight and not math.isfinite(self.torque_limit or math.inf):
            _bad("env.torque_penalty_weight needs a finite env.torque_limit (the cap it penalises)")

    def _check_robustness(self):
        """The payload and disturbance options: a payload is two finite masses 0 <= lo <= hi (kg), a force >= 0 and
        finite (N), a friction noise in [0, 1] (as `envs_mjx.tasks.robustness_error`)."""
        p = self.payload_mass
        if p is not None and not (len(p) == 2 and all(math.isfinite(x) for x in p) and 0.0 <= p[0] <= p[1]):
            _bad(f"env.payload_mass must be two finite masses [lo, hi] with 0 <= lo <= hi kg (got {list(p)})")
        if self.disturb_force is not None and not 0.0 <= self.disturb_force < math.inf:
            _bad(f"env.disturb_force must be >= 0 and finite newtons (got {self.disturb_force})")
        if self.friction_noise is not None and not 0.0 <= self.friction_noise <= 1.0:
            _bad(f"env.friction_noise must be in [0, 1] (got {self.friction_noise})")


@dataclasses.dataclass(frozen=True)
class PhysicsOverrides(_Overrides):
    """The engine options a run may replace: the fields of `morphologies.template.Physics` (docs/physics.md).
    The presets set the engine options (integrator, solver and line-search iterations); the MJCF defaults
    (friction, margins, densities, ...) are overridable too."""

    prefix = "physics"

    integrator: str | None = None
    solver_iterations: int | None = None
    ls_iterations: int | None = None
    timestep: float | None = None
    frame_skip: int | None = None
    joint_armature: float | None = None
    joint_damping: float | None = None
    joint_limited: bool | None = None
    geom_condim: int | None = None
    geom_density: float | None = None
    geom_friction: tuple | None = None
    geom_margin: float | None = None
    geom_solimp: tuple | None = None
    geom_solref: tuple | None = None
    fluid_density: float | None = None
    fluid_viscosity: float | None = None
    floor: str | None = None
    floor_friction: tuple | None = None
    floor_z: float | None = None

    def _check_values(self):
        if self.integrator is not None and self.integrator not in INTEGRATORS:
            _bad(f"unknown physics.integrator {self.integrator!r}; valid: {', '.join(INTEGRATORS)}")
        if self.floor is not None and self.floor not in FLOORS:
            _bad(f"unknown physics.floor {self.floor!r}; valid: {', '.join(FLOORS)}")
        for k in ("solver_iterations", "ls_iterations", "frame_skip", "geom_condim"):
            if getattr(self, k) is not None and getattr(self, k) < 1:
                _bad(f"physics.{k} must be an integer >= 1 (got {getattr(self, k)})")
        if self.timestep is not None and not self.timestep > 0:
            _bad(f"physics.timestep must be > 0 (got {self.timestep})")


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """All settings of one run; construction validates them (`ConfigError`, one line). Frozen and hashable:
    equal settings give equal, equally hashed configs, so a config can key caches and be a static jit argument.
    Defaults are the paper's / reference code's (docs/algorithm.md, hyper-parameters).

    Batch layout (``episode_mode``, docs/batch-layouts.md); design and control steps both count as transitions:
      - "reference" (the paper's batch): every update, each of the ``num_envs`` envs runs whole episodes from the
        initial body with the current policy until it holds ceil(min_batch_size / num_envs) transitions, finishes
        the episode it is in, then idles. The batch is exactly those complete, on-policy episodes (>=
        ``min_batch_size`` transitions), and the leader sees every design of the update with its whole return.
        ``unroll_length`` is unused; ``rollout_loop`` "while" stops stepping once every env idles.
      - "lagged": ``num_envs x unroll_length`` steps per update, envs run on with auto-reset; each env keeps its
        episode's design transitions and a reservoir of its control samples, and a finished episode is handed to
        the next leader update (its design may be many updates old).
      - "lagged-is": "lagged" with the leader's data reweighted to the current leader: per episode the truncated
        importance weight min(leader_is_clip, pi_now(design) / pi_behaviour(design)) from the stored behaviour
        log-probs scales its design advantages and its paired follower samples' advantages; episodes older than
        ``leader_max_age`` updates (None: no cap) are dropped.

    ``damping`` is the Fisher damping lambda of the leader's CG solve (docs/algorithm.md, the leader's CG solve);
    inf is its limit, no Stackelberg term (what method ``ppo-decoupled`` trains), not an "off" switch.
    """

    task: str = "crawler"
    method: str = "sppo"
    seed: int = 0
    env: EnvOverrides = EnvOverrides()  # task settings replaced (a dict of them is accepted)
    physics: PhysicsOverrides = PhysicsOverrides()  # template engine options replaced (a dict is accepted)

    # batch
    episode_mode: str = "reference"
    num_envs: int = 64
    min_batch_size: int = 50_000  # reference sampler: at least this many transitions per update
    rollout_loop: str = "while"  # reference sampler: "while" (stop once all envs idle) or "scan" (static length)
    unroll_length: int = 782  # lagged modes: steps per env and update (~50k transitions with 64 envs)
    num_updates: int = 1000
    updates_per_chunk: int = 1  # updates per jitted call between host-side logging/checkpoints

    # PPO (docs/algorithm.md, the clipped surrogates)
    gamma: float = 0.995
    gae_lambda: float = 0.95
    clip: float | None = 0.2  # None: no PPO clipping in any surrogate (the paper's SID-only ablation)
    num_epochs: int = 10
    minibatch_size: int = 2048
    # real nodes per state that a minibatch step is also compiled for; each minibatch's per-node layers run on its
    # real nodes packed at the smallest one holding their mean (sppo_jax/compact.py); the task's slot count (the
    # padded layout) is always one. Each bucket is another compiled copy of the minibatch step (~1.7x the compile
    # time for two), so None (off) is the default and the GPU presets turn it on (docs/performance.md, what moved it)
    node_buckets: tuple | None = None
    # how a bucket packs the real nodes: "list", one list of them, attention on the padded layout in between
    # (compact.token_layout); "tiles", tiles of several states each, attention within the tiles, the bucket picked
    # by the tiles' rows per state (compact.tile_layout; 13-node designs take 16 rows). No effect without buckets
    token_layout: str = "list"
    policy_lr: float = 5e-5
    critic_lr: float = 3e-4
    max_grad_norm: float = 40.0
    reward_shift: float = 0.0
    obs_clip: float = 10.0

    # Stackelberg leader step (docs/algorithm.md, the leader's Stackelberg gradient)
    follower_samples: int = 6  # m per episode per optimisation epoch
    leader_episodes_per_minibatch: int = 342  # ceil(2048 / 6)
    # episodes per leader minibatch that the leader step is also compiled for: a minibatch holding fewer episodes
    # than leader_episodes_per_minibatch runs at the smallest of these that holds them, so late in training (long
    # episodes, few of them per batch) the leader step and its CG solve cost what the episodes present cost, not
    # the minibatch's capacity; the same math, since every loss is a mean over the episodes present. Each one is
    # another compiled copy of the leader step (times the node buckets), so None (off) is the default
    # (docs/performance.md, what moved it)
    leader_episode_buckets: tuple | None = None
    leader_episodes_cap: int | None = None  # lagged modes: episode slots of a leader batch; None: min(num_envs,
    #                                         3 minibatches)
    leader_is_clip: float = 1.0  # lagged-is: truncation of the leader's importance weight
    leader_max_age: int | None = None  # lagged-is: drop episodes whose design is older (updates); None: no cap
    damping: float = 5.0  # lambda; inf: no Stackelberg term (ppo-decoupled)
    cg_max_iters: int = 20
    cg_rtol: float = 1e-3
    cg_atol: float = 1e-8
    cg_warm_start: bool = False  # x0 = the previous leader minibatch's s (the reference: x0 = 0)
    cg_preconditioner: str | None = None  # "jacobi": diag(F + lambda I) by Hutchinson; None: plain CG
    cg_probes: int = 4  # Rademacher probes of the Jacobi diagonal
    gradient_ratio_limit: float | None = 1.0  # cap on |Stackelberg term| / |surrogate gradient|; None: no cap
    s_gradient_limit: float | None = None  # element-wise clamp of the Stackelberg term; None: no clamp
    curvature: str = "fisher"

    # networks (docs/algorithm.md, networks): "bfloat16" runs the transformers' matmuls and activations in bf16 with
    # float32 accumulation, parameters float32; float32 runs only (an error under jax_enable_x64)
    compute_dtype: str = "float32"
    # the transformer blocks as fused kernels (sppo_jax.fused): in every minibatch step, and in the leader's CG
    # with the "fisher" curvature; with node_buckets on the real nodes, several designs per tile
    # (compact.tile_layout), the bucket picked by the tiles' rows per state; float32 only. Off: XLA's blocks
    fused_blocks: bool = False
    # rows of a fused kernel's tile, at least (32, 64 or 128): smaller tiles are joined (sppo_jax.fused.TILE_ROWS);
    # on Hopper GPUs products of >= 64 rows run as wgmma, and each tile reloads the block's parameters
    fused_tile_rows: int = 32
    # the forward-mode products J u of the leader's CG (the "fisher" curvature's Gauss-Newton Fisher) as fused
    # kernels, XLA's blocks everywhere else (Jᵀ included); with node_buckets in tiles, as with fused_blocks.
    # float32, sppo only
    fused_jvp: bool = False

    # evaluation (docs/algorithm.md, evaluation): deterministic episodes from the initial body
    eval_envs: int = 8
    eval_interval: int | None = 1  # evaluate every this many updates; None: never

    # morphology prior (docs/algorithm.md, morphology priors): a run directory whose leader networks and design
    # critics this run starts from, everything else fresh; None: no prior. ``morph_prior_seed``: which of its seeds
    # (None: the one of the best final evaluation). Checked against the directory when a new run starts
    # (`experiments.prior`), so a config still loads after its prior has moved.
    morph_prior: str | None = None
    morph_prior_seed: int | None = None

    # the evolutionary baselines (methods nge, ess; docs/algorithm.md, the evolutionary baselines): a generation is
    # one update of the run (num_updates = generations); every candidate body trains ``updates_per_generation`` PPO
    # updates of num_envs x unroll_length control steps, then the worst round(elimination_rate x population) are
    # replaced by mutated children of survivors (skeleton edit + N(0, mutation_std^2) on the design vector)
    population: int = 20
    elimination_rate: float = 0.15
    updates_per_generation: int = 1
    mutation_std: float = 0.1

    def __post_init__(self):
        object.__setattr__(self, "env", EnvOverrides.of(self.env))
        object.__setattr__(self, "physics", PhysicsOverrides.of(self.physics))
        types_ = _field_types(type(self))
        for name, (base, optional) in types_.items():
            if base in (EnvOverrides, PhysicsOverrides):
                continue
            object.__setattr__(self, name, _check_type(name, getattr(self, name), base, optional))
        for name in ("node_buckets", "leader_episode_buckets"):
            if getattr(self, name) is not None and all(_is_whole(b) for b in getattr(self, name)):
                object.__setattr__(self, name, tuple(int(b) for b in getattr(self, name)))
        self.validate()

    def replace(self, **kw) -> "TrainConfig":
        return dataclasses.replace(self, **kw)

    # ---------------------------------------------------------------------------------------- derived

    @property
    def batch_size(self) -> int:
        return self.num_envs * self.unroll_length

    @property
    def lagged(self) -> bool:
        return self.episode_mode in ("lagged", "lagged-is")

    @property
    def env_share(self) -> int:
        """Reference sampler: the transitions each env collects before it finishes its episode and idles."""
        return math.ceil(self.min_batch_size / self.num_envs)

    @property
    def lagged_leader_capacity(self) -> int:
        """Lagged modes: static number of episode slots in a leader batch (finished episodes beyond are dropped)."""
        if self.leader_episodes_cap is not None:
            return self.leader_episodes_cap
        return min(self.num_envs, 3 * self.leader_episodes_per_minibatch)

    @property
    def effective_damping(self) -> float:
        return math.inf if self.method == "ppo-decoupled" else self.damping

    # ---------------------------------------------------------------------------------------- validation

    def validate(self) -> "TrainConfig":
        """Raise `ConfigError` with a one-line message naming the first invalid field and its valid values; return
        self. Construction calls it, so every `TrainConfig` in existence is valid."""
        import jax

        import envs_mjx

        for k, valid in (
            ("method", METHODS),
            ("episode_mode", EPISODE_MODES),
            ("rollout_loop", ROLLOUT_LOOPS),
            ("curvature", CURVATURES),
            ("compute_dtype", COMPUTE_DTYPES),
            ("token_layout", TOKEN_LAYOUTS),
            ("task", envs_mjx.names()),
        ):
            if getattr(self, k) not in valid:
                _bad(f"unknown {k} {getattr(self, k)!r}; valid{' tasks' if k == 'task' else ''}: {', '.join(valid)}")
        for k in (
            "num_envs",
            "min_batch_size",
            "unroll_length",
            "num_updates",
            "updates_per_chunk",
            "num_epochs",
            "minibatch_size",
            "follower_samples",
            "leader_episodes_per_minibatch",
            "cg_max_iters",
            "cg_probes",
            "eval_envs",
        ):
            if getattr(self, k) < 1:
                _bad(f"{k} must be >= 1 (got {getattr(self, k)})")
        for k, low, what in (
            ("eval_interval", 1, "never evaluate"),
            ("leader_max_age", 0, "no age cap"),
            ("leader_episodes_cap", 1, "min(num_envs, 3 leader minibatches)"),
        ):
            if getattr(self, k) is not None and getattr(self, k) < low:
                _bad(f"{k} must be an integer >= {low}, or none: {what} (got {getattr(self, k)})")
        for k in ("gamma", "gae_lambda"):
            if not 0.0 <= getattr(self, k) <= 1.0:
                _bad(f"{k} must lie in [0, 1] (got {getattr(self, k)})")
        for k, what in (
            ("clip", "no PPO clipping"),
            ("gradient_ratio_limit", "no ratio cap"),
            ("s_gradient_limit", "no clamp"),
        ):
            if getattr(self, k) is not None and not 0 < getattr(self, k) < math.inf:
                _bad(f"{k} must be > 0 and finite, or none: {what} (got {getattr(self, k)})")
        if self.node_buckets is not None and not all(isinstance(b, int) and b >= 1 for b in self.node_buckets):
            _bad(f"node_buckets must be a list of integers >= 1, or none: no token packing (got {self.node_buckets})")
        if self.leader_episode_buckets is not None and not all(
            isinstance(b, int) and b >= 1 for b in self.leader_episode_buckets
        ):
            _bad(
                "leader_episode_buckets must be a list of integers >= 1, or none: full leader minibatches "
                f"(got {self.leader_episode_buckets})"
            )
        if not self.damping >= 0:
            _bad(f"damping (lambda) must be >= 0, inf for no Stackelberg term (got {self.damping})")
        for k in ("policy_lr", "critic_lr", "max_grad_norm", "cg_rtol", "leader_is_clip", "obs_clip"):
            if not getattr(self, k) > 0:
                _bad(f"{k} must be > 0 (got {getattr(self, k)})")
        if not math.isfinite(self.reward_shift):
            _bad(f"reward_shift must be finite (got {self.reward_shift})")
        if self.cg_preconditioner not in (None, *CG_PRECONDITIONERS):
            _bad(f"unknown cg_preconditioner {self.cg_preconditioner!r}; valid: none, {', '.join(CG_PRECONDITIONERS)}")
        if not self.cg_atol >= 0:
            _bad(f"cg_atol must be >= 0 (got {self.cg_atol})")
        if self.compute_dtype != "float32" and jax.config.jax_enable_x64:
            _bad(f"compute_dtype {self.compute_dtype!r} is for float32 runs: use float32 under jax_enable_x64")
        if self.fused_blocks and self.method in ("transform2act", *EVOLUTION_METHODS):
            _bad(f"fused_blocks fuses the transformer blocks: method {self.method!r} has GNNs")
        if self.fused_tile_rows not in FUSED_TILE_ROWS:
            _bad(f"fused_tile_rows must be one of {', '.join(map(str, FUSED_TILE_ROWS))} (got {self.fused_tile_rows})")
        if self.fused_jvp and self.method != "sppo":
            _bad(f"fused_jvp fuses the leader's CG solve: method {self.method!r} has none (use method 'sppo')")
        if self.fused_jvp and self.curvature != "fisher":
            _bad(f"fused_jvp fuses the Gauss-Newton Fisher's J u: use curvature 'fisher' (got {self.curvature!r})")
        if self.fused_jvp and self.compute_dtype != "float32":
            _bad(f"fused_jvp runs float32 kernels: use compute_dtype 'float32' (got {self.compute_dtype!r})")
        if self.fused_blocks and self.compute_dtype != "float32":
            _bad(f"fused_blocks runs float32 kernels: use compute_dtype 'float32' (got {self.compute_dtype!r})")
        if self.method == "transform2act" and self.compute_dtype != "float32":
            _bad(f"compute_dtype must be 'float32' for method 'transform2act' (got {self.compute_dtype!r})")
        if self.leader_episodes_cap is not None and not self.lagged:
            _bad(
                "leader_episodes_cap applies to the lagged modes only: the reference sampler's leader batch holds "
                "every episode of the update"
            )
        if (self.leader_episodes_cap or 0) > self.num_envs:  # one finished-episode slot per env and update
            _bad(
                f"leader_episodes_cap ({self.leader_episodes_cap}) must be <= num_envs ({self.num_envs}): at most "
                "one finished episode per env and update reaches the leader"
            )
        if self.num_updates % self.updates_per_chunk:  # a chunk is one compiled scan of updates_per_chunk updates
            _bad(
                f"num_updates ({self.num_updates}) must be a multiple of updates_per_chunk ({self.updates_per_chunk})"
                f", else the last chunk would train past it"
            )
        self._validate_prior()
        self._validate_evolution()
        return self

    def _validate_evolution(self) -> None:
        """The evolutionary baselines' fields: a population of >= 2, an elimination rate in [0, 1) that leaves a
        survivor, >= 1 PPO update per generation, a mutation scale >= 0, float32 GNN controllers."""
        if self.population < 2:
            _bad(f"population must be an integer >= 2 (got {self.population})")
        if not 0.0 <= self.elimination_rate < 1.0:
            _bad(f"elimination_rate must lie in [0, 1) (got {self.elimination_rate})")
        if self.updates_per_generation < 1:
            _bad(f"updates_per_generation must be >= 1 (got {self.updates_per_generation})")
        if not 0.0 <= self.mutation_std < math.inf:
            _bad(f"mutation_std must be >= 0 and finite (got {self.mutation_std})")
        if self.method in EVOLUTION_METHODS and self.compute_dtype != "float32":
            _bad(f"compute_dtype must be 'float32' for method {self.method!r} (got {self.compute_dtype!r})")

    def _validate_prior(self) -> None:
        """The morphology prior's fields: a non-empty path, and a seed >= 0 only together with a path."""
        if self.morph_prior is not None and not self.morph_prior.strip():
            _bad("morph_prior must be a run directory, or none: no prior (got an empty path)")
        if self.morph_prior_seed is not None and self.morph_prior is None:
            _bad("morph_prior_seed needs morph_prior (the run directory whose seed it picks)")
        if self.morph_prior_seed is not None and self.morph_prior_seed < 0:
            _bad(f"morph_prior_seed must be an integer >= 0, or none: the best seed (got {self.morph_prior_seed})")

    # ---------------------------------------------------------------------------------------- config.json

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of config.json: plain values, env/physics as dicts of the options set, inf as "inf"."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d["env"], d["physics"] = self.env.as_dict(), self.physics.as_dict()
        d["damping"] = "inf" if math.isinf(self.damping) else self.damping
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        """A config from `to_dict`'s form, also as written by earlier versions: episode_mode "complete" (one whole
        episode per env), and "off" spelt 0 (leader_episodes_cap, eval_interval) or <= 0 (gradient_ratio_limit,
        s_gradient_limit), which read as None."""
        d = dict(d)
        if d.get("episode_mode") == "complete":  # one whole episode per env: the reference sampler with share 1
            d.update(episode_mode="reference", min_batch_size=d.get("num_envs", cls.num_envs))
        if d.get("damping") == "inf":
            d["damping"] = math.inf
        for k in ("leader_episodes_cap", "eval_interval"):
            if d.get(k) == 0:
                d[k] = None
        for k in ("gradient_ratio_limit", "s_gradient_limit"):
            if isinstance(d.get(k), (int, float)) and d[k] <= 0:
                d[k] = None
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ConfigError(f"unknown config key(s): {', '.join(sorted(unknown))}")
        return cls(**d)
