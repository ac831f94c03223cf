"""envs_mjx.render: frames from padded qpos with both backends, PNG / MP4 output, the auto fallback.

Trajectories are made on the host with plain MuJoCo (the concrete body, ``mj_step``), mapped to the padded
layout with ``PaddedMap``: no MJX compile. Small images, few frames.
"""

import functools

import imageio.v2 as iio
import jax
import mujoco
import numpy as np
import pytest

import envs_mjx
import morphologies as M
from envs_mjx import render as R
from envs_mjx.cpu import PaddedMap

W, H = 160, 120


@functools.lru_cache(maxsize=None)
def _env(task):
    return envs_mjx.make(task)


@functools.lru_cache(maxsize=None)
def _case(name):
    """(env, morph, padded qpos [T, nq]): the body driven by a sine control for a few steps from its start."""
    task, random = {
        "crawler": ("crawler", False),
        "cheetah": ("cheetah", False),
        "random-crawler": ("crawler", True),
        "terraincrosser": ("terraincrosser", False),
    }[name]
    env = _env(task)
    if random:
        # jitted at -O0: eager edits would compile op by op (slow on a small shared CPU)
        fn = jax.jit(
            lambda k: M.random_morphology(env.template, k), compiler_options={"xla_backend_optimization_level": 0}
        )
        morph = jax.tree.map(np.asarray, fn(jax.random.PRNGKey(3)))
    else:
        morph = M.initial_morphology(env.template)
    body = M.ConcreteBody(env.template, morph)
    pmap = PaddedMap(env, body)
    m, d = body.model, mujoco.MjData(body.model)
    nv = env.pm.mj_model.nv
    d.qpos[:], d.qvel[:] = pmap.to_concrete(R.execution_start_qpos(env, morph), np.zeros(nv), d.qpos, d.qvel)
    traj = [pmap.to_padded(d.qpos, d.qvel)[0]]
    for t in range(8):
        d.ctrl[:] = np.sin(0.8 * t + np.arange(m.nu))
        for _ in range(env.frame_skip):
            mujoco.mj_step(m, d)
        traj.append(pmap.to_padded(d.qpos, d.qvel)[0])
    return env, morph, np.asarray(traj)


def _robot_pixels(frame):
    """Share of pixels in the robot's tan colour (r > g > b); floor, sky and terrain are blue-grey."""
    f = frame.astype(int)
    r, g, b = f[..., 0], f[..., 1], f[..., 2]
    return float(np.mean((r - b > 40) & (r > 80) & (r >= g)))


def _backend(name):
    if name == "mujoco" and not R.mujoco_available():
        pytest.skip(f"no OpenGL context for mujoco.Renderer: {R.mujoco_unavailable_reason()}")
    return name


