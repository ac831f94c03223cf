"""Padded body templates, the morphology pytree, design edits, MJCF export and morphology -> MJX fields.

Importing changes no process state; on CPU call ``sppo_jax.configure()`` before jax starts (docs/physics.md).
"""

from morphologies.fields import FIELDS, apply_fields, mjx_model, padded_model, to_model_fields
from morphologies.mjcf import ConcreteBody, to_mjcf
from morphologies.morphology import (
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
from morphologies.template import ATTR_NAMES, NUM_ATTRS, TASKS, Template, get_template

__all__ = [
    "ADD",
    "ATTR_NAMES",
    "ConcreteBody",
    "FIELDS",
    "Morphology",
    "NOOP",
    "NUM_ATTRS",
    "REMOVE",
    "TASKS",
    "Template",
    "apply_attributes",
    "apply_fields",
    "apply_skeleton",
    "body_index",
    "body_list",
    "body_names",
    "get_template",
    "initial_morphology",
    "mjx_model",
    "num_children",
    "padded_model",
    "physical_params",
    "random_morphology",
    "to_mjcf",
    "to_model_fields",
]
