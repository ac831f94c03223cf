"""Morphologies: templates, edit rules, derived model fields vs MuJoCo's compile, padded vs concrete physics."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

import morphologies as M
from morphologies.morphology import check_invariants, sibling_ordinal


def _np(x):
    return np.asarray(x)


@pytest.mark.parametrize(
    "task,n",
    [
        ("crawler", 29),
        ("stepper", 29),
        ("pusher", 29),
        ("cheetah", 14),
        ("swimmer", 14),
        ("terraincrosser", 14),
        ("walker-hard", 27),
        ("walker-medium", 15),
        ("walker-regular", 7),
        ("glider-hard", 9),
        ("glider-medium", 7),
        ("glider-regular", 5),
    ],
)
def test_template_sizes(task, n):
    t = M.get_template(task)
    assert t.num_nodes == n
    # parents before children, depth = parent depth + 1
    for i in range(1, n):
        assert t.parent[i] < i and t.depth[i] == t.depth[t.parent[i]] + 1
    assert t.depth.max() == t.max_depth - 1


def test_initial_theta_matches_reference():
    # docs/environments.md, design space: the initial theta
    np.testing.assert_allclose(M.get_template("cheetah").theta0[0], [0, -0.2620, 0, -0.1282, -0.1282], atol=1e-4)
    np.testing.assert_allclose(M.get_template("walker-hard").theta0[1], [0, -0.7129, -0.0335, -0.1282, -1], atol=1e-4)
    np.testing.assert_allclose(M.get_template("crawler").theta0[0], 0.0)
    np.testing.assert_allclose(
        np.abs(M.get_template("crawler").theta0[1]), [0.5903, 0.5903, 0.2045, 0.2820, 1], atol=1e-4
    )
    np.testing.assert_allclose(M.get_template("swimmer").theta0[0], [0, -0.4646, 0, -0.5065, -1], atol=1e-4)
    np.testing.assert_allclose(M.get_template("swimmer").theta0[1], [0, -0.4646, -0.0455, -0.5065, -1], atol=1e-4)


def test_unknown_task_lists_valid_names():
    with pytest.raises(KeyError, match="crawler"):
        M.get_template("crawlr")


def _compiled(task, morph=None):
    t = M.get_template(task)
    return t, M.ConcreteBody(t, morph if morph is not None else M.initial_morphology(t))


@pytest.mark.parametrize(
    "task,root,limb",
    [
        ("cheetah", 3.6652, 4.0579),
        ("walker-hard", 3.6652, 4.0579),
        ("terraincrosser", 3.6652, 4.0579),
        ("crawler", 0.3272, 0.0676),
        ("stepper", 0.3272, 0.0676),
        ("pusher", 0.3272, 0.0676),
        ("swimmer", 22.251, 22.251),
    ],
)
def test_initial_body_masses(task, root, limb):
    """The initial bodies reproduce the reference's compiled masses (docs/environments.md, tasks)."""
    t, c = _compiled(task)
    assert c.model.body_mass[c.body[0]] == pytest.approx(root, abs=5e-4)  # spec rounds
    for i in np.flatnonzero(t.initial)[1:]:
        assert c.model.body_mass[c.body[i]] == pytest.approx(limb, abs=5e-4)
    if task == "pusher":
        cube = mujoco.mj_name2id(c.model, mujoco.mjtObj.mjOBJ_BODY, "cube")
        assert c.model.body_mass[cube] == pytest.approx(8.0)


