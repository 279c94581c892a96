"""ROS parameters <-> config dataclasses, generated from the fields' metadata.

Each component has one config dataclass whose fields carry help, range and
choices (:mod:`nl2ltl_ros.config_meta`).  :func:`declare_config` declares one
ROS parameter per field with a ParameterDescriptor built from that metadata
(description, integer/floating-point range, choices, read-only), lets
``--ros-args --params-file FILE`` (``node_name:`` or ``/**:`` keys) or
``parameter_overrides`` fill them, and builds the dataclass.  Any bad value
raises :class:`ConfigError` with one line naming the parameter and its range
(the nodes exit with code 2).  :func:`watch_config` applies run-time
``set_parameters`` under the same checks and refuses the rest with that line.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Optional

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.parameter import Parameter

from ..config_meta import FieldMeta, field_meta, range_text, value_problem


class ConfigError(ValueError):
    """Parameters that do not make a valid config (one line: the parameter and its range)."""


@dataclass(frozen=True)
class ParamSpec:
    """Explicit descriptor data for a field without metadata (kept for callers that pass tables)."""

    description: str
    min: Optional[float] = None
    max: Optional[float] = None
    choices: tuple = ()
    read_only: bool = False
    none_as: Any = None

    def as_meta(self) -> FieldMeta:
        return FieldMeta(self.description, self.min, self.max, tuple(self.choices), self.read_only, self.none_as)


def _field_default(f: dataclasses.Field, base: Any) -> Any:
    if base is not None:
        return getattr(base, f.name)
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    raise ConfigError(f"field {f.name} has no default")


def descriptor(name: str, value: Any, m: FieldMeta) -> ParameterDescriptor:
    extra = f"one of: {', '.join(map(str, m.choices))}" if m.choices else ""
    d = ParameterDescriptor(name=name, description=m.help, additional_constraints=extra,
                            read_only=m.read_only, dynamic_typing=False)
    lo, hi = m.min, m.max
    if isinstance(value, bool) or (lo is None and hi is None):
        return d
    if isinstance(value, int):
        d.integer_range = [IntegerRange(from_value=int(lo if lo is not None else -2**63),
                                        to_value=int(hi if hi is not None else 2**63 - 1), step=0)]
    elif isinstance(value, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(lo if lo is not None else -1e300),
                                                     to_value=float(hi if hi is not None else 1e300), step=0.0)]
    return d


def _meta_of(f: dataclasses.Field, specs: Optional[Mapping[str, ParamSpec]]) -> FieldMeta:
    if specs and f.name in specs:
        return specs[f.name].as_meta()
    return field_meta(f)


def _plain(v: Any) -> Any:
    if isinstance(v, (list, tuple)) or type(v).__name__ == "array":
        return [float(x) for x in v]
    return v


def _type_name(v: Any) -> str:
    return {bool: "a bool", int: "an integer", float: "a float", str: "a string"}.get(type(v), "a list of floats")


def _override(node, name: str) -> Any:
    """The value a params file or ``-p`` gave ``name`` (rclpy's refusal does not carry it; it
    keeps overrides in a private dict, read defensively)."""
    p = getattr(node, "_parameter_overrides", {}).get(name)
    return None if p is None else p.value


def declare_config(node, cls: type, specs: Optional[Mapping[str, ParamSpec]] = None, base: Any = None) -> Any:
    """Declare a parameter per field of dataclass ``cls`` and return ``cls(**values)``.

    The descriptors come from the fields' metadata (``specs`` may override it per
    field); ``base`` (an instance) gives the defaults instead of the class's.
    """
    values = {}
    for f in dataclasses.fields(cls):
        m = _meta_of(f, specs)
        default = _field_default(f, base)
        if default is None:
            if m.none_as is None:
                raise ConfigError(f"{cls.__name__}.{f.name} defaults to None; its metadata needs none_as")
            default = m.none_as
        default = getattr(default, "value", default)  # str enums
        desc = descriptor(f.name, default, m)
        try:
            if isinstance(default, (list, tuple)):
                default = [float(v) for v in default]
                p = node.declare_parameter(f.name, default if default else Parameter.Type.DOUBLE_ARRAY, desc)
            else:
                p = node.declare_parameter(f.name, default, desc)
        except InvalidParameterValueException:
            given = _override(node, f.name)
            raise ConfigError(value_problem(f.name, _plain(given), m)
                              or f"{f.name}={given!r} is out of range {range_text(m)}") from None
        except InvalidParameterTypeException:
            given = _override(node, f.name)
            raise ConfigError(f"{f.name}={given!r} must be {_type_name(default)} "
                              f"(e.g. {default!r})") from None
        v = p.value
        if isinstance(default, list) and v is None:
            v = []
        v = _plain(v)
        problem = value_problem(f.name, v, m)  # NaN, choices: what rclpy's ranges do not check
        if problem:
            raise ConfigError(problem)
        values[f.name] = None if (m.none_as is not None and v == m.none_as) else v
    try:
        cfg = cls(**values)
        if hasattr(cfg, "validate"):  # TranslatorConfig validates on request, PlannerConfig on creation
            cfg.validate()
        return cfg
    except (TypeError, ValueError) as e:
        raise ConfigError(str(e).splitlines()[0]) from None


def watch_config(node, cls: type, *args, check: Optional[Callable[[Any], str]] = None) -> None:
    """``watch_config(node, cls, [specs,] get, apply)``: accept run-time ``set_parameters``
    for ``cls`` fields when the new config is valid; refuse with the one-line reason.
    ``check(new_config)``: the node's own checks (e.g. the start against its world), a reason or ``""``."""
    specs, (get, apply) = (args[0], args[1:]) if len(args) == 3 else (None, args)
    metas = {f.name: _meta_of(f, specs) for f in dataclasses.fields(cls)}

    def on_set(params) -> SetParametersResult:
        changes = {p.name: _plain(p.value) for p in params if p.name in metas}
        if not changes:
            return SetParametersResult(successful=True)
        for k, v in changes.items():
            m = metas[k]
            if m.none_as is not None and v == m.none_as:
                changes[k] = None
            problem = value_problem(k, v, m)
            if problem:
                return SetParametersResult(successful=False, reason=problem)
        try:
            new = dataclasses.replace(get(), **changes)
            if hasattr(new, "validate"):
                new.validate()
            problem = check(new) if check is not None else ""
        except (TypeError, ValueError) as e:
            return SetParametersResult(successful=False, reason=str(e).splitlines()[0])
        if problem:
            return SetParametersResult(successful=False, reason=problem)
        apply(new)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)

