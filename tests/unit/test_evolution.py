"""The evolutionary baselines' selection and mutation (sppo_jax/evolution.py; docs/algorithm.md, the evolutionary
baselines): the eliminated count and elitism on hand-made fitness vectors, valid bodies from many random mutations,
NGE children inheriting their parent's controller and ESS children getting fresh ones."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import morphologies as M
from morphologies.morphology import check_invariants
from sppo_jax import networks as nets
from sppo_jax.config import ConfigError, TrainConfig
from sppo_jax.evolution import Controllers, make_evolution, mutate, survivors_and_parents

TINY = dict(task="known-optimum", population=6, num_envs=2, unroll_length=8, eval_envs=1, elimination_rate=0.5)


@pytest.mark.parametrize("rate", [0.0, 0.15, 0.5, 0.9])
def test_selection_keeps_the_best_and_eliminates_round_rate_p(rate):
    fitness = jnp.asarray([3.0, -1.0, 7.5, 0.2, 5.0, 2.0, -4.0, 6.0, 1.0, 0.0])
    p = fitness.shape[0]
    n_elim = round(rate * p)
    survives, parent = survivors_and_parents(fitness, jax.random.key(1), n_elim)
    survives, parent = np.asarray(survives), np.asarray(parent)
    worst = set(np.argsort(np.asarray(fitness))[:n_elim].tolist())  # independent: the n_elim lowest
    assert set(np.flatnonzero(~survives).tolist()) == worst
    assert survives[2]  # the best (7.5) always survives
    assert np.all(parent[survives] == np.flatnonzero(survives))  # survivors keep their slot
    assert np.all(survives[parent])  # every child's parent is a survivor


def _valid(template: M.Template, morph: M.Morphology) -> None:
    """The template's rules, checked on host arrays: root present, parents of existing nodes exist, theta folded
    into [-1, 1] and 0 in padded slots (`check_invariants`); every existing node at depth < max_depth; the root's
    children are the initial ones (limbs are added below depth 1 and removed from depth 2 only); any other node
    has at most max_children children."""
    check_invariants(template, morph)
    exists = np.asarray(morph.exists)
    for i in np.flatnonzero(exists):
        kids = [c for c in template.children[i] if c >= 0 and exists[c]]
        assert template.depth[i] < template.max_depth
        if template.depth[i] == 0:
            assert kids == [c for c in template.children[i] if c >= 0 and template.initial[c]]
        else:
            assert len(kids) <= template.max_children


@pytest.mark.parametrize("task", ["known-optimum", "crawler"])
def test_mutations_yield_valid_bodies(task):
    template = M.get_template(task)
    fn = jax.jit(jax.vmap(lambda m, k: mutate(template, m, k, 0.5)))
    morph = jax.vmap(lambda k: M.random_morphology(template, k))(jax.random.split(jax.random.key(0), 256))
    sizes = [np.asarray(morph.exists).sum(1)]
    for g in range(8):  # chains of mutations: children of children
        morph = fn(morph, jax.random.split(jax.random.key(g + 1), 256))
        sizes.append(np.asarray(morph.exists).sum(1))
        for i in range(0, 256, 16):
            _valid(template, jax.tree.map(lambda x: np.asarray(x[i]), morph))
    diff = np.diff(np.stack(sizes), axis=0)
    assert (diff > 0).any() and (diff < 0).any()  # both skeleton edits occur


def _fake_controllers(p):
    ar = jnp.arange(p, dtype=jnp.float32)
    return Controllers(follower={"control": ar}, critic={"control": 10 + ar}, opt={}, obs_norm=ar, ret_norm=ar)


def test_nge_children_inherit_their_parents_controller():
    evo = make_evolution(TrainConfig(method="nge", **TINY))
    p = evo.config.population
    morph = jax.vmap(lambda k: M.random_morphology(evo.env.template, k))(jax.random.split(jax.random.key(0), p))
    fitness = jnp.asarray([0.0, 5.0, 1.0, 4.0, 3.0, 2.0])
    _, ctrl, parent = evo.select(morph, _fake_controllers(p), fitness, jax.random.key(3))
    parent = np.asarray(parent)
    assert np.all(np.asarray(ctrl.follower["control"]) == parent)
    assert np.all(np.asarray(ctrl.critic["control"]) == 10 + parent)
    assert set(np.flatnonzero(parent != np.arange(p)).tolist()) == {0, 2, 5}  # round(0.5 x 6) = 3 worst


def test_ess_candidates_get_fresh_controllers():
    """ESS: after selection every candidate, survivor or child, holds a fresh initialisation (the next generation
    trains all from scratch): no leaf equals the trained population's, and the new ones are real inits."""
    evo = make_evolution(TrainConfig(method="ess", **TINY))
    p = evo.config.population
    ctrl = jax.jit(jax.vmap(evo.init_controller))(jax.random.split(jax.random.key(7), p))
    morph = jax.vmap(lambda k: M.random_morphology(evo.env.template, k))(jax.random.split(jax.random.key(0), p))
    fitness = jnp.asarray([0.0, 5.0, 1.0, 4.0, 3.0, 2.0])
    _, new, parent = jax.jit(evo.select)(morph, ctrl, fitness, jax.random.key(3))
    old_leaves, new_leaves = jax.tree.leaves(ctrl.follower), jax.tree.leaves(new.follower)
    assert set(np.flatnonzero(np.asarray(parent) != np.arange(p)).tolist()) == {0, 2, 5}
    for i in range(p):
        assert not any(
            np.array_equal(o[j], n[i]) for o, n in zip(old_leaves, new_leaves) for j in range(p) if o[j].std() > 0
        )
    assert any(float(n[0].std()) > 0 for n in new_leaves)  # a real initialisation
    assert np.all(np.asarray(new.obs_norm.count) == 0)  # fresh normalisers


