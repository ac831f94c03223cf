"""Stackelberg PPO and the BodyGen baseline: networks, rollout, advantages, updates and the jitted train loop."""

from morphologies._runtime import configure as _configure_runtime

_configure_runtime()

__version__ = "0.1.0"
