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
        try:
            lo = np.asarray(d["bounds"]["min"], float)
            hi = np.asarray(d["bounds"]["max"], float)
        except (KeyError, TypeError) as e:
            raise ValueError(f"world {name}: needs bounds: {{min: [x,y,z], max: [x,y,z]}}") from e
        if lo.shape != (3,) or hi.shape != (3,) or np.any(hi <= lo):
            raise ValueError(f"world {name}: bounds need min < max in 3 coordinates")
        regions = {k: _region(k, v) for k, v in (d.get("regions") or {}).items()}
        obstacles = tuple(_region(o.get("name", f"obstacle_{i}"), o) for i, o in enumerate(d.get("obstacles") or []))
        start = np.asarray(d.get("start", 0.5 * (lo + hi)), float)
        return cls(d.get("name", name), lo, hi, regions, obstacles, start, d.get("description", ""))


def _region(name: str, spec: Mapping[str, Any]) -> Region:
    color = tuple(spec["color"]) if spec.get("color") is not None else None
    if "box" in spec:
        return Region.from_box(name, spec["box"]["min"], spec["box"]["max"], color)
    if "A" in spec and "b" in spec:
        return Region(name, spec["A"], spec["b"], color)
    raise ValueError(f"region {name}: give box: {{min, max}} or A and b")


def load_world(name_or_path: Union[str, Path]) -> World:
    """Load ``config/worlds/<name>.yaml``, or a YAML file given by path."""
    import yaml

    p = Path(name_or_path)
    if not (p.suffix in (".yaml", ".yml") and p.exists()):
        from ..resources import config_dir

        p = config_dir() / "worlds" / f"{name_or_path}.yaml"
        if not p.exists():
            known = sorted(q.stem for q in p.parent.glob("*.yaml"))
            raise FileNotFoundError(f"no world {name_or_path!r} (known: {', '.join(known) or 'none'})")
    return World.from_dict(yaml.safe_load(p.read_text()) or {}, p.stem)
