"""Payload and disturbances (docs/environments.md, payload and disturbances): each option changes exactly the
quantity it names, per episode or control step, inside the vmapped batch; bad values are one-line errors; the
payload preset expands to the paper's runs; the robustness tables render in the paper's layout."""

import json

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from mujoco import mjx

import envs_mjx
from envs_mjx.types import CONTROL
from experiments import presets, report
from experiments.cli import UsageError, main, parse_disturb, run_tag
from sppo_jax.config import ConfigError, TrainConfig

B = 8  # envs of the batch
FREE = dict(max_control_steps=4, min_height=-np.inf, max_height=np.inf, max_angle=np.inf, reset_noise=0.0)
PAYLOAD, FORCE, NOISE = (0.1, 0.6), 4.0, 0.3
LIFT = 5.0  # the planar root's height at each execution start: the body floats, free of contacts


@pytest.fixture(autouse=True)
def _float64():
    with jax.enable_x64(True):
        yield


@pytest.fixture(scope="module")
def episodes():
    """(env, states): Glider-Regular (Euler physics) with a payload, a force disturbance and friction noise, its
    batch's states after each step of two whole episodes with zero actions, the root lifted to ``LIFT`` before
    each episode's first control step (one compiled step for every test of the options)."""
    with jax.enable_x64(True):
        physics = {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4}
        env = envs_mjx.make(
            "glider-regular", physics, payload_mass=PAYLOAD, disturb_force=FORCE, friction_noise=NOISE, **FREE
        )
        zero = jax.tree.map(lambda x: jnp.stack([x] * B), env.zero_action())
        step = jax.jit(jax.vmap(env.step))
        s = jax.jit(jax.vmap(env.reset))(jax.random.split(jax.random.PRNGKey(3), B))
        out = [s]
        for _ in range(2 * (env.config.num_skeleton_steps + 1 + FREE["max_control_steps"])):
            if int(s.stage[0]) == CONTROL and int(s.control_step[0]) == 0:
                s = s.replace(data=s.data.replace(qpos=s.data.qpos.at[:, 1].set(LIFT)))
                out[-1] = s
            s = step(s, zero)
            out.append(s)
        return env, out


def _body_fields(env, morph):
    """The batch's model fields of its bodies without a payload: `to_model_fields` of the same morphologies."""
    import morphologies as M

    return jax.jit(jax.vmap(lambda m: M.to_model_fields(env.template, m)))(morph)


def _tensor(mass, ipos, iquat, inertia, point_mass=0.0):
    """(mass, centre, 3x3 inertia about the centre) of a body (principal ``inertia`` in frame ``iquat`` at ``ipos``)
    plus a point mass at its origin (the parallel-axis theorem, written out)."""
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, np.asarray(iquat, np.float64))
    i_c = r.reshape(3, 3) @ np.diag(inertia) @ r.reshape(3, 3).T
    total = mass + point_mass
    c = mass * np.asarray(ipos) / total

    def shift(m, x):
        d = np.asarray(x) - c
        return m * (d @ d * np.eye(3) - np.outer(d, d))

    return total, c, i_c + shift(mass, ipos) + shift(point_mass, np.zeros(3))


def test_payload_adds_its_mass_to_the_root_every_episode_and_differs_across_envs(episodes):
    env, states = episodes
    lo, hi = PAYLOAD
    n = env.config.num_skeleton_steps + 1
    root = env.pm.body[0]
    payloads = []
    for t in (n, len(states) - 2):  # after the attribute step of episode 1, the last control step of episode 2
        s = states[t]
        assert (np.asarray(s.stage) == CONTROL).all()
        r = _body_fields(env, s.morph)
        dm = np.asarray(s.fields["body_mass"] - r["body_mass"])
        assert np.all((dm[:, root] >= lo) & (dm[:, root] <= hi))
        np.testing.assert_array_equal(np.delete(dm, root, axis=1), 0.0)  # only the root's mass changes
        np.testing.assert_allclose(dm.sum(1), dm[:, root], rtol=1e-12)  # the total mass gains the payload
        sub = np.asarray(s.fields["body_subtreemass"] - r["body_subtreemass"])
        np.testing.assert_allclose(sub[:, [0, root]], dm[:, [root, root]], rtol=1e-12)
        payloads.append(dm[:, root])
        # the root with the payload is the body plus a point mass at its origin (its inertia about its centre)
        f, g = jax.tree.map(lambda x: np.asarray(x[0]), s.fields), jax.tree.map(lambda x: np.asarray(x[0]), r)
        got = _tensor(f["body_mass"][root], f["body_ipos"][root], f["body_iquat"][root], f["body_inertia"][root])
        want = _tensor(
            g["body_mass"][root], g["body_ipos"][root], g["body_iquat"][root], g["body_inertia"][root], dm[0, root]
        )
        for a, b in zip(got, want):
            np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)
    assert len(set(np.round(payloads[0], 12))) == B  # one draw per env
    assert not np.allclose(payloads[0], payloads[1])  # and per episode


