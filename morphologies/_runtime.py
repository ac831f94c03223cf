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
