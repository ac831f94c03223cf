"""Headless rendering of a morphology at a state, or of a recorded rollout, to frames / PNG / MP4.

The input is what the MJX env holds: a ``CoDesignEnv`` (or a task name), one env's ``Morphology`` and padded-layout
qpos (``state.data.qpos``, one row or a ``[T, nq]`` trajectory). The body is compiled on its own with ``to_mjcf``
(``morphologies.ConcreteBody``), each qpos row is mapped into it with ``envs_mjx.cpu.PaddedMap``, and on terrain
tasks the window of terrain boxes is placed at the frame's root x, exactly as the env does.

Two backends draw the same tracking camera (a free camera looking at the robot, distance scaled to its size):

* ``"mujoco"``: ``mujoco.Renderer`` (OpenGL). Headless needs ``MUJOCO_GL=egl`` (NVIDIA GPU) or ``osmesa``
  (CPU) set before ``mujoco`` is first imported.
* ``"matplotlib"``: a pure-software fallback (Agg, no OpenGL): capsules, spheres and boxes from
  ``mujoco.mj_kinematics`` in a perspective view, painter-sorted, with a checker floor, terrain and shadows.

``backend="auto"`` (the default, or ``$SPPO_RENDER_BACKEND``) tries MuJoCo once per process and falls back to
matplotlib with a one-line notice when no OpenGL context can be made.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import warnings

import mujoco
import numpy as np

import morphologies as M
from envs_mjx import tasks
from envs_mjx.cpu import PaddedMap, in_contact
from envs_mjx.env import CoDesignEnv
from morphologies import worlds

__all__ = [
    "BACKENDS",
    "Camera",
    "default_camera",
    "execution_start_qpos",
    "mujoco_available",
    "mujoco_unavailable_reason",
    "render_design_png",
    "render_frame",
    "render_frames",
    "render_rollout",
    "save_mp4",
    "save_png",
]

BACKENDS = ("auto", "mujoco", "matplotlib")

# None: not tried yet; True: works; str: why it does not (auto mode then uses matplotlib)
_MUJOCO_STATUS: bool | str | None = None
_GL_RENDERER = ""  # GL_RENDERER of the probed context (e.g. "llvmpipe ..." for Mesa's software rasteriser)
_NOTICE_SHOWN = False


@dataclasses.dataclass(frozen=True)
class Camera:
    """A free camera. ``None`` fields take the task's defaults (see ``default_camera``).

    azimuth / elevation in degrees as MuJoCo's free camera (azimuth 90 looks along +y, so the x-z plane is
    seen with +x to the right; negative elevation looks down). ``distance`` None: scaled to the body's size.
    ``lookat`` None: track the robot root (plus the offset from the root to the body's centre at the first
    frame); a 3-vector: a fixed point. ``fovy``: vertical field of view in degrees.
    """

    azimuth: float | None = None
    elevation: float | None = None
    distance: float | None = None
    lookat: tuple | None = None
    fovy: float = 45.0


def default_camera(template: M.Template) -> Camera:
    """Side view for the planar x-z bodies, near top-down for the swimmer (x-y plane), oblique for 3-D."""
    kind = template.body.kind
    if kind == "hopper":
        return Camera(azimuth=90.0, elevation=-10.0)
    if kind == "swimmer":
        return Camera(azimuth=90.0, elevation=-75.0)
    return Camera(azimuth=60.0, elevation=-25.0)  # from behind-left, looking along the direction of travel


# ---------------------------------------------------------------------------------------------- scene


_VISUAL_XML = (
    "  <visual>\n"
    '    <global offwidth="1920" offheight="1080"/>\n'
    '    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>\n'
    "  </visual>"
)
_SKYBOX_XML = (
    '    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.74 0.86" rgb2="0.95 0.97 1" '
    'width="32" height="512"/>'
)


class _Scene:
    """A morphology compiled for rendering, with its padded -> concrete qpos map and the camera track."""

    def __init__(self, env: CoDesignEnv, morph: M.Morphology):
        self.env = env
        self.template = env.template
        self.body = M.ConcreteBody(env.template, morph)
        # the same model plus a skybox and offscreen/visual settings: assets and <visual> add no bodies,
        # joints or geoms, so every id of ConcreteBody (and PaddedMap's addresses) stays valid
        xml = self.body.xml.replace("<asset>", "<asset>\n" + _SKYBOX_XML, 1)
        head, sep, tail = xml.partition(">\n")  # after the <mujoco model=...> line
        xml = head + sep + _VISUAL_XML + "\n" + tail
        self.model = mujoco.MjModel.from_xml_string(xml)
        b = self.body.model
        assert (self.model.nq, self.model.nbody, self.model.ngeom) == (b.nq, b.nbody, b.ngeom)
        # the clip planes scale with the model extent, which parked terrain boxes (worlds.FAR) blow up
        self.model.stat.extent = float(np.clip(self.model.stat.extent, 5.0, 40.0))
        self.data = mujoco.MjData(self.model)
        self.map = PaddedMap(env, self.body)
        self.robot_geoms = self.body.geom[self.body.geom >= 0]
        self.root = int(self.body.body[0])
        self.terrain = worlds.terrain_geom_ids(self.model, self.template.world)
        self._zero_qvel = np.zeros(env.pm.mj_model.nv)

    def set_qpos(self, qpos_padded) -> None:
        """Pose the concrete body at a padded-layout qpos (terrain window at its root x) and run kinematics."""
        qpos_padded = np.asarray(qpos_padded, np.float64)
        self.data.qpos[:], _ = self.map.to_concrete(qpos_padded, self._zero_qvel, self.data.qpos, self.data.qvel)
        if len(self.terrain):
            worlds.place_terrain(self.model, self.terrain, self.template.world, qpos_padded[0])
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)

    def body_extent(self):
        """(centre, radius) of a sphere around the robot's geoms at the current pose."""
        d, m = self.data, self.model
        g = self.robot_geoms
        pts = d.geom_xpos[g]
        lo = (pts - m.geom_rbound[g][:, None]).min(0)
        hi = (pts + m.geom_rbound[g][:, None]).max(0)
        centre = (lo + hi) / 2
        radius = float(np.max(np.linalg.norm(pts - centre, axis=1) + m.geom_rbound[g]))
        return centre, max(radius, 0.1)

    def cameras(self, qpos_traj, camera: Camera | None):
        """Per-frame (lookat [3], distance, azimuth, elevation, fovy) of the tracking camera."""
        base = default_camera(self.template)
        cam = camera or Camera()
        az = base.azimuth if cam.azimuth is None else cam.azimuth
        el = base.elevation if cam.elevation is None else cam.elevation
        self.set_qpos(qpos_traj[0])
        centre, radius = self.body_extent()
        dist = float(cam.distance) if cam.distance is not None else max(1.5, 4.0 * radius)
        if cam.lookat is not None:
            fixed = np.asarray(cam.lookat, np.float64)
            return [(fixed, dist, az, el, cam.fovy)] * len(qpos_traj), radius
        offset = centre - self.data.xpos[self.root]
        kind = self.template.body.kind
        out = []
        for q in qpos_traj:
            self.set_qpos(q)
            look = self.data.xpos[self.root] + offset
            if kind == "hopper":  # planar x-z: the body never leaves y = 0
                look = np.array([look[0], 0.0, look[2]])
            elif kind == "swimmer":  # planar x-y: keep the height fixed
                look = np.array([look[0], look[1], centre[2]])
            out.append((look, dist, az, el, cam.fovy))
        return out, radius


