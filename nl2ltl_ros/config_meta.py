"""Per-field metadata of the config dataclasses: the one place a setting is described.

Each field of a config dataclass carries its help text, range and choices in
``dataclasses.field(metadata=meta(...))`` (as Hugging Face's argument
dataclasses do).  Everything else is generated from it: the ROS parameter
descriptors (``ros/params.py``), the range checks of YAML files, CLI flags and
run-time ``set_parameters`` (:func:`problems`), and argparse flags
(:func:`add_arguments`).  No ROS, torch or casadi here.

Params files: :func:`params_section` reads both ROS forms, ``node_name:`` and
``/**:`` (and namespaced ``/robot1/planner_node:``), or a flat mapping.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Sequence, Union


@dataclass(frozen=True)
class FieldMeta:
    help: str = ""
    min: Optional[float] = None  # inclusive
    max: Optional[float] = None  # inclusive
    choices: tuple = ()
    read_only: bool = False  # ROS: fixed once the node runs
    none_as: Any = None  # ROS has no None: a field defaulting to None is declared with this value


def meta(help: str, min: Optional[float] = None, max: Optional[float] = None, *,  # noqa: A002
         choices: Iterable = (), read_only: bool = False, none_as: Any = None) -> dict:
    """``field(default=40, metadata=meta("Steps of the plan", 1, 400))``."""
    return {"nl2ltl": FieldMeta(help, min, max, tuple(choices), read_only, none_as)}


def field_meta(f: dataclasses.Field) -> FieldMeta:
    return f.metadata.get("nl2ltl") or FieldMeta(f"{f.name} (undocumented)")


def fields_meta(cls: type) -> dict[str, FieldMeta]:
    return {f.name: field_meta(f) for f in dataclasses.fields(cls)}


def documented(cls: type) -> tuple[str, ...]:
    """The names of ``cls``'s fields declared with :func:`meta` (help, range, choices)."""
    return tuple(f.name for f in dataclasses.fields(cls) if "nl2ltl" in f.metadata)


def range_text(m: FieldMeta) -> str:
    if m.choices:
        return "one of " + ", ".join(map(str, m.choices))
    lo = "-inf" if m.min is None else f"{m.min:g}"
    hi = "inf" if m.max is None else f"{m.max:g}"
    return f"[{lo}, {hi}]"


def _numbers(value: Any) -> list:
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return []
    if isinstance(value, (int, float)):
        return [value]
    try:
        return [v for v in value if isinstance(v, (int, float)) and not isinstance(v, bool)]
    except TypeError:
        return []


def value_problem(name: str, value: Any, m: FieldMeta) -> Optional[str]:
    """One line naming the parameter and its range when ``value`` breaks ``m``; None when fine."""
    if value is None:
        return None
    v = getattr(value, "value", value)  # str enums
    if m.choices:
        return None if v in m.choices else f"{name}={v!r} must be {range_text(m)}"
    for x in _numbers(v):
        if not math.isfinite(x):
            return f"{name}={_show(v)} must be finite" + (f", in {range_text(m)}" if m.min is not None
                                                          or m.max is not None else "")
        if (m.min is not None and x < m.min) or (m.max is not None and x > m.max):
            return f"{name}={_show(v)} is out of range {range_text(m)}"
    return None


def _show(v: Any) -> str:
    return repr(list(v)) if isinstance(v, tuple) else repr(v)


def problems(cfg: Any, names: Optional[Iterable[str]] = None) -> list[str]:
    """Range, choice and finiteness problems of a config instance (all fields, or ``names``)."""
    out = []
    wanted = None if names is None else set(names)
    for f in dataclasses.fields(cfg):
        if wanted is None or f.name in wanted:
            p = value_problem(f.name, getattr(cfg, f.name), field_meta(f))
            if p:
                out.append(p)
    return out


def check(cfg: Any) -> Any:
    """``cfg``, or ValueError with the first problem (one line)."""
    found = problems(cfg)
    if found:
        raise ValueError(found[0])
    return cfg


# --- params files -------------------------------------------------------------------------------

def _matches(key: str, node_names: Sequence[str]) -> int:
    """0: not for these nodes; 1: a wildcard (``/**``); 2: names one of them (any namespace)."""
    k = str(key).strip()
    if k in ("/**", "**"):
        return 1
    last = k.rstrip("/").rsplit("/", 1)[-1]
    if last in node_names and (k == last or k.startswith("/")):
        return 2
    return 0


