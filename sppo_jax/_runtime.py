"""Process-wide settings that must be in place before jax and mujoco start: one explicit `configure()`.

Importing the packages changes no process state; entry points (the ``sppo`` CLI, the tests, the notebook, the
tools) call `configure()` first, and so should a library user on CPU (docs/physics.md, the CPU deadlock flag).
"""

import os
import sys

# Batched MJX on a small CPU can deadlock: two LAPACK Cholesky custom calls wait on one exhausted
# intra-op thread pool. Turning off the concurrency-optimised scheduler avoids it (docs/physics.md, the CPU
# deadlock flag).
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


def configure_compile_cache(environ=os.environ) -> str | None:
    """Turn on JAX's persistent compilation cache (``~/.cache/sppo-jax/jax``, or ``$XDG_CACHE_HOME``) unless the
    user set ``JAX_COMPILATION_CACHE_DIR`` or ``SPPO_NO_COMPILE_CACHE=1``. The training programs take minutes to
    compile on a small CPU; a second run of the same configuration (a resumed run, ``sppo eval``, the notebook,
    the tests) then loads them in seconds. Returns the cache directory in effect (None: off)."""
    if environ.get("SPPO_NO_COMPILE_CACHE", "") not in ("", "0"):
        return None
    if "JAX_COMPILATION_CACHE_DIR" not in environ:
        base = environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        environ["JAX_COMPILATION_CACHE_DIR"] = os.path.join(base, "sppo-jax", "jax")
    if "jax" in sys.modules:  # jax read its environment already: set the option directly
        import jax

        if not jax.config.jax_compilation_cache_dir:
            jax.config.update("jax_compilation_cache_dir", environ["JAX_COMPILATION_CACHE_DIR"])
    return environ["JAX_COMPILATION_CACHE_DIR"]


def quiet_mjx_import() -> None:
    """Import ``mujoco.mjx`` once with stdout captured: without the optional MuJoCo Warp backend (not used here)
    it prints two "Failed to import warp" lines at import, which would clutter every CLI command."""
    if "mujoco.mjx" in sys.modules:
        return
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        import mujoco.mjx  # noqa: F401
    other = [ln for ln in buf.getvalue().splitlines() if ln and "import warp" not in ln and "mujoco_warp" not in ln]
    if other:
        print("\n".join(other))


def configure() -> None:
    """Everything a process of this project sets before jax / mujoco start: the XLA CPU deadlock flag
    (`configure_xla`), a headless ``MUJOCO_GL`` (`configure_mujoco_gl`) and the persistent compile cache
    (`configure_compile_cache`), each leaving what the user set alone; then ``mujoco.mjx`` is imported quietly.
    Call it first, before anything imports jax or mujoco; it warns if jax's backend has already started."""
    configure_xla()
    configure_mujoco_gl()
    configure_compile_cache()
    quiet_mjx_import()
