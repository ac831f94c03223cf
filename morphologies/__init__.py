"""Padded body templates, the morphology pytree, design edits, MJCF export and morphology -> MJX fields."""

from morphologies._runtime import configure as _configure_runtime

_configure_runtime()

from morphologies.fields import FIELDS, apply_fields, mjx_model, padded_model, to_model_fields  # noqa: E402
from morphologies.mjcf import ConcreteBody, to_mjcf  # noqa: E402
from morphologies.morphology import (  # noqa: E402
    ADD,
    NOOP,
    REMOVE,
    Morphology,
    apply_attributes,
    apply_skeleton,
    body_index,
    body_list,
    body_names,
    initial_morphology,
    num_children,
    physical_params,
    random_morphology,
)
from morphologies.template import ATTR_NAMES, NUM_ATTRS, TASKS, Template, get_template  # noqa: E402

__all__ = [
    "ADD", "ATTR_NAMES", "ConcreteBody", "FIELDS", "Morphology", "NOOP", "NUM_ATTRS", "REMOVE", "TASKS",
    "Template", "apply_attributes", "apply_fields", "apply_skeleton", "body_index", "body_list", "body_names",
    "get_template", "initial_morphology", "mjx_model", "num_children", "padded_model", "physical_params",
    "random_morphology", "to_mjcf", "to_model_fields",
]
