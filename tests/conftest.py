"""Test configuration: the XLA CPU flag is set before jax is imported by any test module."""

from morphologies._runtime import configure

configure()
