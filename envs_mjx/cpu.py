"""The same tasks on CPU MuJoCo with the concrete body compiled from ``to_mjcf`` (the reference path).

Design edits use the same pure functions as the MJX env; at the execution start the body is compiled on its own
(only existing nodes) and stepped with ``mujoco.mj_step``. Observations, rewards and terminations are the very
functions of ``envs_mjx.tasks``, fed with the state mapped into the padded layout. Used by the tests to check the
MJX env step for step, and by the renderer.
"""

from __future__ import annotations

import jax.numpy as jnp
import mujoco
import numpy as np

import morphologies as M
from envs_mjx import tasks
from envs_mjx.env import CoDesignEnv
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON
from morphologies import worlds


class PaddedMap:
    """qpos/qvel index maps between a concrete body's model and the padded template layout."""

    def __init__(self, env: CoDesignEnv, body: M.ConcreteBody):
        pm, m = env.pm, body.model
        self.nq, self.nv = pm.mj_model.nq, pm.mj_model.nv
        self.qpos0 = np.asarray(pm.mj_model.qpos0, np.float64)
        nr_q, nr_v = len(pm.root_qpos), len(pm.root_dof)
        pq = [pm.root_qpos, pm.cube_qpos]
        cq = [
            np.arange(nr_q),
            np.asarray(
                [m.jnt_qposadr[_joint(m, j)] for j in ("cube_slide", "cube_slide2") if _joint(m, j) >= 0], np.int32
            ),
        ]
        pv = [pm.root_dof, pm.cube_dof]
        cv = [
            np.arange(nr_v),
            np.asarray(
                [m.jnt_dofadr[_joint(m, j)] for j in ("cube_slide", "cube_slide2") if _joint(m, j) >= 0], np.int32
            ),
        ]
        ex = np.flatnonzero(body.qpos >= 0)
        pq.append(pm.qpos[ex])
        cq.append(body.qpos[ex])
        pv.append(pm.dof[ex])
        cv.append(body.dof[ex])
        self.pq, self.cq = np.concatenate(pq).astype(int), np.concatenate(cq).astype(int)
        self.pv, self.cv = np.concatenate(pv).astype(int), np.concatenate(cv).astype(int)

    def to_padded(self, qpos, qvel):
        qp = self.qpos0.copy()
        qp[self.pq] = qpos[self.cq]
        qv = np.zeros(self.nv)
        qv[self.pv] = qvel[self.cv]
        return qp, qv

    def to_concrete(self, qpos_padded, qvel_padded, qpos, qvel):
        qpos = np.array(qpos, np.float64)
        qvel = np.array(qvel, np.float64)
        qpos[self.cq] = np.asarray(qpos_padded)[self.pq]
        qvel[self.cv] = np.asarray(qvel_padded)[self.pv]
        return qpos, qvel


def _joint(m, name):
    return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)


def in_contact(data: mujoco.MjData) -> bool:
    """Whether any contact of the last collision pass lies within its margin (a robot geom touches the ground)."""
    return any(data.contact[k].dist < data.contact[k].includemargin for k in range(data.ncon))


