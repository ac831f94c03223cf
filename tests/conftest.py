"""Test configuration: the runtime is configured before any test module imports jax, the tests under tests/e2e/
carry the ``slow`` marker, and ``tiny_config`` gives the smallest training config that runs every part of an
update."""

import pytest

import sppo_jax

sppo_jax.configure()

from sppo_jax.config import TrainConfig  # noqa: E402  (after configure: jax must not start first)

# Glider-Regular in Euler physics with 8-step episodes: 8 envs x 16 steps, so several episodes finish per update and
# the leader batch, the CG solve and the follower epochs all run.
TINY = dict(
    task="glider-regular",
    method="sppo",
    episode_mode="lagged",
    num_envs=8,
    unroll_length=16,
    num_updates=2,
    num_epochs=1,
    minibatch_size=32,
    leader_episodes_per_minibatch=4,
    follower_samples=2,
    eval_envs=1,
    env={"max_control_steps": 8},
    physics={"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4},
)


@pytest.fixture
def tiny_config():
    """``tiny_config(**overrides)`` -> `TrainConfig`: the tiny config with ``overrides`` replacing its fields."""

    def make(**overrides) -> TrainConfig:
        return TrainConfig(**{**TINY, **overrides})

    return make


def pytest_collection_modifyitems(config, items):
    """tests/e2e/ is the slow tier (``-m slow`` selects it, ``-m "not slow"`` or ``tests/unit`` skips it)."""
    for item in items:
        if "e2e" in item.path.parts:
            item.add_marker(pytest.mark.slow)
