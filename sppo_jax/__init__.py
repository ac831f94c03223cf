"""Stackelberg PPO and the BodyGen baseline: networks, rollout, advantages, updates and the jitted train loop.

Importing changes no process state; call ``sppo_jax.configure()`` before jax starts (on CPU batched MJX needs
its XLA flag, docs/physics.md).
"""

from sppo_jax._runtime import configure

__version__ = "0.1.0"

__all__ = ["configure"]
