"""The co-design env on the CPU MuJoCo path: every task against the MuJoCo 2.3.3 fixture over its whole horizon,
zero-control episodes of the initial bodies, the exported pair margins, the Pusher's start depth, and the numpy /
jax terrain and lift helpers (docs/contacts.md)."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest
from mujoco2_fixture import MUJOCO2, fixture_control

import envs_mjx
import morphologies as M
from envs_mjx import tasks
from envs_mjx.cpu import CPUEnv
from morphologies import worlds

# Zero-control rollouts of the initial bodies without reset noise, on the CPU reference path (docs/environments.md,
# terminations; measured with MuJoCo 2.3.3): (terminates at control step, return) or (None: survives).
# Not listed: TerrainCrosser (the reference tips over at step 185 on its heightfield's triangles; on the flat
# top of our box platform the noise-free body balances at pitch 0 for all 1000 steps; docs/contacts.md) and
# Pusher (below).
REFERENCE = {
    "cheetah": (42, 0.0),
    "walker-regular": (42, 0.0),
    "crawler": (None, 0.0),
    "stepper": (None, 0.0),
    "stepper-hard": (None, 0.0),
    "swimmer": (None, 0.0),
}


def _zero_control_episode(task):
    env = envs_mjx.make(task, reset_noise=0.0)
    cpu = CPUEnv(env, seed=0)
    cpu.start_initial_body()
    n = env.num_nodes
    ret = 0.0
    for k in range(env.config.max_control_steps):
        _, r, term, trunc, _ = cpu.step(control=np.zeros(n))
        assert np.isfinite(cpu.data.qpos).all()
        ret += r
        if term or trunc:
            return (k + 1 if term else None), ret, cpu
    raise AssertionError("no truncation after max_control_steps")


@pytest.mark.parametrize("task", sorted(REFERENCE))
def test_zero_control_reference_behaviour(task):
    with jax.enable_x64(True):
        end, ret, _ = _zero_control_episode(task)
    want_end, want_ret = REFERENCE[task]
    if want_end is None:
        assert end is None
    else:
        assert end is not None and abs(end - want_end) <= 3, end
    assert abs(ret - want_ret) < 5.0, (ret, want_ret)


def test_pusher_starts_at_mujoco_2_depth_and_is_pushed_back():
    """The cube starts ``PUSHER_CUBE_SHIFT`` forward of pusher.xml's place (morphologies.worlds): at the execution
    start the deepest robot-cube contact is the limb radius, the depth MuJoCo 2.x reports for the reference's
    0.28 m overlap; with zero control the robot is then pushed back and the cube forward, and the body survives
    its 1000 steps. MuJoCo 2.3.3 on the reference start (docs/environments.md, the Pusher): return ~594, cube x 0.257,
    root x -0.41; here the push acts over 0.08 m instead of 0.28 m at the capped depth, hence the tolerances."""
    with jax.enable_x64(True):
        env = envs_mjx.make("pusher", reset_noise=0.0)
        cpu = CPUEnv(env, seed=0)
        cpu.start_initial_body()
        cube = mujoco.mj_name2id(cpu.model, mujoco.mjtObj.mjOBJ_GEOM, "cube_geom")
        con = cpu.data.contact[: cpu.data.ncon]
        depth = max(-c.dist for c in con if cube in (c.geom1, c.geom2))
        assert abs(depth - env.template.body.limb_size) < 1e-6, depth
        end, ret, cpu = _zero_control_episode("pusher")
    root_x, cube_x = cpu.data.qpos[0], cpu.data.qpos[-2]
    assert end is None and abs(ret - 594) < 60, (end, ret)
    assert 0.1 < cube_x < 0.35 and root_x < -0.2, (cube_x, root_x)


@pytest.mark.parametrize("task", envs_mjx.names())
def test_cpu_path_matches_mujoco_2_over_the_whole_fixture(task):
    """The CPU MuJoCo 3.17 path (the exported body, the terrain window moved along) reproduces MuJoCo 2.3.3 on
    the fixture's whole horizon, termination step included: the contact rules (pair margins, the Pusher's start)
    are 2.x's. Measured: <= 5e-14 of the reward scale in every task (the project's 10 solver iterations converge
    where the reference's 100 do; the fixture's bodies are built in float64, as here)."""
    with jax.enable_x64(True):
        env = envs_mjx.make(task, reset_noise=0.0)
        cpu = CPUEnv(env, seed=0)
        cpu.start_initial_body()
        n = env.num_nodes
        ref = MUJOCO2["tasks"][task]
        control = fixture_control(len(ref["rewards"]), n)
        rewards, end = [], None
        for k, c in enumerate(control):
            _, r, term, _, _ = cpu.step(control=c)
            rewards.append(r)
            if term:
                end = k + 1
                break
    want = np.asarray(ref["rewards"])
    assert end == ref["terminated_at"] and len(rewards) == len(want)
    assert np.max(np.abs(np.asarray(rewards) - want)) <= 1e-9 * max(1.0, np.max(np.abs(want)))


@pytest.mark.parametrize("task", envs_mjx.names())
def test_exported_pair_margins_are_mujoco_2s(task):
    """MuJoCo 3 gives a geom pair the sum of its margins, MuJoCo 2.x the larger one, and the reference's world
    geoms share the robot's default margin: so every robot-world pair of an exported body must sum to the
    robot's margin (the world side carries 0). The MJX env's terrain boxes are inflated by that pair margin and
    cancel it (envs_mjx.env._place_terrain). ``whole_terrain`` exports every box of the course."""
    t = M.get_template(task)
    m = mujoco.MjModel.from_xml_string(M.to_mjcf(t, whole_terrain=True))
    robot = np.flatnonzero(m.body_rootid[m.geom_bodyid] == 1)
    world = np.setdiff1d(np.arange(m.ngeom), robot)
    pairs = [
        (a, b)
        for a in robot
        for b in world
        if (m.geom_contype[a] & m.geom_conaffinity[b]) or (m.geom_contype[b] & m.geom_conaffinity[a])
    ]
    assert np.allclose(m.geom_margin[robot], t.physics.geom_margin)
    assert all(m.geom_margin[a] + m.geom_margin[b] == t.physics.geom_margin for a, b in pairs)
    assert bool(pairs) == (t.world not in ("swimmer",)), "only the swimmer's floor collides with nothing"
    if t.world in worlds.TERRAIN_WINDOW:
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in world]
        assert sum(x.startswith("terrain") for x in names) == len(worlds.terrain_boxes(t.world))
        env = envs_mjx.make(task)
        assert np.allclose(env._terrain_inflate, t.physics.geom_margin)
        assert np.allclose(env._terrain_margin, -t.physics.geom_margin)


def test_terrain_and_lift_helpers_agree_in_numpy_and_jax():
    """The one terrain-placement and one lift-until-free helper give the same numbers with numpy (the CPU path, the
    renderer) and jax.numpy (the MJX env, jitted)."""
    for world in worlds.TERRAIN_WINDOW:
        for x in (-30.0, -3.0, 0.0, 7.3, 60.0, 1e3):
            want = worlds.terrain_fields(np, world, x, 0.01)
            inflate = jnp.full(worlds.TERRAIN_WINDOW[world], 0.01)
            got = jax.jit(lambda x: worlds.terrain_fields(jnp, world, x, inflate))(x)
            assert want.keys() == got.keys()
            for k in want:
                np.testing.assert_allclose(got[k], want[k], rtol=1e-6, atol=1e-4, err_msg=f"{world} {x} {k}")
    for height in (-1.0, 0.12, 0.98, 100.0):  # free at once, after 3 lifts, after 20, never (80 lifts)
        q = np.array([0.3, 0.0, 0.2])
        want = tasks.lift_until_free(np, q, lambda q: q[1] < height)
        got = jax.jit(lambda q: tasks.lift_until_free(jnp, q, lambda q: q[1] < height))(jnp.asarray(q))
        lifts = min(80, max(0, int(np.ceil(height / tasks.LIFT_STEP))))
        np.testing.assert_allclose(want, [0.3, lifts * tasks.LIFT_STEP, 0.2], atol=1e-12)
        np.testing.assert_allclose(got, want, atol=1e-5)
        assert q[1] == 0.0, "the numpy version works on a copy"
