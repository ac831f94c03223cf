"""A morphology prior end to end (docs/cli.md, morphology priors): a Crawler run directory, then a Pusher run whose
initial leader networks and design critics are the Crawler's (design critics mapped column by column) and whose
control networks, observation normaliser and optimiser states are those of a run without a prior of the same seed,
and whose config.json records its prior. The Crawler run is an initialised one (its learner file at update 1),
not a trained one: the transplant reads parameters, and training neither task's update keeps the test short."""

import dataclasses
import json

import jax
import numpy as np

from experiments import prior as ep
from experiments.run import _initial_state, run_meta, seed_keys
from experiments.rundir import RunDir, write_json
from sppo_jax import checkpoint as ckpt
from sppo_jax import sharding
from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train


def _prior_run(config: TrainConfig, path: str, seed: int, update: int) -> None:
    """An initialised run directory of ``config``: config.json, its learner file at ``update`` (the leader and critic
    parameters moved by 0.25), one metrics row."""
    trainer, rd = make_train(config), RunDir(path)
    rd.create(False)
    meta = run_meta(trainer, [seed], sharding.make_mesh(None))
    write_json(rd.config_path, meta)
    state = trainer.init_seeds(seed_keys([seed]))
    # moved off the initialisation, so that no transplanted parameter (a LayerNorm's ones and zeros, say) equals a
    # fresh run's by chance, as a trained prior's would not
    moved = lambda tree: jax.tree.map(lambda x: x + 0.25, tree)  # noqa: E731
    rd.save(update, state.replace(leader=moved(state.leader), critic=moved(state.critic)), meta)
    row = {"update": update, "seed": seed, "transitions": 0.0, "train/episode_return": 0.0}
    with open(rd.path + "/metrics.jsonl", "w") as f:
        f.write(json.dumps(row) + "\n")


def _flat(tree):
    """{tree path: array} of a TrainState's fields (as a dict: the learner file's paths), keys as their key data."""
    tree = {f.name: getattr(tree, f.name) for f in dataclasses.fields(tree)}
    raw = lambda x: jax.random.key_data(x) if jax.dtypes.issubdtype(x.dtype, jax.dtypes.prng_key) else x
    return {jax.tree_util.keystr(p): np.asarray(raw(x)) for p, x in jax.tree_util.tree_flatten_with_path(tree)[0]}


def test_a_pusher_run_starts_from_a_crawler_prior(tiny_config, tmp_path):
    crawler = str(tmp_path / "crawler")
    _prior_run(tiny_config(task="crawler"), crawler, seed=1, update=1)
    cfg = tiny_config(task="pusher", morph_prior=crawler)
    trainer, keys = make_train(cfg), seed_keys([3])
    fresh = trainer.init_seeds(keys)
    prior = ep.resolve(cfg, str(tmp_path / "pusher"))
    state, record = ep.apply(trainer, trainer.init_seeds(keys), prior)

    saved, _ = ckpt.read_learner(crawler + "/learner.npz")
    got, init = _flat(state), _flat(fresh)
    assert got.keys() == init.keys()
    kernel = "['transformer']['input_proj']['kernel']"
    for k, v in got.items():
        assert (v.shape, v.dtype) == (init[k].shape, init[k].dtype), k  # the pusher's own layout throughout
        if k.startswith(("['leader']", "['critic']['skeleton']", "['critic']['attribute']")):
            assert not np.array_equal(v, init[k]), k  # the prior (seed 1) differs from the fresh run (seed 3)
            if k.endswith(kernel) and k.startswith("['critic']"):  # 22 crawler columns into 26: the cube's start at 0
                np.testing.assert_array_equal(v[0, :15], saved[k][0][:15])
                np.testing.assert_array_equal(v[0, 15:19], 0.0)
                np.testing.assert_array_equal(v[0, 19:], saved[k][0][15:])
            else:
                np.testing.assert_array_equal(v[0], saved[k][0])  # the prior's one seed, 1
        else:  # control policy and critic, fresh Adam, normalisers, rollout, key, counters: the no-prior run's
            np.testing.assert_array_equal(v, init[k], err_msg=k)
    assert (record["seed"], record["task"], record["update"]) == (1, "crawler", 1)

    # a new run's initial state is this one, and its config.json records the prior (`experiments.run.train_run`)
    pusher = RunDir(str(tmp_path / "pusher"))
    pusher.create(False)
    meta = run_meta(trainer, [3], sharding.make_mesh(None))
    started, source = _initial_state(trainer, pusher, keys, meta, False, lambda *_: None, prior)
    assert source is None and all(np.array_equal(v, got[k]) for k, v in _flat(started).items())
    meta = json.loads(open(pusher.config_path).read())
    assert meta["morph_prior"]["run"] == crawler and meta["morph_prior"]["seed"] == 1
    assert meta["morph_prior"]["mapped"] == [f"['critic']['{n}']{kernel}" for n in ("skeleton", "attribute")]
    assert meta["config"]["morph_prior"] == crawler