def test_initial_geometry_equals_reference_xml():
    """Local-coordinate conversion of the reference's global XML (docs/environments.md, tasks)."""
    t, c = _compiled("cheetah")
    m, d = c.model, mujoco.MjData(c.model)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.xpos[c.body[0]], [0, 0, 1.25], atol=1e-12)
    np.testing.assert_allclose(d.xpos[c.body[1]], [0, 0, 1.05], atol=1e-12)
    # leg capsule from (0,0,1.05) to (0,0,0.6): centre 0.825, half-length 0.225
    np.testing.assert_allclose(d.geom_xpos[c.geom[1]], [0, 0, 0.825], atol=1e-12)
    assert m.geom_size[c.geom[1], 1] == pytest.approx(0.225)
    assert d.qpos[1] == pytest.approx(1.25)  # rootz ref: qpos[1] is the absolute root height
    t, c = _compiled("crawler")
    m, d = c.model, mujoco.MjData(c.model)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.geom_xpos[c.geom[1]], [0.2, 0.2, 0], atol=1e-12)
    assert m.actuator_gear[c.actuator[1], 0] == pytest.approx(150)
    assert m.geom_size[c.geom[0], 0] == pytest.approx(0.25)


def _ops(t, **by_node):
    ops = np.zeros(t.num_nodes, np.int32)
    for k, v in by_node.items():
        ops[int(k[1:])] = v
    return jnp.asarray(ops)


def _child(t, node, slot):
    return int(t.children[node, slot])


def test_edit_permissions_table():
    t = M.get_template("crawler")  # max_depth 4, max_children 2
    m0 = M.initial_morphology(t)
    add, rem = M.ADD, M.REMOVE
    limb = 1
    c1 = _child(t, limb, 0)
    # rows: (description, morphology, ops, expected exists-set change)
    m1 = M.apply_skeleton(t, m0, _ops(t, n1=add))  # limb 1 gets one child
    m2 = M.apply_skeleton(t, m1, _ops(t, **{f"n{c1}": add}))  # the depth-2 child gets a depth-3 child
    c2 = _child(t, c1, 0)
    cases = [
        ("root never adds", m0, _ops(t, n0=add), set()),
        ("root never removed", m0, _ops(t, n0=rem), set()),
        ("depth-1 limb adds", m0, _ops(t, n1=add), {c1}),
        ("depth-1 limb never removed", m0, _ops(t, n1=rem), set()),
        ("depth-2 leaf removed", m1, _ops(t, **{f"n{c1}": rem}), {-c1}),
        ("depth-2 non-leaf not removed", m2, _ops(t, **{f"n{c1}": rem}), set()),
        ("depth-3 leaf removed", m2, _ops(t, **{f"n{c2}": rem}), {-c2}),
        ("depth-3 (= max_depth-1) never adds", m2, _ops(t, **{f"n{c2}": add}), set()),
        ("limb with one child adds a second", m1, _ops(t, n1=add), {_child(t, limb, 1)}),
        ("no-op", m2, _ops(t), set()),
    ]
    for desc, m, ops, change in cases:
        out = M.apply_skeleton(t, m, ops)
        check_invariants(t, out)
        before, after = set(np.flatnonzero(_np(m.exists))), set(np.flatnonzero(_np(out.exists)))
        got = {i for i in after - before} | {-i for i in before - after}
        assert got == change, desc
    # full parent: a limb with 2 children cannot add a third
    m3 = M.apply_skeleton(t, m1, _ops(t, n1=add))
    out = M.apply_skeleton(t, m3, _ops(t, n1=add))
    assert (_np(out.exists) == _np(m3.exists)).all()
    # in the same step a full parent's add is judged on the snapshot (its child's removal comes later in the
    # body list): the reference ignores the add, then removes the child
    out = M.apply_skeleton(t, m3, _ops(t, n1=add, **{f"n{c1}": rem}))
    assert not out.exists[c1] and out.exists[_child(t, limb, 1)] and int(M.num_children(t, out.exists)[1]) == 1
    # a node and its only child both asked to go: the parent is not a leaf at its turn, stays
    out = M.apply_skeleton(t, m2, _ops(t, **{f"n{c1}": rem, f"n{c2}": rem}))
    assert out.exists[c1] and not out.exists[c2]


