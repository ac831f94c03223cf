"""A morphology prior end to end (docs/cli.md, morphology priors): a tiny Crawler run, then a Pusher run whose
initial leader networks and design critics are the Crawler's (design critics mapped column by column) and whose
control networks, observation normaliser and optimiser states are those of a run without a prior of the same seed;
the Pusher run trains an update from it and records its prior."""

import dataclasses
import json

import jax
import numpy as np

from experiments import prior as ep
from experiments.run import seed_keys, train_run
from sppo_jax import checkpoint as ckpt
from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train

TINY = dict(
    episode_mode="lagged",
    num_envs=4,
    unroll_length=8,
    num_updates=1,
    num_epochs=1,
    minibatch_size=16,
    leader_episodes_per_minibatch=2,
    follower_samples=2,
    eval_envs=1,
    eval_interval=None,
    env={"max_control_steps": 4},
    physics={"integrator": "Euler", "solver_iterations": 2, "ls_iterations": 2},
)


def _flat(tree):
    """{tree path: array} of a TrainState's fields (as a dict: the learner file's paths), keys as their key data."""
    tree = {f.name: getattr(tree, f.name) for f in dataclasses.fields(tree)}
    raw = lambda x: jax.random.key_data(x) if jax.dtypes.issubdtype(x.dtype, jax.dtypes.prng_key) else x
    return {jax.tree_util.keystr(p): np.asarray(raw(x)) for p, x in jax.tree_util.tree_flatten_with_path(tree)[0]}


def test_a_pusher_run_starts_from_a_crawler_prior(tmp_path):
    crawler = str(tmp_path / "crawler")
    train_run(TrainConfig(task="crawler", **TINY), crawler, seeds=[1], progress=False, log=lambda *_: None)
    cfg = TrainConfig(task="pusher", morph_prior=crawler, **TINY)
    trainer, keys = make_train(cfg), seed_keys([3])
    fresh = trainer.init_seeds(keys)
    state, record = ep.apply(trainer, trainer.init_seeds(keys), ep.resolve(cfg, str(tmp_path / "pusher")))

    saved, _ = ckpt.read_learner(crawler + "/learner.npz")
    got, init = _flat(state), _flat(fresh)
    kernel = "['transformer']['input_proj']['kernel']"
    for k, v in got.items():
        if k.startswith(("['leader']", "['critic']['skeleton']", "['critic']['attribute']")):
            if k.endswith(kernel) and k.startswith("['critic']"):  # 22 crawler columns into 26: the cube's start at 0
                np.testing.assert_array_equal(v[0, :15], saved[k][0][:15])
                np.testing.assert_array_equal(v[0, 15:19], 0.0)
                np.testing.assert_array_equal(v[0, 19:], saved[k][0][15:])
            else:
                np.testing.assert_array_equal(v[0], saved[k][0])  # the prior's one seed, 1
        else:  # control policy and critic, fresh Adam, normalisers, rollout, key, counters: the no-prior run's
            np.testing.assert_array_equal(v, init[k], err_msg=k)
    assert (record["seed"], record["task"], record["update"]) == (1, "crawler", 1)

    pusher = str(tmp_path / "pusher")
    summary = train_run(cfg, pusher, seeds=[3], progress=False, log=lambda *_: None)
    assert summary["updates"] == 1
    meta = json.loads(open(pusher + "/config.json").read())
    assert meta["morph_prior"]["run"] == crawler and meta["morph_prior"]["seed"] == 1
    assert meta["morph_prior"]["mapped"] == [f"['critic']['{n}']{kernel}" for n in ("skeleton", "attribute")]
    assert meta["config"]["morph_prior"] == crawler
