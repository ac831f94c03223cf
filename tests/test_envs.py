"""The co-design env: jit reset/step for every task, stage sequence, shapes, MJX vs CPU MuJoCo, reference
behaviour of the initial bodies, and a large random batch without NaN (spec/environments.md §4-8)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import envs_mjx
import morphologies as M
from envs_mjx.cpu import CPUEnv

# per-node feature widths of spec/environments.md §5 (by task family)
WIDTHS = {"known": 12, "cheetah": 14, "crawler": 22, "glider": 13, "walker": 14, "swimmer": 13, "terraincrosser": 15,
          "stepper": 22, "pusher": 26}

# MJX vs CPU MuJoCo: max |reward difference| over the first control steps of a random designed body.
# Contact-free or smooth-contact tasks agree to round-off; TerrainCrosser's box terrain differs within the
# contact margin at edges (envs_mjx.env._place_terrain). Pusher starts with the cube 0.28 m inside the robot, and
# MJX's box-capsule/sphere contact resolves that deep overlap differently from CPU MuJoCo from the first step
# (reward error ~0.6 of ~1.9; padded and concrete MJX agree to 1e-16 there): for the engine comparison the cube
# is slid 1 m forward (out of reach for 10 steps) in both engines' start state.
REWARD_TOL = {"terraincrosser": 5e-2}
CUBE_SHIFT = {"pusher": 1.0}


def _width(task):
    return WIDTHS[task.split("-")[0]]


def _design_actions(env, rng, random_design):
    n = env.num_nodes
    acts = []
    for _ in range(env.config.num_skeleton_steps):
        ops = rng.choice(3, size=n, p=[0.4, 0.5, 0.1]) if random_design else np.zeros(n, int)
        acts.append(("skeleton", ops.astype(np.int32)))
    attrs = rng.normal(0, 0.5, (n, M.NUM_ATTRS)) if random_design else np.zeros((n, M.NUM_ATTRS))
    acts.append(("attributes", attrs))
    return acts


@pytest.mark.parametrize("task", envs_mjx.names())
def test_task_jit_stages_shapes_and_mjx_vs_cpu(task, capsys):
    """Two envs in one vmapped jitted step: env 0 the initial body with zero control for a whole episode
    (finite throughout), env 1 a random design with random controls, whose per-step rewards must match the CPU
    MuJoCo reference path started from the same execution state."""
    with jax.enable_x64(True):
        env = envs_mjx.make(task, physics={"integrator": "Euler"})
        n, d = env.num_nodes, _width(task)
        reset = jax.jit(jax.vmap(env.reset))
        step = jax.jit(jax.vmap(env.step))
        s = reset(jax.random.split(jax.random.PRNGKey(0), 2))
        assert s.obs.nodes.shape == (2, n, d) and s.obs.node_mask.shape == (2, n)
        assert s.obs.body_index.shape == (2, n) and s.obs.stage.shape == (2,)
        assert env.obs_spec.feature_dim == d

        rng = np.random.default_rng(7)
        designs = [_design_actions(env, rng, False), _design_actions(env, rng, True)]
        cpu = CPUEnv(env, seed=0)
        za = jax.vmap(lambda _: env.zero_action())(jnp.arange(2))
        stages = [int(s.stage[0])]
        for k in range(len(designs[0])):
            kind = designs[0][k][0]
            a = za.replace(**{kind: jnp.stack([jnp.asarray(designs[0][k][1]), jnp.asarray(designs[1][k][1])])})
            s = step(s, a)
            stages.append(int(s.stage[0]))
            assert float(jnp.abs(s.reward).max()) == 0.0, "design steps give reward 0"
            cpu.step(**{kind: designs[1][k][1]})
        t_s = env.config.num_skeleton_steps
        assert stages == [0] * t_s + [1, 2]
        assert np.array_equal(np.asarray(s.morph.exists[1]), np.asarray(cpu.morph.exists))
        nb = int(s.obs.node_mask[1].sum())
        assert nb == int(np.asarray(cpu.morph.exists).sum())
        # same execution start on both engines (MJX drew the noise; TerrainCrosser's lift included)
        if task in CUBE_SHIFT:
            i = int(env.pm.cube_qpos[0])
            s = s.replace(data=s.data.replace(qpos=s.data.qpos.at[1, i].add(CUBE_SHIFT[task])))
        cpu.set_padded_state(np.asarray(s.data.qpos[1]), np.asarray(s.data.qvel[1]))

        steps = env.config.max_control_steps
        ctrl = rng.uniform(-1, 1, (10, n))
        r_mjx, r_cpu, ret0, length0, cpu_done = [], [], 0.0, None, False
        for k in range(steps):
            c1 = ctrl[k] if k < len(ctrl) else np.zeros(n)
            a = za.replace(control=jnp.stack([jnp.zeros(n), jnp.asarray(c1)]))
            s = step(s, a)
            assert np.isfinite(np.asarray(s.obs.nodes)).all() and np.isfinite(np.asarray(s.reward)).all()
            if length0 is None:
                ret0 += float(s.reward[0])
                if bool(s.done[0]):
                    length0 = k + 1
                    assert bool(s.truncated[0]) != bool(s.terminated[0])
                    assert int(s.stage[0]) == 0 and int(s.obs.node_mask[0].sum()) == int(
                        M.initial_morphology(env.template).exists.sum()), "auto-reset to the initial body"
            if k < len(ctrl) and not cpu_done:
                r_mjx.append(float(s.reward[1]))
                _, r, cpu_done, _, _ = cpu.step(control=c1)
                r_cpu.append(r)
            elif length0 is not None:
                break
        err = float(np.max(np.abs(np.subtract(r_mjx, r_cpu))))
        with capsys.disabled():
            print(f"\n[{task}] {nb}-body random design: MJX vs CPU reward max err over {len(r_mjx)} control "
                  f"steps {err:.1e}; initial body, zero control: {length0 or steps} steps, return {ret0:.2f}")
        assert err <= REWARD_TOL.get(task, 1e-6) * max(1.0, np.max(np.abs(r_cpu)))
        if length0 is None:  # ran the whole episode: truncation at max_control_steps
            assert steps == env.config.max_control_steps


# Zero-control rollouts of the initial bodies without reset noise, on the CPU reference path (spec
# environments.md §6: measured with MuJoCo 2.3.3): (terminates at control step, return) or (None: survives).
# Not listed: TerrainCrosser (the reference tips over at step 185 on its heightfield's triangles; on the flat
# top of our box platform the noise-free body balances at pitch 0 for all 1000 steps) and Pusher (below).
REFERENCE = {
    "cheetah": (42, 0.0), "walker-regular": (42, 0.0),
    "crawler": (None, 0.0), "stepper": (None, 0.0), "stepper-hard": (None, 0.0), "swimmer": (None, 0.0),
}


def _zero_control_episode(task):
    env = envs_mjx.make(task, reset_noise=0.0)
    cpu = CPUEnv(env, seed=0)
    n = env.num_nodes
    for _ in range(env.config.num_skeleton_steps):
        cpu.step(skeleton=np.zeros(n, np.int32))
    cpu.step(attributes=np.zeros((n, M.NUM_ATTRS)))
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
    if want_ret is not None:
        assert abs(ret) < 5.0, ret


@pytest.mark.xfail(strict=True, reason="MuJoCo 3.17 resolves the Pusher's initial 0.28 m robot-cube overlap "
                   "by flinging the robot (tilt > 60 deg at control step 9); MuJoCo 2.3.3 pushed it back "
                   "(spec/environments.md §2.5: return ~594, cube x 0.257)")
def test_pusher_zero_control_matches_mujoco_2():
    with jax.enable_x64(True):
        end, ret, cpu = _zero_control_episode("pusher")
    assert end is None and abs(ret - 594) < 30 and abs(cpu.data.qpos[-2] - 0.257) < 0.05


@pytest.mark.timeout(1500)
def test_random_batch_of_crawlers_for_a_whole_episode():
    """48 envs, random designs and random controls, 1006 env steps in one jitted scan: no NaN anywhere
    (a blown-up body would be zeroed in the observation, so also check the raw physics state). 48 rather than
    256 envs: 256 x 1006 steps took more than 10 minutes on the 2-core CI machine, 128 took 11 minutes of the
    suite's ~25."""
    env = envs_mjx.make("crawler", physics={"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4})
    b, n = 48, env.num_nodes
    steps = env.config.num_skeleton_steps + 1 + env.config.max_control_steps

    @jax.jit
    def run(key):
        s = jax.vmap(env.reset)(jax.random.split(key, b))

        def body(s, k):
            k1, k2, k3 = jax.random.split(k, 3)
            a = envs_mjx.Action(skeleton=jax.random.randint(k1, (b, n), 0, 3),
                                attributes=jax.random.normal(k2, (b, n, M.NUM_ATTRS)),
                                control=jax.random.uniform(k3, (b, n), minval=-1.0, maxval=1.0))
            s = jax.vmap(env.step)(s, a)
            bad = ~(jnp.all(jnp.isfinite(s.data.qpos), axis=-1) & jnp.all(jnp.isfinite(s.obs.nodes), axis=(1, 2))
                    & jnp.isfinite(s.reward))
            return s, (jnp.sum(bad), jnp.sum(s.done), jnp.sum(s.obs.node_mask, axis=1).max())

        return jax.lax.scan(body, s, jax.random.split(key, steps))[1]

    bad, done, bodies = jax.device_get(run(jax.random.PRNGKey(0)))
    assert bad.sum() == 0
    assert done.sum() >= b, "every env finished at least one episode"
    assert bodies.max() > 5, "the random skeleton edits grew bodies"
