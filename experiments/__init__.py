"""The ``sppo`` experiment launcher: CLI, presets for the paper's experiments, benchmarks and reports."""

from morphologies._runtime import configure as _configure_runtime

_configure_runtime()
