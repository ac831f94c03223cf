"""Test configuration of the tools' tests: the tools folder and the repository root are importable (the tools are
scripts, not an installed package), and the runtime is configured before jax is imported, as in tests/."""

import os
import sys

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for path in (TOOLS, os.path.dirname(TOOLS)):
    if path not in sys.path:
        sys.path.insert(0, path)

import sppo_jax  # noqa: E402

sppo_jax.configure()
