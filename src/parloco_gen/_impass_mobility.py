"""Mobility of IMPASS's axle in a contact case (thesis Ch. 7): the count of Eq. 7.3 and its DOF.

The platform twists allowed by all the S-P limbs (``_impass_screws``) are the twists reciprocal
to every limb's planar pencil, so the instantaneous mobility is ``6 - rank`` of the stacked
wrenches; the thesis's Modified Grubler-Kutzbach criterion (Eq. 7.3) with n = k+2 links,
g = 2k joints, sum f = 4k is that same number identically. The body has the axle's DOF plus its
rotation about the axle; the tail is left out, as in Ch. 7. Beyond the thesis, :func:`mobility`
tells which DOF are continuous (finite-motion Newton projection of ``_impass_motion``,
cross-checked by an exact second-order test) and describes each DOF as a motion.

Tolerances (all documented at their use)
----------------------------------------
* rank: singular values of the (scale-normalised) wrench matrix count if ``> rtol * sigma_max``,
  ``rtol = 1e-10`` by default.  Coordinates are first shifted to the contact centroid and divided by
  the contact spread L, a change of basis that leaves the rank unchanged but makes force and
  moment rows commensurate.
* continuity: finite step ``step = 1e-3`` (radians / L) and Newton (Gauss-Newton, minimum norm)
  projection back onto the closure; see :func:`mobility`.

Thesis vs computed (evidence in tests/test_impass_topology.py)
--------------------------------------------------------------
* Eq. 7.15: "+16+3" should be "+16+2" (v = 2: rank 6 from 8 wrenches).
* Eq. 7.3 with n = k+2, g = 2k, sum f = 4k is identically m = 6 - rank, whatever S^c is: it counts
  *instantaneous* DOF. "1-1: parallel & equal" has m = 3 of which 2 are continuous (the third,
  omega_z of Fig. 7.4, is instantaneous); "1-3: parallel & equal" and "1-2: skew" have m = 1 and
  0 continuous. ``mobility`` checks the identity on every call.
* S^c of "1-1: parallel & equal" is not empty: the two pencils are coplanar and share the force
  along P1P2 (d = 5, v = 0, m = 3; the thesis's d = 6, v = 1 gives the same m). ``redundant`` is
  the S^c-consistent v, ``redundant_total = 2k - rank`` what the thesis prints.
* "1-3: parallel & equal" has its instantaneous DOF only when the middle right spoke is normal to
  the ground; "1-2: skew" only when the axle is parallel to the ground (a screw of non-zero pitch
  when the wheel is tilted) and the left spoke reaches the right contact line.
* Fig. 7.8: the hub travels on the circle of radius r = c/sqrt 3 about O (a = c/(2 sqrt 3) from
  P1P2), but the *instantaneous* axis is the line where the pencil planes meet, through the point
  O' opposite the hub; the body turns at half the rate at which the hub goes round O.
* Sensitivity: in 2-1 / 1-2 / 2-2 the smallest singular value grows like (length difference)^2,
  so with rtol = 1e-10 lengths within ~1e-4 (of ~11 in) count as "equal" by rank.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._impass_motion import _Closure, _exp_twist, _pose_coords
from ._impass_screws import Screw, _check_inputs, _null_space, _orth, limb_constraint_wrenches
from ._impass_wheels import LEFT, RIGHT


@dataclass(frozen=True)
class MobilityReport:
    """Mobility of the axle (platform) of a contact case.

    * ``rank``: rank of the constraint screw system <S^r> (2k wrenches), SVD, ``tolerance``.
    * ``common``: dim S^c, the wrenches shared by *every* limb (intersection of the pencils);
      ``common_wrenches`` (common, 6) a basis.  ``d = 6 - common``.
    * ``redundant``: v = card <S_v^r> = k (2 - common) - (rank - common), the limb constraints left
      after the common ones that are linearly dependent; ``redundant_total = 2k - rank`` is the
      bookkeeping with S^c left in the limbs (what the thesis prints when S^c is non-empty).
    * ``n_links = k + 2``, ``n_joints = 2k``, ``sum_f = 4k``, ``v_local = 0``;
      ``mobility``: m = d (n - g - 1) + sum f + v - v_local (Eq. 7.3), always equal to 6 - rank.
    * ``continuous``: how many of the m instantaneous DOF are finite (continuous) motions, from the
      finite-motion test (see :func:`mobility`); ``second_order``: dimension of the subspace of
      instantaneous twists that pass the exact second-order closure test (cross-check).
    * ``twists`` (m, Screw), ``twist_array`` (m,6), ``motions`` (m, str), ``continuous_mask`` (m,),
      ``violations`` (m,): closure violation (divided by the contact spread L) after a finite step
      ``step`` along each twist and a Newton projection that keeps that twist's coordinate fixed --
      round-off for a continuous motion, ~ step**2 for an instantaneous-only one.
    * ``wrenches`` (2k,6): the pencils, two per limb in input order; ``singular_values`` (6,) of the
      normalised wrench matrix (padded with exact zeros when 2k < 6); ``continuity_sv`` (m,): singular values of the extrapolated
      projected-displacement matrix of the continuity test (~1 continuous, ~step**2 or 0 not).
    """

    rank: int
    common: int
    common_wrenches: np.ndarray
    d: int
    redundant: int
    redundant_total: int
    n_links: int
    n_joints: int
    sum_f: int
    v_local: int
    mobility: int
    continuous: int
    second_order: int
    twists: tuple
    twist_array: np.ndarray
    motions: tuple
    continuous_mask: tuple
    violations: np.ndarray
    wrenches: np.ndarray
    singular_values: np.ndarray
    continuity_sv: np.ndarray
    tolerance: float
    step: float
    length_scale: float
    centroid: np.ndarray

    def criterion(self) -> str:
        """Eq. 7.3 written out, e.g. ``'m = 6(4-4-1) + 8 + 0 - 0 = 2'``."""
        return (f"m = {self.d}({self.n_links}-{self.n_joints}-1) + {self.sum_f} + {self.redundant}"
                f" - {self.v_local} = {self.mobility}")

    def summary(self) -> str:
        lines = [f"rank {self.rank}, S^c {self.common}, v {self.redundant}, {self.criterion()}, "
                 f"continuous {self.continuous}"]
        lines += [f"  {i + 1}. {txt}" for i, txt in enumerate(self.motions)]
        return "\n".join(lines)


def mobility(contact_points, spoke_directions, *, wheels=None, axle=None, rtol: float = 1e-10,
             step: float = 1e-3) -> MobilityReport:
    """Mobility of a rigid platform held by k S-P limbs (IMPASS axle + wheels, Ch. 7).

    Parameters
    ----------
    contact_points : (k,3) ground contact points P_i (k >= 2), any frame and unit.
    spoke_directions : (k,3) spoke directions hub -> tip (normalised here; zero rows rejected).
    wheels : optional k labels 'left'/'right' (only used to word the motion descriptions).
    axle : optional (2,3) left and right hub centres (only used to word the descriptions).
    rtol : relative SVD tolerance for every rank decision (default 1e-10).
    step : finite step of the continuity test, in radians / (contact spread L) (default 1e-3).

    Method
    ------
    1. Normalise: X_i = (P_i - c) / L with c the contact centroid and L the largest |P_i - c|.
       Stack the pencils (two unit forces through X_i normal to s_i) into W (2k x 6); rank by SVD
       (sigma > rtol sigma_max); the instantaneous twists K = null space of the reciprocal
       products, m = 6 - rank.  S^c = intersection of all the limbs' 2-systems.
    2. Continuous DOF (beyond the thesis).  For each basis twist xi of K, move the platform by
       exp(h xi) for h = step and step/2, Newton-project back onto the exact closure (the contacts
       on their spoke lines; Gauss-Newton, minimum norm) and record the displacement of the
       projected pose divided by h, Richardson-extrapolated to h -> 0.  These vectors span the
       tangent space of the set of closed configurations; its dimension (singular values > 1e-2,
       continuous directions give ~1, instantaneous ones ~h) is ``continuous``.
       Cross-check: the exact second-order condition -- a curve with tangent xi exists to second
       order iff N^T B(xi, xi) = 0 with N the cokernel of the constraint Jacobian and
       B_i = E_i^T (w x (w x X_i + v)); ``second_order`` is the dimension of the common null
       space of these quadratic forms on K.  When both agree the exact second-order subspace is
       used as the continuous basis.  Finally each reported twist is re-tested with a finite step
       and a Newton projection that keeps its own coordinate fixed (``violations``).
    3. Descriptions: geometric candidates (translation along the spokes; rotation about a pivot
       line through two contacts, about the line through a wheel's contacts, about the line where
       two pencil planes meet, about the axle) are taken when they lie in the continuous (then the
       instantaneous) subspace; the rest is described as the screw orthogonal to them.
    """
    P, S = _check_inputs(contact_points, spoke_directions)
    k = P.shape[0]
    if wheels is not None:
        wheels = tuple(wheels)
        if len(wheels) != k or any(w not in (LEFT, RIGHT) for w in wheels):
            raise ValueError(f"wheels must be {k} labels 'left'/'right', got {wheels!r}")
    if axle is not None:
        axle = np.array(axle, dtype=float)
        if axle.shape != (2, 3) or not np.all(np.isfinite(axle)):
            raise ValueError("axle must be a finite (2,3) array: left and right hub centres")
    if not (0 < rtol < 1e-2):
        raise ValueError(f"rtol must be in (0, 1e-2), got {rtol!r}")
    if not (0 < step < 1e-2):
        raise ValueError(f"step must be in (0, 1e-2), got {step!r}")

    c = P.mean(axis=0)
    L = float(np.max(np.linalg.norm(P - c, axis=1)))
    if L <= 0:
        L = 1.0
    X = (P - c) / L
    clo = _Closure(X, S)

    # wrenches (normalised coords), reciprocal-product matrix A (rows act on twists (w, v))
    Wn = np.vstack([limb_constraint_wrenches(x, s) for x, s in zip(X, S)])      # (2k,6) (f, m)
    A = np.hstack([Wn[:, 3:], Wn[:, :3]])                                       # A t = m.w + f.v
    U, sv, Vt = np.linalg.svd(A)
    thr = rtol * sv[0]
    rank = int(np.sum(sv > thr))
    K = Vt[rank:].T.copy()                                                      # (6,m)
    m = 6 - rank
    N = U[:, rank:]                                                             # cokernel (2k,c)

    # common constraints: intersection of the limbs' 2-systems
    stack = []
    for i in range(k):
        Bi = Wn[2 * i:2 * i + 2].T                                              # (6,2) orthonormal
        stack.append(np.eye(6) - Bi @ Bi.T)
    Cn, _ = _null_space(np.vstack(stack), rtol, atol=1e-10)
    lam = Cn.shape[1]
    d = 6 - lam
    v = k * (2 - lam) - (rank - lam)
    n_links, n_joints, sum_f, v_local = k + 2, 2 * k, 4 * k, 0
    m_gk = d * (n_links - n_joints - 1) + sum_f + v - v_local
    if m_gk != m:
        raise RuntimeError(f"Eq. 7.3 gave {m_gk} but 6 - rank = {m}; inconsistent rank decisions")

    # ---- continuity --------------------------------------------------------------------
    cont_dim, T, second, sD = 0, np.zeros((6, 0)), 0, np.zeros(0)
    if m > 0:
        D = np.zeros((6, m))
        for h, wgt in ((step, -1.0), (step / 2, 2.0)):
            for a in range(m):
                R0, t0 = _exp_twist(h * K[:, a])
                R1, t1, _ = clo.project(R0, t0)
                D[:, a] += wgt * _pose_coords(R1, t1) / h
        sD = np.linalg.svd(D, compute_uv=False)
        cont_dim = int(np.sum(sD > 1e-2))
        # exact second-order forms on K
        if N.shape[1] == 0:
            R2 = K.copy()
        else:
            Qs = []
            for j in range(N.shape[1]):
                Q = np.zeros((m, m))
                for a in range(m):
                    for b in range(m):
                        val = 0.0
                        for i in range(k):
                            wa, va = K[:3, a], K[3:, a]
                            wb, vb = K[:3, b], K[3:, b]
                            ua = np.cross(wa, X[i]) + va
                            ub = np.cross(wb, X[i]) + vb
                            bi = 0.5 * (np.cross(wa, ub) + np.cross(wb, ua))
                            val += N[2 * i:2 * i + 2, j] @ (clo.E[i].T @ bi)
                        Q[a, b] = val
                Qs.append(Q)
            # normalised coordinates: the forms are O(1) unless they vanish
            Z, _ = _null_space(np.vstack(Qs), rtol=1e-8, atol=1e-8)
            R2 = K @ Z
        second = R2.shape[1]
        TD = _orth(D, rtol=1e-2)[:, :cont_dim] if cont_dim else np.zeros((6, 0))
        TD = _orth(K @ (K.T @ TD)) if cont_dim else TD
        if second == cont_dim and (cont_dim == 0 or np.linalg.norm(TD - R2 @ (R2.T @ TD)) < 1e-3):
            T = R2
        else:
            T = TD

    # ---- descriptions --------------------------------------------------------------------
    axle_n = None if axle is None else (axle - c) / L
    cands = _candidates(X, S, wheels, axle_n)
    twists_n, labels, mask = _choose_basis(K, T, cands)

    # back to input coordinates: w unchanged, v_O = L v_c - w x c ; wrench m_O = L m_c + c x f
    def to_orig_twist(tn):
        w, vc = tn[:3], tn[3:] * L
        return np.concatenate([w, vc - np.cross(w, c)])

    def to_orig_wrench(wn):
        f, mc = wn[:3], wn[3:] * L
        return np.concatenate([f, mc + np.cross(c, f)])

    screws, tw, viol = [], [], []
    for a, tn in enumerate(twists_n):
        scr = Screw.from_twist(to_orig_twist(tn), centre=c, scale=L)
        if labels[a] is None:
            labels[a] = _fallback_label(scr, c, S, axle)
        screws.append(scr)
        tw.append(scr.twist())
        xi = tn / np.linalg.norm(tn)
        R0, t0 = _exp_twist(step * xi)
        viol.append(clo.project(R0, t0, keep=xi)[2])
    motions = tuple(f"{'continuous' if cm else 'instantaneous only'}: {lab}"
                    for lab, cm in zip(labels, mask))
    return MobilityReport(
        rank=rank, common=lam,
        common_wrenches=np.array([to_orig_wrench(w) for w in Cn.T]).reshape(lam, 6),
        d=d, redundant=v, redundant_total=2 * k - rank, n_links=n_links, n_joints=n_joints,
        sum_f=sum_f, v_local=v_local, mobility=m, continuous=cont_dim, second_order=second,
        twists=tuple(screws), twist_array=np.array(tw).reshape(len(tw), 6), motions=motions,
        continuous_mask=tuple(mask), violations=np.array(viol),
        wrenches=np.array([to_orig_wrench(w) for w in Wn]),
        singular_values=np.concatenate([sv, np.zeros(6 - sv.size)]), continuity_sv=sD,
        tolerance=rtol, step=step, length_scale=L, centroid=c)


def _line_twist(p, u):
    u = u / np.linalg.norm(u)
    return np.concatenate([u, np.cross(p, u)])


def _pname(idx):
    return ", ".join(f"P{i + 1}" for i in idx)


def _candidates(X, S, wheels, axle):
    """Named candidate twists (label, twist) in normalised coordinates, in order of preference."""
    k = len(X)
    out = []
    # translations along spoke directions
    dirs = []
    for i, s in enumerate(S):
        if not any(np.linalg.norm(np.cross(s, d)) < 1e-9 for d, _ in dirs):
            dirs.append((s, i))
    if len(dirs) == 1:
        out.append(("translation along the (parallel) contacting spokes",
                    np.concatenate([np.zeros(3), S[0]])))
    else:
        for s, i in dirs:
            out.append((f"translation along the spoke at P{i + 1}", np.concatenate([np.zeros(3), s])))
    # lines through contacts: cross-wheel pivot lines first, then each wheel's contact line
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k) if np.linalg.norm(X[i] - X[j]) > 1e-9]
    if wheels is not None:
        pairs.sort(key=lambda ij: wheels[ij[0]] == wheels[ij[1]])
    for i, j in pairs:
        u = X[j] - X[i]
        u = u / np.linalg.norm(u)
        on = [q for q in range(k) if np.linalg.norm(np.cross(X[q] - X[i], u)) < 1e-9]
        if wheels is not None and wheels[i] == wheels[j]:
            same = [q for q in range(k) if wheels[q] == wheels[i]]
            if set(same) <= set(on):
                lab = f"rotation about the line through the {wheels[i]}-wheel contacts ({_pname(same)})"
            else:
                lab = f"rotation about the line through {_pname(on)} ({wheels[i]} wheel)"
        elif len(on) > 2:
            lab = f"rotation about the line through the contacts {_pname(on)}"
        else:
            lab = f"rotation about the pivot line through P{i + 1} and P{j + 1}"
        out.append((lab, _line_twist(X[i], u)))
    # intersections of distinct pencil planes (plane i: s_i . x = s_i . X_i)
    planes = []
    for i, (x, s) in enumerate(zip(X, S)):
        off = float(s @ x)
        for pl in planes:
            if np.linalg.norm(np.cross(pl[0], s)) < 1e-9 and abs(pl[0] @ s * off - pl[1]) < 1e-9:
                pl[2].append(i)
                break
        else:
            planes.append([s, off, [i]])
    for a in range(len(planes)):
        for b in range(a + 1, len(planes)):
            n1, o1, i1 = planes[a]
            n2, o2, i2 = planes[b]
            u = np.cross(n1, n2)
            if np.linalg.norm(u) < 1e-9:
                continue
            p = np.linalg.lstsq(np.vstack([n1, n2]), np.array([o1, o2]), rcond=None)[0]
            lab = (f"rotation about the line where the pencil planes of {{{_pname(i1)}}} and "
                   f"{{{_pname(i2)}}} meet (instantaneous axis of the circular motion of Figs. "
                   f"7.8/7.14; the hubs circle about the parallel virtual axis O)")
            out.append((lab, _line_twist(p, u)))
    if axle is not None:
        out.append(("rotation about the axle", _line_twist(axle[0], axle[1] - axle[0])))
    return out


def _residual(t, B):
    t = t / np.linalg.norm(t)
    if B.shape[1] == 0:
        return 1.0
    return float(np.linalg.norm(t - B @ (B.T @ t)))


def _describe_direction(u, S, axle):
    tags = []
    if axle is not None:
        ax = axle[1] - axle[0]
        ax = ax / np.linalg.norm(ax)
        if np.linalg.norm(np.cross(u, ax)) < 1e-6:
            tags.append("parallel to the axle")
        if len(S) and all(np.linalg.norm(np.cross(S[0], s)) < 1e-9 for s in S):
            nrm = np.cross(ax, S[0])
            if np.linalg.norm(np.cross(u, nrm)) < 1e-6:
                tags.append("normal to the plane of the axle and the spokes")
    if len(S) and all(np.linalg.norm(np.cross(S[0], s)) < 1e-9 for s in S):
        if np.linalg.norm(np.cross(u, S[0])) < 1e-6:
            tags.append("along the spokes")
    return f" ({', '.join(tags)})" if tags else ""


def _choose_basis(K, T, cands):
    """Basis of K: named candidates lying in T first, then candidates in K independent of T, then
    orthogonal fill (label None).  Returns twists (normalised), labels, continuity mask."""
    m, r = K.shape[1], T.shape[1]
    chosen, labels, mask = [], [], []

    def span_of(cont):
        mats = ([] if cont else [T]) + ([np.array(chosen).T] if chosen else [])
        mats = [M for M in mats if M.shape[1]]
        return _orth(np.hstack(mats)) if mats else np.zeros((6, 0))

    for cont, space, target in ((True, T, r), (False, K, m - r)):
        count = lambda: sum(1 for f in mask if f == cont)  # noqa: E731
        for lab, tw in cands:
            if count() >= target:
                break
            if _residual(tw, space) < 1e-6 and _residual(tw, span_of(cont)) > 1e-6:
                chosen.append(tw / np.linalg.norm(tw))
                labels.append(lab)
                mask.append(cont)
        while count() < target:
            span = span_of(cont)
            comp = space - span @ (span.T @ space) if span.shape[1] else space
            chosen.append(_orth(comp, rtol=1e-6)[:, 0])
            labels.append(None)
            mask.append(cont)
    return chosen, labels, mask


def _fallback_label(scr, centroid, S, axle):
    fmt = lambda a: "(" + ", ".join(f"{x:.4g}" for x in np.where(np.abs(a) < 5e-13, 0.0, a)) + ")"  # noqa: E731
    if scr.kind == "translation":
        lab = f"translation along {fmt(scr.direction)}"
    else:
        where = ("the contact centroid " if np.linalg.norm(scr.point - centroid)
                 <= 1e-9 * max(1.0, np.linalg.norm(centroid)) else "")
        kind = "rotation" if scr.kind == "rotation" else f"screw motion (pitch {scr.pitch:.6g})"
        lab = f"{kind} about the axis through {where}{fmt(scr.point)} along {fmt(scr.direction)}"
    return lab + _describe_direction(scr.direction, S, axle)
