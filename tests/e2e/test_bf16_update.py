"""compute_dtype "bfloat16" (docs/algorithm.md, networks) runs a whole Stackelberg update: rollout, CG solve and
PPO steps, with finite losses and float32 parameters that move."""

import jax
import numpy as np

from sppo_jax.train import make_train, params_checksum


def test_bfloat16_update_runs_and_keeps_float32_master_weights(tiny_config):
    tr = make_train(tiny_config(compute_dtype="bfloat16"))
    assert tr.learner.networks.compute_dtype == np.dtype("bfloat16")
    state = tr.init(jax.random.key(0))
    before = float(params_checksum(state))
    state, m = tr.jit_train_chunk(state)
    for k in ("update/control_value_loss", "update/design_value_loss"):
        assert np.all(np.isfinite(np.asarray(m[k]))), k
    assert float(params_checksum(state)) != before
    leaves = jax.tree.leaves((state.leader, state.follower, state.critic))
    assert {x.dtype for x in leaves} == {np.dtype("float32")}
