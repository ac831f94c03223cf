"""Padded morphologies against MuJoCo's own compile, for every task: the derived model fields (masses, inertias,
invweights, geom bounds) of random designs, and MJX simulation of a padded template with absent nodes like the
concrete body and like CPU MuJoCo over a short horizon (docs/physics.md, absent nodes)."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from mujoco import mjx

import morphologies as M
from morphologies.morphology import check_invariants


def _np(x):
    return np.asarray(x)


def _random_batch(t, n, seed):
    keys = jax.random.split(jax.random.PRNGKey(seed), n)
    return jax.jit(jax.vmap(lambda k: M.random_morphology(t, k)))(keys)


def _tensor(q, inertia):
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, np.asarray(q, np.float64))
    r = r.reshape(3, 3)
    return r @ np.diag(inertia) @ r.T


def _rel(a, b):
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-12))


@pytest.mark.parametrize("task", M.TASKS)
def test_derived_fields_match_mujoco_compile(task, capsys):
    with jax.enable_x64(True):
        t = M.get_template(task)
        morphs = _random_batch(t, 20, seed=1)
        fields = jax.jit(jax.vmap(lambda m: M.to_model_fields(t, m)))(morphs)
        pm = M.padded_model(t)
        worst = {}
        for e in range(20):
            morph = jax.tree.map(lambda x: x[e], morphs)
            check_invariants(t, morph)
            f = {k: _np(v[e]) for k, v in fields.items()}
            c = M.ConcreteBody(t, morph)
            m = c.model
            for i in np.flatnonzero(_np(morph.exists)):
                pb, cb, pg, cg = pm.body[i], c.body[i], pm.geom[i], c.geom[i]
                errs = {
                    k: _rel(f[k][pb], getattr(m, k)[cb])
                    for k in ("body_pos", "body_mass", "body_ipos", "body_subtreemass", "body_invweight0")
                }
                errs["inertia"] = _rel(
                    _tensor(f["body_iquat"][pb], f["body_inertia"][pb]), _tensor(m.body_iquat[cb], m.body_inertia[cb])
                )
                errs.update(
                    {
                        k: _rel(f[k][pg], getattr(m, k)[cg])
                        for k in ("geom_size", "geom_pos", "geom_quat", "geom_rbound", "geom_aabb")
                    }
                )
                if i > 0:
                    pa, ca = pm.actuator[i], c.actuator[i]
                    errs["actuator_gear"] = _rel(f["actuator_gear"][pa], m.actuator_gear[ca])
                    errs["actuator_acc0"] = _rel(f["actuator_acc0"][pa], m.actuator_acc0[ca])
                    errs["dof_invweight0"] = _rel(f["dof_invweight0"][pm.dof[i]], m.dof_invweight0[c.dof[i]])
                for k, v in errs.items():
                    worst[k] = max(worst.get(k, 0.0), v)
            nr = len(pm.root_dof)  # the root's joints come first in both models
            worst["dof_invweight0"] = max(
                worst.get("dof_invweight0", 0.0), _rel(f["dof_invweight0"][pm.root_dof], m.dof_invweight0[:nr])
            )
            # absent nodes are inert
            ab = ~_np(morph.exists)
            assert (f["body_mass"][pm.body[ab]] == 0).all() and (f["geom_margin"][pm.geom[ab]] < -1e3).all()
            assert (f["actuator_gear"][pm.actuator[np.flatnonzero(ab)], 0] == 0).all()
        with capsys.disabled():
            print(
                f"\n[{task}] max relative error per field over 20 random bodies: "
                + ", ".join(f"{k} {v:.1e}" for k, v in sorted(worst.items()))
            )
        assert max(worst.values()) < 1e-9, worst


def _rollout(m, qpos0, ctrl):
    d = mjx.make_data(m)
    d = d.replace(qpos=qpos0)

    def body(d, c):
        d = mjx.step(m, d.replace(ctrl=c))
        return d, (d.qpos, d.qvel)

    return jax.lax.scan(body, d, ctrl)[1]


# Euler keeps CI compile times down; the padding argument does not depend on the integrator. (The 256-env
# random-batch stress test lives in test_envs.py, through the whole env.)
@pytest.mark.parametrize(
    "task,physics",
    [
        ("crawler", {"integrator": "Euler"}),
        ("cheetah", {"integrator": "Euler"}),
        ("walker-hard", {"integrator": "Euler"}),
    ],
)
def test_padded_equals_concrete_in_mjx(task, physics, capsys):
    """The padded template with a morphology's fields steps exactly like that body compiled alone (MJX, f64)."""
    steps, n_bodies = 200, 3
    with jax.enable_x64(True):
        t = M.get_template(task, physics=physics)
        morphs = _random_batch(t, n_bodies, seed=7)
        pm = M.padded_model(t)
        base = M.mjx_model(t)
        rng = np.random.default_rng(0)
        ctrl_nodes = rng.uniform(-1, 1, (n_bodies, steps, t.num_nodes))
        ctrl_pad = np.zeros((n_bodies, steps, base.nu))
        ctrl_pad[:, :, pm.actuator[1:]] = ctrl_nodes[:, :, 1:]
        q0 = np.asarray(pm.mj_model.qpos0).copy()
        if t.body.kind == "ant":
            q0[2] = 0.6  # start above the floor
        padded = jax.jit(
            jax.vmap(lambda morph, c: _rollout(base.replace(**M.to_model_fields(t, morph)), jnp.asarray(q0), c))
        )
        qp, vp = (_np(x) for x in padded(morphs, jnp.asarray(ctrl_pad)))
        report = []
        for e in range(n_bodies):
            morph = jax.tree.map(lambda x: x[e], morphs)
            c = M.ConcreteBody(t, morph)
            ex = _np(morph.exists)
            act = [int(np.flatnonzero(c.actuator == a)[0]) for a in range(c.model.nu)]
            qc0 = np.asarray(c.model.qpos0).copy()
            qc0[: len(pm.root_qpos)] = q0[pm.root_qpos]
            qc, vc = (
                _np(x)
                for x in jax.jit(_rollout)(mjx.put_model(c.model), jnp.asarray(qc0), jnp.asarray(ctrl_nodes[e][:, act]))
            )
            root_err = np.abs(qp[e][:, pm.root_qpos] - qc[:, : len(pm.root_qpos)]).max()
            hinges = np.flatnonzero(ex)[1:]
            joint_err = np.abs(qp[e][:, pm.qpos[hinges]] - qc[:, c.qpos[hinges]]).max()
            absent = np.flatnonzero(~ex)
            if absent.size:  # padded joints do not move at all
                assert np.abs(qp[e][:, pm.qpos[absent]]).max() == 0.0
                assert np.abs(vp[e][:, pm.dof[absent]]).max() == 0.0
            report.append(f"{int(ex.sum())} bodies: root {root_err:.1e}, joints {joint_err:.1e}")
            assert root_err < 1e-6 and joint_err < 1e-6
        with capsys.disabled():
            print(f"\n[{task}] padded vs concrete MJX after {steps} steps: " + "; ".join(report))


