"""LTL → mixed-integer linear program on a bounded lasso (CasADi ``Opti``).

Formulation (``T`` = horizon, knots ``x_0..x_T ∈ R^12``, inputs ``u_0..u_{T-1}``)::

    min  dt · Σ_k ||u_k||_1
    s.t. x_0 = x_start,  x_{k+1} = A x_k + B u_k     (exact ZOH; rows from the motion model, :mod:`.motion`)
         box bounds on v, θ, θ̇, u at the knots; p_k, θ_k and the mid Bézier
         points q_k + dt/2·q̇_k inside the bounds, so the whole continuous path is in
         λ ∈ {0,1}^T, Σ λ_l = 1,  |x_T − x_l| ≤ M_x (1 − λ_l)      (lasso: x_T = x_l)
         [φ]_0 = 1

Trace positions are the knots ``0..T-1``; position ``T-1`` is followed by the
loop start ``l`` (``hover``: ``l = T-1`` fixed, λ not needed).  Every subformula ψ gets a vector ``[ψ] ∈ [0,1]^N`` of
continuous variables that the constraints pin to the exact 0/1 truth value
given the binaries (``∧``: y ≤ a, y ≤ b, y ≥ a+b−1; ``∨``: y ≥ a, y ≥ b,
y ≤ a+b).  Temporal operators use the linear two-pass lasso encoding: a
*finite* pass ``f`` over positions ``0..T-1`` (LTLf, end value false for
F/U, true for G) and ``s = f_l`` picked by λ (``s ≤ f_k + 1 − λ_k``,
``s ≥ f_k − 1 + λ_k``)::

    [F a]_k = f_k ∨ s,   f_k = a_k ∨ f_{k+1}              (f_T = 0)
    [G a]_k = f_k ∧ s,   f_k = a_k ∧ f_{k+1}              (f_T = 1)
    [a U b]_k = b_k ∨ (a_k ∧ y_{k+1}),  y_T = s,  f_k = b_k ∨ (a_k ∧ f_{k+1}), f_T = 0
    [X a]_k = a_{k+1},  [X a]_{T-1} = a_l

so the binaries are only λ and the AP literals: linear in T.  APs use one
binary per step, and only the side their polarity needs: positive
``z_k = 1 ⇒ A p_k ≤ b − ε``; negative ``z_k = 0 ⇒ ∃ face j: a_j·p_k ≥ b_j + ε``
(one binary per face that can separate inside the map).  Big-M per face is the
range of ``a_j·p`` over the map box (see :mod:`.geometry`; with
``segment_constraints`` a step whose two knots agree on an AP stays on that
side all along).

Continuous semantics (``continuous_semantics``, formulas with ``G``/``U``):
the trace becomes ``w_0 m_0 w_1 m_1 … w_{T-1} m_{T-1}`` (length ``N = 2T``,
loop start ``2l``), where ``m_k`` is what holds on the open step ``k → k+1``
(positive atom: ``z_k ∧ z_{k+1}``; negative: ``z_k``, as an outside knot keeps
the step outside until ``t_{k+1}``; no new binaries).  Regions are closed (see
:mod:`.geometry`): a knot on a face two regions share is in both, so
``G (first_floor | second_floor)`` or ``first_floor U green_room`` cross the
floor at a knot on ``z = 3``: steps ``{first_floor}``, knot ``{first_floor,
second_floor, green_room}``, steps ``{second_floor, green_room}``.  So ``¬a U b`` cannot be met by jumping over ``a`` between two
samples, and ``(¬b U a) U c`` must really keep its promise on the way from
``a`` to ``c``.  Without ``X`` (stutter-invariant LTL), the densely sampled
path then satisfies φ whenever the encoding does, except for paths that cross
a face twice within one step, which the verifier reports.

Sizes: ``T`` (λ, free loop) + ``T`` per positive AP + ``T·(#faces)`` per
negative AP binaries, + ``T·(#free cells)`` with box obstacles (:mod:`.cells`); ``O(|φ|·N)`` continuous variables and constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..ltl.ast import Atom, Binary, Constant, Formula, Unary
from ..ltl.grammar import Op
from .config import PlannerConfig
from .dynamics import DOUBLE_INTEGRATOR
from .analysis import needs_steps, polarity  # noqa: F401 - polarity re-exported
from .cells import free_cells
from .geometry import RegionConstraints
from .world import World


@dataclass
class Model:
    """A built MILP: ``opti``, knots ``X (12, T+1)``, inputs ``U (6, T)``, loop ``lam (T,)``."""

    opti: ca.Opti
    X: ca.MX
    U: ca.MX
    lam: ca.MX
    objective: ca.MX
    num_binaries: int
    discrete: list  # the binary MX variables, for fixing them in the polish LP
    knot_atoms: dict = None  # atom name → its knot membership z (T,) (binary for positive atoms)
    hover: bool = True
    knot_faces: dict = None  # atom name → (face rows, face binaries (rows, T)) of its outside side
    obstacle_faces: list = None  # (obstacle, face rows, face binaries (rows, T)) of every obstacle
    free_cells: tuple = None  # (lo (n, 3), hi (n, 3), cell binaries (n, T)) when obstacles use free cells


class _Builder(RegionConstraints):
    def __init__(self, formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray, hover: bool, dynamics):
        self.hover, self.dyn = hover, dynamics
        self.f, self.w, self.c, self.T = formula, world, cfg, int(cfg.horizon)
        self.opti = ca.Opti("conic")
        self.nbin = 0
        self.memo: dict = {}
        self.knot_atoms: dict = {}
        self.knot_faces: dict = {}
        self.obstacle_faces: list = []
        self.discrete: list = []
        self.lo, self.hi = world.lower, world.upper
        self.eps = float(cfg.margin)
        self.pol = polarity(formula)
        self.N = 2 * self.T if cfg.continuous_semantics and needs_steps(formula) else self.T
        self._dynamics(x0)

    # -- variables ---------------------------------------------------------
    def binary(self, n: int, m: int = 1) -> ca.MX:
        v = self.opti.variable(n, m)
        self.opti.set_domain(v, "integer")
        self.opti.subject_to(self.opti.bounded(0, ca.vec(v), 1))
        self.nbin += n * m
        self.discrete.append(v)
        return v

    def var(self) -> ca.MX:
        return self.opti.variable(self.N)

    def ones(self, n: int) -> ca.DM:
        return ca.DM.ones(n)

    # -- dynamics and lasso (the injected motion model) ----------------------
    def _dynamics(self, x0: np.ndarray) -> None:
        tr = self.dyn.milp(self.opti, x0, self.T, self.c, self.lo, self.hi, self.hover, self.binary)
        self.X, self.U, self.lam, self.objective = tr.X, tr.U, tr.lam, tr.objective
        self.P, self.P1, self.P2 = tr.P, tr.P1, tr.P2
        self.opti.minimize(self.objective)

    def sel(self, v) -> ca.MX:
        """``v_l`` for the loop start l chosen by λ."""
        if self.hover:
            return v[self.T - 1]
        s = self.opti.variable()
        self.opti.subject_to(s <= v + 1 - self.lam)
        self.opti.subject_to(s >= v - 1 + self.lam)
        return s

    def tsel(self, v) -> ca.MX:
        """Trace value at the loop start (trace position ``l`` or ``2l``)."""
        return self.sel(v if self.N == self.T else v[0::2])

    def shift(self, v, last) -> ca.MX:
        return ca.vertcat(v[1:], last)

    def expand(self, z, signs: set):
        """Knot values ``z (T,)`` → trace values: ``z`` itself, or with continuous semantics the
        interleaving ``z_0, m_0, z_1, m_1, …`` where ``m_k`` is the value on the open step
        ``k → k+1``: ``z_k ∧ z_{k+1}`` for positive atoms (inside all along only when both
        knots are, by the segment constraints), ``z_k`` for negative ones (outside until
        ``t_{k+1}`` once knot k is; ``z_k ∨ z_{k+1}`` without segment constraints)."""
        if self.N == self.T:
            return z
        if isinstance(z, ca.DM):
            return ca.DM(np.repeat(np.asarray(z, float).ravel(), 2))
        zn = self.shift(z, self.sel(z))
        if signs == {1}:
            m = self.and2(z, zn, self.opti.variable(self.T))
        elif signs == {-1} and self.c.segment_constraints:
            m = z  # outside at knot k ⇒ outside on [t_k, t_{k+1}) (geometry's segment rule)
        elif signs == {-1}:
            m = self.or2(z, zn, self.opti.variable(self.T))
        else:
            m = zn  # two-sided atom: assume the crossing happens first (the verifier re-checks)
        return ca.vec(ca.horzcat(z, m).T)

    # -- Boolean gates (exact on 0/1 inputs) ---------------------------------
    def and2(self, a, b, y=None) -> ca.MX:
        y = self.var() if y is None else y
        self.opti.subject_to(y <= a)
        self.opti.subject_to(y <= b)
        self.opti.subject_to(y >= a + b - 1)
        return y

    def or2(self, a, b, y=None) -> ca.MX:
        y = self.var() if y is None else y
        self.opti.subject_to(y >= a)
        self.opti.subject_to(y >= b)
        self.opti.subject_to(y <= a + b)
        return y

    def until_step(self, y, a, b, nxt) -> None:
        """``y = b ∨ (a ∧ nxt)`` elementwise."""
        o = self.opti
        o.subject_to(y >= b)
        o.subject_to(y >= a + nxt - 1)
        o.subject_to(y <= b + a)
        o.subject_to(y <= b + nxt)

    # -- formulas -------------------------------------------------------------
    def enc(self, f: Formula):
        if f in self.memo:
            return self.memo[f]
        N = self.N
        if isinstance(f, Atom):
            z = self.atom(self.w.regions[f.name], self.pol[f.name])
            self.knot_atoms[f.name] = z
            y = self.expand(z, self.pol[f.name])
        elif isinstance(f, Constant):
            y = ca.DM.ones(N) * float(f.value)
        elif isinstance(f, Unary):
            a = self.enc(f.operand)
            if f.op is Op.NOT:
                y = 1 - a
            elif f.op is Op.NEXT:
                y = self.shift(a, self.tsel(a))
            elif f.op is Op.FINALLY:
                fin = self.var()
                self.or2(a, self.shift(fin, 0), fin)
                y = self.or2(fin, self.tsel(fin) * self.ones(N))
            elif f.op is Op.GLOBALLY:
                fin = self.var()
                self.and2(a, self.shift(fin, 1), fin)
                y = self.and2(fin, self.tsel(fin) * self.ones(N))
        elif isinstance(f, Binary):
            a, b = self.enc(f.left), self.enc(f.right)
            if f.op is Op.AND:
                y = self.and2(a, b)
            elif f.op is Op.OR:
                y = self.or2(a, b)
            elif f.op is Op.IMPLIES:
                y = self.or2(1 - a, b)
            elif f.op is Op.UNTIL:
                fin, y = self.var(), self.var()
                self.until_step(fin, a, b, self.shift(fin, 0))
                self.until_step(y, a, b, self.shift(y, self.tsel(fin)))
        self.memo[f] = y
        return y

def build(formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray, hover: bool = False,
          effort_cut: bool = True, dynamics=DOUBLE_INTEGRATOR) -> Model:
    """Build the MILP for ``formula`` from start state ``x0 (12,)``; atoms must exist in ``world``.

    ``dynamics`` is the motion model (default the 12D double integrator, see
    :class:`~.dynamics.DoubleIntegrator`): it adds the knots, inputs, limits, lasso and
    objective; this module adds the formula and the regions on top of its hull points.

    ``hover=True`` fixes the loop to ``l = T-1`` (``x_T = x_{T-1}``: the plan ends
    hovering, the trace ends ``w_{T-1}^ω``), which removes λ's T binaries.
    """
    b = _Builder(formula, world, cfg, np.asarray(x0, float), hover, dynamics)
    cells = free_cells(world, cfg.margin)
    if cells is not None:  # box obstacles: one binary per free cell per step (see .cells)
        free = (*cells, b.free_space(*cells))
    else:
        free = None
        for obs in world.obstacles:
            b.obstacle(obs)
    x0 = np.asarray(x0, float)
    if effort_cut and hover and not np.any(x0[6:9]):  # a valid cut (see .bounds; on free loops it slows HiGHS)
        from .bounds import effort_lower_bound

        lb = effort_lower_bound(formula, world, x0[:3], b.T, cfg.dt, hover=hover)
        if lb > 0:
            b.opti.subject_to(b.objective >= lb * (1 - 1e-6))
    root = b.enc(formula)
    if isinstance(root, ca.DM):
        if float(root[0]) < 0.5:
            b.opti.subject_to(b.X[0, 0] >= b.hi[0] + 1.0)  # constant false: an infeasible model
    else:
        b.opti.subject_to(root[0] == 1)
    return Model(b.opti, b.X, b.U, b.lam, b.objective, b.nbin, b.discrete, b.knot_atoms, hover, b.knot_faces,
                 b.obstacle_faces, free)
