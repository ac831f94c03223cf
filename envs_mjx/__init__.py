"""The phase-separated co-design environments (skeleton -> attribute -> control) in MuJoCo MJX."""

from morphologies._runtime import configure_xla as _configure_xla

_configure_xla()