@pytest.mark.parametrize("task", ["crawler", "cheetah"])
def test_padded_mjx_vs_cpu_mujoco_short_horizon(task, capsys):
    """Across engines the same body agrees only over the first steps (contact dynamics are chaotic and the
    two solvers differ, docs/physics.md, absent nodes); check the first 100 physics steps, with ground contact."""
    steps = 100
    with jax.enable_x64(True):
        t = M.get_template(task, physics={"integrator": "Euler"})
        morph = jax.tree.map(lambda x: x[0], _random_batch(t, 1, seed=3))
        pm = M.padded_model(t)
        base = M.mjx_model(t)
        c = M.ConcreteBody(t, morph)
        rng = np.random.default_rng(1)
        ctrl_nodes = rng.uniform(-1, 1, (steps, t.num_nodes))
        ctrl_pad = np.zeros((steps, base.nu))
        ctrl_pad[:, pm.actuator[1:]] = ctrl_nodes[:, 1:]
        q0 = np.asarray(pm.mj_model.qpos0).copy()
        if t.body.kind == "ant":
            q0[2] = 0.3  # the sphere (r 0.25) is about to touch the floor
        else:
            q0[1] = 0.9  # planar: legs start in the floor, so contacts from step 1
        qp, _ = jax.jit(lambda m, c: _rollout(m.replace(**M.to_model_fields(t, morph)), jnp.asarray(q0), c))(
            base, jnp.asarray(ctrl_pad)
        )
        qp = _np(qp)
        d = mujoco.MjData(c.model)
        d.qpos[: len(pm.root_qpos)] = q0[pm.root_qpos]
        act = [int(np.flatnonzero(c.actuator == a)[0]) for a in range(c.model.nu)]
        errs, ncon = [], 0
        for k in range(steps):
            d.ctrl[:] = ctrl_nodes[k][act]
            mujoco.mj_step(c.model, d)
            ncon = max(ncon, d.ncon)
            errs.append(np.abs(d.qpos[: len(pm.root_qpos)] - qp[k][pm.root_qpos]).max())
        assert ncon > 0, "the comparison must include ground contacts"
        with capsys.disabled():
            print(
                f"\n[{task}] MJX vs CPU MuJoCo root error after 1/10/40/100 physics steps: "
                f"{errs[0]:.1e} / {errs[9]:.1e} / {errs[39]:.1e} / {errs[-1]:.1e}"
            )
        assert errs[9] < 1e-4 and errs[39] < 1e-2