def test_a_fixed_payload_adds_exactly_its_mass_and_the_crawler_root_keeps_its_inertia():
    import morphologies as M

    t = M.get_template("crawler")
    morph = M.initial_morphology(t)
    fields = jax.jit(lambda p: M.to_model_fields(t, morph, payload=p))
    got, ref = fields(0.4), fields(0.0)
    root = M.padded_model(t).body[0]
    assert float(got["body_mass"][root] - ref["body_mass"][root]) == pytest.approx(0.4, abs=1e-12)
    assert float(jnp.sum(got["body_mass"]) - jnp.sum(ref["body_mass"])) == pytest.approx(0.4, abs=1e-12)
    # the sphere root is centred on its origin: a point mass there moves neither its centre nor its inertia
    np.testing.assert_allclose(got["body_inertia"], ref["body_inertia"], rtol=1e-14)
    np.testing.assert_allclose(got["body_ipos"], ref["body_ipos"], atol=1e-15)


def test_an_off_centre_root_gains_the_payloads_parallel_axis_inertia():
    """A capsule root whose centre lies 0.3 m along its (tilted) axis from its origin, as a designed bone's does."""
    from morphologies.fields import root_payload

    axis = np.array([0.6, 0.0, 0.8])
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, axis)
    mass, inertia, com = np.array([2.0, 1.0]), np.array([[0.3, 0.3, 0.1], [1.0, 1.0, 1.0]]), np.stack([0.3 * axis] * 2)
    m, i, c = jax.device_get(root_payload(jnp.asarray(mass), jnp.asarray(inertia), jnp.asarray(com), 0.5))
    np.testing.assert_array_equal(m[1:], mass[1:])
    got = _tensor(m[0], c[0], quat, i[0])  # the principal frame stays the capsule's
    want = _tensor(mass[0], com[0], quat, inertia[0], 0.5)
    for a, b in zip(got, want):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-15)
    assert i[0, 0] - inertia[0, 0] == pytest.approx(2.0 * 0.5 / 2.5 * 0.09)  # the reduced mass x 0.3^2


def _momentum_x(env, fields, data):
    """Total x momentum of the planar body: the slide-x row of the mass matrix times qvel."""
    m = env.model.replace(**fields)
    d = mjx.crb(m, mjx.com_pos(m, mjx.kinematics(m, data)))
    return (mjx.full_m(m, d) @ d.qvel)[0]


def test_a_force_disturbance_is_in_xfrc_applied_and_moves_the_body_as_newton_predicts(episodes):
    env, states = episodes
    n = env.config.num_skeleton_steps + 1
    before, after = states[n], states[n + 1]
    x = np.asarray(after.data.xfrc_applied)
    root = env.pm.body[0]
    np.testing.assert_array_equal(np.delete(x, root, axis=1), 0.0)  # on the root only, no torque
    np.testing.assert_array_equal(x[:, root, 1:], 0.0)  # the planar body's horizontal: +-x
    np.testing.assert_allclose(np.abs(x[:, root, 0]), FORCE)
    assert set(np.sign(x[:, root, 0])) == {-1.0, 1.0}  # a random direction per env
    # Newton: the body floats (no contact; gravity is vertical), so its x momentum gains F dt over the control step
    assert float(np.max(np.asarray(before.data.qpos[:, 1]))) == LIFT
    momentum = jax.jit(jax.vmap(lambda fl, d: _momentum_x(env, fl, d)))
    p0, p1 = momentum(before.fields, before.data), momentum(after.fields, after.data)
    np.testing.assert_allclose(np.asarray(p0), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.asarray(p1 - p0), x[:, root, 0] * env.dt, rtol=1e-6)


