"""The joint-PPO baselines on the CPU co-design task with a known optimum (`sanity` preset, task known-optimum,
docs/environments.md): BodyGen's and Transform2Act's deterministic designs move from the initial u ~ -0.7
(return ~5) to the optimum u = 0 (return L_max / 2 = 10) within a stated number of updates. A design learner that
does not learn stays near the initial u. (Stackelberg PPO's check: test_reference_sampler_sanity.py; NGE / ESS:
test_evolution_runs.py.)"""

import jax
import numpy as np
import pytest

from experiments import presets
from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train

TOL = 0.15  # |u| within this: return >= 97.7% of the best (tools/leader_sanity.py)


@pytest.mark.timeout(1200)
@pytest.mark.parametrize(
    "method, updates",
    # seed 0 on the 2-core CPU: bodygen first |u| <= 0.15 at update 3 (0.078, return 9.94), there through
    # update 12; transform2act |u| 0.555 / 0.318 / 0.159 at updates 3 / 5 / 7, 0.027 at update 8 (return 9.99)
    [("bodygen", 5), ("transform2act", 10)],
)
def test_baseline_reaches_the_known_optimum(method, updates, capsys):
    from envs_mjx import tasks

    tr = make_train(TrainConfig(task="known-optimum", method=method, **presets.preset_overrides("sanity")))
    st = tr.init(jax.random.PRNGKey(0))
    update, design = jax.jit(tr.update), jax.jit(tr.design)
    u_of = lambda s: float(tasks.optimum_design_value(np, np.asarray(design(s, jax.random.PRNGKey(0)).theta)))  # noqa
    us = [u_of(st)]
    for _ in range(updates):
        st, _ = update(st)
        us.append(u_of(st))
    ret = float(tr.jit_evaluate(st, jax.random.PRNGKey(3))["eval/episode_return"])
    with capsys.disabled():
        print(
            f"\n[known-optimum, {method}] u after updates 0..{updates}: {np.round(us, 3).tolist()}; deterministic "
            f"return {ret:.2f} (best {tasks.optimum_return(tr.env.config, 0.0):.1f})"
        )
    assert us[0] < -0.5, us  # the initial body is far from the optimum
    first = next((i for i, u in enumerate(us) if abs(u) <= TOL), None)
    assert first is not None and all(abs(u) <= TOL for u in us[first:]), us  # reached, and kept to the end
    assert ret >= 9.5, ret
