"""Training configuration: every hyper-parameter of spec/algorithm.md §10, plus the batch layout of this code base."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

METHODS = ("sppo", "bodygen", "ppo-decoupled")
EPISODE_MODES = ("reference", "lagged", "lagged-is")
ROLLOUT_LOOPS = ("while", "scan")
CURVATURES = ("fisher", "fisher_correct", "analytic")


class ConfigError(ValueError):
    """An invalid configuration value (reported to CLI users as a one-line error)."""


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """All settings of one run. Defaults are the paper's / reference code's (spec/algorithm.md §10).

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
    """

    task: str = "crawler"
    method: str = "sppo"
    seed: int = 0
    env: dict = dataclasses.field(default_factory=dict)  # envs_mjx.make overrides (TaskConfig fields)
    physics: dict = dataclasses.field(default_factory=dict)  # template physics overrides

    # batch
    episode_mode: str = "reference"
    num_envs: int = 64
    min_batch_size: int = 50_000  # reference sampler: at least this many transitions per update (spec §9.2)
    rollout_loop: str = "while"  # reference sampler: "while" (stop once all envs idle) or "scan" (static length)
    unroll_length: int = 782  # lagged modes: steps per env and update (~50k transitions with 64 envs)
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
    leader_episodes_cap: int = 0  # lagged modes: episode slots of a leader batch; 0: min(num_envs, 3 minibatches)
    leader_is_clip: float = 1.0  # lagged-is: truncation of the leader's importance weight
    leader_max_age: int | None = None  # lagged-is: drop episodes whose design is older (updates); None: no cap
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
    def lagged(self) -> bool:
        return self.episode_mode in ("lagged", "lagged-is")

    @property
    def env_share(self) -> int:
        """Reference sampler: the transitions each env collects before it finishes its episode and idles."""
        return math.ceil(self.min_batch_size / self.num_envs)

    @property
    def lagged_leader_capacity(self) -> int:
        """Lagged modes: static number of episode slots in a leader batch (finished episodes beyond are dropped)."""
        if self.leader_episodes_cap:
            return self.leader_episodes_cap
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
        if self.rollout_loop not in ROLLOUT_LOOPS:
            bad(f"unknown rollout_loop {self.rollout_loop!r}; valid: {', '.join(ROLLOUT_LOOPS)}")
        if self.curvature not in CURVATURES:
            bad(f"unknown curvature {self.curvature!r}; valid: {', '.join(CURVATURES)}")
        for k in ("num_envs", "min_batch_size", "unroll_length", "num_updates", "updates_per_chunk", "num_epochs",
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
        for k in ("policy_lr", "critic_lr", "max_grad_norm", "cg_rtol", "leader_is_clip"):
            if not getattr(self, k) > 0:
                bad(f"{k} must be > 0 (got {getattr(self, k)})")
        if self.leader_max_age is not None and int(self.leader_max_age) < 0:
            bad(f"leader_max_age must be >= 0 or none (got {self.leader_max_age})")
        if self.leader_episodes_cap and not self.lagged:
            bad("leader_episodes_cap applies to the lagged modes only: the reference sampler's leader batch holds "
                "every episode of the update")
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
        if d.get("episode_mode") == "complete":  # one whole episode per env: the reference sampler with share 1
            d.update(episode_mode="reference", min_batch_size=d.get("num_envs", cls.num_envs))
        if d.get("damping") == "inf":
            d["damping"] = math.inf
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ConfigError(f"unknown config key(s): {', '.join(sorted(unknown))}")
        return cls(**d)