def _as_env(env) -> CoDesignEnv:
    if isinstance(env, CoDesignEnv):
        return env
    if isinstance(env, str):
        import envs_mjx

        return envs_mjx.make(env)
    raise TypeError(
        f"env must be a CoDesignEnv or a task name, got {type(env).__name__}; "
        "from a template and task config use CoDesignEnv(config, template)"
    )


def _as_traj(env: CoDesignEnv, qpos_traj) -> np.ndarray:
    q = np.asarray(qpos_traj, np.float64)
    if q.ndim == 1:
        q = q[None]
    nq = env.pm.mj_model.nq
    if q.ndim != 2 or q.shape[1] != nq or q.shape[0] == 0:
        raise ValueError(
            f"qpos_traj must be padded-layout qpos of shape [T, {nq}] (state.data.qpos of one env "
            f"over time) or [{nq}], got {q.shape}"
        )
    q = q.copy()
    last = env.qpos0
    for t in range(len(q)):  # a blown-up state shows the last finite pose
        if np.isfinite(q[t]).all():
            last = q[t]
        else:
            q[t] = last
    return q


def _as_morph(env: CoDesignEnv, morph):
    if morph is None:
        return M.initial_morphology(env.template)
    if np.ndim(morph.exists) != 1:
        raise ValueError(
            "morph must be one env's morphology (exists of shape [N]); for a batched state use "
            "jax.tree.map(lambda x: x[i], state.morph)"
        )
    return morph


