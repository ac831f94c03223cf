"""Data-parallel training on 4 fake CPU devices equals the single-device run with the same total batch
(sppo_jax.sharding). Runs in a subprocess: the device count is fixed when jax starts."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

SCRIPT = r"""
import json
import jax, numpy as np
from sppo_jax import sharding
from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train

assert jax.device_count() == 4, jax.devices()
cfg = TrainConfig.from_dict(json.loads(CONFIG))
tr = make_train(cfg)
keys = jax.vmap(jax.random.PRNGKey)(np.arange(2))  # two seeds, vmapped
s0 = jax.device_get(tr.init_seeds(keys))

single = jax.jit(jax.vmap(tr.train_chunk))
a, ma = single(jax.device_put(s0, jax.devices()[0]))

mesh = sharding.make_mesh(4)
b = sharding.shard_state(s0, cfg.num_envs, mesh)
leaf = b.carry.env_state.data.qpos
assert leaf.sharding.shard_shape(leaf.shape) == (2, 2) + leaf.shape[2:], leaf.sharding
step = sharding.sharded_train_chunk(tr, b, mesh)
b, mb = step(b)
assert b.carry.env_state.data.qpos.sharding.shard_shape(leaf.shape)[1] == 2  # still split after the update
a, ma, b_host, mb = jax.device_get((a, ma, b, mb))
n_compiles = step._cache_size()
step(b)  # the next chunk reuses the program (b is donated): the state keeps its sharding
assert step._cache_size() == n_compiles == 1
b = b_host

pa = jax.tree.leaves((a.leader, a.follower, a.critic))
pb = jax.tree.leaves((b.leader, b.follower, b.critic))
p0 = jax.tree.leaves((s0.leader, s0.follower, s0.critic))
flat = lambda t: np.concatenate([np.ravel(x) for x in t])  # noqa: E731
diff = float(np.linalg.norm(flat(pa) - flat(pb)))
moved = float(np.linalg.norm(flat(pa) - flat(p0)))
obs = float(np.max(np.abs(a.obs_norm.mean - b.obs_norm.mean)))
trans = float(np.max(np.abs(a.carry.env_state.data.qpos - b.carry.env_state.data.qpos)))
print(json.dumps({"param_diff": diff, "param_moved": moved, "obs_norm_diff": obs, "qpos_diff": trans,
                  "ret_a": np.asarray(ma["train/step_reward"]).tolist(),
                  "ret_b": np.asarray(mb["train/step_reward"]).tolist()}))
"""


@pytest.mark.timeout(1200)
def test_sharded_update_equals_single_device(tiny_config):
    script = f"CONFIG = {json.dumps(json.dumps(tiny_config().to_dict()))}\n" + SCRIPT
    env = dict(os.environ)
    env["XLA_FLAGS"] = (env.get("XLA_FLAGS", "") + " --xla_force_host_platform_device_count=4").strip()
    env["JAX_PLATFORMS"] = "cpu"
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=1200, env=env)
    assert p.returncode == 0, p.stderr[-4000:]
    res = json.loads(p.stdout.strip().splitlines()[-1])
    print(res)
    assert res["param_moved"] > 1e-6, "the updates changed the parameters"
    # the same rollouts (per-env physics is not reduced across devices) ...
    assert res["qpos_diff"] < 1e-5 and res["obs_norm_diff"] < 1e-5
    np.testing.assert_allclose(res["ret_a"], res["ret_b"], rtol=1e-5, atol=1e-6)
    # ... and the same update up to float32 summation order. Adam normalises each gradient entry, so entries whose
    # gradient is ~0 (round-off sized) take full-size steps of either sign: compare the whole update by norm.
    assert res["param_diff"] < 0.1 * res["param_moved"], res