def test_clone_rule_and_one_child_per_step():
    t = M.get_template("walker-hard")
    m = M.initial_morphology(t)
    m = M.apply_attributes(t, m, jnp.full((t.num_nodes, 5), 0.3))  # make parents distinct from template
    ops = jnp.full((t.num_nodes,), M.ADD, jnp.int32)
    out = M.apply_skeleton(t, m, ops)
    new = np.flatnonzero(_np(out.exists) & ~_np(m.exists))
    assert len(new) == 2  # one child per depth-1 limb, none for the new children themselves
    for c in new:
        p = t.parent[c]
        np.testing.assert_array_equal(_np(out.theta[c]), _np(m.theta[p]))  # a clone of its parent
        assert int(out.order[c]) >= int(m.next_order)  # appended to the body list
    # order of new nodes follows the body-list order of their parents
    assert int(out.order[new[0]]) < int(out.order[new[1]])
    # geometry: the clone continues collinearly beyond its parent
    c = M.ConcreteBody(t, out)
    d = mujoco.MjData(c.model)
    mujoco.mj_kinematics(c.model, d)
    for k in new:
        p = t.parent[k]
        dp = d.xpos[c.body[k]] - d.xpos[c.body[p]]
        assert np.linalg.norm(dp) > 0.1
        grand = d.xpos[c.body[p]] - d.xpos[c.body[t.parent[p]]]
        if t.parent[p] > 0:
            np.testing.assert_allclose(dp, grand, atol=1e-12)


REACHABLE = {  # docs/environments.md, design space: body count after skeleton steps 0..5 when always adding
    "cheetah": [2, 3, 5, 8, 11, 13],
    "swimmer": [2, 3, 5, 8, 11, 13],
    "crawler": [5, 9, 17, 25, 29, 29],
    "walker-hard": [3, 5, 9, 15, 21, 25],
    "walker-medium": [3, 5, 9, 13, 15, 15],
    "walker-regular": [3, 5, 7, 7, 7, 7],
    "glider-hard": [3, 5, 7, 9, 9, 9],
    "glider-medium": [3, 5, 7, 7, 7, 7],
    "glider-regular": [3, 5, 5, 5, 5, 5],
}


@pytest.mark.parametrize("task", sorted(REACHABLE))
def test_reachable_body_counts(task):
    t = M.get_template(task)
    m = M.initial_morphology(t)
    counts = [int(m.exists.sum())]
    step = jax.jit(lambda m: M.apply_skeleton(t, m, jnp.full((t.num_nodes,), M.ADD, jnp.int32)))
    for _ in range(5):
        m = step(m)
        check_invariants(t, m)
        counts.append(int(m.exists.sum()))
    assert counts == REACHABLE[task]


def test_body_index_and_renaming():
    t = M.get_template("crawler")  # base 5
    m = M.initial_morphology(t)
    m = M.apply_skeleton(t, m, _ops(t, n1=M.ADD))
    m = M.apply_skeleton(t, m, _ops(t, n1=M.ADD))
    a, b = _child(t, 1, 0), _child(t, 1, 1)
    names = M.body_names(t, m)
    assert names[a] == "11" and names[b] == "21" and names[1] == "1" and names[0] == "0"
    idx = _np(M.body_index(t, m))
    assert idx[a] == 6 and idx[b] == 11 and idx[0] == 0 and idx[1] == 1  # "11" -> 6, "21" -> 11 (base 5)
    m = M.apply_skeleton(t, m, _ops(t, **{f"n{a}": M.ADD}))
    g = _child(t, a, 0)
    assert M.body_names(t, m)[g] == "111" and int(M.body_index(t, m)[g]) == 31
    # removing "111" then "11" renames "21" -> "11" (docs/environments.md, design space)
    m = M.apply_skeleton(t, m, _ops(t, **{f"n{g}": M.REMOVE}))
    m = M.apply_skeleton(t, m, _ops(t, **{f"n{a}": M.REMOVE}))
    assert M.body_names(t, m)[b] == "11" and int(M.body_index(t, m)[b]) == 6
    # after the removal, a new child of limb 1 is appended after "11" as "21", reusing the free slot
    m = M.apply_skeleton(t, m, _ops(t, n1=M.ADD))
    assert M.body_names(t, m)[a] == "21" and int(sibling_ordinal(t, m)[a]) == 2
    # base 4 (cheetah): "11" -> 5, "321" -> 57
    t4 = M.get_template("cheetah")
    m = M.initial_morphology(t4)
    for _ in range(3):
        m = M.apply_skeleton(t4, m, _ops(t4, n1=M.ADD))
    n21 = _child(t4, 1, 1)
    m = M.apply_skeleton(t4, m, _ops(t4, **{f"n{n21}": M.ADD}))
    m = M.apply_skeleton(t4, m, _ops(t4, **{f"n{n21}": M.ADD}))
    m = M.apply_skeleton(t4, m, _ops(t4, **{f"n{n21}": M.ADD}))
    names = M.body_names(t4, m)
    k = names.index("321")
    assert int(M.body_index(t4, m)[k]) == 57 and int(M.body_index(t4, m)[_child(t4, 1, 0)]) == 5