# ------------------------------------------------------------------------------------------- public API


def render_frames(
    env,
    morph: M.Morphology | None,
    qpos_traj,
    width: int = 640,
    height: int = 480,
    camera: Camera | None = None,
    backend: str | None = None,
) -> np.ndarray:
    """Render padded-layout qpos (``[T, nq]`` or ``[nq]``) of ``morph`` in ``env``'s task: uint8 ``[T, H, W, 3]``.

    ``env``: a ``CoDesignEnv`` or a task name. ``morph`` None: the task's initial body. ``backend``: "auto"
    (default; ``$SPPO_RENDER_BACKEND`` overrides), "mujoco" (OpenGL; raises if unavailable) or "matplotlib".
    """
    env, morph, traj, width, height, backend = _check_args(env, morph, qpos_traj, width, height, backend)
    out = np.empty((len(traj), height, width, 3), np.uint8)
    for t, frame in enumerate(_frames(env, morph, traj, width, height, camera, backend)):
        out[t] = frame
    return out


def _check_args(env, morph, qpos_traj, width, height, backend):
    backend = backend or os.environ.get("SPPO_RENDER_BACKEND", "auto")
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    width, height = int(width), int(height)
    if width < 8 or height < 8:
        raise ValueError(f"image size {width}x{height} too small")
    env = _as_env(env)
    return env, _as_morph(env, morph), _as_traj(env, qpos_traj), width, height, backend


def _frames(env, morph, traj, width, height, camera, backend):
    """Frame by frame (uint8 [H, W, 3]) with the chosen backend; "auto" falls back if MuJoCo's first frame fails."""
    global _MUJOCO_STATUS
    scene = _Scene(env, morph)
    cams, radius = scene.cameras(traj, camera)
    if backend == "mujoco" and not mujoco_available():
        raise RuntimeError(
            f"MuJoCo rendering unavailable ({_MUJOCO_STATUS}); set MUJOCO_GL=egl (NVIDIA GPU) or "
            "osmesa before mujoco is first imported, or use backend='matplotlib'"
        )
    if backend in ("mujoco", "auto") and mujoco_available():
        frames = _render_mujoco(scene, traj, cams, width, height)
        try:
            first = next(frames)
        except Exception as e:  # a context that probes fine but cannot render: use the software renderer
            if backend == "mujoco":
                raise
            _MUJOCO_STATUS = _reason(e)
        else:
            yield first
            yield from frames
            return
    if backend == "auto":
        _notice()
    yield from _render_matplotlib(scene, traj, cams, radius, width, height)


def render_frame(env, morph: M.Morphology | None, qpos, **kwargs) -> np.ndarray:
    """One padded-layout qpos ``[nq]`` -> uint8 ``[H, W, 3]`` (see ``render_frames``)."""
    return render_frames(env, morph, np.asarray(qpos)[None], **kwargs)[0]


def execution_start_qpos(env, morph: M.Morphology | None = None) -> np.ndarray:
    """The padded qpos the control stage starts from, without the reset noise: qpos0, the ant family's
    ``init_height``, and TerrainCrosser's lift until no geom touches the ground (as ``CPUEnv``)."""
    env = _as_env(env)
    morph = _as_morph(env, morph)
    qp = env.initial_qpos()
    if env.config.lift_until_free:
        scene = _Scene(env, morph)

        def touching(q):
            scene.set_qpos(q)
            mujoco.mj_forward(scene.model, scene.data)
            return in_contact(scene.data)

        qp = tasks.lift_until_free(np, qp, touching)
    return qp


def render_design_png(
    env,
    morph: M.Morphology | None,
    path,
    width: int = 640,
    height: int = 480,
    camera: Camera | None = None,
    backend: str | None = None,
) -> np.ndarray:
    """A picture of the design: the body at its (noise-free) execution-start pose, written to ``path``."""
    env = _as_env(env)
    morph = _as_morph(env, morph)
    frame = render_frame(
        env, morph, execution_start_qpos(env, morph), width=width, height=height, camera=camera, backend=backend
    )
    save_png(frame, path)
    return frame


