"""The env API's pytrees: observation, action and env state (docs/environments.md, observations and actions).

Everything is per env (unbatched); callers vmap. N = the template's node count, D = per-node feature width.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
from flax import struct

SKELETON, ATTRIBUTE, CONTROL = 0, 1, 2  # stage ids (docs/algorithm.md, the episode: leader and follower)


@dataclasses.dataclass(frozen=True)
class ObsSpec:
    """Static shape facts the networks need.

    Node feature row layout: [depth one-hot (depth_dim) | sim features (sim_dim) | design theta (design_dim)].
    Design-stage policies read only the depth and design columns (docs/algorithm.md, networks).
    """

    num_nodes: int
    depth_dim: int
    sim_dim: int
    design_dim: int = 5

    @property
    def feature_dim(self) -> int:
        return self.depth_dim + self.sim_dim + self.design_dim

    @property
    def design_columns(self) -> tuple:
        """Column indices of [depth one-hot | design] within a node row."""
        d = self.depth_dim
        return tuple(range(d)) + tuple(range(d + self.sim_dim, self.feature_dim))


@struct.dataclass
class Observation:
    """nodes: float [N, D] raw (unnormalised) features, zero rows for absent nodes; node_mask: bool [N];
    body_index: int32 [N] tree-path index (0 for absent nodes; < 256); stage: int32 [] (0/1/2)."""

    nodes: jax.Array
    node_mask: jax.Array
    body_index: jax.Array
    stage: jax.Array


@struct.dataclass
class Action:
    """One action pytree for every stage; the env reads the part of the current stage.

    skeleton: int32 [N] op per node (0 no-op, 1 add, 2 remove); attributes: float [N, 5] theta deltas;
    control: float [N] raw torque command per node (node 0, the root, has no motor and is ignored).
    """

    skeleton: jax.Array
    attributes: jax.Array
    control: jax.Array


@struct.dataclass
class State:
    """Env state. ``done = terminated | truncated``; after a done step the state has already auto-reset, and
    ``obs`` is the first observation of the next episode (``final_obs`` keeps the last one of the old episode,
    for bootstrapping on truncation)."""

    morph: Any  # morphologies.Morphology
    fields: dict  # per-env mjx.Model array fields of the body (morphologies.to_model_fields)
    data: Any  # mjx.Data
    stage: jax.Array  # int32 []
    design_step: jax.Array  # int32 [] steps taken in the design stages of this episode
    control_step: jax.Array  # int32 [] control steps taken in this episode
    obs: Observation
    final_obs: Observation
    reward: jax.Array
    done: jax.Array
    terminated: jax.Array
    truncated: jax.Array
    metrics: dict  # per-term reward values of the last step, episode statistics
    rng: jax.Array
