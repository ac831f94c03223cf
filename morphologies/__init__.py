"""Padded body templates, the morphology pytree, design edits, MJCF export and morphology -> MJX fields."""

from morphologies._runtime import configure_xla as _configure_xla

_configure_xla()