def render_rollout(
    env,
    morph: M.Morphology | None,
    qpos_traj,
    path,
    fps: float | None = None,
    width: int = 640,
    height: int = 480,
    camera: Camera | None = None,
    backend: str | None = None,
) -> int:
    """Render a recorded trajectory straight into an MP4 (frames are streamed, not held in memory).

    Default fps: real time, 1 / env.dt (subsample with ``qpos_traj[::k]`` and ``fps / k``). Returns the frame count.
    """
    env, morph, traj, width, height, backend = _check_args(env, morph, qpos_traj, width, height, backend)
    return save_mp4(
        _frames(env, morph, traj, width, height, camera, backend), path, fps=fps if fps is not None else 1.0 / env.dt
    )


def save_png(frame, path) -> None:
    """Write one uint8 ``[H, W, 3]`` frame as PNG."""
    import imageio.v2 as iio

    frame = np.asarray(frame)
    if frame.ndim != 3 or frame.shape[2] not in (3, 4):
        raise ValueError(f"frame must be [H, W, 3], got {frame.shape}")
    _mkdir(path)
    iio.imwrite(os.fspath(path), frame.astype(np.uint8))


def save_mp4(frames, path, fps: float = 30.0) -> int:
    """Write uint8 frames (``[T, H, W, 3]`` or any iterable of ``[H, W, 3]``) as H.264 MP4 (yuv420p; odd sizes
    are padded to even). Returns the number of frames written."""
    import imageio.v2 as iio

    _mkdir(path)
    count = 0
    with iio.get_writer(
        os.fspath(path), fps=float(fps), codec="libx264", macro_block_size=2, quality=7, ffmpeg_log_level="error"
    ) as writer:
        for f in frames:
            f = np.asarray(f)
            if f.ndim != 3 or f.shape[2] != 3:
                raise ValueError(f"frames must be [H, W, 3] each, got {f.shape}")
            h, w = f.shape[:2]
            writer.append_data(np.pad(f, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge").astype(np.uint8))
            count += 1
    if count == 0:
        raise ValueError("no frames to write")
    return count


def mujoco_available() -> bool:
    """Whether ``mujoco.Renderer`` can make an OpenGL context in this process (probed once, cached)."""
    global _MUJOCO_STATUS, _GL_RENDERER
    if _MUJOCO_STATUS is None:
        try:
            with warnings.catch_warnings():  # glfw warns (no DISPLAY) before it fails
                warnings.simplefilter("ignore")
                m = mujoco.MjModel.from_xml_string(
                    '<mujoco><worldbody><geom type="sphere" size="1"/></worldbody></mujoco>'
                )
                r = mujoco.Renderer(m, 16, 16)
                try:
                    d = mujoco.MjData(m)
                    mujoco.mj_forward(m, d)
                    r.update_scene(d)
                    r.render()
                    _GL_RENDERER = _gl_renderer_name()
                finally:
                    r.close()
            _MUJOCO_STATUS = True
        except Exception as e:
            _MUJOCO_STATUS = _reason(e)
    return _MUJOCO_STATUS is True


def _gl_renderer_name() -> str:
    try:
        from OpenGL import GL

        name = GL.glGetString(GL.GL_RENDERER)
        return name.decode() if isinstance(name, bytes) else str(name or "")
    except Exception:
        return ""


def _software_gl() -> bool:
    """OSMesa or a software rasteriser behind EGL (Mesa llvmpipe): shadows and multisampling cost a lot."""
    name = _GL_RENDERER.lower()
    return os.environ.get("MUJOCO_GL", "").lower() == "osmesa" or any(
        s in name for s in ("llvmpipe", "softpipe", "swrast", "software")
    )


def _reason(e: Exception) -> str:
    msg = str(e).strip().splitlines()
    return f"{type(e).__name__}: {msg[0]}" if msg else type(e).__name__


def _notice() -> None:
    global _NOTICE_SHOWN
    if not _NOTICE_SHOWN:
        _NOTICE_SHOWN = True
        print(
            f"sppo-jax: MuJoCo rendering unavailable (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r}; "
            f"{_MUJOCO_STATUS}); using the matplotlib renderer",
            file=sys.stderr,
        )


def mujoco_unavailable_reason() -> str | None:
    """Why the MuJoCo backend cannot be used (None when it can)."""
    return None if mujoco_available() else str(_MUJOCO_STATUS)


def _mkdir(path) -> None:
    d = os.path.dirname(os.fspath(path))
    if d:
        os.makedirs(d, exist_ok=True)


# ------------------------------------------------------------------------------------------ MuJoCo backend


def _render_mujoco(scene: _Scene, traj, cams, width, height):
    m = scene.model
    m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), width)
    m.vis.global_.offheight = max(int(m.vis.global_.offheight), height)
    # shadows only around the camera's lookat: sharp without a huge shadow map; software GL (OSMesa, llvmpipe)
    # gets a small map and no multisampling (together 4x faster there)
    m.vis.map.shadowclip = 2.5 * max(c[1] for c in cams) / m.stat.extent
    software = _software_gl()
    m.vis.quality.shadowsize = 1024 if software else 4096
    m.vis.quality.offsamples = 0 if software else 4
    renderer = mujoco.Renderer(m, height, width)
    try:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        for q, (look, dist, az, el, fovy) in zip(traj, cams):
            m.vis.global_.fovy = fovy
            scene.set_qpos(q)
            cam.lookat[:] = look
            cam.distance, cam.azimuth, cam.elevation = dist, az, el
            renderer.update_scene(scene.data, cam)
            yield renderer.render()
    finally:
        renderer.close()