def test_the_3d_force_is_horizontal_with_its_magnitude_and_a_uniform_direction():
    env = envs_mjx.make("crawler", disturb_force=6.0)
    force = np.asarray(jax.jit(jax.vmap(env.disturbance_force))(jax.random.split(jax.random.PRNGKey(0), 4000)))
    np.testing.assert_allclose(np.linalg.norm(force, axis=1), 6.0, rtol=1e-12)
    np.testing.assert_array_equal(force[:, 2], 0.0)
    quadrants = np.histogram(np.arctan2(force[:, 1], force[:, 0]), bins=4, range=(-np.pi, np.pi))[0]
    assert np.all(np.abs(quadrants - 1000) < 120)  # ~4 sigma of a uniform angle


def test_friction_noise_scales_every_geoms_friction_by_one_factor_per_episode(episodes):
    env, states = episodes
    n = env.config.num_skeleton_steps + 1
    base = np.asarray(env.model.geom_friction)
    np.testing.assert_array_equal(
        np.asarray(states[1].fields["geom_friction"]), np.broadcast_to(base, (B,) + base.shape)
    )
    factors = []
    for t in (n, len(states) - 2):  # episode 1, episode 2
        fr = np.asarray(states[t].fields["geom_friction"])
        factor = fr[:, 0, 0] / base[0, 0]  # geom 0: the floor
        assert np.all((factor >= 1 - NOISE) & (factor <= 1 + NOISE)) and len(set(np.round(factor, 12))) == B
        np.testing.assert_allclose(fr, factor[:, None, None] * base, rtol=1e-12)  # every geom, one factor
        factors.append(factor)
    assert not np.allclose(*factors)  # drawn per episode
    np.testing.assert_array_equal(states[n + 1].fields["geom_friction"], states[n].fields["geom_friction"])


