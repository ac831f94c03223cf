"""Stackelberg PPO and the BodyGen baseline: networks, rollout, advantages, updates and the jitted train loop."""

from morphologies._runtime import configure_xla as _configure_xla

_configure_xla()

__version__ = "0.1.0"
