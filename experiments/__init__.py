"""The ``sppo`` experiment launcher: CLI, presets for the paper's experiments, benchmarks and reports.

Importing changes no process state: ``experiments.cli.main`` calls ``sppo_jax.configure()`` first.
"""