@pytest.mark.parametrize(
    "env, message",
    [
        ({"payload_mass": [0.6, 0.2]}, "env.payload_mass must be two finite masses [lo, hi] with 0 <= lo <= hi kg"),
        ({"payload_mass": [-0.1, 0.2]}, "env.payload_mass must be two finite masses"),
        ({"payload_mass": [0.1]}, "env.payload_mass must be two finite masses"),
        ({"payload_mass": 0.3}, "env.payload_mass must be a list of numbers or none (got 0.3)"),
        ({"disturb_force": -2.0}, "env.disturb_force must be >= 0 and finite newtons (got -2.0)"),
        ({"disturb_force": float("inf")}, "env.disturb_force must be >= 0 and finite"),
        ({"friction_noise": 1.5}, "env.friction_noise must be in [0, 1] (got 1.5)"),
    ],
)
def test_bad_values_are_one_line_errors(env, message):
    with pytest.raises(ConfigError) as e:
        TrainConfig(env=env)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_bad_values_in_the_env_and_the_cli(capsys):
    with pytest.raises(ValueError, match="friction_noise must be in"):
        envs_mjx.make("crawler", friction_noise=-0.1)
    with pytest.raises(ValueError, match="payload_mass must be two finite masses"):
        envs_mjx.make("crawler", payload_mass=(0.5, 0.1))
    assert parse_disturb(["force=2,4,6", "payload=0.2"]) == [
        ("force", 2.0),
        ("force", 4.0),
        ("force", 6.0),
        ("payload", 0.2),
    ]
    for item, message in [
        ("wind=3", "--disturb expects KIND=LEVEL[,LEVEL...] with KIND one of force, friction, payload"),
        ("force=2,x", "--disturb force: not a number: 'x'"),
        ("friction=1.2", "--disturb friction: env.friction_noise must be in [0, 1] (got 1.2)"),
        ("payload=-1", "--disturb payload: env.payload_mass must be two finite masses"),
    ]:
        with pytest.raises(UsageError) as e:
            parse_disturb([item])
        assert message in str(e.value)
    assert main(["train", "crawler", "--set", "env.disturb_force=-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "env.disturb_force must be >= 0" in err


def test_the_payload_preset_expands_to_the_papers_runs(monkeypatch, tmp_path, capsys):
    import experiments.run

    want = [("crawler", m, {"env": {"payload_mass": (0.0, 0.6)}}) for m in ("sppo", "bodygen")]
    assert presets.expand("payload", "crawler") == want
    trained = []
    monkeypatch.setattr(experiments.run, "train_run", lambda cfg, out, seeds, **kw: trained.append((cfg, out, seeds)))
    assert main(["train", "crawler", "--preset", "payload", "--base", "smoke", "--out", str(tmp_path)]) == 0
    assert [(c.task, c.method, c.env.payload_mass) for c, _, _ in trained] == [
        ("crawler", "sppo", (0.0, 0.6)),
        ("crawler", "bodygen", (0.0, 0.6)),
    ]
    assert all(seeds == list(range(7)) for _, _, seeds in trained)
    assert [out for _, out, _ in trained] == [str(tmp_path / run_tag(*r)) for r in want]
    assert run_tag(*want[0]) == "crawler-sppo-env.payload_mass=0.0-0.6"
    assert envs_mjx.make("crawler", **trained[0][0].env.as_dict()).config.payload_mass == (0.0, 0.6)
    capsys.readouterr()
    assert main(["list"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if "experiment:payload" in x)
    assert "0-0.6 kg" in line and "sppo eval RUN --disturb payload=0.2,0.4,0.6" in line


def _fake_run(root, method, entries):
    """A run directory with a config, one metrics row and ``eval_disturb.json`` of ``entries`` (kind, level,
    forward return per seed)."""
    path = root / f"crawler-{method}"
    path.mkdir()
    cfg = TrainConfig(task="crawler", method=method)
    (path / "config.json").write_text(
        json.dumps({"config": cfg.to_dict(), "seeds": [0], "task": "crawler", "method": method})
    )
    row = {"update": 1, "seed": 0, "transitions": 1000.0, "train/episode_return": 1.0, "eval/episode_return": 1.0}
    (path / "metrics.jsonl").write_text(json.dumps(row) + "\n")
    rows = [
        {"kind": k, "level": lv, "seed": s, "eval/episode_return": fwd - 1.0, "eval/return_forward": fwd}
        for k, lv, by_seed in entries
        for s, fwd in enumerate(by_seed)
    ]
    (path / "eval_disturb.json").write_text(json.dumps({"entries": rows}))
    return str(path)


def test_the_report_renders_the_robustness_tables_in_the_papers_layout(tmp_path):
    runs = [
        _fake_run(tmp_path, "sppo", [("force", 2.0, [100.0, 300.0]), ("force", 5.0, [50.0]), ("payload", 0.4, [70.0])]),
        _fake_run(tmp_path, "bodygen", [("force", 2.0, [80.0])]),
    ]
    out = report.make_report(runs, str(tmp_path / "rep"), note="fake runs")
    assert out["disturb"] == [str(tmp_path / "rep" / f"crawler_{k}.md") for k in ("force", "payload")]
    lines = (tmp_path / "rep" / "crawler_force.md").read_text().splitlines()
    assert "**fake runs**" in lines
    assert lines[lines.index("**fake runs**") + 4] == (
        "| level | sppo (ours) | sppo (paper) | bodygen (ours) | bodygen (paper) |"
    )
    rows = {x.split(" | ")[0]: x.split(" | ")[1:] for x in lines if " N | " in x}
    assert list(rows) == ["| 2 N", "| 4 N", "| 5 N", "| 6 N"]  # the paper's levels and ours, in order
    assert rows["| 2 N"] == ["200.00 ± 100.00 (2)", "11557.31 ± 124.68", "80.00 ± 0.00 (1)", "6963.05 ± 450.48 |"]
    assert rows["| 4 N"] == ["not run", "11290.13 ± 164.54", "not run", "4621.82 ± 597.71 |"]
    assert rows["| 5 N"] == ["50.00 ± 0.00 (1)", "-", "not run", "- |"]
    pay = (tmp_path / "rep" / "crawler_payload.md").read_text()
    assert "| 0.4 kg | 70.00 ± 0.00 (1) | 6966.34 ± 473.43 | not run | 5116.54 ± 546.55 |" in pay
    assert "| 0.2 kg | not run | 8675.08 ± 286.42 | not run | 5186.31 ± 659.87 |" in pay
    js = json.loads((tmp_path / "rep" / "crawler_force.json").read_text())
    assert js["ours"]["2"]["sppo"]["per_seed"] == [100.0, 300.0]
    assert js["paper"]["6"]["bodygen"] == [2816.16, 857.83]
    assert report.disturb_markdown("crawler", "friction", {}, None).count("| 30% | not run | 11424.66 ± 112.08 |") == 1