def params_section(data: Any, node_names: Union[str, Sequence[str]], source: str = "params file") -> dict:
    """The ``ros__parameters`` for ``node_names`` in a parsed params file, or the flat mapping.

    ``/**`` sections apply first, then the node's own (``planner_node`` or
    ``/ns/planner_node``), as rcl merges them.
    """
    names = (node_names,) if isinstance(node_names, str) else tuple(node_names)
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ValueError(f"{source} must hold a mapping, not a {type(data).__name__}")
    ros_form = any(isinstance(v, Mapping) and "ros__parameters" in v for v in data.values())
    if not ros_form:
        return dict(data)
    out: dict = {}
    for rank in (1, 2):
        for key, section in data.items():
            if _matches(key, names) != rank:
                continue
            params = section.get("ros__parameters") if isinstance(section, Mapping) else None
            if not isinstance(params, Mapping):
                raise ValueError(f"{source}: {key}: ros__parameters must be a mapping")
            out.update(params)
    return out


def load_params_file(path: Union[str, Path], node_names: Union[str, Sequence[str]]) -> dict:
    """Read a YAML params file (either ROS form, or flat) for ``node_names``."""
    import yaml

    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8-sig"))
    except yaml.YAMLError as e:
        raise ValueError(f"{p}: not valid YAML: {str(e).splitlines()[0]}") from None
    return params_section(data, node_names, str(p))


# --- argparse -----------------------------------------------------------------------------------

def _sample(f: dataclasses.Field, m: FieldMeta) -> Any:
    """A value of the field's type: its default, else its ``none_as``, else its factory's value."""
    if f.default is not dataclasses.MISSING and f.default is not None:
        return f.default
    if m.none_as is not None:
        return m.none_as
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    return ""


def _number_list(text: str) -> list:
    """``6,4,1`` (or ``[6, 4, 1]``) -> ``[6.0, 4.0, 1.0]``; empty -> ``[]``."""
    import argparse

    body = text.strip().strip("[]").strip()
    try:
        return [float(v) for v in body.split(",")] if body else []
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def add_arguments(parser, cls: type, names: Optional[Iterable[str]] = None, *,
                  aliases: Optional[Mapping[str, Sequence[str]]] = None,
                  notes: Optional[Mapping[str, str]] = None) -> None:
    """``--field-name`` flags for ``cls``'s fields (default None: "keep the config's value").

    Help, range and choices come from the field's metadata; ``aliases`` adds
    other flag names for a field (``{"num_threads": ["--threads"]}``) and
    ``notes`` a sentence to its help.  Bools get ``--x/--no-x``, lists a
    comma-separated value (``--start 6,4,1``).  Ranges are checked where the
    config is built (:func:`problems`), so a bad value gets the same one-line
    error from a flag, a YAML file or a ROS parameter.
    """
    import argparse

    wanted = None if names is None else list(names)
    aliases = aliases or {}
    notes = notes or {}
    for f in dataclasses.fields(cls):
        if wanted is not None and f.name not in wanted:
            continue
        m = field_meta(f)
        flags = ["--" + f.name.replace("_", "-"), *aliases.get(f.name, ())]
        sample = _sample(f, m)
        default = f.default if f.default is not dataclasses.MISSING else None
        extra = f" ({range_text(m)})" if (m.choices or m.min is not None or m.max is not None) else ""
        helptext = m.help + extra
        if f.name in notes:
            helptext += "; " + notes[f.name]
        if default is not None:
            helptext += f"; default {default!r}"
        helptext = helptext.replace("%", "%%")
        if isinstance(sample, bool):
            parser.add_argument(*flags, dest=f.name, default=None, action=argparse.BooleanOptionalAction,
                                help=helptext)
            continue
        if isinstance(sample, (list, tuple)):
            parser.add_argument(*flags, dest=f.name, type=_number_list, default=None, metavar="X,Y,...",
                                help=helptext)
            continue
        kind = type(sample) if isinstance(sample, (int, float, str)) else str
        parser.add_argument(*flags, dest=f.name, type=kind, default=None,
                            choices=list(m.choices) or None, help=helptext)


def args_changes(args: Any, cls: type) -> dict:
    """The fields of ``cls`` given on the command line (see :func:`add_arguments`).

    A field whose ROS form stands ``none_as`` for None (``num_threads`` 0:
    torch's default) gets None back for that value.  A value out of its range
    raises ValueError with one line naming the flag's field and the range, before
    any of the config's own checks can word it differently.
    """
    out = {}
    for f in dataclasses.fields(cls):
        v = getattr(args, f.name, None)
        if v is None:
            continue
        m = field_meta(f)
        problem = value_problem(f.name, v, m)
        if problem:
            raise ValueError(problem)
        out[f.name] = None if (m.none_as is not None and v == m.none_as) else v
    return out
