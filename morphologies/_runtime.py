"""Process-wide runtime settings that must be in place before jax starts (spec/mjx.md §0)."""

import os
import sys

# Batched MJX on a small CPU can deadlock: two LAPACK Cholesky custom calls wait on one exhausted
# intra-op thread pool. Turning off the concurrency-optimised scheduler avoids it (spec/mjx.md §0).
CPU_DEADLOCK_FLAG = "--xla_cpu_enable_concurrency_optimized_scheduler=false"


def configure_xla(environ=os.environ) -> bool:
    """Add the CPU deadlock workaround to ``XLA_FLAGS`` without touching flags the user set.

    Returns True when the flag is (now) part of ``XLA_FLAGS``. If jax was imported before this ran,
    XLA may already be initialised; then a warning is printed and the caller should set the flag in
    the environment before starting Python.
    """
    flags = environ.get("XLA_FLAGS", "")
    if "xla_cpu_enable_concurrency_optimized_scheduler" not in flags:
        if _jax_backend_started():
            print(
                "sppo-jax: warning: jax started before XLA_FLAGS could be set; batched MJX on CPU may "
                f"deadlock. Set XLA_FLAGS={CPU_DEADLOCK_FLAG} before starting Python.",
                file=sys.stderr,
            )
            return False
        environ["XLA_FLAGS"] = (flags + " " + CPU_DEADLOCK_FLAG).strip()
    return True


def _jax_backend_started() -> bool:
    """True when a jax backend has already been created (then XLA_FLAGS is no longer read)."""
    if "jax" not in sys.modules:
        return False
    try:
        from jax._src import xla_bridge

        return bool(getattr(xla_bridge, "_backends", {}))
    except Exception:  # pragma: no cover - private API moved
        return True


def configure_mujoco_gl(environ=os.environ) -> str | None:
    """Pick a headless OpenGL backend for ``mujoco.Renderer`` unless the user chose one (``MUJOCO_GL``).

    MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, so this must run before that. Linux
    only (macOS / Windows: MuJoCo's defaults). An NVIDIA driver and libEGL -> ``egl``; else a desktop session
    (``DISPLAY`` / ``WAYLAND_DISPLAY``) -> unset (MuJoCo's GLFW default uses the desktop's GL); else libOSMesa
    -> ``osmesa``; else unset (``envs_mjx.render`` then falls back to matplotlib). A ``PYOPENGL_PLATFORM`` of
    egl/osmesa set by the user wins (MuJoCo refuses a mismatch). Returns the value in effect (None: default).
    """
    if "MUJOCO_GL" in environ or "mujoco" in sys.modules or not sys.platform.startswith("linux"):
        return environ.get("MUJOCO_GL")
    import ctypes.util

    pyopengl = environ.get("PYOPENGL_PLATFORM", "").lower()
    nvidia = any(os.path.exists(p) for p in ("/proc/driver/nvidia/version", "/dev/nvidiactl", "/dev/nvidia0"))
    if pyopengl in ("egl", "osmesa"):
        gl = pyopengl
    elif nvidia and ctypes.util.find_library("EGL"):
        gl = "egl"
    elif environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return None
    elif ctypes.util.find_library("OSMesa"):
        gl = "osmesa"
    else:
        return None
    environ["MUJOCO_GL"] = gl
    return gl


def configure() -> None:
    """Everything a process of this project sets before jax / mujoco start."""
    configure_xla()
    configure_mujoco_gl()
