"""The learner file (`save_learner` / `load_learner`): what travels between GPU sessions. Round trip, and one-line
errors for a corrupt file or one of another run."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from sppo_jax import checkpoint as ckpt
from sppo_jax.advantages import RunningNorm
from sppo_jax.train import TrainState


def _state(seed, width=4):
    """A tiny TrainState (toy networks; the rollout carry an array: the learner file must leave it alone)."""
    k = jax.random.split(jax.random.PRNGKey(seed), 4)
    norm = RunningNorm(count=jnp.asarray(3.0 + seed), mean=jnp.full((5,), 0.1 * seed), var=jnp.ones((5,)))
    return TrainState(
        leader={"w": jax.random.normal(k[0], (3, width)), "empty": jnp.zeros((0,))},
        follower={"w": jax.random.normal(k[1], (width,))},
        critic={"v": jax.random.normal(k[2], (2, 2))},
        opt={"mu": jnp.full((7,), float(seed))},
        obs_norm=norm,
        design_ret_norm=norm,
        control_ret_norm=norm,
        carry=jnp.full((6,), float(seed)),
        rng=k[3],
        update=jnp.asarray(10 * seed, jnp.int32),
        transitions=jnp.asarray(512.0 * seed),
    )


def test_round_trip_restores_the_learner_and_keeps_the_rest(tmp_path):
    path = str(tmp_path / "learner.npz")
    saved = _state(1)
    ckpt.save_learner(path, saved, {"task": "crawler", "update": 10})
    assert ckpt.read_learner_meta(path) == {"task": "crawler", "update": 10}
    target = _state(2)
    got, meta = ckpt.load_learner(path, target)
    assert meta["update"] == 10
    for f in ckpt.LEARNER_FIELDS:
        for a, b in zip(jax.tree.leaves(getattr(got, f)), jax.tree.leaves(getattr(saved, f))):
            np.testing.assert_array_equal(a, b)
            assert np.asarray(a).dtype == np.asarray(b).dtype
    # the optimiser moments and the rollout carry are not in the file: the target's stay
    np.testing.assert_array_equal(got.opt["mu"], target.opt["mu"])
    np.testing.assert_array_equal(got.carry, target.carry)
    assert not (tmp_path / "learner.npz.tmp.npz").exists()


def test_corrupt_or_foreign_learner_files_are_one_line_errors(tmp_path):
    path = str(tmp_path / "learner.npz")
    (tmp_path / "learner.npz").write_bytes(b"garbage")
    with pytest.raises(ckpt.CheckpointError, match="is not a learner file"):
        ckpt.load_learner(path, _state(0))
    with pytest.raises(ckpt.CheckpointError, match="is not a learner file"):
        ckpt.read_learner_meta(path)
    ckpt.save_learner(path, _state(0, width=4), {"task": "crawler", "update": 0})
    with pytest.raises(
        ckpt.CheckpointError,
        match=r"does not match this run: \['follower'\]\['w'\] is float32\[4\], "
        r"the run needs float32\[8\]",
    ):
        ckpt.load_learner(path, _state(0, width=8))
    other = _state(0).replace(critic={"v": jnp.zeros((2, 2)), "extra": jnp.zeros((1,))})
    with pytest.raises(ckpt.CheckpointError, match="it has no"):
        ckpt.load_learner(path, other)
    fewer = _state(0).replace(critic={})
    with pytest.raises(ckpt.CheckpointError, match="which the run has not"):
        ckpt.load_learner(path, fewer)
