"""AP and obstacle constraints of the MILP: H-polytope membership with big-M.

Boundary convention (the one the verifier and the pre-checks use too): regions
are **closed**, so a point on a face shared by two regions is in both, and a
flight through that face leaves one region and enters the other at that
instant.  "Outside" is robust: only ``ε`` (``margin``) away from the region
counts, so solver round-off can never turn an outside knot into an inside one.

For a region ``{p | A p ≤ b}`` and the map box ``[lo, hi]``, face ``j`` ranges
over ``a_j·p ∈ [bot_j, top_j]`` on the map, which gives the big-Ms (no magic
constants)::

    inside  (z_k = 1 ⇒):  A p_k ≤ b + (top − b)(1 − z_k)
    outside (z_k = 0 ⇒):  Σ_j f_jk ≥ 1 − z_k,  a_j·p_k ≥ b_j + ε − (b_j + ε − bot_j)(1 − f_jk)

only for faces with ``top_j ≥ b_j + ε`` (others cannot separate inside the
map).  A knot may therefore sit on a shared face with both regions' ``z = 1``:
that is how a path crosses from one region into an adjacent one, whose steps
are then each inside one closed region (the continuous-semantics step letter
of :mod:`.encoding`).  Segment constraints (``segment_constraints``): when ``z_k = z_{k+1} =
1`` the Bézier mid point ``P1_k = p_k + dt/2·v_k`` is inside too; when both
are 0, the face chosen at ``k`` also separates ``P1_k`` and ``p_{k+1}``.  As the
step's path lies in the hull of ``p_k, P1_k, p_{k+1}`` (see :mod:`.dynamics`),
the region is then entered or left only on steps where the knots say so.
Obstacles use the outside form on every step with ``P1`` and ``p_{k+1}``, or, when they
are all boxes, the free-space cells of :mod:`.cells`: one binary per cell per step,
``Σ_c s_ck = 1``, and per hull point and axis ``Σ_c lo_c s_ck ≤ p ≤ Σ_c hi_c s_ck``.  That
is exact on 0/1 values and, for one point, the convex hull of the union of the cells
(the disaggregated hull formulation projected), so tighter than a big-M per cell, with
6 rows per point whatever the number of cells.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .world import Region


class RegionConstraints:
    """Mixin for the MILP builder (needs ``opti, T, P, P1, P2, lo, hi, eps, c, binary, sel, shift``)."""

    def faces(self, r: Region):
        """Face ranges over the map: ``(max_j, min_j)`` of ``a_j·p`` on the bounds box."""
        a = r.A
        top = np.maximum(a * self.lo, a * self.hi).sum(axis=1)
        bot = np.minimum(a * self.lo, a * self.hi).sum(axis=1)
        return top, bot

    def atom(self, r: Region, signs: set) -> ca.MX:
        o, T, eps = self.opti, self.T, self.eps
        top, bot = self.faces(r)
        pos, neg = 1 in signs, -1 in signs
        inside_possible = bool(np.all(bot <= r.b))  # closed: touching the map counts
        rows = np.flatnonzero(top >= r.b + eps)  # faces that can separate within the map
        if not inside_possible:
            return ca.DM.zeros(T)
        if neg and not pos and len(rows) == 0:
            return ca.DM.ones(T)
        fb = None
        if neg and not pos:
            fb = self.binary(len(rows), T)
            z = 1 - ca.sum1(fb).T
            o.subject_to(ca.sum1(fb).T <= 1)
        else:
            z = self.binary(T)
            fb = self.binary(len(rows), T) if neg and len(rows) else None
            if fb is not None:
                o.subject_to(ca.sum1(fb).T >= 1 - z)
            elif neg:
                o.subject_to(z == 1)  # never ε-outside within the map
        if fb is not None:
            self.knot_faces[r.name] = (rows, fb)
        zn = self.shift(z, self.sel(z))
        seg = self.c.segment_constraints
        if pos:
            m = ca.DM(np.maximum(top - r.b, 0.0))
            bb = ca.repmat(ca.DM(r.b), 1, T)
            o.subject_to(ca.vec(ca.mtimes(ca.DM(r.A), self.P)) <= ca.vec(bb + ca.mtimes(m, (1 - z).T)))
            if seg:
                o.subject_to(ca.vec(ca.mtimes(ca.DM(r.A), self.P1)) <= ca.vec(bb + ca.mtimes(m, (2 - z - zn).T)))
        if fb is not None:
            ar, br = r.A[rows], r.b[rows] + eps
            m = ca.repmat(ca.DM(br - bot[rows]), 1, T)
            bb = ca.repmat(ca.DM(br), 1, T)
            o.subject_to(ca.vec(ca.mtimes(ca.DM(ar), self.P)) >= ca.vec(bb - m * (1 - fb)))
            if seg:
                relax = m * (1 - fb) + m * ca.repmat((z + zn).T, len(rows), 1)
                o.subject_to(ca.vec(ca.mtimes(ca.DM(ar), self.P1)) >= ca.vec(bb - relax))
                o.subject_to(ca.vec(ca.mtimes(ca.DM(ar), self.P2)) >= ca.vec(bb - relax))
        return z

    def obstacle(self, r: Region) -> None:
        """Every step, knots and Bézier mid point, strictly outside ``r`` (by ε)."""
        o, T = self.opti, self.T
        top, bot = self.faces(r)
        rows = np.flatnonzero(top >= r.b + self.eps)
        if len(rows) == 0:
            raise ValueError(f"obstacle {r.name} covers the whole map")
        ar, br = ca.DM(r.A[rows]), r.b[rows] + self.eps
        bb = ca.repmat(ca.DM(br), 1, T)
        if len(rows) == 1:
            relax = ca.DM.zeros(1, T)
        else:
            fb = self.binary(len(rows), T)
            o.subject_to(ca.sum1(fb).T >= 1)
            relax = ca.repmat(ca.DM(br - bot[rows]), 1, T) * (1 - fb)
            self.obstacle_faces.append((r, rows, fb))
        for pts in (self.P, self.P1, self.P2):
            o.subject_to(ca.vec(ca.mtimes(ar, pts)) >= ca.vec(bb - relax))

    def free_space(self, lo: np.ndarray, hi: np.ndarray) -> ca.MX:
        """Each step (its three hull points) inside one of the cells ``[lo_c, hi_c]`` → cell binaries (n, T)."""
        o, T = self.opti, self.T
        s = self.binary(len(lo), T)
        o.subject_to(ca.sum1(s).T == 1)
        low, high = ca.mtimes(ca.DM(lo.T), s), ca.mtimes(ca.DM(hi.T), s)  # (3, T): the chosen cell's box
        for pts in (self.P, self.P1, self.P2):
            o.subject_to(ca.vec(pts) >= ca.vec(low))
            o.subject_to(ca.vec(pts) <= ca.vec(high))
        return s
