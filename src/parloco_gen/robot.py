"""Any robot whose legs have three revolute joints and a point foot, from its description.

``Robot.from_urdf(path)`` or ``Robot.from_description(path)`` (the project's TOML) reads the
legs (see :mod:`parloco_gen.description`), classifies each (:mod:`parloco_gen.leg_structure`)
and calls the compiled leg kernels of generated/parloco_leg.c (and parloco_leg_general_3r.c):
closed forms derived by SymPy once for each leg class, with the leg's numbers as a runtime
argument, so a new robot needs neither a compiler nor SymPy. ``parloco derive --urdf`` writes
the same closed forms with one robot's numbers folded in, as a C folder for the robot itself.

Frames and units: the base frame is the base link's frame (default: the URDF's root link);
``pose`` arguments are the base's pose in the world frame, 4x4 homogeneous, metres. Joint
angles are the description's (URDF joint positions; for a DH table, the DH joint variables),
radians, one row per leg in ``robot.legs`` order, base to foot. Forces in newtons, torques in
newton metres.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import NamedTuple, Sequence

import numpy as np

from . import _stance_fit, _stance_fk, _stance_jacobian, leg_structure
from ._arrays import _DOUBLES, double_ptr, exact_pointer, int_ptr, require_rigid
from ._core import ffi, lib
from ._errors import SingularConfigurationWarning, Status, UnreachableError

BRANCHES = lib.PARLOCO_LEG_BRANCHES
if BRANCHES != 4:  # an R⊥R∥R leg has four IK branches; leg_inverse_kinematics unpacks four slots
    raise ImportError(f"parloco_gen._core has PARLOCO_LEG_BRANCHES = {BRANCHES}, expected 4: rebuild it (make build)")
# Status codes as plain ints: comparing a numpy integer with an IntEnum member costs about
# 1 us (numpy probes the enum class for its array protocols); these are the same values.
_OK, _UNREACHABLE, _SINGULAR, _BAD_INPUT = (int(Status.OK), int(Status.UNREACHABLE),
                                            int(Status.SINGULAR), int(Status.BAD_INPUT))
_IDENTITY = np.eye(4)
_IDENTITY.flags.writeable = False
_IDENTITY_POINTER = ffi.from_buffer("double[]", _IDENTITY)  # (read-only: C only reads it)
# A single call's status word, per thread (cffi releases the GIL during the call); read right
# after the call that writes it
_status_local = threading.local()


def _status_scratch():
    try:
        return _status_local.word
    except AttributeError:
        _status_local.word = ffi.new("int *")
        return _status_local.word
_from_buffer = ffi.from_buffer
# General 3R legs: as many branches as the C solver finds (at most 4), in its order (sorted by
# theta1, then theta2, then theta3), so a label names a position in that order, not a geometric
# family as the R⊥R∥R labels do.
GENERAL_3R_LABELS = ("branch 1", "branch 2", "branch 3", "branch 4")


# One single leg IK's outputs, per thread (cffi releases the GIL during the call), as
# parloco_py_leg_rprr_ik writes them: joints (B, 3), residuals (B,), then each slot's status
# and within-limits flag (B each) as doubles; with views of the joints' rows and the cffi
# pointer made once. A call copies what it returns out of it before anything else can run in
# its thread.
_ik_scratch = threading.local()
_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__
_FLOAT64 = np.dtype(np.float64)
_leg_ik = lib.parloco_py_leg_rprr_ik  # (src/parloco_gen/_python_calls.c: the foot by value)
_py_inverse_displacement = lib.parloco_py_robot_inverse_displacement  # (every leg's IK and choice)
_py_jacobians = lib.parloco_py_stance_jacobians  # (the stance rows read in C)
_py_fit = lib.parloco_py_stance_least_squares_pose  # (the stance rows read in C)
_new_object, _set_object = object.__new__, object.__setattr__
_STATUS_OK = Status.OK
_py_joint_torques, _py_foot_forces = lib.parloco_py_leg_joint_torques, lib.parloco_py_leg_foot_forces  # (the status returned)
_UNREACHABLE_F, _SINGULAR_F = float(_UNREACHABLE), float(_SINGULAR)  # the slot codes as written there
_StancePose, _fit_scratch = _stance_fit.StancePose, _stance_fit._fit_scratch  # (least_squares_pose's fast path)


def _new_ik_scratch():
    values = np.empty(BRANCHES * 6)
    _ik_scratch.buffers = (values, values[:3 * BRANCHES].reshape(BRANCHES, 3), values[3 * BRANCHES:],
                           _from_buffer(_DOUBLES, values))
    return _ik_scratch.buffers


class Branch(NamedTuple):
    """One inverse-kinematics branch of one leg.

    ``joints``: (3,) [rad], wrapped to (-pi, pi] or moved by 2 pi into the joint limits when
    that puts them inside; ``residual``: |foot(joints) - target| [m]; ``within_limits``: every
    angle inside the description's limits; ``branch``: the label (see
    :attr:`Leg.branch_labels`); ``singular``: the branch lies on a singularity (it coincides
    with another branch, or the foot Jacobian is rank-deficient there).
    """

    joints: np.ndarray
    residual: float
    within_limits: bool
    branch: str
    singular: bool


@dataclass(frozen=True)
class Leg:
    """One leg of a :class:`Robot`.

    ``name``: the foot link; ``joint_names``: the three joints, base to foot; ``structure``:
    ``"R⊥R∥R"`` or ``"general 3R"``; ``limits``: (3, 2) lower/upper [rad] (-inf/+inf for a
    joint without limits), or None when the description has none; ``branch_labels``: the
    labels of the inverse-kinematics branch slots; ``classification``: the
    :class:`parloco_gen.leg_structure.LegStructure` (axis tolerances, model arrays).
    """

    index: int
    name: str
    joint_names: tuple
    structure: str
    limits: np.ndarray | None
    branch_labels: tuple
    classification: leg_structure.LegStructure = field(repr=False)
    description: object = field(repr=False)
    # the arrays the C kernels take, contiguous float64 (set in __post_init__)
    _poe: np.ndarray = field(init=False, repr=False, compare=False)
    _rprr: np.ndarray | None = field(init=False, repr=False, compare=False, default=None)
    _c_limits: np.ndarray = field(init=False, repr=False, compare=False)
    _general: np.ndarray | None = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        c_limits = np.full(6, np.inf)
        c_limits[0::2] = -np.inf
        if self.limits is not None:
            c_limits = np.asarray(self.limits, dtype=np.float64).reshape(6)
        object.__setattr__(self, "_c_limits", np.ascontiguousarray(c_limits))
        object.__setattr__(self, "_poe", np.ascontiguousarray(self.classification.poe))
        if self.classification.rprr_model is not None:
            object.__setattr__(self, "_rprr", np.ascontiguousarray(self.classification.rprr_model))
        else:
            from ._leg_general_3r import general_3r_model
            object.__setattr__(self, "_general", general_3r_model(self.description.axes, self.description.points,
                                                                 self.description.foot))


class Robot:
    """A legged robot: per-leg forward and inverse kinematics, foot Jacobians and statics.

    Build one with :meth:`from_urdf` or :meth:`from_description`. ``legs``: the legs in order
    (``feet`` as given, else sorted by foot name); ``name``; ``base``: the base link.
    """

    def __init__(self, description, tolerance: float = leg_structure.DEFAULT_TOLERANCE):
        self.description = description
        self.name = description.name
        self.base = description.base
        legs = []
        for index, leg in enumerate(description.legs):
            limits = None if leg.limits is None else np.asarray(leg.limits, dtype=np.float64).reshape(3, 2)
            try:  # a degenerate leg (e.g. axes 2 and 3 on one line) is the description's error
                structure = leg_structure.classify(leg.axes, leg.points, leg.foot, tolerance)
                labels = (leg_structure.RPRR_BRANCH_LABELS if structure.structure == leg_structure.RPRR
                          else GENERAL_3R_LABELS)
                legs.append(Leg(index, leg.name, tuple(leg.joint_names), structure.structure, limits,
                                labels, structure, leg))
            except ValueError as exc:
                from .description import DescriptionError
                raise DescriptionError(str(exc), leg=leg.name,
                                       source=getattr(description, "source", None)) from None
        self.legs: tuple[Leg, ...] = tuple(legs)
        self._poe = np.ascontiguousarray(np.concatenate([leg._poe for leg in self.legs]))
        self._leg_rows = np.arange(len(self.legs))
        self._all_rprr = all(leg._rprr is not None for leg in self.legs)
        self._all_legs = tuple(range(len(self.legs)))
        self._stance_poe_cache: dict[tuple, np.ndarray] = {}
        self._pointers: dict = {}  # cffi pointers to the models, made once (not pickled)
        # Robot.jacobians' stances seen: stance tuple -> (that tuple, its Jacobian model's
        # pointer, joints shape); an entry is used only for the very tuple object it was made
        # from (a float or bool spelling equal to an int stance takes the checks)
        self._jacobian_stances: dict = {}
        self._fit_stances: dict = {}  # Robot.least_squares_pose's, alike: (tuple, *_stance_fit._fit_legs)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_pointers"] = {}  # cffi pointers do not pickle; a copy makes its own
        state["_jacobian_stances"] = {}
        state["_fit_stances"] = {}
        return state

    def __setstate__(self, state: dict) -> None:
        # a Robot pickled by an older parloco_gen lacks the newer caches: they start empty
        for cache in ("_pointers", "_jacobian_stances", "_fit_stances"):
            state.setdefault(cache, {})
        self.__dict__.update(state)

    def _leg_ik_models(self) -> tuple:
        """Per leg, a cffi pointer to its model, R⊥R∥R constants and limits, contiguous, as
        parloco_py_leg_rprr_ik takes them (None for a general 3R leg); made once, kept with
        the legs they are copied from."""
        return self._leg_ik_kept()[1]

    def _leg_ik_models_all(self):
        """A cffi pointer to every leg's :meth:`_leg_ik_models` model, leg after leg (as
        parloco_py_robot_inverse_displacement takes them), None unless every leg is R⊥R∥R."""
        return self._leg_ik_kept()[3]

    def _leg_ik_kept(self) -> tuple:
        kept = self._pointers.get("leg ik")
        if kept is None or kept[0] is not self.legs:
            models = [None if leg._rprr is None else np.concatenate([leg._poe, leg._rprr, leg._c_limits])
                      for leg in self.legs]
            pointers = tuple(None if model is None else _from_buffer(_DOUBLES, model) for model in models)
            every: np.ndarray | None = np.concatenate(models) if all(model is not None for model in models) else None
            kept = self._pointers["leg ik"] = (self.legs, pointers, (models, every),
                                               None if every is None else _from_buffer(_DOUBLES, every))
        return kept

    def _stance_poe_pointer(self, legs: tuple):
        """A cffi pointer to :meth:`_stance_poe` of ``legs`` (made once per stance)."""
        try:
            return self._pointers[legs]
        except KeyError:
            pointer = self._pointers[legs] = _from_buffer(_DOUBLES, self._stance_poe(legs))
            return pointer

    def _stance_poe(self, legs: tuple) -> np.ndarray:
        """The product-of-exponentials models of ``legs`` (indices), leg-major, contiguous
        (built once per stance: the stance calls pass it to C every time)."""
        try:
            return self._stance_poe_cache[legs]
        except KeyError:
            poe = np.ascontiguousarray(np.concatenate([self.legs[leg]._poe for leg in legs]))
            poe.flags.writeable = False
            self._stance_poe_cache[legs] = poe
            return poe

    # ---- construction -------------------------------------------------------------------

    @classmethod
    def from_urdf(cls, path, feet: Sequence[str] | None = None, base: str | None = None,
                  name: str | None = None) -> "Robot":
        """The robot of a URDF file: legs from ``base`` (default: the root link) to ``feet``
        (default: every leaf link reached through exactly three revolute or continuous
        joints, fixed joints merged). Raises parloco_gen.description.DescriptionError."""
        from .description import load_urdf
        return cls(load_urdf(path, feet=feet, base=base, name=name))

    @classmethod
    def from_description(cls, path) -> "Robot":
        """The robot of a parloco TOML description (DH tables and hip placements; see
        docs/robots.md). Raises parloco_gen.description.DescriptionError."""
        from .description import load_description
        return cls(load_description(path))

    def __repr__(self) -> str:
        legs = ", ".join(f"{leg.name} ({leg.structure})" for leg in self.legs)
        return f"Robot({self.name!r}, base={self.base!r}, legs=[{legs}])"

    @property
    def n_legs(self) -> int:
        return len(self.legs)

    def leg(self, leg) -> Leg:
        """A leg by index or foot name."""
        if type(leg) is int and 0 <= leg < len(self.legs):
            return self.legs[leg]
        if isinstance(leg, Leg):
            return leg
        if isinstance(leg, str):
            for candidate in self.legs:
                if candidate.name == leg:
                    return candidate
            raise ValueError(f"{self.name} has no leg {leg!r}; its legs: {[l.name for l in self.legs]}")
        if isinstance(leg, (int, np.integer)) and not isinstance(leg, bool) and 0 <= leg < len(self.legs):
            return self.legs[int(leg)]
        raise ValueError(f"leg must be an index 0..{len(self.legs) - 1} or a foot name, got {leg!r}")

    # ---- forward kinematics -------------------------------------------------------------

    def _joints(self, joints, name="joints") -> np.ndarray:
        array = _as_float(joints, name)
        if array.shape[-2:] != (self.n_legs, 3):
            raise ValueError(f"{name} must have shape ({self.n_legs}, 3) or (N, {self.n_legs}, 3): "
                             f"one row of three angles per leg in robot.legs order, got {array.shape}")
        return array

    def feet_from_joints(self, joints, pose=None):
        """Feet in the world frame, (n_legs, 3) [m], for ``joints`` (n_legs, 3) and the base's
        pose (4, 4) (identity by default). With leading dimensions (N, n_legs, 3) (and poses
        (4, 4) or (N, 4, 4)) the loop runs in C and returns (feet (N, n_legs, 3), status (N,))."""
        n_legs = len(self.legs)
        joints_ptr = exact_pointer(joints, (n_legs, 3))
        pose_ptr = _IDENTITY_POINTER if pose is None else exact_pointer(pose, (4, 4))
        if joints_ptr is not None and pose_ptr is not None:  # one reading, as C takes it
            feet = np.empty((n_legs, 3))
            try:
                status = _status_local.word
            except AttributeError:  # this thread's first call
                status = _status_scratch()
            lib.parloco_leg_feet_batch(1, n_legs, self._pointers.get("poe") or self._poe_pointer(), pose_ptr, 0,
                                       joints_ptr, _from_buffer(_DOUBLES, feet), status)
            if status[0] == _OK:
                return feet  # else: the checks below name the bad argument
        q = self._joints(joints)
        single = q.ndim == 2
        q = q.reshape(-1, self.n_legs, 3)
        n = q.shape[0]
        if pose is None:
            poses, stride = _IDENTITY, 0
        else:
            poses = _as_float(pose, "pose")
            if poses.shape[-2:] != (4, 4) or poses.ndim not in (2, 3) or \
                    (poses.ndim == 3 and poses.shape[0] != n):
                raise ValueError(f"pose must have shape (4, 4) or ({n}, 4, 4), got {poses.shape}")
            stride = 0 if poses.ndim == 2 else 16
            if single:
                require_rigid(poses)
        feet = np.empty((n, self.n_legs, 3))
        status = np.empty(n, dtype=np.intc)
        lib.parloco_leg_feet_batch(n, self.n_legs, double_ptr(self._poe), double_ptr(poses), stride,
                                   double_ptr(q), double_ptr(feet), int_ptr(status))
        if single:
            if status[0] != _OK:
                raise ValueError("joints must be finite angles (|angle| <= 1e6 rad) and pose rigid")
            return feet[0]
        return feet, status

    def foot_jacobian(self, leg, joints):
        """d(foot in base)/d(joints) of one leg, (3, 3) [m/rad], column j for joint j; joints
        (3,) of that leg. With (N, 3): (jacobians (N, 3, 3), status (N,))."""
        legs = self.legs
        leg = legs[leg] if type(leg) is int and 0 <= leg < len(legs) else self.leg(leg)
        joints_ptr = exact_pointer(joints, (3,))
        if joints_ptr is not None:  # one leg's reading, as C takes it
            jacobian = np.empty((3, 3))
            try:
                status = _status_local.word
            except AttributeError:  # this thread's first call
                status = _status_scratch()
            kept = self._pointers.get("leg poe")
            if kept is None or kept[0] is not legs:  # each leg's model pointer, made once
                kept = self._pointers["leg poe"] = (legs, tuple(_from_buffer(_DOUBLES, l._poe) for l in legs))
            lib.parloco_leg_jacobians_batch(1, 1, kept[1][leg.index], joints_ptr, _from_buffer(_DOUBLES, jacobian),
                                            status)
            if status[0] == _OK:
                return jacobian
        q = _as_float(joints, "joints")
        if q.shape[-1:] != (3,):
            raise ValueError(f"joints must have shape (3,) or (N, 3) for one leg, got {q.shape}")
        single = q.ndim == 1
        q = q.reshape(-1, 3)
        out = np.empty((q.shape[0], 3, 3))
        status = np.empty(q.shape[0], dtype=np.intc)
        lib.parloco_leg_jacobians_batch(q.shape[0], 1, double_ptr(leg._poe), double_ptr(q),
                                        double_ptr(out), int_ptr(status))
        if single:
            _raise_bad(status[0], "joints")
            return out[0]
        return out, status

    def foot_jacobians(self, joints):
        """Every leg's foot Jacobian, (n_legs, 3, 3), for joints (n_legs, 3); with (N, n_legs, 3):
        (jacobians (N, n_legs, 3, 3), status (N,))."""
        q = self._joints(joints)
        single = q.ndim == 2
        q = q.reshape(-1, self.n_legs, 3)
        out = np.empty((q.shape[0], self.n_legs, 3, 3))
        status = np.empty(q.shape[0], dtype=np.intc)
        lib.parloco_leg_jacobians_batch(q.shape[0], self.n_legs, double_ptr(self._poe), double_ptr(q),
                                        double_ptr(out), int_ptr(status))
        if single:
            _raise_bad(status[0], "joints")
            return out[0]
        return out, status

    def feet_and_jacobians(self, joints):
        """Every foot (n_legs, 3) and foot Jacobian (n_legs, 3, 3) in the base frame, one
        evaluation of the trigonometry per leg; with (N, n_legs, 3): (feet, jacobians, status)."""
        q = self._joints(joints)
        single = q.ndim == 2
        q = q.reshape(-1, self.n_legs, 3)
        feet = np.empty((q.shape[0], self.n_legs, 3))
        jacobians = np.empty((q.shape[0], self.n_legs, 3, 3))
        status = np.empty(q.shape[0], dtype=np.intc)
        lib.parloco_leg_feet_and_jacobians_batch(q.shape[0], self.n_legs, double_ptr(self._poe), double_ptr(q),
                                                 double_ptr(feet), double_ptr(jacobians), int_ptr(status))
        if single:
            _raise_bad(status[0], "joints")
            return feet[0], jacobians[0]
        return feet, jacobians, status

    def joint_torques(self, joints, foot_forces):
        """tau = J^T f per leg, (n_legs, 3) [N m]: the torques that make each foot exert the
        force ``foot_forces`` (n_legs, 3) [N, base frame] on the ground, quasi-statically.
        With leading dimensions: (torques (N, n_legs, 3), status (N,))."""
        return self._statics(joints, foot_forces, "foot_forces", _py_joint_torques, lib.parloco_leg_joint_torques_batch)

    def foot_forces(self, joints, torques):
        """f = J^-T tau per leg, (n_legs, 3) [N, base frame]: the force each foot exerts for the
        joint torques (n_legs, 3) [N m]. A leg whose Jacobian is singular raises ValueError
        (batched: that item's status is SINGULAR and its forces NaN)."""
        return self._statics(joints, torques, "torques", _py_foot_forces, lib.parloco_leg_foot_forces_batch)

    def _poe_pointer(self):
        """A cffi pointer to every leg's product-of-exponentials model (made once)."""
        try:
            return self._pointers["poe"]
        except KeyError:
            pointer = self._pointers["poe"] = _from_buffer(_DOUBLES, self._poe)
            return pointer

    def _statics(self, joints, values, name, single, function):
        n_legs = len(self.legs)
        joints_ptr = exact_pointer(joints, (n_legs, 3))
        values_ptr = exact_pointer(values, (n_legs, 3))
        if joints_ptr is not None and values_ptr is not None:  # one reading, as C takes it
            result = np.empty((n_legs, 3))
            if single(self._pointers.get("poe") or self._poe_pointer(), n_legs, joints_ptr, values_ptr,
                      _from_buffer(_DOUBLES, result)) == _OK:
                return result
        q = self._joints(joints)
        v = _as_float(values, name)
        if v.shape != q.shape:
            raise ValueError(f"{name} must have the shape of joints {q.shape}, got {v.shape}")
        single = q.ndim == 2
        q, v = q.reshape(-1, self.n_legs, 3), v.reshape(-1, self.n_legs, 3)
        out = np.empty_like(q)
        status = np.empty(q.shape[0], dtype=np.intc)
        function(q.shape[0], self.n_legs, double_ptr(self._poe), double_ptr(q), double_ptr(v),
                 double_ptr(out), int_ptr(status))
        if single:
            if status[0] == _SINGULAR:
                raise ValueError("a leg's foot Jacobian is singular: no unique foot force")
            if status[0] == Status.BAD_INPUT and np.all(np.isfinite(v)) and np.all(np.abs(q) <= 1e6):
                raise ValueError(f"{name} too large: the result overflows a double")
            _raise_bad(status[0], f"joints and {name}")
            return out[0]
        return out, status

    # ---- inverse kinematics -------------------------------------------------------------

    def leg_inverse_kinematics(self, leg, foot):
        """Every inverse-kinematics branch of one leg to ``foot`` (3,) in the base frame [m]:
        a list of :class:`Branch` in the slot order of ``leg.branch_labels``, empty when the
        foot is out of reach. With feet (N, 3): (joints (N, B, 3), status (N, B)) over the B
        branch slots (status per slot: OK, SINGULAR, UNREACHABLE with NaN joints)."""
        legs = self.legs
        leg = legs[leg] if type(leg) is int and 0 <= leg < len(legs) else self.leg(leg)
        if type(foot) is np.ndarray and foot.shape == (3,) and foot.dtype is _FLOAT64 and leg._rprr is not None:
            # one float64 target, every slot a branch (the common case): the foot by value to
            # C, which checks it; the branches built without loops (the general code below
            # takes what this does not)
            try:
                values, block, tail, values_ptr = _ik_scratch.buffers
            except AttributeError:
                values, block, tail, values_ptr = _new_ik_scratch()
            x, y, z = foot.tolist()
            kept = self._pointers.get("leg ik")
            model = kept[1][leg.index] if kept is not None and kept[0] is legs else self._leg_ik_models()[leg.index]
            if _leg_ik(model, x, y, z, values_ptr) != _BAD_INPUT:
                e0, e1, e2, e3, s0, s1, s2, s3, w0, w1, w2, w3 = tail.tolist()
                if _UNREACHABLE_F != s0 and _UNREACHABLE_F != s1 and _UNREACHABLE_F != s2 and _UNREACHABLE_F != s3:
                    # the call's own copy of the four rows (the next call reuses the scratch), each
                    # branch's joints a row of it (one copy and four views cost less than four copies)
                    rows = block.copy()
                    l0, l1, l2, l3 = leg.branch_labels
                    return [_new_tuple(Branch, (rows[0], e0, w0 != 0.0, l0, s0 == _SINGULAR_F)),
                            _new_tuple(Branch, (rows[1], e1, w1 != 0.0, l1, s1 == _SINGULAR_F)),
                            _new_tuple(Branch, (rows[2], e2, w2 != 0.0, l2, s2 == _SINGULAR_F)),
                            _new_tuple(Branch, (rows[3], e3, w3 != 0.0, l3, s3 == _SINGULAR_F))]
                return _reachable_branches(block.copy(), leg.branch_labels, (s0, s1, s2, s3), (w0, w1, w2, w3),
                                           (e0, e1, e2, e3))
        return self._leg_ik_general(leg, foot)

    def _leg_ik_general(self, leg: Leg, foot):
        """leg_inverse_kinematics for the feet its fast path does not take (kept apart: the
        comprehensions' variables would make cells of the fast path's locals, created on
        every call)."""
        target = _as_float(foot, "foot")
        if target.shape[-1:] != (3,):
            raise ValueError(f"foot must have shape (3,) or (N, 3), got {target.shape}")
        if target.ndim == 1:
            if not np.all(np.isfinite(target)):
                raise ValueError("foot contains NaN or inf")
            joints, residual, status, within = self._leg_ik(leg, target.reshape(1, 3))
            return [Branch(joints[0, k].copy(), float(residual[0, k]), bool(within[0, k]),
                           leg.branch_labels[k], bool(status[0, k] == _SINGULAR))
                    for k in range(len(leg.branch_labels)) if status[0, k] != _UNREACHABLE]
        joints, _, status, _ = self._leg_ik(leg, target.reshape(-1, 3))
        shape = target.shape[:-1]
        return joints.reshape(*shape, *joints.shape[1:]), status.reshape(*shape, status.shape[1])  # N may be 0

    def _leg_ik(self, leg: Leg, feet: np.ndarray):
        n = feet.shape[0]
        if leg.structure != leg_structure.RPRR:
            return _general_3r_ik(leg, feet)
        joints = np.empty((n, BRANCHES, 3))
        residual = np.empty((n, BRANCHES))
        branch_status = np.empty((n, BRANCHES), dtype=np.intc)
        within = np.empty((n, BRANCHES), dtype=np.intc)
        status = np.empty(n, dtype=np.intc)
        lib.parloco_leg_rprr_ik_batch(n, double_ptr(leg._poe), double_ptr(leg._rprr),
                                      double_ptr(leg._c_limits), double_ptr(feet), double_ptr(joints),
                                      double_ptr(residual), int_ptr(branch_status), int_ptr(within),
                                      int_ptr(status))
        return joints, residual, branch_status, within.astype(bool)

    def within_limits(self, leg, joints) -> np.ndarray:
        """Whether joint angles (..., 3) of one leg are inside its limits (all True without)."""
        leg = self.leg(leg)
        q = _as_float(joints, "joints")
        if leg.limits is None:
            return np.ones(q.shape[:-1], dtype=bool)
        return np.all((q >= leg.limits[:, 0]) & (q <= leg.limits[:, 1]), axis=-1)

    def inverse_displacement(self, pose, feet, branch=None, reference=None):
        """Joint angles (n_legs, 3) that put the feet (n_legs, 3) [m, world frame] under the
        base pose (4, 4).

        ``branch``: one label of ``leg.branch_labels`` for every leg, or one per leg; by default
        each leg takes the branch within its limits nearest to ``reference`` (n_legs, 3) (default
        zero angles), nearest in the largest wrapped angle difference. Raises
        :class:`parloco_gen.UnreachableError` naming the leg that cannot reach its foot (or
        reaches it only outside its limits, when no branch is given); warns
        :class:`parloco_gen.SingularConfigurationWarning` for a branch on a singularity.

        Batched: poses (4, 4) or (N, 4, 4) and feet (N, n_legs, 3) (reference (n_legs, 3) or
        (N, n_legs, 3)) return (joints (N, n_legs, 3), status (N, n_legs)) without raising: per
        leg OK, SINGULAR, or UNREACHABLE with NaN angles (also when only branches outside the
        limits reach, if no branch is given).
        """
        if branch is None and self._all_rprr:
            joints = self._inverse_displacement_one(pose, feet, reference)
            if joints is not None:
                return joints
        targets = _as_float(feet, "feet")
        if targets.shape[-2:] != (self.n_legs, 3) or targets.ndim not in (2, 3):
            raise ValueError(f"feet must have shape ({self.n_legs}, 3) or (N, {self.n_legs}, 3), "
                             f"got {targets.shape}")
        single = targets.ndim == 2
        targets = targets.reshape(-1, self.n_legs, 3)
        n = targets.shape[0]
        o_T_b = _as_float(pose, "pose")
        if o_T_b.shape not in ((4, 4), (n, 4, 4)):
            raise ValueError(f"pose must have shape (4, 4) or ({n}, 4, 4), got {o_T_b.shape}")
        poses = np.broadcast_to(o_T_b, (n, 4, 4))
        for k in range(1 if o_T_b.ndim == 2 else n):
            require_rigid(poses[k])
        if single and not np.all(np.isfinite(targets)):
            raise ValueError("feet contains NaN or inf")
        reference = np.zeros((self.n_legs, 3)) if reference is None else _as_float(reference, "reference")
        if reference.shape not in ((self.n_legs, 3), (n, self.n_legs, 3)) or not np.all(np.isfinite(reference)):
            raise ValueError(f"reference must be finite with shape ({self.n_legs}, 3) or (N, {self.n_legs}, 3)")
        reference = np.broadcast_to(reference, (n, self.n_legs, 3))
        branches = self._branch_choice(branch)
        base_feet = _in_base_frame(o_T_b, targets)
        out = np.full((n, self.n_legs, 3), np.nan)
        status = np.full((n, self.n_legs), _UNREACHABLE, dtype=np.intc)
        for leg in self.legs:
            joints, _, slot_status, within = self._leg_ik(leg, np.ascontiguousarray(base_feet[:, leg.index]))
            reachable = slot_status != _UNREACHABLE
            if branches[leg.index] is not None:
                choice = np.full(n, leg.branch_labels.index(branches[leg.index]))
                usable = reachable
            else:
                usable = reachable & within
                choice = _nearest_slot(joints, reference[:, leg.index, None, :], usable)
            rows = np.arange(n)
            ok = usable[rows, choice]
            out[ok, leg.index] = joints[rows, choice][ok]
            status[ok, leg.index] = slot_status[rows, choice][ok]
            if single and not ok[0]:
                if branches[leg.index] is not None:
                    raise UnreachableError(f"leg {leg.name!r} cannot reach its foot on branch "
                                           f"{branches[leg.index]!r}", leg=leg.index + 1)
                if not np.any(reachable[0]):
                    raise UnreachableError(f"leg {leg.name!r} cannot reach its foot "
                                           f"{targets[0, leg.index].tolist()}", leg=leg.index + 1)
                labels = [leg.branch_labels[s] for s in np.flatnonzero(reachable[0])]
                raise UnreachableError(f"leg {leg.name!r} reaches its foot only outside its joint limits "
                                       f"(branches {labels}); pass branch= to take one", leg=leg.index + 1)
        if single:
            singular = [leg.name for leg in self.legs if status[0, leg.index] == _SINGULAR]
            if singular:
                import warnings
                warnings.warn(f"legs {singular} are on a singularity", SingularConfigurationWarning,
                              stacklevel=2)
            return out[0]
        return out, status

    def _inverse_displacement_one(self, pose, feet, reference):
        """inverse_displacement for one pose and feet given as float64 arrays, every leg
        R⊥R∥R and no branch named: the same slots and choice as the general path, in one C call
        (parloco_py_robot_inverse_displacement). None when the inputs are not in that form or
        any leg cannot take its nearest branch cleanly (unreachable, outside its limits,
        singular): the general path then raises or warns as documented."""
        n_legs = self.n_legs
        pose_ptr, feet_ptr = exact_pointer(pose, (4, 4)), exact_pointer(feet, (n_legs, 3))
        if pose_ptr is None or feet_ptr is None:
            return None
        reference_ptr = ffi.NULL if reference is None else exact_pointer(reference, (n_legs, 3))
        if reference_ptr is None:
            return None
        kept = self._pointers.get("leg ik")
        models = kept[3] if kept is not None and kept[0] is self.legs else self._leg_ik_models_all()
        joints = np.empty((n_legs, 3))
        if _py_inverse_displacement(models, n_legs, pose_ptr, feet_ptr, reference_ptr,
                                    _from_buffer(_DOUBLES, joints)) != _OK:
            return None
        return joints

    # ---- stance kinematics (issue: stance kinematics for any robot) ----------------------

    # the function itself (src/parloco_gen/_stance_fk.py, its docstring there): a method calling
    # it cost ~0.15 us more per call (timeit, best of 6 alternated runs)
    forward_displacement = _stance_fk.forward_displacement

    def tracker(self, stance, feet=None, foot_distances=None, initial_pose=None, nominal_joints=None,
                settings=None):
        """A fault-tolerant stance tracker (Sec. 2.4, Ch. 10): the body pose every control cycle.

        ``stance``: three or more legs (indices or foot names) on the ground; ``feet``
        (len(stance), 3): their world positions (poses then in the world frame), or
        ``foot_distances`` (three legs: poses in the frame of Eqs. 2.9-2.11). The first step
        starts in the assembly mode nearest ``initial_pose`` (4, 4) when given, else in the
        stable one (body above the feet, world +Z up) whose estimated joints are nearest
        ``nominal_joints`` (n_legs, 3) (default: zero angles). ``settings``: a
        :class:`parloco_gen._tracker.TrackerSettings` (default: the C defaults for this robot).
        Returns a :class:`parloco_gen._tracker.Tracker` with ``step(joints, sensor_ok=None)``,
        ``run(joints_log, sensor_ok_log=None, stance_log=None, feet_log=None)`` and
        ``set_stance(stance, feet=None)``; docs/tracking.md describes the method.
        """
        from ._tracker import Tracker
        return Tracker(self, stance, feet=feet, foot_distances=foot_distances, initial_pose=initial_pose,
                       nominal_joints=nominal_joints, settings=settings)

    def _branch_choice(self, branch):
        if branch is None:
            return [None] * self.n_legs
        if isinstance(branch, str):
            choice = [branch] * self.n_legs
        else:
            choice = list(branch)
            if len(choice) != self.n_legs:
                raise ValueError(f"branch must be one label or {self.n_legs} labels, got {branch!r}")
        for leg, label in zip(self.legs, choice):
            if label is not None and label not in leg.branch_labels:
                raise ValueError(f"branch {label!r} is not one of leg {leg.name!r}'s {leg.branch_labels}")
        return choice

    def info(self) -> str:
        """A text report: the legs, their structure, joint order and limits."""
        lines = [f"robot {self.name}: base link {self.base!r}, {self.n_legs} legs "
                 "(joint angles in this order, radians)"]
        for leg in self.legs:
            c = leg.classification
            lines.append(f"  leg {leg.index} {leg.name}: {leg.structure} "
                         f"(|w1.w2| = {c.perpendicularity:.1e}, |w2 x w3| = {c.parallelism:.1e}, "
                         f"tolerance {c.tolerance:.0e})")
            for k, joint in enumerate(leg.joint_names):
                limit = "no limits" if leg.limits is None else \
                    f"[{leg.limits[k, 0]:+.4f}, {leg.limits[k, 1]:+.4f}] rad"
                lines.append(f"    joint {k + 1} {joint}: {limit}")
        return "\n".join(lines)

    # ---- stance Jacobians and singularities (thesis Ch. 4-5; _stance_jacobian.py) ----------

    def jacobians(self, joints, stance):
        """Screw-based Jacobians of a three-leg stance (Eq. 4.10 generalised): ``(J_x (9, 6),
        J_q (9,))`` for joints (n_legs, 3) and ``stance`` three legs (indices or foot names).

        Row 3 m + j of J_x is the reciprocal screw [S_or; S_r] of joint j (0-2, base to foot) of
        the m-th stance leg (moment about the base origin), and ``J_x @ twist == -J_q * rates``
        for the base twist [w; v] relative to the ground (base frame) and the stance legs' joint
        rates, the feet fixed on the ground. Batched: joints (N, n_legs, 3) give (J_x, J_q,
        status), status SINGULAR with NaN rows where a reciprocal line is undefined (the foot on
        one of the other two axes). A single call raises ValueError for NaN/inf angles or a bad
        stance and parloco_gen.strider.SingularJacobianError for an undefined line (docs/robots.md)."""
        # One reading of a stance seen before, as C takes it, written out inline (each helper
        # call costs about a tenth of the C call); anything else, or a reading that C refuses,
        # takes _stance_jacobian.jacobians, which checks and names the problem.
        entry = self._jacobian_stances.get(stance) if type(stance) is tuple else None
        if entry is not None and entry[0] is stance and type(joints) is np.ndarray \
                and joints.dtype is _FLOAT64 and joints.shape == entry[2]:
            try:
                rows = _from_buffer(_DOUBLES, joints)
                J_x, J_q, x_pointer, q_pointer = _stance_jacobian._jacobians_scratch.buffers
            except ValueError:  # not C-contiguous
                rows = None
            except AttributeError:  # this thread's first call
                J_x, J_q, x_pointer, q_pointer = _stance_jacobian._new_jacobians_scratch()
            if rows is not None and _py_jacobians(entry[1], rows, entry[3], stance[0], stance[1], stance[2],
                                                  x_pointer, q_pointer) == _OK:
                return J_x.copy(), J_q.copy()  # (copied out of this thread's scratch)
        result = _stance_jacobian.jacobians(self, joints, stance)
        if entry is None and type(stance) is tuple and _stance_jacobian.stance_legs(self, stance) is stance:
            self._jacobian_stances[stance] = (stance, _stance_jacobian.jacobian_model(self, stance)[1],
                                              (len(self.legs), 3), len(self.legs))
        return result

    def singularity(self, joints, active, stance, tolerance: float = 1e-9):
        """Inverse and forward singularities of a three-leg stance and how to fix them (Ch. 5):
        a :class:`parloco_gen._stance_jacobian.StanceSingularityReport` (``.inverse``,
        ``.rank``, ``.variety``, ``.free_twists``, ``.fix``, ...). ``active``: an (n_legs, 3)
        boolean mask like ``joints`` or (leg, joint) pairs, at least six stance joints."""
        return _stance_jacobian.singularity(self, joints, active, stance, tolerance)

    def joint_rates(self, joints, stance, twist, pose=None, passive: bool = False):
        """Inverse instantaneous kinematics (Ch. 4): the joint rates (n_legs, 3) [rad/s] that move
        the base with ``twist`` [w; v] (relative to the ground; base-frame components, or world
        components with ``pose`` o_T_b), the stance feet fixed: ``-(J_x[k] @ twist) / J_q[k]``,
        NaN rows for legs outside the stance. ``passive=True`` adds each stance leg's last-link
        angular velocity relative to the ground. Raises SingularJacobianError (kind "inverse")
        where J_q vanishes; batched: (rates, [foot_rates,] status). See _stance_jacobian.joint_rates."""
        return _stance_jacobian.joint_rates(self, joints, stance, twist, pose, passive)

    def body_twist(self, joints, stance, joint_rates, active, pose=None):
        """Forward instantaneous kinematics (Ch. 4): ``(twist (6,), residual)`` of the base from
        the rates (n_legs, 3) of at least six ``active`` stance joints (least squares beyond six;
        world components with ``pose``). Raises SingularJacobianError (kind "forward") at rank < 6;
        batched: (twist, residual, status). See _stance_jacobian.body_twist."""
        return _stance_jacobian.body_twist(self, joints, stance, joint_rates, active, pose)

    def conditioning(self, joints, stance, active, tolerance: float = 1e-9):
        """The controller's per-configuration check of a stance: singular values of the active
        rows of J_x and the smallest |J_q| / leg scale (a _stance_jacobian.StanceConditioning);
        batched over joints (N, n_legs, 3)."""
        return _stance_jacobian.conditioning(self, joints, stance, active, tolerance)

    def joint_screws(self, joints, stance):
        """The stance legs' joint screws (Eqs. 4.5-4.6), (3, 6, 6) [S; So] in the base frame: each
        leg's three joints, then its passive foot joints (base axes through the foot)."""
        return _stance_jacobian.joint_screws(self, joints, stance)

    # ---- stance: the body pose from three or more legs (parloco_gen._stance_fit) --------

    def least_squares_pose(self, joints, stance, feet):
        """The base pose that best puts the stance feet where they are in the world.

        ``joints`` (n_legs, 3) [rad] in ``robot.legs`` order (rows outside the stance are not
        read); ``stance``: three or more distinct legs (0-based indices of ``robot.legs``, or
        foot names), at most PARLOCO_STANCE_MAX_LEGS (8); ``feet`` (len(stance), 3): the
        stance feet's world positions [m] in ``stance`` order. Returns a
        :class:`parloco_gen._stance_fit.StancePose`: ``.pose`` o_T_b (4, 4) minimising
        sum_i |o_T_b foot_i(joints_i) - feet_i|^2 (Horn's closed-form absolute orientation, in
        C), ``.leg_residuals`` (len(stance),) [m], ``.residual`` (the largest), ``.status``,
        ``.stance``. Raises ValueError for bad shapes, NaN, a repeated leg, fewer than three
        legs, or collinear/coincident feet (the rotation about their line is undetermined).

        Batched: joints (N, n_legs, 3) and feet (len(stance), 3) or (N, len(stance), 3) loop
        in C: ``.pose`` (N, 4, 4), ``.leg_residuals`` (N, k), ``.residual`` (N,), ``.status``
        (N,) (OK, SINGULAR, BAD_INPUT; NaN outputs where not OK), nothing raised per item.
        """
        # One reading of a stance seen before, as C takes it, written out inline (as jacobians)
        entry = self._fit_stances.get(stance) if type(stance) is tuple else None
        if entry is not None and entry[0] is stance and type(joints) is np.ndarray and type(feet) is np.ndarray \
                and joints.shape == entry[6] and feet.shape == entry[7] and joints.dtype is _FLOAT64 \
                and feet.dtype is _FLOAT64:
            try:
                joints_pointer, feet_pointer = _from_buffer(_DOUBLES, joints), _from_buffer(_DOUBLES, feet)
                out, _, _, out_pointer = _fit_scratch.buffers
            except ValueError:  # not C-contiguous
                joints_pointer = None
            except AttributeError:  # this thread's first call
                out, _, _, out_pointer = _stance_fit._new_fit_scratch()
            k = entry[4]
            if joints_pointer is not None and \
                    _py_fit(entry[2], joints_pointer, entry[5], entry[3], k, feet_pointer, out_pointer) == _OK:
                result = _new_object(_StancePose)  # as _stance_fit._single_pose, written out inline
                _set_object(result, "__dict__", {"residual": out.item(16 + k), "status": _STATUS_OK,
                                                 "stance": entry[1], "_raw": (out.copy(), k)})
                return result
        result = _stance_fit.least_squares_pose(self, joints, stance, feet)
        if entry is None and type(stance) is tuple and all(type(leg) is int for leg in stance):
            self._fit_stances[stance] = (stance, *_stance_fit._fit_legs(self, stance))
        return result

    def detect_sensor_faults(self, joints, stance, feet=None, foot_distances=None, tol=1e-6):
        """Which joint reading of a stance is wrong (Sec. 2.4 generalised).

        ``joints`` (n_legs, 3) [rad], every joint of the stance legs sensed; ``stance``: 3 to 8
        legs (0-based indices of ``robot.legs`` or foot names); ``feet`` (len(stance), 3): their
        world positions [m]; ``tol`` [m]. Four or more legs: fit all legs (:meth:`least_squares_pose`); if
        every leg residual is <= tol, "ok"; else leave each leg out in turn: a single faulty leg
        is the one whose removal makes all remaining residuals <= tol ("multiple_legs" if none
        or more than one); then for each joint j of that leg re-solve that angle alone (the
        foot on the circle joint j sweeps, nearest where the others' pose puts it): the faulty
        joint is the unique j that brings the leg within tol ("sensor"), otherwise "leg".

        Returns a :class:`parloco_gen._stance_fit.StanceFaultReport`: ``.status``; ``.leg``
        (0-based index of robot.legs) and ``.leg_name``; ``.joint`` (0-based index into that
        leg's ``joint_names``) and ``.joint_name``; ``.pose`` re-estimated without the faulty
        reading; ``.joints`` (the readings with the faulty one re-solved, for "sensor"); the
        evidence (``.leg_residuals``, ``.side_errors``, ``.leave_one_out``, ``.joint_refits``,
        ``.evidence``).

        A stance of THREE legs uses the thesis's Sec. 2.4.1 itself (no leg to leave out): the
        foot distances from the readings against ``feet`` or ``foot_distances``, then the leg at
        the two bad distances re-solved with one reading at a time (3-3-1); the pose is
        re-estimated with the faulty reading unsensed (3-3-2). ``foot_distances`` is for three
        legs only.
        """
        return _stance_fit.detect_sensor_faults(self, joints, stance, feet=feet, foot_distances=foot_distances, tol=tol)


def _as_float(value, name) -> np.ndarray:
    try:
        return np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric: {exc}") from None


def _in_base_frame(o_T_b: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """R^T (p - o) for each foot p (N, n_legs, 3) of each base pose (R, o), o_T_b (4, 4) or
    (N, 4, 4) contiguous, in C (parloco_py_feet_in_base: the arithmetic of the single call)."""
    n, n_legs = targets.shape[:2]
    out = np.empty((n, n_legs, 3))
    lib.parloco_py_feet_in_base(n, n_legs, double_ptr(o_T_b), 0 if o_T_b.ndim == 2 else 16,
                                double_ptr(np.ascontiguousarray(targets)), double_ptr(out))
    return out


def _nearest_slot(joints: np.ndarray, reference, usable: np.ndarray) -> np.ndarray:
    """Per row, the usable branch slot of ``joints`` (..., B, 3) nearest ``reference`` in the
    largest wrapped angle difference (inverse_displacement's default choice)."""
    delta = joints - reference
    distance = np.max(np.abs(np.arctan2(np.sin(delta), np.cos(delta))), axis=-1)
    return np.argmin(np.where(usable, distance, np.inf), axis=-1)


def _raise_bad(status, name):
    if status == _BAD_INPUT:
        raise ValueError(f"{name} must be finite (|angle| <= 1e6 rad)")


def _fit_limits(joints: np.ndarray, limits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rule of the C kernels (templates/_leg_kernels.jinja leg_fit_limit) in numpy: each
    angle wrapped to (-pi, pi], or moved by +-2 pi into [lower, upper] when that puts it
    inside; (angles, all three inside)."""
    lower, upper = limits[0::2], limits[1::2]
    wrapped = np.pi - np.mod(np.pi - joints, 2 * np.pi)
    out = wrapped.copy()
    inside = (wrapped >= lower) & (wrapped <= upper)
    for shift in (2 * np.pi, -2 * np.pi):
        moved = wrapped + shift
        take = ~inside & (moved >= lower) & (moved <= upper)
        out = np.where(take, moved, out)
        inside |= take
    return out, np.all(inside, axis=-1)


def _reachable_branches(rows, labels, status, within, errors) -> list:
    """The Branch records of the reachable slots of one fast-path leg IK call."""
    return [_new_tuple(Branch, (rows[k], errors[k], within[k] != 0.0, labels[k], status[k] == _SINGULAR_F))
            for k in range(BRANCHES) if status[k] != _UNREACHABLE_F]


def _general_3r_ik(leg: Leg, feet: np.ndarray):
    from ._leg_general_3r import general_3r_ik_batch

    joints, residual, n_branches, status = general_3r_ik_batch(leg._general, feet)
    slots = np.arange(joints.shape[-2])
    found = slots[None, :] < n_branches[:, None]
    branch_status = np.where(found, np.where(status[:, None] == Status.SINGULAR, int(Status.SINGULAR),
                                             int(Status.OK)), int(Status.UNREACHABLE)).astype(np.intc)
    fitted, within = _fit_limits(joints, leg._c_limits)
    joints = np.where(found[..., None], fitted, np.nan)
    return joints, np.where(found, residual, np.nan), branch_status, within & found


__all__ = ["Robot", "Leg", "Branch", "BRANCHES"]
