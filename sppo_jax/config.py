"""Training configuration: every hyper-parameter of spec/algorithm.md §10, plus the batch layout of this code base."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

METHODS = ("sppo", "bodygen", "ppo-decoupled")
EPISODE_MODES = ("lagged", "complete")
CURVATURES = ("fisher", "fisher_correct", "analytic")


class ConfigError(ValueError):
    """An invalid configuration value (reported to CLI users as a one-line error)."""


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """All settings of one run. Defaults are the paper's / reference code's (spec/algorithm.md §10).

    Batch layout (DESIGN.md "Episodes that outlive a batch"): each update collects ``num_envs x unroll_length``
    env steps (design and control steps both count). ``episode_mode``:
      - "complete": every update starts all envs from the initial body and runs one whole episode each
        (``unroll_length`` is set to the maximum episode length); the leader learns from exactly these on-policy
        episodes, as the reference does.
      - "lagged": envs run continuously with auto-reset; each env keeps its episode's design transitions and a
        reservoir of its control samples, and a finished episode is handed to the next leader update.
    """

    task: str = "crawler"
    method: str = "sppo"
    seed: int = 0
    env: dict = dataclasses.field(default_factory=dict)  # envs_mjx.make overrides (TaskConfig fields)
    physics: dict = dataclasses.field(default_factory=dict)  # template physics overrides

    # batch
    episode_mode: str = "lagged"
    num_envs: int = 64
    unroll_length: int = 782  # ~50k transitions per update with 64 envs
    num_updates: int = 1000
    updates_per_chunk: int = 1  # updates per jitted call between host-side logging/checkpoints

    # PPO (spec §5-6)
    gamma: float = 0.995
    gae_lambda: float = 0.95
    clip: float | None = 0.2  # None: no PPO clipping in any surrogate (the paper's SID-only ablation)
    num_epochs: int = 10
    minibatch_size: int = 2048
    policy_lr: float = 5e-5
    critic_lr: float = 3e-4
    max_grad_norm: float = 40.0
    reward_shift: float = 0.0
    obs_clip: float = 10.0

    # Stackelberg leader step (spec §7)
    follower_samples: int = 6  # m per episode per optimisation epoch
    leader_episodes_per_minibatch: int = 342  # ceil(2048 / 6)
    leader_episodes_cap: int = 0  # 0: automatic (see `leader_capacity`)
    damping: float = 5.0  # lambda; inf = no Stackelberg term (ppo-decoupled)
    cg_max_iters: int = 20
    cg_rtol: float = 1e-3
    cg_atol: float = 1e-8
    gradient_ratio_limit: float = 1.0
    s_gradient_limit: float = -1.0
    curvature: str = "fisher"

    # evaluation (spec §9.3): deterministic episodes from the initial body
    eval_envs: int = 8
    eval_interval: int = 1  # evaluate every this many updates (0: never)

    def replace(self, **kw) -> "TrainConfig":
        return dataclasses.replace(self, **kw)

    # ---------------------------------------------------------------------------------------- derived

    @property
    def batch_size(self) -> int:
        return self.num_envs * self.unroll_length

    @property
    def leader_capacity(self) -> int:
        """Static number of episode slots in a leader batch (finished episodes beyond it are dropped)."""
        if self.leader_episodes_cap:
            return self.leader_episodes_cap
        if self.episode_mode == "complete":
            return self.num_envs
        return min(self.num_envs, 3 * self.leader_episodes_per_minibatch)

    @property
    def effective_damping(self) -> float:
        return math.inf if self.method == "ppo-decoupled" else float(self.damping)

    def validate(self) -> "TrainConfig":
        """Raise `ConfigError` with a one-line message on any invalid value; return self."""
        def bad(msg):
            raise ConfigError(msg)

        if self.method not in METHODS:
            bad(f"unknown method {self.method!r}; valid: {', '.join(METHODS)}")
        if self.episode_mode not in EPISODE_MODES:
            bad(f"unknown episode_mode {self.episode_mode!r}; valid: {', '.join(EPISODE_MODES)}")
        if self.curvature not in CURVATURES:
            bad(f"unknown curvature {self.curvature!r}; valid: {', '.join(CURVATURES)}")
        for k in ("num_envs", "unroll_length", "num_updates", "updates_per_chunk", "num_epochs",
                  "minibatch_size", "follower_samples", "leader_episodes_per_minibatch", "cg_max_iters"):
            if int(getattr(self, k)) < 1:
                bad(f"{k} must be >= 1 (got {getattr(self, k)})")
        for k in ("eval_envs", "eval_interval", "leader_episodes_cap"):
            if int(getattr(self, k)) < 0:
                bad(f"{k} must be >= 0 (got {getattr(self, k)})")
        if not (0.0 <= self.gamma <= 1.0) or not (0.0 <= self.gae_lambda <= 1.0):
            bad("gamma and gae_lambda must lie in [0, 1]")
        if self.clip is not None and not self.clip > 0:
            bad(f"clip must be > 0 or none (got {self.clip})")
        if not self.damping >= 0:
            bad(f"damping (lambda) must be >= 0 (got {self.damping})")
        for k in ("policy_lr", "critic_lr", "max_grad_norm", "cg_rtol"):
            if not getattr(self, k) > 0:
                bad(f"{k} must be > 0 (got {getattr(self, k)})")
        if self.leader_episodes_cap > self.num_envs:  # one finished-episode slot per env and update (train.py)
            bad(f"leader_episodes_cap ({self.leader_episodes_cap}) must be <= num_envs ({self.num_envs}): at most one "
                "finished episode per env and update reaches the leader")
        if self.num_updates % self.updates_per_chunk:  # a chunk is one compiled scan of updates_per_chunk updates
            bad(f"num_updates ({self.num_updates}) must be a multiple of updates_per_chunk ({self.updates_per_chunk}),"
                f" else the last chunk would train past it")
        return self

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["damping"] = "inf" if math.isinf(self.damping) else self.damping
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "TrainConfig":
        d = dict(d)
        if d.get("damping") == "inf":
            d["damping"] = math.inf
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ConfigError(f"unknown config key(s): {', '.join(sorted(unknown))}")
        return cls(**d)
