"""ROS parameters <-> config dataclasses.

Each component has one config dataclass (the source of truth: names, defaults,
validation).  :func:`declare_config` declares one ROS parameter per field, with
a description and a range from a :class:`ParamSpec` table, lets
``--ros-args --params-file config/<node>.yaml`` (or ``parameter_overrides``)
fill them, and builds the dataclass from the values.  An out-of-range value is
refused by rclpy at declaration; a value the dataclass rejects raises
:class:`ConfigError` with the dataclass's own message.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Optional

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.parameter import Parameter


class ConfigError(ValueError):
    """Parameters that do not make a valid config."""


@dataclass(frozen=True)
class ParamSpec:
    description: str
    min: Optional[float] = None
    max: Optional[float] = None
    choices: tuple = ()
    read_only: bool = False
    none_as: Any = None  # ROS has no None: a field defaulting to None is declared with this value


def _field_default(f: dataclasses.Field, base: Any) -> Any:
    if base is not None:
        return getattr(base, f.name)
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    raise ConfigError(f"field {f.name} has no default")


def _descriptor(name: str, value: Any, spec: ParamSpec) -> ParameterDescriptor:
    extra = f"one of: {', '.join(map(str, spec.choices))}" if spec.choices else ""
    d = ParameterDescriptor(name=name, description=spec.description, additional_constraints=extra,
                            read_only=spec.read_only, dynamic_typing=False)
    lo, hi = spec.min, spec.max
    if isinstance(value, bool) or (lo is None and hi is None):
        return d
    if isinstance(value, int):
        d.integer_range = [IntegerRange(from_value=int(lo if lo is not None else -2**31),
                                        to_value=int(hi if hi is not None else 2**31 - 1), step=0)]
    elif isinstance(value, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(lo if lo is not None else -1e300),
                                                     to_value=float(hi if hi is not None else 1e300),
                                                     step=0.0)]
    return d


def declare_config(node, cls: type, specs: Mapping[str, ParamSpec], base: Any = None) -> Any:
    """Declare a parameter per field of dataclass ``cls`` and return ``cls(**values)``.

    ``base`` (an instance) gives the defaults instead of the class's.  Fields
    missing from ``specs`` are declared too, described as "(see <cls> docs)".
    """
    values = {}
    for f in dataclasses.fields(cls):
        default = _field_default(f, base)
        spec = specs.get(f.name, ParamSpec(f"{cls.__name__}.{f.name}"))
        if default is None:
            if spec.none_as is None:
                raise ConfigError(f"{cls.__name__}.{f.name} defaults to None; its ParamSpec needs none_as")
            default = spec.none_as
        default = getattr(default, "value", default)  # str enums
        desc = _descriptor(f.name, default, spec)
        if isinstance(default, (list, tuple)):
            default = [float(v) for v in default]
            p = node.declare_parameter(f.name, default if default else Parameter.Type.DOUBLE_ARRAY, desc)
        else:
            p = node.declare_parameter(f.name, default, desc)
        v = p.value
        if isinstance(default, list) and v is None:
            v = []
        if isinstance(v, (list, tuple)) or type(v).__name__ == "array":
            v = [float(x) for x in v]
        if spec.choices and v not in spec.choices:
            raise ConfigError(f"parameter {f.name}={v!r} must be one of {', '.join(map(str, spec.choices))}")
        values[f.name] = None if (spec.none_as is not None and v == spec.none_as) else v
    try:
        cfg = cls(**values)
        if hasattr(cfg, "validate"):  # TranslatorConfig validates on request, PlannerConfig on creation
            cfg.validate()
        return cfg
    except (TypeError, ValueError) as e:
        raise ConfigError(str(e)) from e


def watch_config(node, cls: type, specs: Mapping[str, ParamSpec], get: Callable[[], Any],
                 apply: Callable[[Any], None]) -> None:
    """Accept run-time ``set_parameters`` for ``cls`` fields when the new config is valid."""
    names = {f.name for f in dataclasses.fields(cls)}

    def on_set(params) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in names}
        if not changes:
            return SetParametersResult(successful=True)
        for k, v in changes.items():
            choices = specs.get(k, ParamSpec("")).choices
            if choices and v not in choices:
                return SetParametersResult(successful=False, reason=f"{k} must be one of {choices}")
            if isinstance(v, (list, tuple)) or type(v).__name__ == "array":
                changes[k] = [float(x) for x in v]
        try:
            new = dataclasses.replace(get(), **changes)
            if hasattr(new, "validate"):
                new.validate()
        except (TypeError, ValueError) as e:
            return SetParametersResult(successful=False, reason=str(e))
        apply(new)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