# -------------------------------------------------------------------------------------- matplotlib backend

_SKY_TOP, _SKY_BOTTOM = np.array([0.62, 0.74, 0.86]), np.array([0.95, 0.97, 1.0])
_FLOOR_A, _FLOOR_B = np.array([0.50, 0.57, 0.65]), np.array([0.40, 0.46, 0.54])
_HAZE = np.array([0.88, 0.91, 0.95])
_NEAR = 0.05


class _View:
    """Perspective projection of a MuJoCo-style free camera (same lookat / distance / azimuth / elevation)."""

    def __init__(self, look, dist, az, el, fovy, aspect):
        a, e = np.radians(az), np.radians(el)
        self.f = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        self.r = np.array([np.sin(a), -np.cos(a), 0.0])
        self.u = np.cross(self.r, self.f)
        self.eye = np.asarray(look) - dist * self.f
        self.focal = 1.0 / np.tan(np.radians(fovy) / 2)
        self.dist = dist
        self.aspect = aspect
        # light: from above, a little from the camera's left and front
        light = np.array([0.0, 0.0, 1.0]) - 0.35 * self.f - 0.3 * self.r
        self.light = light / np.linalg.norm(light)

    def cam(self, p):
        """World points [..., 3] -> camera coordinates [..., 3] (right, up, depth)."""
        q = np.asarray(p) - self.eye
        return np.stack([q @ self.r, q @ self.u, q @ self.f], axis=-1)

    def screen(self, c):
        """Camera coordinates [..., 3] (depth > 0) -> screen [..., 2] in [-aspect, aspect] x [-1, 1]."""
        return self.focal * c[..., :2] / c[..., 2:3]

    def polygon(self, pts):
        """A world polygon [K, 3] -> screen polygon (clipped at the near plane) or None."""
        c = self.cam(pts)
        if (c[:, 2] > _NEAR).all():
            return self.screen(c)
        c = _clip_near(c)
        return None if c is None else self.screen(c)


def _clip_plane(poly, normal, offset):
    """Sutherland-Hodgman clip of a polygon [K, 3] to the half-space normal . p >= offset (None if empty)."""
    s = poly @ normal - offset
    out = []
    n = len(poly)
    for i in range(n):
        j = (i + 1) % n
        if s[i] >= 0:
            out.append(poly[i])
        if (s[i] >= 0) != (s[j] >= 0):
            out.append(poly[i] + s[i] / (s[i] - s[j]) * (poly[j] - poly[i]))
    return np.asarray(out) if len(out) >= 3 else None


def _clip_near(c):
    """Clip a camera-space polygon against depth >= _NEAR."""
    return _clip_plane(c, np.array([0.0, 0.0, 1.0]), _NEAR)


def _stadium(ca, ra, cb, rb, n=12):
    """Outline of the convex hull of two screen circles (a perspective capsule): [2n, 2]."""
    d = cb - ca
    length = float(np.hypot(d[0], d[1]))
    if length <= abs(ra - rb) + 1e-12:  # one circle inside the other
        c, r = (ca, ra) if ra >= rb else (cb, rb)
        return c + r * _CIRCLE
    th = np.arctan2(d[1], d[0])
    ph = np.arcsin((ra - rb) / length)
    back = np.linspace(th + np.pi / 2 + ph, th + 3 * np.pi / 2 - ph, n)
    front = np.linspace(th - np.pi / 2 - ph, th + np.pi / 2 + ph, n)
    return np.concatenate(
        [ca + ra * np.stack([np.cos(back), np.sin(back)], 1), cb + rb * np.stack([np.cos(front), np.sin(front)], 1)]
    )


