"""The phase-separated co-design env in MJX: skeleton steps -> one attribute step -> control steps.

Pure functions over pytrees (``reset(key)``, ``step(state, action)``), unbatched; callers vmap. An episode is
``num_skeleton_steps`` skeleton steps, 1 attribute step, then up to ``max_control_steps`` control steps of
``frame_skip`` physics steps each; design steps give reward 0; on ``done`` the state auto-resets to the task's
initial body (docs/environments.md, episode structure).

Under vmap, ``lax.cond`` becomes a select, so every branch (design edits, the body's model fields and
execution reset, the physics) is evaluated for every env each step and the stage picks the result.
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx

import morphologies as M
from envs_mjx import tasks
from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec, State
from morphologies import worlds


def _select(pred, a, b):
    return jax.tree.map(lambda x, y: jnp.where(pred, x, y), a, b)


class CoDesignEnv:
    """One task: its padded template, physics, observations, reward and termination."""

    def __init__(self, config: tasks.TaskConfig, template: M.Template):
        self.config = config
        self.template = template
        self.pm = M.padded_model(template)
        self.frame_skip = template.physics.frame_skip
        self.dt = template.physics.timestep * self.frame_skip
        self.obs_spec = ObsSpec(
            num_nodes=template.num_nodes, depth_dim=template.max_depth, sim_dim=tasks.SIM_DIMS[config.body]
        )
        nq, nv = self.pm.mj_model.nq, self.pm.mj_model.nv
        self._qpos0 = np.asarray(self.pm.mj_model.qpos0, np.float64)
        self._depth_onehot = np.eye(template.max_depth)[template.depth]
        # qpos/qvel components that get reset noise: root joints and the cube always; hinges if they exist
        self._noise_q_fixed = np.zeros(nq, bool)
        self._noise_q_fixed[self.pm.root_qpos] = True
        self._noise_q_fixed[self.pm.cube_qpos] = True
        self._noise_v_fixed = np.zeros(nv, bool)
        self._noise_v_fixed[self.pm.root_dof] = True
        self._noise_v_fixed[self.pm.cube_dof] = True
        self._has_terrain = template.world in worlds.TERRAIN_WINDOW
        # MJX box-contact margin workaround (see _boxes): MuJoCo >= 3 pairs take the SUM of both geoms' margins
        # (CPU and MJX alike); the robot's geoms all carry the template's margin, the world's 0 (worlds.py).
        mj = self.pm.mj_model
        robot_margin = float(template.physics.geom_margin)
        box_margin = np.asarray(mj.geom_margin[self.pm.terrain_geoms], np.float64)
        self._terrain_inflate = robot_margin + box_margin  # the pair margin CPU MuJoCo applies
        self._terrain_margin = np.full(box_margin.shape, -robot_margin)  # pair margin 0 in MJX
        cube = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_GEOM, "cube_geom")
        self._cube_geom = np.asarray([cube] if cube >= 0 else [], np.int32)  # the Pusher's cube, a box too
        self._cube_size = (
            np.asarray(mj.geom_size[self._cube_geom], np.float64)
            + (robot_margin + mj.geom_margin[self._cube_geom])[:, None]
        )

    # ------------------------------------------------------------------------------------------ public API

    @property
    def model(self) -> mjx.Model:
        """The padded template as an `mjx.Model`; per-env fields (``State.fields``) replace its body fields."""
        return M.mjx_model(self.template)

    @property
    def num_nodes(self) -> int:
        """N, the template's node count: the leading axis of every per-node array."""
        return self.template.num_nodes

    @property
    def qpos0(self) -> np.ndarray:
        """float64 [nq]: the padded model's reference pose (every joint at 0, the root at the template's pose)."""
        return self._qpos0.copy()

    @functools.cached_property
    def reward_term_names(self) -> tuple:
        """The names of the task's reward terms (`tasks.reward_terms`), whose sum is the reward: the keys of
        ``State.metrics`` that are parts of the reward (e.g. crawler: ``forward``, the velocity part of the paper's
        Equation velocity_reward_3d, and ``ctrl_cost``, its control-cost part)."""
        return tuple(k for k in self._zero_metrics(0.0) if k not in ("x_position",) + self.leader_term_names)

    @functools.cached_property
    def leader_term_names(self) -> tuple:
        """The leader-only terms of ``State.metrics`` (`tasks.leader_term_names`: ``complexity``, ``material``,
        ``torque_violation``, where the task options turn them on): parts of the leader's objective, not of the
        reward (docs/environments.md, leader-objective terms)."""
        return tasks.leader_term_names(self.config)

    def total_mass(self, fields: dict):
        """kg: the robot's mass in a body's model fields (its nodes' bodies; absent ones weigh 0)."""
        return jnp.sum(fields["body_mass"][self.pm.body])

    def design_mass(self, morph: M.Morphology):
        """kg: the total mass of a design (`total_mass` of its model fields, only their masses computed)."""
        return self.total_mass(M.to_model_fields(self.template, morph))

    def joint_gear(self, fields: dict):
        """float [N - 1]: the gear of every non-root node's motor in a body's model fields (0 for absent nodes)."""
        return fields["actuator_gear"][self.pm.actuator[1:], 0]

    def initial_qpos(self) -> np.ndarray:
        """float64 [nq]: `qpos0` with the ant family's root at ``init_height``: the pose at reset, and the
        execution start without its noise."""
        qpos = self._qpos0.copy()
        if self.config.init_height is not None:
            qpos[2] = self.config.init_height
        return qpos

    def zero_action(self) -> Action:
        n = self.num_nodes
        f = self.model.body_mass.dtype
        return Action(
            skeleton=jnp.zeros((n,), jnp.int32), attributes=jnp.zeros((n, M.NUM_ATTRS), f), control=jnp.zeros((n,), f)
        )

    def reset(self, key: jax.Array) -> State:
        """The task's initial body at the first skeleton step (no noise; docs/environments.md, resets)."""
        data = self.design_data(reset=True)
        stage = jnp.asarray(SKELETON, jnp.int32)
        return self._first_state(M.initial_morphology(self.template), self._initial_fields(), data, stage, 0, key)

    def reset_to(self, key: jax.Array, morph: M.Morphology) -> State:
        """The first control state of an episode with the fixed body ``morph``: the design stages skipped, the
        state the attribute step would leave (the body's model fields with this episode's payload and friction,
        the noisy execution start; docs/environments.md, resets). The evolutionary baselines train a given body
        from it (docs/algorithm.md, the evolutionary baselines)."""
        fields = M.to_model_fields(self.template, morph, payload=self.sample_payload(key))
        fields, data = self._execution_start(self._noisy_friction(fields, key), morph, key)
        stage = jnp.asarray(CONTROL, jnp.int32)
        return self._first_state(morph, fields, data, stage, self.config.num_skeleton_steps + 1, key)

    def _first_state(self, morph, fields, data, stage, design_step: int, key) -> State:
        """An episode's first state at ``stage``: its observation, no reward, not done, zero metrics."""
        obs = self.observe(morph, data.qpos, data.qvel, stage)
        zero = jnp.zeros((), data.qpos.dtype)
        return State(
            morph=morph,
            fields=fields,
            data=data,
            stage=stage,
            design_step=jnp.asarray(design_step, jnp.int32),
            control_step=jnp.zeros((), jnp.int32),
            obs=obs,
            final_obs=obs,
            reward=zero,
            done=jnp.zeros((), bool),
            terminated=jnp.zeros((), bool),
            truncated=jnp.zeros((), bool),
            metrics=self._zero_metrics(zero),
            rng=key,
        )

    def step(self, state: State, action: Action) -> State:
        """One env step; the stage decides which part of ``action`` applies (docs/environments.md, episode
        structure)."""
        cfg = self.config
        stage = state.stage
        rng, k_exec, k_reset = jax.random.split(state.rng, 3)
        is_skel, is_attr, is_ctrl = stage == SKELETON, stage == ATTRIBUTE, stage == CONTROL

        # design stages: edit the body (cheap), count the step, move on to the next stage
        skel = M.apply_skeleton(self.template, state.morph, action.skeleton)
        attr = M.apply_attributes(self.template, state.morph, action.attributes)
        morph = _select(is_skel, skel, _select(is_attr, attr, state.morph))
        design_step = state.design_step + (stage != CONTROL).astype(jnp.int32)
        next_stage = jnp.where(
            is_skel, jnp.where(design_step >= cfg.num_skeleton_steps, ATTRIBUTE, SKELETON), CONTROL
        ).astype(jnp.int32)

        # attribute step: the new body's model fields (with this episode's payload and friction, where set) and the
        # noisy execution start (docs/environments.md, resets; payload and disturbances)
        exec_fields = M.to_model_fields(self.template, attr, payload=self.sample_payload(k_exec))
        exec_fields = self._noisy_friction(exec_fields, k_exec)
        exec_fields, exec_data = self._execution_start(exec_fields, attr, k_exec)

        # control step: physics (with this step's disturbance force, where set), reward, termination
        ctrl_fields, ctrl_data, reward, terms, failed = self._control_step(state, action.control, k_exec)

        design_data = self.design_data(reset=False)
        data = _select(is_ctrl, ctrl_data, _select(is_attr, exec_data, design_data))
        fields = _select(is_ctrl, ctrl_fields, _select(is_attr, exec_fields, state.fields))
        control_step = state.control_step + is_ctrl.astype(jnp.int32)
        # A terminating step keeps its reward, as in the reference (reward first, termination check after);
        # only a blown-up simulation (the reference's simulator exception) gives reward 0.
        sim_ok = jnp.all(jnp.isfinite(ctrl_data.qpos)) & jnp.all(jnp.isfinite(ctrl_data.qvel))
        reward = jnp.where(is_ctrl & sim_ok, reward, 0.0)
        terms = jax.tree.map(lambda x: jnp.where(is_ctrl & sim_ok, x, 0.0), terms)
        leader = self._leader_terms(state, action.control, attr, exec_fields, is_attr, is_ctrl & sim_ok)
        terminated = is_ctrl & failed
        truncated = is_ctrl & ~terminated & (control_step >= cfg.max_control_steps)
        done = terminated | truncated

        # the observation after this step; a blown-up state is zeroed (never leaks NaN; no bootstrap)
        finite = jnp.all(jnp.isfinite(data.qpos)) & jnp.all(jnp.isfinite(data.qvel))
        qpos = jnp.where(finite, data.qpos, 0.0)
        qvel = jnp.where(finite, data.qvel, 0.0)
        obs = self.observe(morph, qpos, qvel, next_stage)
        metrics = {**terms, **leader, "x_position": tasks.root_position(jnp, cfg, qpos)[0]}

        new = State(
            morph=morph,
            fields=fields,
            data=data,
            stage=next_stage,
            design_step=design_step,
            control_step=control_step,
            obs=obs,
            final_obs=obs,
            reward=reward,
            done=done,
            terminated=terminated,
            truncated=truncated,
            metrics=metrics,
            rng=rng,
        )
        # auto-reset: the next episode's first state; keep this step's reward/flags and its final obs
        fresh = self.reset(k_reset)
        fresh = fresh.replace(
            final_obs=obs,
            reward=reward,
            done=done,
            terminated=terminated,
            truncated=truncated,
            metrics=metrics,
            rng=rng,
        )
        return _select(done, fresh, new)

    def design_data(self, reset: bool) -> mjx.Data:
        """Data shown during design stages: the freshly loaded model (`qpos0`, zero velocity); at reset
        `initial_qpos` (docs/environments.md, observations of the design stages)."""
        qpos = self.initial_qpos() if reset else self._qpos0
        return mjx.make_data(self.model).replace(qpos=jnp.asarray(qpos, self.model.body_mass.dtype))

    def observe(self, morph: M.Morphology, qpos, qvel, stage) -> Observation:
        """The observation of a state: per-node rows (`node_features`), node mask, body index and stage."""
        rows = self.node_features(jnp, morph, qpos, qvel)
        return Observation(
            nodes=rows, node_mask=morph.exists, body_index=M.body_index(self.template, morph), stage=stage
        )

    def node_features(self, xp, morph: M.Morphology, qpos, qvel):
        """[N, D] rows [depth one-hot | sim | design theta] in ``qpos``'s dtype, absent rows 0, with numpy or
        jax.numpy ``xp`` (docs/environments.md, observations)."""
        dtype = qpos.dtype
        sim = tasks.sim_features(xp, self.config, self.template, self.pm, qpos, qvel)
        rows = xp.concatenate(
            [xp.asarray(self._depth_onehot, dtype), sim.astype(dtype), xp.asarray(morph.theta).astype(dtype)], axis=1
        )
        return xp.where(xp.asarray(morph.exists)[:, None], rows, 0.0)

    def noise_masks(self, morph: M.Morphology):
        """(bool [nq], bool [nv]): the qpos / qvel entries that get the execution start's reset noise: the root's
        and the Pusher cube's joints, and the hinges of the body's existing nodes."""
        n = self.num_nodes
        nq, nv = self._noise_q_fixed.shape[0], self._noise_v_fixed.shape[0]
        hinge = np.arange(n) > 0  # the root's entries map to index 0 with False: harmless under the OR
        q = self._noise_q_fixed | jnp.zeros(nq, bool).at[np.maximum(self.pm.qpos, 0)].set(morph.exists & hinge)
        v = self._noise_v_fixed | jnp.zeros(nv, bool).at[np.maximum(self.pm.dof, 0)].set(morph.exists & hinge)
        assert q.shape == (nq,) and v.shape == (nv,)
        return q, v

    # -------------------------------------------------------------------------- payload and disturbances
    # docs/environments.md, payload and disturbances. Each draws from its own fold of the step's execution key
    # (`step`), which the execution start uses unfolded; off (the task's defaults), none of them traces anything.

    def sample_payload(self, key):
        """This episode's payload mass (kg) on the root, uniform in ``payload_mass`` = (lo, hi); None without."""
        if self.config.payload_mass is None:
            return None
        lo, hi = self.config.payload_mass
        return jax.random.uniform(jax.random.fold_in(key, 1), (), self.model.body_mass.dtype, lo, hi)

    def friction_factor(self, key):
        """This episode's friction factor, uniform in [1 - X, 1 + X] for ``friction_noise`` X."""
        x = self.config.friction_noise
        return jax.random.uniform(jax.random.fold_in(key, 2), (), self.model.body_mass.dtype, 1.0 - x, 1.0 + x)

    def disturbance_force(self, key):
        """float [3]: this control step's force on the root, ``disturb_force`` newtons in a uniformly random
        horizontal direction: in the x-y plane for the 3-D bodies and the swimmer, +-x for the bodies that move in
        the x-z plane (their one horizontal direction)."""
        f = self.config.disturb_force
        dtype = self.model.body_mass.dtype
        k = jax.random.fold_in(key, 3)
        if self.config.body in ("hopper", "walker", "gap"):
            sign = jnp.where(jax.random.bernoulli(k), 1.0, -1.0)
            return jnp.asarray([f, 0.0, 0.0], dtype) * sign
        angle = jax.random.uniform(k, (), dtype, 0.0, 2.0 * np.pi)
        return f * jnp.stack([jnp.cos(angle), jnp.sin(angle), jnp.zeros_like(angle)])

    def _noisy_friction(self, fields: dict, key) -> dict:
        """``fields`` with every geom's friction (sliding, torsional, rolling) times this episode's factor: a
        contact's friction is the larger of its two geoms' (MuJoCo and MJX), so each contact's friction -- the
        ground's under the robot -- is scaled by exactly the factor (scaling the floor alone would change nothing
        where the robot's geoms are as rough, as on the ant family)."""
        if not self.config.friction_noise:
            return fields
        return {**fields, "geom_friction": self.model.geom_friction * self.friction_factor(key)}

    # ------------------------------------------------------------------------------------------- internals

    def _initial_fields(self) -> dict:
        fields = jax.tree.map(jnp.asarray, _initial_fields_host(self.template, bool(jax.config.jax_enable_x64)))
        if self.config.friction_noise:  # a per-env field from the first step on: the state keeps one structure
            fields["geom_friction"] = jnp.asarray(self.model.geom_friction)
        return fields

    def _zero_metrics(self, zero) -> dict:
        terms = tasks.reward_terms(
            np, self.config, self.pm, self.dt, self._qpos0, self._qpos0, np.zeros(1), np.zeros(1, bool)
        )[1]
        return {**{k: zero for k in (*terms, *self.leader_term_names)}, "x_position": zero}

    def _execution_start(self, fields: dict, morph: M.Morphology, key):
        """Switch to execution: qpos0 + U(-c, c) and U(-c, c) velocities on the body's dofs (docs/environments.md,
        resets)."""
        cfg = self.config
        dtype = self.model.body_mass.dtype
        qmask, vmask = self.noise_masks(morph)
        kq, kv = jax.random.split(key)
        c = cfg.reset_noise
        qpos = jnp.asarray(self._qpos0, dtype) + qmask * jax.random.uniform(kq, qmask.shape, dtype, -c, c)
        qvel = vmask * jax.random.uniform(kv, vmask.shape, dtype, -c, c)
        if cfg.init_height is not None:
            qpos = qpos.at[2].set(cfg.init_height)
        if self._has_terrain:
            fields = self._place_terrain(fields, qpos)
        if self._cube_geom.size:
            margin = jnp.full(self._cube_geom.shape, -float(self.template.physics.geom_margin))
            fields = self._boxes(fields, self._cube_geom, worlds.box_fields(jnp, jnp.asarray(self._cube_size)), margin)
        data = mjx.make_data(self.model).replace(qpos=qpos, qvel=qvel)
        if cfg.lift_until_free:
            m = self.model.replace(**fields)

            def touching(q):  # any robot geom within contact margin of the ground
                d = mjx.collision(m, mjx.kinematics(m, data.replace(qpos=q)))
                return jnp.any(d._impl.contact.dist < d._impl.contact.includemargin)

            data = data.replace(qpos=tasks.lift_until_free(jnp, qpos, touching))
        return fields, data

    def _place_terrain(self, fields: dict, qpos) -> dict:
        """Move the window of terrain boxes under the robot (`morphologies.worlds.terrain_fields`), as MJX boxes
        (``_boxes``)."""
        boxes = worlds.terrain_fields(jnp, self.template.world, qpos[0], self._terrain_inflate)
        return self._boxes(fields, self.pm.terrain_geoms, boxes, jnp.asarray(self._terrain_margin))

    def _boxes(self, fields: dict, g, boxes: dict, margin) -> dict:
        """Box geoms ``g`` with the fields ``boxes`` (`morphologies.worlds.box_fields` of half-sizes inflated by the
        pair margin) and margin ``margin``.

        MJX's box collisions (capsule/sphere vs box) ignore the contact margin: they report a contact only once
        the geoms overlap, and then with ``dist - includemargin`` as if already ``includemargin`` deep, where
        CPU MuJoCo (the reference path) makes contact at ``dist < margin`` smoothly. So in MJX each box is
        inflated by the pair margin and the box's own margin cancels the robot's (pair margin 0): a face contact
        then starts, and pushes, exactly as CPU MuJoCo's on the uninflated box (edges and corners differ within
        the margin, 1-2 mm / 1-2 cm). Measured on TerrainCrosser: the first box contact differed by ~5e-2 in
        reward without this (MJX missed a contact at dist 1e-4 < margin 2e-3).
        """
        out = dict(fields)
        for name, value in {**boxes, "geom_margin": margin}.items():
            out[name] = fields[name].at[g].set(jnp.asarray(value, fields[name].dtype))
        return out

    def _leader_terms(self, state: State, control, morph: M.Morphology, fields: dict, at_attr, at_ctrl) -> dict:
        """The leader-only terms of this step (`tasks.leader_term_names`): the manufacturability cost of the
        design ``morph`` (model fields ``fields``) at the attribute step, the torque violation of ``control`` at a
        control step; 0 elsewhere."""
        cfg, out = self.config, {}
        f = state.reward.dtype
        if cfg.manufacturing_weight:
            cost = tasks.manufacturing_terms(cfg, jnp.sum(morph.exists).astype(f), self.total_mass(fields))
            out.update({k: jnp.where(at_attr, v, 0.0).astype(f) for k, v in cost.items()})
        if cfg.torque_penalty_weight:
            v = tasks.torque_violation(jnp, cfg, control[1:], self.joint_gear(state.fields))
            out[tasks.TORQUE_TERM] = jnp.where(at_ctrl, v, 0.0).astype(f)
        return out

    def _control_step(self, state: State, control, key):
        cfg = self.config
        fields = state.fields
        if self._has_terrain:
            fields = self._place_terrain(fields, state.data.qpos)
        m = self.model.replace(**fields)
        act = self.pm.actuator[1:]
        applied = control[1:]
        if np.isfinite(cfg.torque_limit):  # the torque cap, in the physics (docs/environments.md)
            applied = tasks.capped_control(jnp, cfg, applied, self.joint_gear(fields))
        ctrl = jnp.zeros((m.nu,), control.dtype).at[act].set(applied)
        d0 = state.data.replace(ctrl=ctrl)
        if cfg.disturb_force:  # held for the step's frame_skip physics steps, at the root's centre of mass
            xfrc = jnp.zeros_like(d0.xfrc_applied).at[self.pm.body[0], :3].set(self.disturbance_force(key))
            d0 = d0.replace(xfrc_applied=xfrc)
        d1 = jax.lax.fori_loop(0, self.frame_skip, lambda _, d: mjx.step(m, d), d0)
        mask = state.morph.exists[1:]
        theta = state.morph.theta
        k = state.control_step + 1
        reward, terms = tasks.reward_terms(jnp, cfg, self.pm, self.dt, d0.qpos, d1.qpos, control[1:], mask, theta, k)
        failed = tasks.is_terminated(jnp, cfg, d1.qpos, d1.qvel, theta, k)
        return fields, d1, reward, terms, failed


@functools.lru_cache(maxsize=None)
def _initial_fields_host(template: M.Template, x64: bool) -> dict:
    """The initial body's model fields as host constants, per template and dtype mode (float32 / float64).

    Computed by one ahead-of-time compiled call, which runs concretely even while a caller is being traced.
    (Evaluating ``to_model_fields`` op by op under ``ensure_compile_time_eval`` compiled ~700 tiny XLA programs,
    ~40 s on a 2-core CPU, at the first trace of every env.)"""
    assert bool(jax.config.jax_enable_x64) == x64
    with jax.ensure_compile_time_eval():  # concrete leaves even while a caller is being traced
        morph = jax.tree.map(np.asarray, M.initial_morphology(template))
    fn = jax.jit(functools.partial(M.to_model_fields, template)).lower(morph).compile()
    return jax.tree.map(np.asarray, fn(morph))
