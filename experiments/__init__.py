"""The ``sppo`` experiment launcher: CLI, presets for the paper's experiments, benchmarks and reports."""

from morphologies._runtime import configure_xla as _configure_xla

_configure_xla()