def test_attribute_step_sin_mapping():
    t = M.get_template("cheetah")
    m = M.initial_morphology(t)
    delta = jnp.zeros((t.num_nodes, 5)).at[1, 0].set(1.3).at[1, 3].set(-0.5).at[0, 2].set(0.7)
    out = M.apply_attributes(t, m, delta)
    # theta 1.3 folds to 0.7 (same physical value); padded slot (root gear) stays 0
    assert float(out.theta[1, 0]) == pytest.approx(0.7, abs=1e-6)
    assert float(out.theta[0, 2]) == 0.0
    p = _np(M.physical_params(t, out))
    assert p[1, 0] == pytest.approx(0.5 * np.sin(0.7 * np.pi / 2), abs=1e-6)  # offset x in [-0.5, 0.5]
    assert p[1, 3] == pytest.approx(0.03 + (np.sin((-0.1282 - 0.5) * np.pi / 2) + 1) * 0.025, abs=1e-4)
    # absent nodes are untouched
    assert (_np(out.theta[~t.initial]) == _np(m.theta[~t.initial])).all()


_SETTINGS = ("XLA_FLAGS", "MUJOCO_GL", "PYOPENGL_PLATFORM", "JAX_COMPILATION_CACHE_DIR", "SPPO_NO_COMPILE_CACHE")


def _fresh_python(code: str, tmp_path):
    """Run ``code`` in a new interpreter whose environment holds none of the settings `configure` makes."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in _SETTINGS}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return subprocess.run([sys.executable, "-c", code], cwd=root, env=env, capture_output=True, text=True, timeout=300)


def test_imports_change_no_process_state_and_configure_sets_it(tmp_path):
    code = (
        "import os, sys\n"
        "before = dict(os.environ)\n"
        "import sppo_jax, experiments, experiments.cli\n"
        "assert 'mujoco' not in sys.modules and 'jax' not in sys.modules, 'import sppo_jax starts nothing'\n"
        "import morphologies, envs_mjx\n"
        "assert dict(os.environ) == before, set(os.environ.items()) ^ set(before.items())\n"
        "sppo_jax.configure()\n"
        "assert sppo_jax._runtime.CPU_DEADLOCK_FLAG in os.environ['XLA_FLAGS'].split()\n"
        "assert os.environ['JAX_COMPILATION_CACHE_DIR'].startswith(os.environ['XDG_CACHE_HOME'])\n"
        "print('ok')\n"
    )
    r = _fresh_python(code, tmp_path)
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stdout + r.stderr
    assert "warning" not in r.stderr


def test_configure_warns_once_jax_started(tmp_path):
    code = "import jax, sppo_jax\njax.devices()\nsppo_jax.configure()\n"
    r = _fresh_python(code, tmp_path)
    assert r.returncode == 0, r.stderr
    assert "jax started before XLA_FLAGS could be set" in r.stderr
