"""The evaluation's reward terms (the power experiment): each term's part of the return, summed over the episode's
control steps, beside a total return bit-identical to the evaluation without them."""

import jax
import numpy as np
import pytest

from envs_mjx.types import CONTROL


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


def test_eval_splits_the_return_into_its_terms_and_keeps_the_total(tiny_config):
    from sppo_jax.train import make_train

    w = 1e-3
    tr = make_train(tiny_config(eval_envs=2, env={"max_control_steps": 8, "ctrl_cost_weight": w}))
    st = tr.init(jax.random.PRNGKey(0))
    key = jax.random.PRNGKey(5)
    ev, traj = jax.device_get(jax.jit(lambda s, k: tr.evaluate(s, k))(st, key))
    ref, ref_traj = jax.device_get(jax.jit(lambda s, k: tr.evaluate(s, k, terms=False))(st, key))

    # the total return and every step's reward: bit for bit the evaluation without the terms
    assert ev["eval/episode_return"] == ref["eval/episode_return"]
    np.testing.assert_array_equal(traj.raw_reward, ref_traj.raw_reward)
    assert ref_traj.terms is None and not [k for k in ref if k.startswith("eval/return_")]
    assert sorted(k for k in ev if k.startswith("eval/return_")) == ["eval/return_ctrl_cost", "eval/return_forward"]

    # the parts sum to the return; the control-cost part is -w x the episode's summed effort (mean squared control)
    assert ev["eval/return_forward"] + ev["eval/return_ctrl_cost"] == pytest.approx(ev["eval/episode_return"], 1e-12)
    ctrl = traj.valid & (traj.obs.stage == CONTROL)
    mask = traj.obs.node_mask[..., 1:]
    effort = np.sum(np.where(mask, traj.action.control[..., 1:] ** 2, 0.0), -1) / np.maximum(mask.sum(-1), 1)
    want = -w * np.mean(np.sum(np.where(ctrl, effort, 0.0), 0))
    assert want < 0 and ev["eval/return_ctrl_cost"] == pytest.approx(want, rel=1e-12)