_CIRCLE = np.stack(
    [np.cos(np.linspace(0, 2 * np.pi, 24, endpoint=False)), np.sin(np.linspace(0, 2 * np.pi, 24, endpoint=False))],
    axis=1,
)


def _blend(c, target, t):
    return np.clip(np.asarray(c) * (1 - t) + np.asarray(target) * t, 0.0, 1.0)


class _Painter:
    """Collects screen polygons in painter order; ``draw`` adds them to the axes as one collection."""

    def __init__(self):
        self.polys, self.faces, self.edges, self.widths = [], [], [], []

    def add(self, poly, face, edge=None, width=0.0, alpha=1.0):
        if poly is None or len(poly) < 3:
            return
        face = np.clip(face, 0, 1)
        edge = face if edge is None else np.clip(edge, 0, 1)
        self.polys.append(poly)
        self.faces.append(np.array([[face[0], face[1], face[2], alpha]]))
        self.edges.append(np.array([[edge[0], edge[1], edge[2], alpha]]))
        self.widths.append(np.array([width]))

    def extend(self, polys, faces):
        """Many polygons at once, without edges: polys [K, V, 2], faces [K, 3]."""
        if len(polys) == 0:
            return
        rgba = np.concatenate([np.clip(faces, 0, 1), np.ones((len(faces), 1))], axis=1)
        self.polys.extend(list(polys))
        self.faces.append(rgba)
        self.edges.append(rgba)
        self.widths.append(np.zeros(len(faces)))

    def draw(self, ax, zorder):
        from matplotlib.collections import PolyCollection

        if not self.polys:
            return None
        coll = PolyCollection(
            self.polys,
            facecolors=np.concatenate(self.faces),
            edgecolors=np.concatenate(self.edges),
            linewidths=np.concatenate(self.widths),
            antialiaseds=True,
            zorder=zorder,
        )
        ax.add_collection(coll)
        return coll


def _render_matplotlib(scene: _Scene, traj, cams, radius, width, height):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    dpi = 100
    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()
    aspect = width / height
    sky = np.linspace(0, 1, 64)[:, None, None] * (_SKY_BOTTOM - _SKY_TOP) + _SKY_TOP
    ax.imshow(sky, extent=(-aspect, aspect, -1, 1), aspect="auto", interpolation="bilinear", zorder=0)
    ax.set_xlim(-aspect, aspect)
    ax.set_ylim(-1, 1)
    drawn = []
    for q, (look, dist, az, el, fovy) in zip(traj, cams):
        for coll in drawn:
            coll.remove()
        scene.set_qpos(q)
        drawn = _draw_world(ax, scene, _View(look, dist, az, el, fovy, aspect), radius)
        canvas.draw()
        img = np.asarray(canvas.buffer_rgba())[..., :3]
        out = np.full((height, width, 3), 255, np.uint8)  # Agg may round the canvas size by a pixel
        h, w = min(img.shape[0], height), min(img.shape[1], width)
        out[:h, :w] = img[:h, :w]
        yield out