@pytest.mark.parametrize("backend", ["matplotlib", "mujoco"])
@pytest.mark.parametrize("case", ["crawler", "cheetah", "random-crawler"])
def test_frames(case, backend):
    backend = _backend(backend)
    env, morph, traj = _case(case)
    pick = traj[[0, len(traj) // 2, -1]]
    frames = R.render_frames(env, morph, pick, width=W, height=H, backend=backend)
    assert frames.shape == (3, H, W, 3) and frames.dtype == np.uint8
    for f in frames:
        assert f.reshape(-1, 3).std(axis=0).mean() > 8.0  # not blank
        assert _robot_pixels(f) > 0.005  # the body is in view
    # different poses give different pictures; the same pose the same picture
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 0.5
    again = R.render_frame(env, morph, pick[0], width=W, height=H, backend=backend)
    np.testing.assert_array_equal(again, frames[0])


def test_backends_agree_on_framing():
    backend = _backend("mujoco")
    env, morph, traj = _case("crawler")
    a = R.render_frame(env, morph, traj[0], width=W, height=H, backend=backend)
    b = R.render_frame(env, morph, traj[0], width=W, height=H, backend="matplotlib")
    # the same camera: the robot covers roughly the same part of the image
    ma, mb = (np.argwhere(_mask(x)).mean(0) for x in (a, b))
    assert np.abs(ma - mb).max() < 0.15 * H


def _mask(frame):
    f = frame.astype(int)
    return (f[..., 0] - f[..., 2] > 40) & (f[..., 0] > 80)


def test_terrain_window_follows_robot():
    env, morph, traj = _case("terraincrosser")
    q = np.stack([traj[0], traj[0]])
    q[1, 0] += 7.0  # further along the gap course: other pits under the robot
    frames = R.render_frames(env, morph, q, width=W, height=H, backend="matplotlib")
    assert np.abs(frames[0].astype(int) - frames[1].astype(int)).mean() > 1.0
    assert all(_robot_pixels(f) > 0.005 for f in frames)


# imageio-ffmpeg runs ffmpeg in a subprocess (fork + exec): harmless, but JAX warns about any fork
@pytest.mark.filterwarnings("ignore:os.fork:RuntimeWarning")
def test_png_mp4_roundtrip(tmp_path):
    env, morph, traj = _case("cheetah")
    frames = R.render_frames(env, morph, traj[:5], width=W + 1, height=H + 1, backend="matplotlib")  # odd size
    R.save_png(frames[0], tmp_path / "f.png")
    np.testing.assert_array_equal(iio.imread(tmp_path / "f.png")[..., :3], frames[0])
    assert R.save_mp4(frames, tmp_path / "sub" / "v.mp4", fps=10) == 5
    reader = iio.get_reader(tmp_path / "sub" / "v.mp4")
    try:
        assert reader.count_frames() == 5
        first = reader.get_data(0)
    finally:
        reader.close()
    assert first.shape[:2] == (H + 2, W + 2)  # padded to even for yuv420p
    assert np.abs(first[: H + 1, : W + 1].astype(int) - frames[0].astype(int)).mean() < 12  # lossy, but close
    out = R.render_design_png(env, morph, tmp_path / "design.png", width=W, height=H, backend="matplotlib")
    assert iio.imread(tmp_path / "design.png").shape[:2] == (H, W) and _robot_pixels(out) > 0.005
    assert R.render_rollout(env, morph, traj[:3], tmp_path / "r.mp4", width=W, height=H, backend="matplotlib") == 3
    reader = iio.get_reader(tmp_path / "r.mp4")
    try:
        assert reader.count_frames() == 3
    finally:
        reader.close()


def test_auto_falls_back_with_one_notice(monkeypatch, capsys):
    env, morph, traj = _case("crawler")
    monkeypatch.setattr(R, "_MUJOCO_STATUS", None)
    monkeypatch.setattr(R, "_NOTICE_SHOWN", False)

    def broken(*args, **kwargs):
        raise RuntimeError("no OpenGL here")

    monkeypatch.setattr(R.mujoco, "Renderer", broken)
    a = R.render_frame(env, morph, traj[0], width=W, height=H, backend="auto")
    b = R.render_frame(env, morph, traj[0], width=W, height=H, backend="auto")
    err = capsys.readouterr().err
    assert err.count("using the matplotlib renderer") == 1 and "no OpenGL here" in err
    np.testing.assert_array_equal(a, R.render_frame(env, morph, traj[0], width=W, height=H, backend="matplotlib"))
    np.testing.assert_array_equal(a, b)
    with pytest.raises(RuntimeError, match="MuJoCo rendering unavailable"):
        R.render_frame(env, morph, traj[0], width=W, height=H, backend="mujoco")


def test_bad_inputs():
    env, morph, traj = _case("crawler")
    with pytest.raises(ValueError, match="padded-layout qpos"):
        R.render_frames(env, morph, traj[:, :5], width=W, height=H, backend="matplotlib")
    with pytest.raises(ValueError, match="backend"):
        R.render_frames(env, morph, traj, backend="vulkan")
    batched = jax.tree.map(lambda x: np.stack([x, x]), morph)
    with pytest.raises(ValueError, match="one env's morphology"):
        R.render_frames(env, batched, traj)
