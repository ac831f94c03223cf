"""Method transform2act end to end on small crawler batches: BodyGen's joint PPO update on the GNN networks is one
jitted program that steps only the stage networks present in a minibatch, and its state round-trips through the
checkpoint and the learner file (docs/algorithm.md, the Transform2Act baseline)."""

import functools

import jax
import jax.numpy as jnp
import numpy as np
from test_learner_updates import _bodygen_batches, _tiny_learner


def test_update_is_one_jitted_program_stepping_the_present_stages(tiny_config):
    """The batches of the BodyGen gating test: 12 design states in the first of two minibatches of 16, so per
    epoch the skeleton/attribute networks take 1 Adam step and the control ones 2. A second call with the same
    shapes reuses the one compiled program."""
    from sppo_jax import gnn
    from sppo_jax.updates import bodygen_update

    tr, st, rng, obs = _tiny_learner(tiny_config, "transform2act", seed=1)
    assert isinstance(tr.learner.networks.control, gnn.GNNPolicy)
    assert float(st.follower["control"]["action_log_std"]) == gnn.CONTROL_LOG_STD_INIT
    fb, lb = _bodygen_batches(tr, st, rng, obs)
    update = jax.jit(functools.partial(bodygen_update, tr.learner, num_skel=tr.env.config.num_skeleton_steps))
    params, opt, met = update((st.leader, st.follower, st.critic), st.opt, fb, lb, jax.random.PRNGKey(2))
    assert float(met["minibatches"]) == 2
    count = lambda state: int(state[0].count)  # noqa: E731
    for group in ("policy", "critic"):
        assert count(opt[group]["skeleton"]) == 2 and count(opt[group]["attribute"]) == 2, group
        assert count(opt[group]["control"]) == 4, group
    for new, old in zip(params, (st.leader, st.follower, st.critic)):
        for name in new:
            moved = [not np.array_equal(a, b) for a, b in zip(jax.tree.leaves(new[name]), jax.tree.leaves(old[name]))]
            assert any(moved), name
    assert all(np.all(np.isfinite(x)) for x in jax.tree.leaves(params))
    update(params, opt, fb.replace(adv=-fb.adv), lb, jax.random.PRNGKey(3))
    assert update._cache_size() == 1


def test_checkpoint_and_learner_file_round_trip(tiny_config, tmp_path):
    """A transform2act TrainState saved and restored (orbax checkpoint; learner .npz) into a fresh state of another
    seed gives back its parameters exactly."""
    from sppo_jax import checkpoint as ckpt

    tr, st, _, _ = _tiny_learner(tiny_config, "transform2act", seed=0)
    st = st.replace(update=jnp.asarray(3, jnp.int32))
    other = tr.init(jax.random.PRNGKey(5))
    ckpt.save(str(tmp_path / "ck"), 3, st, {"task": "crawler", "method": "transform2act"})
    got, _ = ckpt.restore(str(tmp_path / "ck"), other)
    ckpt.save_learner(str(tmp_path / "learner.npz"), st, {"update": 3})
    learned, _ = ckpt.load_learner(str(tmp_path / "learner.npz"), other)
    for restored in (got, learned):
        for f in ("leader", "follower", "critic"):
            for a, b in zip(jax.tree.leaves(getattr(restored, f)), jax.tree.leaves(getattr(st, f))):
                np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
        assert int(restored.update) == 3