def _draw_world(ax, scene: _Scene, view: _View, radius: float) -> list:
    """Add this frame's artists to the axes; returns them (removed before the next frame)."""
    m, d = scene.model, scene.data
    G = mujoco.mjtGeom
    static, dynamic = _Painter(), _Painter()
    # floor planes
    planes = np.flatnonzero(m.geom_type == int(G.mjGEOM_PLANE))
    for g in planes:
        _floor(static, view, float(d.geom_xpos[g, 2]))
    floor_z = max((float(d.geom_xpos[g, 2]) for g in planes), default=None)
    # static boxes (terrain), far to near
    boxes = [
        g
        for g in np.flatnonzero((m.geom_bodyid == 0) & (m.geom_type == int(G.mjGEOM_BOX)))
        if np.abs(d.geom_xpos[g]).max() < 0.5 * worlds.FAR
    ]
    boxes.sort(key=lambda g: -view.cam(d.geom_xpos[g])[2])
    for g in boxes:
        _box(
            static,
            view,
            d.geom_xpos[g],
            d.geom_xmat[g].reshape(3, 3),
            m.geom_size[g],
            m.geom_rgba[g, :3],
            above=floor_z,
        )
    drawn = [static.draw(ax, 1)]
    # blob shadows of the robot on the ground below it
    shadow = _Painter()
    for g in scene.robot_geoms:
        _shadow(shadow, view, scene, g)
    if shadow.polys:
        from matplotlib.collections import PolyCollection

        drawn.append(PolyCollection(shadow.polys, facecolors=(0, 0, 0, 0.22), edgecolors="none", zorder=2))
        ax.add_collection(drawn[-1])
    # the robot (and the pusher cube), far to near; far-side parts a little darker
    dyn = [g for g in range(m.ngeom) if m.geom_bodyid[g] != 0]
    depth = {g: view.cam(d.geom_xpos[g])[2] for g in dyn}
    sph = int(mujoco.mjtGeom.mjGEOM_SPHERE)
    # a sphere sorts by its front surface: limbs starting at its centre show only outside its disc
    key = {g: depth[g] - (0.7 * m.geom_size[g, 0] if m.geom_type[g] == sph else 0.0) for g in dyn}
    dyn.sort(key=lambda g: -key[g])
    rob = set(scene.robot_geoms.tolist())
    rd = np.array([depth[g] for g in dyn if g in rob]) if rob else np.zeros(1)
    lo, span = rd.min(), max(rd.max() - rd.min(), 2.0 * radius)
    for g in dyn:
        rgba = m.geom_rgba[g, :3]
        if g in rob:
            rgba = rgba * (1.0 - 0.3 * (depth[g] - lo) / span)
        _geom(dynamic, view, m, d, g, rgba)
    drawn.append(dynamic.draw(ax, 3))
    return [c for c in drawn if c is not None]


def _floor(p: _Painter, view: _View, z: float) -> None:
    """A checker floor around the camera's lookat, hazing out with distance; a far plane to the horizon."""
    look = view.eye + view.dist * view.f
    far = 500.0 * view.dist
    big = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) * far + look[:2]
    p.add(view.polygon(np.column_stack([big, np.full(4, z)])), _blend((_FLOOR_A + _FLOOR_B) / 2, _HAZE, 0.6))
    tile = float(min((s for s in (0.25, 0.5, 1.0, 2.0, 5.0, 10.0) if s >= view.dist / 5), default=10.0))
    n = int(np.ceil(3.5 * view.dist / tile))
    i0, j0 = np.floor(look[0] / tile), np.floor(look[1] / tile)
    ii, jj = np.meshgrid(np.arange(-n, n + 1) + i0, np.arange(-n, n + 1) + j0, indexing="ij")
    ii, jj = ii.ravel(), jj.ravel()
    corners = np.stack([np.stack([ii + a, jj + b], -1) for a, b in ((0, 0), (1, 0), (1, 1), (0, 1))], 1) * tile
    pts = np.concatenate([corners, np.full(corners.shape[:2] + (1,), z)], -1)  # [K, 4, 3]
    c = view.cam(pts)
    dist = np.linalg.norm(pts.mean(1) - view.eye, axis=1)
    haze = np.clip((dist - view.dist) / (3.5 * view.dist), 0.0, 1.0)[:, None] * 0.6
    even = ((ii + jj) % 2 == 0)[:, None]
    faces = np.where(even, _FLOOR_A, _FLOOR_B) * (1 - haze) + _HAZE * haze
    front = (c[..., 2] > _NEAR).all(1)
    scr = view.screen(c[front])
    a = view.aspect
    on = ~((scr[..., 0] < -a).all(1) | (scr[..., 0] > a).all(1) | (scr[..., 1] < -1).all(1) | (scr[..., 1] > 1).all(1))
    p.extend(scr[on], faces[front][on])
    for k in np.flatnonzero(~front & (c[..., 2] > _NEAR).any(1)):  # tiles through the near plane
        p.add(view.polygon(pts[k]), faces[k])