class CPUEnv:
    """One env of a task on CPU MuJoCo (not batched, not jitted; numpy in, numpy out)."""

    def __init__(self, env: CoDesignEnv, seed: int = 0):
        self.env = env
        self.cfg = env.config
        self.template = env.template
        self.rng = np.random.default_rng(seed)
        self.reset()

    def reset(self):
        self.morph = M.initial_morphology(self.template)
        self.stage, self.design_step, self.control_step = SKELETON, 0, 0
        self.body = self.model = self.data = None
        return self._obs(self.env.initial_qpos(), np.zeros(self.env.pm.mj_model.nv))

    def start_initial_body(self):
        """Take the design steps with zero actions: the task's initial body at its execution start (the noise of
        ``reset_noise`` drawn); returns the observation."""
        n = self.template.num_nodes
        for _ in range(self.cfg.num_skeleton_steps):
            self.step(skeleton=np.zeros(n, np.int32))
        return self.step(attributes=np.zeros((n, M.NUM_ATTRS)))[0]

    def _obs(self, qpos_p, qvel_p):
        return self.env.node_features(np, self.morph, np.asarray(qpos_p, np.float64), qvel_p)

    def padded_state(self):
        return self.map.to_padded(self.data.qpos, self.data.qvel)

    def set_padded_state(self, qpos_p, qvel_p):
        """Put a padded-layout state (e.g. the MJX env's execution start) into the CPU model."""
        self.data.qpos[:], self.data.qvel[:] = self.map.to_concrete(qpos_p, qvel_p, self.data.qpos, self.data.qvel)
        mujoco.mj_forward(self.model, self.data)

    def step(self, skeleton=None, attributes=None, control=None):
        """One env step; returns (obs [N, D], reward, terminated, truncated, reward terms)."""
        t, cfg = self.template, self.cfg
        if self.stage == SKELETON:
            self.morph = M.apply_skeleton(t, self.morph, jnp.asarray(skeleton))
            self.design_step += 1
            self.stage = ATTRIBUTE if self.design_step >= cfg.num_skeleton_steps else SKELETON
            return self._obs(self.env.qpos0, np.zeros(self.env.pm.mj_model.nv)), 0.0, False, False, {}
        if self.stage == ATTRIBUTE:
            self.morph = M.apply_attributes(t, self.morph, jnp.asarray(attributes))
            self.design_step += 1
            self.stage = CONTROL
            self.body = M.ConcreteBody(t, self.morph)
            self.model, self.data = self.body.model, mujoco.MjData(self.body.model)
            if np.isfinite(cfg.torque_limit):  # the torque cap as MuJoCo's own actuator force range: the force
                bound = cfg.torque_limit / self.model.actuator_gear[:, 0]  # is the control, the torque gear x it
                self.model.actuator_forcelimited[:] = 1
                self.model.actuator_forcerange[:] = np.stack([-bound, bound], axis=1)
            self.map = PaddedMap(self.env, self.body)
            self._terrain = worlds.terrain_geom_ids(self.model, t.world)
            qp, qv = self._execution_start()
            self.set_padded_state(qp, qv)
            return self._obs(*self.padded_state()), 0.0, False, False, {}
        # control
        qp0, _ = self.padded_state()
        if self.template.world in worlds.TERRAIN_WINDOW:
            worlds.place_terrain(self.model, self._terrain, self.template.world, self.data.qpos[0])
        ctrl = np.asarray(control, np.float64)
        ex = np.asarray(self.morph.exists)
        for i in np.flatnonzero(ex)[1:]:
            self.data.ctrl[self.body.actuator[i]] = ctrl[i]
        for _ in range(self.env.frame_skip):
            mujoco.mj_step(self.model, self.data)
        qp1, qv1 = self.padded_state()
        self.control_step += 1
        reward, terminated, terms = self.score(qp0, qp1, qv1, ctrl, self.control_step)
        truncated = (not terminated) and self.control_step >= cfg.max_control_steps
        return self._obs(qp1, qv1), reward, terminated, truncated, terms

    def score(self, qp0, qp1, qv1, ctrl, control_step):
        """(reward, terminated, reward terms) of the control step ``control_step`` (1-based) from padded-layout
        states before (``qp0``) and after (``qp1``, ``qv1``) it, for the current body: the very formulas of
        ``envs_mjx.tasks``, so that states simulated elsewhere (another engine) are scored as the env scores."""
        ex = np.asarray(self.morph.exists)
        theta = np.asarray(self.morph.theta, np.float64)
        ctrl = np.asarray(ctrl, np.float64)
        reward, terms = tasks.reward_terms(
            np, self.cfg, self.env.pm, self.env.dt, qp0, qp1, ctrl[1:], ex[1:], theta, control_step
        )
        terminated = bool(tasks.is_terminated(np, self.cfg, qp1, qv1, theta, control_step))
        if terminated and not (np.isfinite(qp1).all() and np.isfinite(qv1).all()):
            reward, terms = 0.0, {k: 0.0 for k in terms}
        return float(reward), terminated, {k: float(v) for k, v in terms.items()}

    def _execution_start(self):
        """Noise on the body's dofs, ant height, terraincrosser lift (docs/environments.md, resets)."""
        env, cfg = self.env, self.cfg
        qmask, vmask = (np.asarray(x) for x in env.noise_masks(self.morph))
        c = cfg.reset_noise
        qp = env.qpos0 + qmask * self.rng.uniform(-c, c, qmask.shape)
        qv = vmask * self.rng.uniform(-c, c, vmask.shape)
        if cfg.init_height is not None:
            qp[2] = cfg.init_height
        if self.template.world in worlds.TERRAIN_WINDOW:
            worlds.place_terrain(self.model, self._terrain, self.template.world, qp[0])
        if cfg.lift_until_free:

            def touching(q):
                self.set_padded_state(q, qv)
                return in_contact(self.data)

            qp = tasks.lift_until_free(np, qp, touching)
        return qp, qv
