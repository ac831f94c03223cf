"""Test configuration: the XLA CPU flag, MUJOCO_GL and the compile cache are set before any test module imports jax."""

import sppo_jax

sppo_jax.configure()