def _box(p: _Painter, view: _View, pos, mat, size, rgb, edge_dark=0.7, above=None) -> None:
    """The camera-facing faces of a box, Lambert-shaded; ``above``: only the part above that floor height."""
    axes = mat.T * np.asarray(size)[:, None]  # row k: half-extent along the box's k-th axis
    faces = []
    for k in range(3):
        for s in (-1.0, 1.0):
            n = s * mat[:, k]
            fc = pos + s * axes[k]
            if np.dot(n, view.eye - fc) <= 0:
                continue
            a, b = axes[(k + 1) % 3], axes[(k + 2) % 3]
            quad = np.stack([fc - a - b, fc + a - b, fc + a + b, fc - a + b])
            faces.append((view.cam(fc)[2], quad, n))
    for _, quad, n in sorted(faces, key=lambda f: -f[0]):
        if above is not None:
            quad = _clip_plane(quad, np.array([0.0, 0.0, 1.0]), above + 1e-4)
            if quad is None:
                continue
        shade = 0.45 + 0.55 * max(0.0, float(np.dot(n, view.light)))
        col = np.asarray(rgb) * shade
        p.add(view.polygon(quad), col, col * edge_dark, 0.4)


def _disc(view: _View, centre_cam, r):
    """Screen circle of a sphere of radius r at camera-space centre (depth > 0)."""
    c = view.screen(centre_cam)
    rr = view.focal * r / centre_cam[2]
    return c + rr * _CIRCLE, c, rr


def _geom(p: _Painter, view: _View, m, d, g, rgb) -> None:
    G = mujoco.mjtGeom
    typ = int(m.geom_type[g])
    pos, mat, size = d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3), m.geom_size[g]
    hi = _blend(rgb, (1, 1, 1), 0.45)
    edge = np.asarray(rgb) * 0.55
    if typ == int(G.mjGEOM_BOX):
        _box(p, view, pos, mat, size, rgb)
        return
    if typ in (int(G.mjGEOM_SPHERE), int(G.mjGEOM_ELLIPSOID)):
        c = view.cam(pos)
        if c[2] <= _NEAR:
            return
        r = float(size[0] if typ == int(G.mjGEOM_SPHERE) else size.max())
        poly, centre, rr = _disc(view, c, r)
        p.add(poly, rgb, edge, 0.6)
        off = np.array([-0.3, 0.3]) * rr
        p.add(centre + off + 0.35 * rr * _CIRCLE, hi)
        return
    if typ in (int(G.mjGEOM_CAPSULE), int(G.mjGEOM_CYLINDER)):
        r, half = float(size[0]), float(size[1])
        ends = view.cam(np.stack([pos - half * mat[:, 2], pos + half * mat[:, 2]]))
        if (ends[:, 2] <= _NEAR).any():
            return
        (_, ca, ra), (_, cb, rb) = _disc(view, ends[0], r), _disc(view, ends[1], r)
        p.add(_stadium(ca, ra, cb, rb), rgb, edge, 0.6)
        # a highlight band along the upper side of the limb
        ax = cb - ca
        nrm = np.array([-ax[1], ax[0]]) / max(np.linalg.norm(ax), 1e-9)
        if nrm[1] < 0:
            nrm = -nrm
        sa, sb = ca + 0.35 * ra * nrm, cb + 0.35 * rb * nrm
        p.add(_stadium(sa, 0.3 * ra, sb, 0.3 * rb), _blend(hi, rgb, 0.25))


def _shadow(p: _Painter, view: _View, scene: _Scene, g) -> None:
    """A soft blob under a robot geom on the ground (plane or terrain surface) directly below it."""
    m, d = scene.model, scene.data
    pos = d.geom_xpos[g]
    world = scene.template.world
    if world in worlds.TERRAIN_WINDOW:
        z = float(worlds.terrain_height(np, world, pos[0], pos[1]))
        if z < -50:
            return
    else:
        planes = np.flatnonzero(m.geom_type == int(mujoco.mjtGeom.mjGEOM_PLANE))
        if not len(planes):
            return
        z = float(d.geom_xpos[planes[0], 2])
    if pos[2] < z:
        return
    G = mujoco.mjtGeom
    size = m.geom_size[g]
    if m.geom_type[g] in (int(G.mjGEOM_CAPSULE), int(G.mjGEOM_CYLINDER)):
        axis = d.geom_xmat[g].reshape(3, 3)[:, 2] * size[1]
        ends = [pos - axis, pos + axis]
        r = size[0]
    else:
        ends, r = [pos], float(size.max())
    r = r * (1.0 + 0.15 * min(pos[2] - z, 2.0))  # a higher part casts a softer, larger blob
    foot = _stadium(ends[0][:2], r, ends[-1][:2], r, n=8)  # the footprint on the ground, in world x-y
    c = view.cam(np.column_stack([foot, np.full(len(foot), z + 1e-3)]))
    if (c[:, 2] <= _NEAR).any():
        return
    p.add(view.screen(c), (0, 0, 0))
