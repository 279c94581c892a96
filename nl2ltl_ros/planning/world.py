"""Worlds as data: map bounds, AP regions (H-polytopes), obstacles, a start.

A region is the polytope ``P = {p ∈ R³ | A p ≤ b}`` with ``A (m, 3)``, ``b (m,)``.
Boxes ``{lo ≤ p ≤ hi}`` are the common case (``A = [I; -I]``, ``b = [hi; -lo]``).
World YAML (``config/worlds/<name>.yaml``)::

    name: drone
    bounds: {min: [x, y, z], max: [x, y, z]}      # the trajectory never leaves it
    start: [x, y, z]                               # default start position
    regions:                                       # one per atomic proposition
      blue_room: {box: {min: [...], max: [...]}}
      some_zone: {A: [[1, 0, 0], ...], b: [...]}   # general polytope
    obstacles:                                     # optional, always avoided
      - {name: pillar, box: {min: [...], max: [...]}}
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Optional, Union

import numpy as np

_BOX_A = np.vstack([np.eye(3), -np.eye(3)])

# Regions are closed sets: a point on a face belongs to the region (so a point on a face
# two regions share is in both).  Points this close [m] to a region count as on its face,
# so the solver's round-off (≤ 1e-7 relative) never drops a knot that sits on a face.
BOUNDARY_TOL = 1e-5


@dataclass(frozen=True, eq=False)
class Region:
    """A named H-polytope ``{p | A p ≤ b}``; ``A (m, 3)``, ``b (m,)``."""

    name: str
    A: np.ndarray
    b: np.ndarray
    color: Optional[tuple] = None

    def __post_init__(self) -> None:
        a = np.asarray(self.A, dtype=float).reshape(-1, 3)
        b = np.asarray(self.b, dtype=float).reshape(-1)
        if a.shape[0] != b.shape[0] or a.shape[0] == 0:
            raise ValueError(f"region {self.name}: A has {a.shape[0]} rows, b has {b.shape[0]}")
        object.__setattr__(self, "A", a)
        object.__setattr__(self, "b", b)

    @classmethod
    def from_box(cls, name: str, lo, hi, color=None) -> "Region":
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(hi <= lo):
            raise ValueError(f"region {name}: box needs min < max in 3 coordinates")
        return cls(name, _BOX_A.copy(), np.concatenate([hi, -lo]), color)

    def contains(self, point, tol: float = 0.0) -> np.ndarray:
        """Membership of ``point (3,)`` (→ bool) or of ``points (N, 3)`` (→ ``(N,)``)."""
        p = np.asarray(point, dtype=float)
        inside = np.all(p @ self.A.T <= self.b + tol, axis=-1)
        return bool(inside) if p.ndim == 1 else inside

    @property
    def is_box(self) -> bool:
        """Axis-aligned box, i.e. every face normal is ±e_i."""
        n = np.abs(self.A) / np.linalg.norm(self.A, axis=1, keepdims=True)
        return bool(np.all(np.isclose(n.max(axis=1), 1.0)))

    @property
    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """``(min (3,), max (3,))`` corners: the box itself, or the bounding box of a polytope."""
        if self.is_box:
            lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
            for a, b in zip(self.A, self.b):
                i = int(np.argmax(np.abs(a)))
                if a[i] > 0:
                    hi[i] = min(hi[i], b / a[i])
                else:
                    lo[i] = max(lo[i], b / a[i])
            return lo, hi
        from scipy.optimize import linprog

        lo, hi = np.empty(3), np.empty(3)
        for i in range(3):
            c = np.zeros(3)
            c[i] = 1.0
            bnd = [(None, None)] * 3
            lo[i] = linprog(c, A_ub=self.A, b_ub=self.b, bounds=bnd).fun
            hi[i] = -linprog(-c, A_ub=self.A, b_ub=self.b, bounds=bnd).fun
        return lo, hi

    @property
    def center(self) -> np.ndarray:
        lo, hi = self.box
        return 0.5 * (lo + hi)


@dataclass(frozen=True, eq=False)
class World:
    """Map ``bounds`` (lo (3,), hi (3,)), AP ``regions`` by name, ``obstacles``, ``start`` (3,)."""

    name: str
    lower: np.ndarray
    upper: np.ndarray
    regions: Mapping[str, Region]
    obstacles: tuple = ()
    start: np.ndarray = field(default_factory=lambda: np.zeros(3))
    description: str = ""

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.lower, self.upper

    @property
    def atoms(self) -> tuple[str, ...]:
        return tuple(self.regions)

    def in_bounds(self, point, tol: float = 0.0) -> bool:
        p = np.asarray(point, float)
        return bool(np.all(p >= self.lower - tol) and np.all(p <= self.upper + tol))

    def valuation(self, point, tol: float = BOUNDARY_TOL) -> frozenset:
        """Names of the regions holding ``point (3,)`` (closed polytopes, see ``BOUNDARY_TOL``)."""
        return frozenset(n for n, r in self.regions.items() if r.contains(point, tol))

    def valuations(self, points, tol: float = BOUNDARY_TOL) -> list[frozenset]:
        """AP valuation of every row of ``points (N, 3)``."""
        pts = np.asarray(points, float).reshape(-1, 3)
        member = {n: r.contains(pts, tol) for n, r in self.regions.items()}
        return [frozenset(n for n in self.regions if member[n][i]) for i in range(len(pts))]

    def in_obstacle(self, point, tol: float = 0.0) -> Optional[str]:
        """Name of an obstacle whose interior (shrunk by ``tol``) holds the point, else None."""
        for o in self.obstacles:
            if o.contains(point, -tol):
                return o.name
        return None

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], name: str = "world") -> "World":
        """A world from its YAML mapping, validated: every problem is a one-line ValueError naming
        the world and the field (bounds finite with min < max, regions a mapping from AP names that
        are no LTL constant or operator to finite boxes or polytopes, obstacles a list, the start
        finite and inside the bounds)."""
        if not isinstance(d, Mapping):
            raise ValueError(f"world {name}: the file must hold a mapping (name, bounds, regions, ...), "
                             f"not {_kind(d)}")
        try:
            b = d["bounds"]
            lo, hi = _vector(b["min"], 3), _vector(b["max"], 3)
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError(f"world {name}: needs bounds: {{min: [x,y,z], max: [x,y,z]}} of finite numbers"
                             f"{': ' + str(e) if isinstance(e, ValueError) else ''}") from None
        if np.any(hi <= lo):
            raise ValueError(f"world {name}: bounds need min < max in 3 coordinates")
        spec = d.get("regions") or {}
        if not isinstance(spec, Mapping):
            raise ValueError(f"world {name}: regions must be a mapping from AP name to region "
                             f"(blue_room: {{box: {{min, max}}}}), not {_kind(spec)}")
        regions = {}
        for k, v in spec.items():
            problem = ap_name_problem(k)
            if problem:
                raise ValueError(f"world {name}: region {k!r}: {problem}")
            regions[k] = _checked_region(name, "region", k, v)
        obs = d.get("obstacles") or []
        if not isinstance(obs, (list, tuple)):
            raise ValueError(f"world {name}: obstacles must be a list of {{name, box}} or {{name, A, b}}, "
                             f"not {_kind(obs)}")
        obstacles = []
        for i, o in enumerate(obs):
            oname = o.get("name", f"obstacle_{i}") if isinstance(o, Mapping) else f"obstacle_{i}"
            obstacles.append(_checked_region(name, "obstacle", str(oname), o))
        try:
            start = _vector(d["start"], 3) if d.get("start") is not None else 0.5 * (lo + hi)
        except (TypeError, ValueError) as e:
            raise ValueError(f"world {name}: start must be [x, y, z], finite: {e}") from None
        if np.any(start < lo) or np.any(start > hi):
            raise ValueError(f"world {name}: start {start.tolist()} is outside the bounds {lo.tolist()}..{hi.tolist()}")
        title, text = d.get("name", name), d.get("description", "")
        if not isinstance(title, str) or not isinstance(text, str):
            raise ValueError(f"world {name}: name and description must be strings")
        return cls(title, lo, hi, regions, tuple(obstacles), start, text)


def _region(name: str, spec: Mapping[str, Any]) -> Region:
    color = tuple(spec["color"]) if spec.get("color") is not None else None
    if "box" in spec:
        return Region.from_box(name, spec["box"]["min"], spec["box"]["max"], color)
    if "A" in spec and "b" in spec:
        return Region(name, spec["A"], spec["b"], color)
    raise ValueError(f"region {name}: give box: {{min, max}} or A and b")


# --- world-file validation -----------------------------------------------------------------------

#: largest world file read [bytes]: worlds are a few KB; a 100 MB YAML took minutes to parse
MAX_WORLD_BYTES = 1 << 20
#: most YAML nodes a world may hold once its aliases are expanded (an alias bomb is refused)
MAX_WORLD_NODES = 200_000
#: deepest nesting of a world file (a world nests 5 levels)
MAX_WORLD_DEPTH = 32

_AP_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _reserved_names() -> frozenset:
    """Words an AP cannot be named: the LTL constants, every operator symbol and word of the
    grammar (infix, prefix, canonical), Spot's other operators, the monitor's end marker."""
    from ..ltl.grammar import FALSE_SPELLINGS, OP_SPECS, TRUE_SPELLINGS, Op

    words = set(TRUE_SPELLINGS) | set(FALSE_SPELLINGS) | {op.value for op in Op}
    for spec in OP_SPECS.values():
        words |= set(spec.infix) | set(spec.prefix)
    words |= {"R", "W", "M", "V", "xor", "equiv", "__end__"}
    return frozenset(words)


def ap_name_problem(name: Any) -> str:
    """Why ``name`` cannot name an atomic proposition (empty when it can): an identifier
    (letters, digits, ``_``) that is no LTL constant or operator (``true``, ``F``, ``U``, ``until``)."""
    if not isinstance(name, str) or not _AP_NAME.match(name):
        return "an AP name is an identifier (letters, digits and _, not starting with a digit)"
    if name in _reserved_names():
        return f"{name!r} is an LTL constant or operator, not an AP name"
    return ""


def _kind(v: Any) -> str:
    return {list: "a list", tuple: "a list", str: "a string", type(None): "nothing"}.get(type(v), type(v).__name__)


def _vector(v: Any, n: int) -> np.ndarray:
    if isinstance(v, (str, bytes, Mapping)) or not isinstance(v, (list, tuple)):
        raise ValueError(f"{v!r:.60} is not a list of {n} numbers")
    if len(v) != n or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        raise ValueError(f"{v!r:.60} is not a list of {n} numbers")
    if not all(abs(x) <= 1e9 for x in v):  # NaN fails too; exact for integers of any size
        raise ValueError(f"{v!r:.60} holds NaN, infinite or huge values")
    return np.asarray([float(x) for x in v])


def _checked_region(world: str, what: str, name: str, spec: Any) -> Region:
    where = f"world {world}: {what} {name}"
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where}: give box: {{min, max}} or A and b, not {_kind(spec)}")
    try:
        if spec.get("color") is not None:
            c = spec["color"]
            if not isinstance(c, (list, tuple)) or not 3 <= len(c) <= 4 or \
                    not all(isinstance(x, (int, float)) and not isinstance(x, bool) and 0 <= x <= 255 for x in c):
                raise ValueError("color must be 3 or 4 numbers in 0..255")
        if "box" in spec:
            box = spec["box"]
            if not isinstance(box, Mapping) or "min" not in box or "max" not in box:
                raise ValueError("box needs min and max")
            _vector(box["min"], 3), _vector(box["max"], 3)
        elif "A" in spec and "b" in spec:
            rows = spec["A"]
            if not isinstance(rows, (list, tuple)) or not rows:
                raise ValueError("A must be a list of rows [a_x, a_y, a_z]")
            for r in rows:
                _vector(r, 3)
            if not isinstance(spec["b"], (list, tuple)):
                raise ValueError("b must be a list of numbers")
            _vector(spec["b"], len(spec["b"]))
        return _region(name, spec)
    except (KeyError, TypeError, ValueError) as e:
        text = str(e).splitlines()[0] if str(e) else type(e).__name__
        text = text.removeprefix(f"region {name}: ")
        raise ValueError(f"{where}: {text}") from None


def _expanded_nodes(obj: Any, limit: int) -> int:
    """YAML nodes of ``obj`` with its aliases written out (shared objects counted per use, each
    computed once), stopping past ``limit``; ValueError for a recursive alias or deep nesting."""
    memo: dict[int, int] = {}
    active: set[int] = set()

    def go(o: Any, depth: int) -> int:
        if not isinstance(o, (list, dict)):
            return 1
        if depth > MAX_WORLD_DEPTH:
            raise ValueError(f"nested deeper than {MAX_WORLD_DEPTH} levels")
        k = id(o)
        if k in memo:
            return memo[k]
        if k in active:
            raise ValueError("holds a recursive alias")
        active.add(k)
        n = 1
        for v in (list(o.keys()) + list(o.values())) if isinstance(o, dict) else o:
            n = min(n + go(v, depth + 1), limit + 1)
            if n > limit:
                break
        active.discard(k)
        memo[k] = n
        return n

    return go(obj, 0)


def read_world_yaml(path: Path) -> Any:
    """The YAML of a world file, read with a size cap (:data:`MAX_WORLD_BYTES`) and refused when its
    aliases expand past :data:`MAX_WORLD_NODES` nodes (an alias bomb) or it nests too deep; every
    problem is a one-line ValueError."""
    import yaml

    with open(path, "rb") as fh:
        data = fh.read(MAX_WORLD_BYTES + 1)
    if len(data) > MAX_WORLD_BYTES:
        raise ValueError(f"world {path.stem}: {path} is over {MAX_WORLD_BYTES // 1024} KiB: not a world file")
    try:
        doc = yaml.safe_load(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise ValueError(f"world {path.stem}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise ValueError(f"world {path.stem}: malformed YAML{where}: {getattr(e, 'problem', None) or e}"
                         .splitlines()[0]) from None
    except RecursionError:
        raise ValueError(f"world {path.stem}: nested too deep") from None
    try:
        nodes = _expanded_nodes(doc, MAX_WORLD_NODES)
    except ValueError as e:
        raise ValueError(f"world {path.stem}: {e}") from None
    if nodes > MAX_WORLD_NODES:
        raise ValueError(f"world {path.stem}: more than {MAX_WORLD_NODES} YAML nodes once its aliases are "
                         "expanded (an alias bomb?)")
    return doc


def load_world(name_or_path: Union[str, Path]) -> World:
    """Load ``config/worlds/<name>.yaml``, or a YAML file given by path (validated:
    :func:`read_world_yaml`, :meth:`World.from_dict`; ValueError with one line otherwise)."""
    p = Path(name_or_path)
    if not (p.suffix in (".yaml", ".yml") and p.exists()):
        from ..resources import config_dir

        p = config_dir() / "worlds" / f"{name_or_path}.yaml"
        if not p.exists():
            known = sorted(q.stem for q in p.parent.glob("*.yaml"))
            raise FileNotFoundError(f"no world {name_or_path!r} (known: {', '.join(known) or 'none'})")
    doc = read_world_yaml(p)
    return World.from_dict({} if doc is None else doc, p.stem)