@pytest.mark.parametrize(
    "bad, msg",
    [
        (dict(population=1), "population must be an integer >= 2"),
        (dict(elimination_rate=1.0), "elimination_rate must lie in [0, 1)"),
        (dict(updates_per_generation=0), "updates_per_generation must be >= 1"),
        (dict(mutation_std=-0.1), "mutation_std must be >= 0"),
        (dict(method="nge", compute_dtype="bfloat16"), "compute_dtype must be 'float32' for method 'nge'"),
    ],
)
def test_evolution_options_are_validated(bad, msg):
    with pytest.raises(ConfigError, match=msg.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        TrainConfig(**bad)


def test_main_table_list_and_report_include_nge_and_ess():
    from experiments import cli, presets, report

    runs = presets.expand("main-table", "crawler")
    assert [m for _, m, _ in runs] == ["sppo", "bodygen", "transform2act", "nge", "ess"]
    for _, m, extra in runs[3:]:
        cfg = TrainConfig(task="crawler", method=m, **{**presets.preset_overrides("paper"), **extra})
        per_candidate = cfg.updates_per_generation * cfg.num_envs * cfg.unroll_length
        assert (cfg.population, cfg.num_updates, cfg.elimination_rate) == (20, 125, 0.15)  # the paper's appendix
        assert abs(cfg.population * cfg.num_updates * per_candidate - 50e6) / 50e6 < 0.03  # 1000 x 50,000
    assert {"nge", "ess"} <= set(cli.METHOD_DOCS)
    assert report.PAPER["crawler"]["nge"] == (1482.45, 524.97)  # the paper, Table 1
    assert report.PAPER["stepper-hard"]["ess"] == (392.54, 151.83)
    assert report.PAPER_METHODS[-2:] == ("nge", "ess")


def test_controllers_are_nges_gnn_with_a_tanh_trunk():
    """The paper's appendix, NGE: GraphConv (64, 64, 64) with tanh, policy MLP (128, 128), value MLP (512, 256),
    learning rates 5e-5 / 3e-4 (the config's defaults)."""
    from sppo_jax import gnn

    evo = make_evolution(TrainConfig(method="nge", **TINY))
    net = evo.learner.networks
    assert net.control.activation is jnp.tanh and net.critic.activation is jnp.tanh
    assert (gnn.GNN_HIDDEN, gnn.JSMLP_HIDDEN, gnn.VALUE_MLP) == ((64, 64, 64), (128, 128), (512, 256))
    assert (evo.config.policy_lr, evo.config.critic_lr) == (5e-5, 3e-4)
    _, follower, _ = nets.init_params(net, jax.random.key(0))
    assert follower["control"]["gnn"]["conv_2"]["lin_root"]["kernel"].shape == (64, 64)


def test_a_fixed_body_episode_starts_in_control_and_resets_to_its_body():
    """`CoDesignEnv.reset_to` starts in the control stage with the given body's model fields; the evolution's env
    auto-resets to that body (not the task's initial design) when the episode ends (known-optimum: 20 steps at
    most)."""
    from envs_mjx.types import CONTROL

    evo = make_evolution(TrainConfig(method="nge", **TINY))
    env, template = evo.env, evo.env.template
    bodies = jax.vmap(lambda k: M.random_morphology(template, k))(jax.random.split(jax.random.key(4), 16))
    other = int(np.argmax(np.any(np.asarray(bodies.exists) != template.initial, axis=1)))  # not the initial body
    morph = jax.tree.map(lambda x: x[other], bodies)
    assert not np.array_equal(np.asarray(morph.exists), template.initial)
    s0 = jax.jit(env.reset_to)(jax.random.key(1), morph)
    assert int(s0.stage) == CONTROL and int(s0.control_step) == 0
    assert np.array_equal(np.asarray(s0.obs.node_mask), np.asarray(morph.exists))
    mass = np.asarray(M.to_model_fields(template, morph)["body_mass"])
    np.testing.assert_allclose(np.asarray(s0.fields["body_mass"]), mass, rtol=1e-6)

    def run(s, _):
        s = evo.fixed_env.step(s, env.zero_action())
        return s, (s.done, s.stage, s.morph.exists, s.control_step)

    steps = env.config.max_control_steps + 1
    _, (done, stage, exists, count) = jax.jit(lambda s: jax.lax.scan(run, s, None, length=steps))(s0)
    assert bool(np.asarray(done).any())
    assert np.all(np.asarray(stage) == CONTROL)
    assert np.all(np.asarray(exists) == np.asarray(morph.exists)[None])
    first = int(np.argmax(np.asarray(done)))
    assert int(np.asarray(count)[first]) == 0  # the state after ``done`` is the body's fresh first control state


def test_a_population_search_has_no_trainer_and_a_train_bench_row_only():
    from experiments import bench
    from sppo_jax.train import make_train

    for method in ("nge", "ess"):
        with pytest.raises(ConfigError, match="population search"):
            make_train(TrainConfig(task="known-optimum", method=method))
        bench._check_parts(("physics", "train"), (method, "sppo"))
        for part in ("cost", "big"):
            with pytest.raises(KeyError, match=f"have a train row only, not the {part} part"):
                bench._check_parts(("train", part), ("sppo", method))
    with pytest.raises(KeyError, match="unknown bench method"):
        bench._check_parts(("train",), ("cma-es",))
