"""quatdyn.dynamics: mass properties, attitude and 6-DOF propagation, torque-free closed forms.

Conventions (CONVENTIONS.md): quaternions scalar-first (w, x, y, z), Hamilton product; ``q_nb`` rotates body
vectors into the inertial reference frame n, v_n = q_nb ⊗ v_b ⊗ q_nb* (``q_ib`` in the 6-DOF, i the inertial
frame); ``omega_b`` is the body rate relative to that inertial frame, in body axes (rad/s) — Euler's equations hold
only for the rate relative to an inertial frame; inertia about the CG in body axes (kg·m²); SI units throughout.
The names without a frame (``q0``, ``omega0``, ``result.q``) still work and warn (DeprecationWarning).

Options of a run are a :class:`PropagationOptions` (validated once, picklable) or the same keywords given to
:func:`simulate_attitude` / :func:`simulate` directly.

Each propagation is one call into Rust. Python callables (torques, loads, events) are accepted for prototyping;
they are called several times per step with the GIL held, so such runs are much slower than the built-in models.

Examples
--------
>>> import numpy as np
>>> import quatdyn.dynamics as dyn
>>> body = dyn.MassProperties.solid_cylinder(10.0, 0.2, 1.0)
>>> res = dyn.simulate_attitude(body, [1, 0, 0, 0], [0.0, 0.0, 3.0], (0.0, 10.0), t_eval=[0.0, 10.0])
>>> np.round(res.omega_b[-1], 12)                       # a steady spin about the symmetry axis
array([0., 0., 3.])
"""

from __future__ import annotations

import functools
import math
import pathlib
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _quatdyn as _k
from ._arrays import floats
from ._pandas import WXYZ, XYZ, frame, html_table
from ._quaternion import Quaternion
from ._rotation import Rotation
from .errors import InputError, ResultFileError

__all__ = ["ATTITUDE_COLUMNS", "AttitudeResult", "EventRecord", "MassProperties", "PrincipalAxes", "PropagationOptions",
           "SixDofResult", "kinematics_accuracy", "read_attitude_result", "simulate", "simulate_attitude",
           "stop_below_radius", "torque_free_axisymmetric", "torque_free_jacobi"]

F64 = NDArray[np.float64]
_METHODS = ("rk4", "rkmk4", "rk45", "dop853")

#: Propagation options, validated once in Rust (method, rtol, atol, dt, max_step, max_steps, stabilization, t_eval,
#: max_output); keyword-only, picklable.
PropagationOptions = _k.PropagationOptions
# doctest does not look inside the native module: its class's example runs with this module's
__test__ = {"PropagationOptions": _k.PropagationOptions.__doc__ or ""}

_F = TypeVar("_F", bound=Callable[..., Any])


def _renamed(**old_to_new: str) -> Callable[[_F], _F]:
    """Accepts the old keyword names (without their frame) as deprecated aliases of the new ones."""

    def wrap(f: _F) -> _F:
        @functools.wraps(f)
        def inner(*args: Any, **kw: Any) -> Any:
            for old, new in old_to_new.items():
                if old in kw:
                    if new in kw:
                        raise TypeError(f"{f.__name__}() got both `{old}` and its new name `{new}`")
                    warnings.warn(f"`{old}` is deprecated; use `{new}`", DeprecationWarning, stacklevel=2)
                    kw[new] = kw.pop(old)
            return f(*args, **kw)

        return inner  # type: ignore[return-value]

    return wrap


def _deprecated_alias(new: str) -> property:
    def get(self: Any) -> Any:
        warnings.warn(f"`.q` is deprecated; use `.{new}`", DeprecationWarning, stacklevel=2)
        return getattr(self, new)

    return property(get, doc=f"Deprecated alias of ``{new}``.")


def _vec(x: ArrayLike, n: int, name: str) -> F64:
    a = floats(x, name)
    if a.shape != (n,):
        raise InputError(f"Expected `{name}` to have shape ({n},), got {a.shape}.")
    if not np.all(np.isfinite(a)):
        raise InputError(f"`{name}` contains NaN or infinity.")
    return a


def _quat_wxyz(q: Any, name: str = "q0") -> F64:
    if isinstance(q, Quaternion):
        q = np.concatenate([np.atleast_1d(q.scalar), q.vector])
    a = _vec(q, 4, name)
    n = float(np.linalg.norm(a))
    if n == 0.0:
        raise InputError(f"`{name}` has zero norm.")
    return a / n


def _rad(x: float, deg: bool) -> float:
    return math.radians(x) if deg else float(x)


@dataclass(frozen=True)
class PrincipalAxes:
    """Principal moments (ascending, kg·m²) and the rotation q_bp from principal to body axes.

    ``axes_b[:, k]`` is principal axis k in body axes; J_b = axes_b @ diag(moments) @ axes_b.T.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> pa = dyn.MassProperties(1.0, inertia_cg_b=np.diag([3.0, 1.0, 2.0])).principal_axes()
    >>> pa.moments, np.round(np.abs(pa.axes_b), 12)
    (array([1., 2., 3.]), array([[0., 0., 1.],
           [1., 0., 0.],
           [0., 1., 0.]]))
    """

    moments: F64
    q_bp: Quaternion
    axes_b: F64


class MassProperties:
    """Mass (kg), centre of gravity ``cg_b`` (m) and inertia about the CG ``inertia_cg_b`` (kg·m²) in one body frame.

    ``a + b`` combines parts (parallel-axis theorem), ``a - b`` removes a cut-out, ``placed`` moves/rotates a part
    into another frame. Primitives are built in a local frame with the symmetry axis +z. Every constructor validates
    the result (positive mass; symmetric, positive semi-definite inertia obeying the triangle inequality).

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> body = dyn.MassProperties.solid_cylinder(10.0, 0.5, 2.0)
    >>> tip = dyn.MassProperties.point_mass(1.0, [0.0, 0.0, 1.0])
    >>> both = body + tip
    >>> both.mass, both.cg_b
    (11.0, array([0.        , 0.        , 0.09090909]))
    """

    __slots__ = {"_core": None, "_cg": None, "_j": None,
                 "frame": "The name of the frame the part is expressed in; parts combine only in the same frame."}

    def __init__(self, mass: float, cg_b: ArrayLike = (0.0, 0.0, 0.0), inertia_cg_b: ArrayLike | None = None, *,
                 frame: str = "body") -> None:
        j = np.zeros((3, 3)) if inertia_cg_b is None else np.asarray(inertia_cg_b, dtype=np.float64)
        if j.shape != (3, 3):
            raise InputError(f"Expected `inertia_cg_b` to have shape (3, 3), got {j.shape}.")
        cg = _vec(cg_b, 3, "cg_b")
        self._set(_k.MassPropertiesCore(float(mass), cg.tolist(), j.tolist()))
        self.frame = frame

    def _set(self, core: Any) -> None:
        self._core = core
        self._cg = np.array(core.cg_b, dtype=np.float64)
        self._j = np.array(core.inertia_cg_b, dtype=np.float64)
        self._cg.flags.writeable = False
        self._j.flags.writeable = False

    @classmethod
    def _wrap(cls, core: Any, frame: str) -> MassProperties:
        obj = cls.__new__(cls)
        obj._set(core)
        obj.frame = frame
        return obj

    def __reduce__(self) -> tuple[Any, tuple[Any, str]]:
        return (MassProperties._wrap, (self._core, self.frame))

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, MassProperties) and other.frame == self.frame and other.mass == self.mass
                and np.array_equal(other._cg, self._cg) and np.array_equal(other._j, self._j))

    __hash__ = None  # type: ignore[assignment]

    @property
    def mass(self) -> float:
        """The mass (kg)."""
        return float(self._core.mass)

    @property
    def cg_b(self) -> F64:
        """The centre of gravity in the part's frame (m), read-only."""
        return self._cg

    @property
    def inertia_cg_b(self) -> F64:
        """The inertia tensor about the CG in the part's frame axes (kg·m²), read-only."""
        return self._j

    def __repr__(self) -> str:
        pa = self.principal_axes()
        return (f"MassProperties(mass={self.mass:.6g} kg, cg_b={np.array2string(self._cg, precision=6)} m, "
                f"principal moments={np.array2string(pa.moments, precision=6)} kg m^2, frame={self.frame!r})")

    def _same_frame(self, other: MassProperties) -> None:
        if not isinstance(other, MassProperties):
            raise TypeError(f"can only combine MassProperties, not {type(other).__name__}")
        if other.frame != self.frame:
            raise InputError(f"parts are in different frames ({self.frame!r} and {other.frame!r}); place them first")

    def __add__(self, other: MassProperties) -> MassProperties:
        self._same_frame(other)
        return MassProperties._wrap(_k.MassPropertiesCore.combine([self._core, other._core]), self.frame)

    def __sub__(self, other: MassProperties) -> MassProperties:
        self._same_frame(other)
        return MassProperties._wrap(self._core.subtract(other._core), self.frame)

    @staticmethod
    def sum(parts: Sequence[MassProperties]) -> MassProperties:
        """All the parts combined (parallel-axis theorem); they must be in the same frame.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> parts = [dyn.MassProperties.point_mass(1.0, [x, 0.0, 0.0]) for x in (-1.0, 1.0)]
        >>> total = dyn.MassProperties.sum(parts)
        >>> total.mass, total.inertia_cg_b.diagonal()
        (2.0, array([0., 2., 2.]))
        """
        if not parts:
            raise InputError("no parts to combine")
        for p in parts[1:]:
            parts[0]._same_frame(p)
        return MassProperties._wrap(_k.MassPropertiesCore.combine([p._core for p in parts]), parts[0].frame)

    def placed(self, q_ab: Any = (1.0, 0.0, 0.0, 0.0), origin_a: ArrayLike = (0.0, 0.0, 0.0), *,
               frame: str = "body") -> MassProperties:
        """This part expressed in frame ``frame`` (a): q_ab rotates this part's axes into a (scalar-first or a
        ``Quaternion``), ``origin_a`` is where this part's origin sits in a (m).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> rod = dyn.MassProperties.solid_cylinder(1.0, 0.01, 1.0, frame="rod")        # axis along the rod's z
        >>> q = [np.cos(np.pi / 4), 0.0, np.sin(np.pi / 4), 0.0]                       # rod z → body x
        >>> on_body = rod.placed(q, [0.0, 0.0, 2.0])
        >>> on_body.frame, on_body.cg_b, np.round(on_body.inertia_cg_b.diagonal(), 6)
        ('body', array([0., 0., 2.]), array([5.0000e-05, 8.3358e-02, 8.3358e-02]))
        """
        q = _quat_wxyz(q_ab, "q_ab")
        return MassProperties._wrap(self._core.placed(q.tolist(), _vec(origin_a, 3, "origin_a").tolist()), frame)

    def translated(self, offset: ArrayLike) -> MassProperties:
        """The same part moved by ``offset`` (m) in its own frame.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> dyn.MassProperties.solid_sphere(1.0, 0.1).translated([1.0, 0.0, 0.0]).cg_b
        array([1., 0., 0.])
        """
        return self.placed((1.0, 0.0, 0.0, 0.0), offset, frame=self.frame)

    def inertia_about(self, point_b: ArrayLike) -> F64:
        """Inertia tensor about a point of the body frame (parallel-axis theorem), kg·m².

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> ball = dyn.MassProperties.solid_sphere(2.0, 0.5)
        >>> ball.inertia_about([0.0, 0.0, 1.0]).diagonal()             # 2/5 m r² + m d² about x and y
        array([2.2, 2.2, 0.2])
        """
        return np.array(self._core.inertia_about(_vec(point_b, 3, "point_b").tolist()))

    def principal_axes(self, rel_tol: float = 1e-9) -> PrincipalAxes:
        """Principal moments ascending and axes as a right-handed rotation; moments within ``rel_tol`` of each
        other are treated as equal and their axes chosen deterministically (see the Rust docs).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> j = np.array([[2.0, 0.5, 0.0], [0.5, 2.0, 0.0], [0.0, 0.0, 1.0]])
        >>> dyn.MassProperties(1.0, inertia_cg_b=j).principal_axes().moments
        array([1. , 1.5, 2.5])
        """
        moments, q = _k.mp_principal(self._j.tolist(), float(rel_tol))
        quat = Quaternion(np.array(q))
        return PrincipalAxes(np.array(moments), quat, Rotation.from_quat(q, scalar_first=True).as_matrix())

    # primitives ------------------------------------------------------------------------------------------------
    @classmethod
    def _prim(cls, kind: str, params: Sequence[float], frame: str) -> MassProperties:
        return cls._wrap(_k.MassPropertiesCore.primitive(kind, [float(p) for p in params]), frame)

    @classmethod
    def point_mass(cls, mass: float, position: ArrayLike = (0.0, 0.0, 0.0), *, frame: str = "body") -> MassProperties:
        """A point mass at ``position`` (m): no inertia about its own CG.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> p = dyn.MassProperties.point_mass(2.0, [1.0, 0.0, 0.0])
        >>> p.cg_b, p.inertia_about([0.0, 0.0, 0.0]).diagonal()
        (array([1., 0., 0.]), array([0., 2., 2.]))
        """
        return cls._prim("point_mass", [mass, *_vec(position, 3, "position")], frame)

    @classmethod
    def solid_sphere(cls, mass: float, radius: float, *, frame: str = "body") -> MassProperties:
        """I = 2/5 m r² (Meriam & Kraige, Dynamics, Table D/4).

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> dyn.MassProperties.solid_sphere(5.0, 0.2).inertia_cg_b.diagonal()
        array([0.08, 0.08, 0.08])
        """
        return cls._prim("solid_sphere", [mass, radius], frame)

    @classmethod
    def spherical_shell(cls, mass: float, radius: float, *, frame: str = "body") -> MassProperties:
        """Thin shell, I = 2/3 m r².

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> np.round(dyn.MassProperties.spherical_shell(3.0, 1.0).inertia_cg_b.diagonal(), 12)
        array([2., 2., 2.])
        """
        return cls._prim("spherical_shell", [mass, radius], frame)

    @classmethod
    def solid_cylinder(cls, mass: float, radius: float, length: float, *, frame: str = "body") -> MassProperties:
        """Centred at the origin, axis z: I_zz = m r²/2, I_xx = m(3r² + L²)/12.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> np.round(dyn.MassProperties.solid_cylinder(12.0, 1.0, 2.0).inertia_cg_b.diagonal(), 12)
        array([7., 7., 6.])
        """
        return cls._prim("solid_cylinder", [mass, radius, length], frame)

    @classmethod
    def thin_disk(cls, mass: float, radius: float, *, frame: str = "body") -> MassProperties:
        """A thin disk centred at the origin in the x-y plane: I_zz = m r²/2, I_xx = I_yy = m r²/4.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> dyn.MassProperties.thin_disk(4.0, 1.0).inertia_cg_b.diagonal()
        array([1., 1., 2.])
        """
        return cls._prim("thin_disk", [mass, radius], frame)

    @classmethod
    def solid_cone(cls, mass: float, base_radius: float, height: float, *, frame: str = "body") -> MassProperties:
        """Apex at the origin, base at z = h.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> cone = dyn.MassProperties.solid_cone(10.0, 1.0, 4.0)
        >>> cone.cg_b, np.round(cone.inertia_cg_b.diagonal(), 12)      # CG at ¾ h; I_xx = 3/80 m (4r² + h²), I_zz = 3/10 m r²
        (array([0., 0., 3.]), array([7.5, 7.5, 3. ]))
        """
        return cls._prim("solid_cone", [mass, base_radius, height], frame)

    @classmethod
    def conical_shell(cls, mass: float, base_radius: float, height: float, *, frame: str = "body") -> MassProperties:
        """Thin lateral surface without base, apex at the origin, rim at z = h.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> shell = dyn.MassProperties.conical_shell(6.0, 1.0, 3.0)
        >>> shell.cg_b, np.round(shell.inertia_cg_b[2, 2], 12)          # CG at ⅔ h; I_zz = ½ m r²
        (array([0., 0., 2.]), np.float64(3.0))
        """
        return cls._prim("conical_shell", [mass, base_radius, height], frame)

    @classmethod
    def conical_frustum_shell(cls, mass: float, half_angle: float, s1: float, s2: float, *, deg: bool = False,
                              frame: str = "body") -> MassProperties:
        """Conical surface between slant distances s1 < s2 from the (virtual) apex at the origin.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> whole = dyn.MassProperties.conical_shell(1.0, 1.0, np.sqrt(3.0))         # half-angle 30°, slant 2
        >>> same = dyn.MassProperties.conical_frustum_shell(1.0, 30.0, 0.0, 2.0, deg=True)
        >>> bool(np.allclose(whole.inertia_cg_b, same.inertia_cg_b)), bool(np.allclose(whole.cg_b, same.cg_b))
        (True, True)
        """
        return cls._prim("conical_frustum_shell", [mass, _rad(half_angle, deg), s1, s2], frame)

    @classmethod
    def conical_shell_patch(cls, areal_density: float, half_angle: float, s1: float, s2: float, phi1: float,
                            phi2: float, *, deg: bool = False, frame: str = "body") -> MassProperties:
        """A window cut from a conical shell: slant s ∈ [s1, s2], azimuth φ ∈ [φ1, φ2] from +x towards +y;
        ``areal_density`` in kg/m²; ``deg`` applies to the half-angle and the azimuths.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> full = dyn.MassProperties.conical_frustum_shell(1.0, 30.0, 1.0, 2.0, deg=True)
        >>> density = 1.0 / (np.pi * np.sin(np.radians(30.0)) * (2.0**2 - 1.0**2))     # kg/m² of that frustum
        >>> half = dyn.MassProperties.conical_shell_patch(density, 30.0, 1.0, 2.0, -90.0, 90.0, deg=True)
        >>> round(half.mass, 12), bool(half.cg_b[0] > 0)                           # the +x half: CG off the axis
        (0.5, True)
        """
        return cls._prim("conical_shell_patch",
                         [areal_density, _rad(half_angle, deg), s1, s2, _rad(phi1, deg), _rad(phi2, deg)], frame)

    @classmethod
    def spherical_shell_zone(cls, areal_density: float, radius: float, theta1: float, theta2: float, *,
                             deg: bool = False, frame: str = "body") -> MassProperties:
        """Zone of a thin spherical shell between polar angles θ1 < θ2 from +z (a nose cap for θ1 = 0).

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> cap = dyn.MassProperties.spherical_shell_zone(1.0, 1.0, 0.0, 90.0, deg=True)     # a hemisphere, 1 kg/m²
        >>> round(cap.mass / (2 * np.pi), 12), np.round(cap.cg_b, 12)                    # CG at r/2
        (1.0, array([0. , 0. , 0.5]))
        """
        return cls._prim("spherical_shell_zone", [areal_density, radius, _rad(theta1, deg), _rad(theta2, deg)],
                         frame)

    @classmethod
    def from_mass_elements(cls, masses: ArrayLike, points: ArrayLike, *, frame: str = "body") -> MassProperties:
        """Seed 001's inertia integral M = Σ((xᵀx)I − xxᵀ)mᵢ over mass elements (mᵢ, xᵢ), x from the CG: use it
        with quadrature or Monte Carlo samples of any density to check a closed form.

        Examples
        --------
        >>> import numpy as np
        >>> import quatdyn.dynamics as dyn
        >>> pts = np.random.default_rng(0).uniform(-0.5, 0.5, (200000, 3))                 # a 1 m cube by Monte Carlo
        >>> mc = dyn.MassProperties.from_mass_elements(np.full(len(pts), 1.0 / len(pts)), pts)
        >>> np.round(mc.inertia_cg_b.diagonal(), 2)                                    # closed form m a²/6 = 0.1667
        array([0.17, 0.17, 0.17])
        """
        return cls._wrap(_k.MassPropertiesCore.from_elements(np.asarray(masses, dtype=np.float64),
                                                              np.asarray(points, dtype=np.float64)), frame)


def _inertia(inertia: Any) -> F64:
    if isinstance(inertia, MassProperties):
        return np.array(inertia.inertia_cg_b)
    j = floats(inertia, "inertia")
    if j.shape == (3,):
        j = np.diag(j)
    if j.shape != (3, 3):
        raise InputError(f"Expected `inertia` to have shape (3, 3) or (3,) (principal moments), got {j.shape}.")
    return np.ascontiguousarray(j)


def _events(events: Sequence[Callable[..., float]]) -> list[tuple[Callable[..., float], int, bool]]:
    out = []
    for e in events:
        if not callable(e):
            raise TypeError("events must be callables g(t, y) with optional attributes `terminal`, `direction`")
        d = getattr(e, "direction", 0)
        out.append((e, int(np.sign(d)), bool(getattr(e, "terminal", False))))
    return out


#: the largest kinematics-accuracy comparison (steps)
_ACCURACY_MAX_STEPS = 10_000_000


def _options(options: Any, t_eval: ArrayLike | None, **kw: Any) -> Any:
    """The run's :class:`PropagationOptions`: ``options`` as given, else built from the keywords (validated in
    Rust: the one place an option is defined)."""
    if options is not None:
        if not isinstance(options, PropagationOptions):
            raise InputError(f"`options` must be a PropagationOptions, got {type(options).__name__}")
        return options
    if not isinstance(kw["method"], str):  # None would silently mean the default
        raise InputError(f"`method` must be one of {', '.join(_METHODS)}, got {kw['method']!r}")
    te = None if t_eval is None else np.ascontiguousarray(t_eval, dtype=np.float64)
    return PropagationOptions(t_eval=te, **kw)


def _span(t_span: Sequence[float]) -> tuple[float, float]:
    if len(t_span) != 2:
        raise InputError("`t_span` must be (t_start, t_end)")
    return float(t_span[0]), float(t_span[1])


@dataclass
class EventRecord:
    """A located event: which event (index into ``events``), when, and the state there.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> def spin_past_half_turn(t, y):
    ...     return t - 2.0
    >>> spin_past_half_turn.terminal = True
    >>> res = dyn.simulate_attitude([1.0, 1.0, 1.0], [1, 0, 0, 0], [0.0, 0.0, 1.0], (0.0, 10.0),
    ...                             events=[spin_past_half_turn])
    >>> ev = res.events[0]
    >>> ev.index, round(ev.t, 9), res.terminated_by
    (0, 2.0, 0)
    """

    index: int
    t: float
    y: F64


@dataclass
class AttitudeResult:
    """Output of :func:`simulate_attitude`: ``t`` (N,), ``q_nb`` (N, 4) scalar-first body → inertial reference
    frame n as integrated (its norm shows the integrator's drift), ``omega_b`` (N, 3) the body rate relative to n
    in body axes, ``energy`` (N,) J, ``momentum_ref`` (N, 3) kg·m²/s in n, and the located ``events``.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([1.0, 1.0, 1.0], [1, 0, 0, 0], [0.0, 0.0, 0.5], (0.0, 2.0), t_eval=[0.0, 1.0, 2.0])
    >>> res.t, np.round(res.q_nb[-1], 9)                            # 1 rad about z after 2 s
    (array([0., 1., 2.]), array([0.87758256, 0.        , 0.        , 0.47942554]))
    """

    t: F64
    q_nb: F64
    omega_b: F64
    energy: F64
    momentum_ref: F64
    events: list[EventRecord] = field(default_factory=list)
    terminated_by: int | None = None
    nfev: int = 0
    n_steps: int = 0
    n_rejected: int = 0

    def to_pandas(self) -> Any:
        """One row per sample: ``t`` (s), ``q_nb_w…z``, ``omega_b_x…z`` (rad/s), ``energy`` (J),
        ``momentum_ref_x…z`` (kg·m²/s); units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> df = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0]).to_pandas()
        >>> list(df.columns[:5]), df.attrs["units"]["energy"]
        (['t', 'q_nb_w', 'q_nb_x', 'q_nb_y', 'q_nb_z'], 'J')
        """
        return frame([("t", self.t, "s", None), ("q_nb", self.q_nb, "1", WXYZ), ("omega_b", self.omega_b, "rad/s", XYZ),
                      ("energy", self.energy, "J", None), ("momentum_ref", self.momentum_ref, "kg·m²/s", XYZ)],
                     "AttitudeResult.to_pandas", frames="q_nb: body → reference n; omega_b: body rate relative to n, "
                     "in body axes; momentum_ref: in n")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span, the final state and the drifts the integrator left (‖q‖ − 1, energy)."""
        norm = np.linalg.norm(self.q_nb, axis=1)
        rows = [("samples", float(len(self.t)), ""), ("t", self.t[[0, -1]], "s"), ("final q_nb", self.q_nb[-1], "1"),
                ("final omega_b", self.omega_b[-1], "rad/s"), ("max |‖q‖ − 1|", float(np.max(np.abs(norm - 1))), "1"),
                ("energy drift", float(self.energy[-1] - self.energy[0]), "J"), ("steps", float(self.n_steps), "")]
        return html_table(f"<b>AttitudeResult</b>: {len(self.events)} events", rows)

    q = _deprecated_alias("q_nb")

    @property
    def quaternion(self) -> Quaternion:
        """``q_nb`` as a :class:`quatdyn.Quaternion` array (scalar first), for the quaternion algebra."""
        return Quaternion(self.q_nb)

    @property
    def q_norm_error(self) -> F64:
        """‖q_nb‖ − 1 at each sample: the integrator's drift off the unit sphere."""
        return np.linalg.norm(self.q_nb, axis=1) - 1.0

    def to_parquet(self, path: Any, inertia: Any = None, name: str = "attitude") -> pathlib.Path:
        """Writes the run as Parquet (columns in :data:`ATTITUDE_COLUMNS`, units and conventions in the
        metadata, the inertia tensor when given) for ``quatdyn view``; returns the path.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> import quatdyn.dynamics as dyn
        >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0])
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = res.to_parquet(pathlib.Path(d) / "spin.parquet", inertia=[1.0, 2.0, 3.0])
        ...     back, inertia = dyn.read_attitude_result(path)
        >>> bool((back.q_nb == res.q_nb).all()), inertia.diagonal()
        (True, array([1., 2., 3.]))
        """
        import json

        from ._files import write_parquet

        data = np.column_stack([self.t, self.q_nb, self.omega_b, self.energy, self.momentum_ref])
        meta = {"quatdyn.kind": "attitude", "quatdyn.case": name,
                "quatdyn.units": json.dumps({n: u for n, u, _ in ATTITUDE_COLUMNS}),
                "quatdyn.conventions": json.dumps({
                    "quaternion": "Hamilton product, scalar-first (w, x, y, z); q_rb rotates body vectors into the "
                    "reference frame: v_ref = q_rb * v_b * conj(q_rb)", "units": "SI"}),
                "quatdyn.integrator": json.dumps({"n_steps": self.n_steps, "n_rejected": self.n_rejected,
                                                  "nfev": self.nfev})}
        if inertia is not None:
            meta["quatdyn.inertia_b"] = json.dumps(_inertia(inertia).tolist())
        p = pathlib.Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        return write_parquet(p, ((n, u, d, np.ascontiguousarray(data[:, i]))
                                 for i, (n, u, d) in enumerate(ATTITUDE_COLUMNS)), meta)


#: (name, unit, description) of the columns :meth:`AttitudeResult.to_parquet` writes.
ATTITUDE_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("t", "s", "time"),
    ("qw_rb", "1", "attitude q_rb (body -> reference), scalar part, as integrated"),
    ("qx_rb", "1", "attitude q_rb, x"), ("qy_rb", "1", "attitude q_rb, y"), ("qz_rb", "1", "attitude q_rb, z"),
    ("wx_b", "rad/s", "body rate about x_b relative to the (inertial) reference frame, in b"),
    ("wy_b", "rad/s", "body rate about y_b"), ("wz_b", "rad/s", "body rate about z_b"),
    ("energy", "J", "rotational kinetic energy"),
    ("hx_ref", "kg m^2/s", "angular momentum about the CG in the reference frame, x"),
    ("hy_ref", "kg m^2/s", "angular momentum, y"), ("hz_ref", "kg m^2/s", "angular momentum, z"),
)


def read_attitude_result(path: Any) -> tuple[AttitudeResult, F64 | None]:
    """Reads :meth:`AttitudeResult.to_parquet` back: the result and the inertia tensor (None if not saved).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 0.0, 0.0], (0.0, 1.0), t_eval=[0.0, 1.0])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back, inertia = dyn.read_attitude_result(res.to_parquet(pathlib.Path(d) / "spin.parquet"))
    >>> back.t, inertia is None
    (array([0., 1.]), True)
    """
    import json

    from ._files import read_parquet

    p = pathlib.Path(path)
    table, meta = read_parquet(p)
    if meta.get("quatdyn.kind") != "attitude":
        raise ResultFileError(f"{p} is not a quatdyn attitude result (no quatdyn.kind = attitude metadata)", path=str(p))
    missing = [n for n, _, _ in ATTITUDE_COLUMNS if n not in table.column_names]
    if missing:
        raise ResultFileError(f"{p} lacks the columns {', '.join(missing)}", path=str(p))
    if table.num_rows < 2:
        raise ResultFileError(f"{p} holds {table.num_rows} samples: a result needs at least two", path=str(p))
    col = {n: table.column(n).to_numpy() for n, _, _ in ATTITUDE_COLUMNS}
    for n, arr in col.items():
        if not np.isfinite(arr).any():
            raise ResultFileError(f"{p}: column {n!r} holds no finite value", path=str(p))

    def stack(*names: str) -> F64:
        return np.ascontiguousarray(np.column_stack([col[n] for n in names]))

    from ._files import meta_json

    work = meta_json(meta, "quatdyn.integrator", p, {})
    inertia_list = meta_json(meta, "quatdyn.inertia_b", p, None)
    try:
        nfev, n_steps, n_rejected = (int(work.get(k, 0)) for k in ("nfev", "n_steps", "n_rejected"))
        inertia = None if inertia_list is None else np.array(inertia_list, dtype=np.float64).reshape(3, 3)
    except (AttributeError, TypeError, ValueError):
        raise ResultFileError(f"{p}: the integrator or inertia metadata is damaged", path=str(p)) from None
    res = AttitudeResult(col["t"], stack("qw_rb", "qx_rb", "qy_rb", "qz_rb"), stack("wx_b", "wy_b", "wz_b"),
                         np.ascontiguousarray(col["energy"]), stack("hx_ref", "hy_ref", "hz_ref"),
                         nfev=nfev, n_steps=n_steps, n_rejected=n_rejected)
    return res, inertia


def _energy_momentum(j: F64, q: F64, w: F64) -> tuple[F64, F64]:
    h_b = w @ j.T
    energy = 0.5 * np.einsum("ij,ij->i", w, h_b)
    momentum = _k.q_rotate(np.ascontiguousarray(q), np.ascontiguousarray(h_b), False)
    return energy, np.asarray(momentum)


@_renamed(q0="q0_nb", omega0="omega0_b")
def simulate_attitude(inertia: Any, q0_nb: Any, omega0_b: ArrayLike, t_span: Sequence[float], *,
                      torque: ArrayLike | Callable[[float, F64, F64], ArrayLike] | None = None,
                      torque_frame: str = "body", method: str = "dop853", rtol: float = 1e-9, atol: float = 1e-12,
                      dt: float | None = None, stabilization: float = 1.0, t_eval: ArrayLike | None = None,
                      events: Sequence[Callable[[float, F64], float]] = (), max_step: float = math.inf,
                      max_steps: int = 50_000_000, max_output: int = 20_000_000,
                      options: Any = None) -> AttitudeResult:
    """Propagates Euler's equations and q̇ = ½ q ⊗ (s, ω_b) with the stabilizing scalar s (gain ``stabilization``,
    1/s; 0 disables it).

    ``inertia`` (3, 3) about the CG in body axes, (3,) principal moments, or a :class:`MassProperties`; ``q0_nb``
    scalar-first body → inertial reference frame n (normalized); ``omega0_b`` body rates relative to n (rad/s).
    ``torque``: None, a constant 3-vector (in body axes, or in the reference frame with
    ``torque_frame="reference"``), or a callable ``torque(t, q_nb, omega_b) -> (3,)`` in body axes (slow path).
    ``method``: "rk4" or "rkmk4" (fixed step ``dt``; rkmk4 keeps ‖q‖ = 1 by construction), "rk45" or "dop853"
    (adaptive, ``rtol``/``atol``; dense output at ``t_eval``). ``events``: callables g(t, y) on the state
    y = [q_nb, ω_b] with optional ``terminal`` and ``direction`` attributes, as in scipy. ``options``: a
    :class:`PropagationOptions` instead of the separate keywords. Ctrl-C stops a long run (KeyboardInterrupt);
    a run that would keep more than ``max_output`` samples stops with an IntegrationError.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate_attitude([2.0, 3.0, 4.0], [1, 0, 0, 0], [0.3, 0.2, 1.5], (0.0, 100.0), rtol=1e-12)
    >>> np.round(res.omega_b[-1], 6)                                # body rates at 100 s (rad/s)
    array([ 0.145917, -0.362782,  1.488505])
    >>> bool(abs(res.energy[-1] - res.energy[0]) < 1e-11)           # energy kept (J)
    True
    """
    j = _inertia(inertia)
    span = _span(t_span)
    opts = _options(options, t_eval, method=method, rtol=rtol, atol=atol, dt=dt, max_step=max_step,
                    max_steps=max_steps, stabilization=stabilization, max_output=max_output)
    y0 = np.concatenate([_quat_wxyz(q0_nb, "q0_nb"), _vec(omega0_b, 3, "omega0_b")])
    kw: dict[str, Any] = {}
    if callable(torque):
        kw["torque_fn"] = torque
    elif torque is not None:
        if torque_frame not in ("body", "reference"):
            raise InputError("`torque_frame` must be 'body' or 'reference'")
        kw["torque_b" if torque_frame == "body" else "torque_ref"] = _vec(torque, 3, "torque")
    t, y, ev, term, (nfev, nst, nrej) = _k.propagate_attitude(j, y0, span, opts, events=_events(events), **kw)
    q, w = np.ascontiguousarray(y[:, :4]), np.ascontiguousarray(y[:, 4:])
    energy, momentum = _energy_momentum(j, q, w)
    return AttitudeResult(t, q, w, energy, momentum, [EventRecord(i, ti, yi) for i, ti, yi in ev], term, nfev, nst,
                          nrej)


@dataclass
class SixDofResult:
    """Output of :func:`simulate`: ``t`` (N,), ``r_i`` and ``v_i`` (N, 3) in the inertial frame (m, m/s),
    ``q_ib`` (N, 4) scalar-first body → inertial, ``omega_b`` (N, 3) the body rate relative to the inertial frame
    in body axes, ``y`` the raw (N, 13) state, ``events``.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [10.0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 2.0),
    ...                    gravity=[0.0, 0.0, -9.80665], t_eval=[0.0, 2.0])
    >>> res.r_i[-1]                                                 # 20 m downrange, ½ g t² lower
    array([20.    ,  0.    , 80.3867])
    """

    t: F64
    r_i: F64
    v_i: F64
    q_ib: F64
    omega_b: F64
    y: F64
    events: list[EventRecord] = field(default_factory=list)
    terminated_by: int | None = None
    nfev: int = 0
    n_steps: int = 0
    n_rejected: int = 0

    def to_pandas(self) -> Any:
        """One row per sample: ``t`` (s), ``r_i_x…z`` (m), ``v_i_x…z`` (m/s), ``q_ib_w…z``, ``omega_b_x…z``
        (rad/s); units in ``.attrs['units']``. Needs pandas.

        Examples
        --------
        >>> import quatdyn.dynamics as dyn
        >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [10.0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 2.0),
        ...                    gravity=[0.0, 0.0, -9.80665], t_eval=[0.0, 1.0, 2.0])
        >>> df = res.to_pandas()
        >>> df.shape, df.attrs["units"]["v_i_z"]
        ((3, 14), 'm/s')
        """
        return frame([("t", self.t, "s", None), ("r_i", self.r_i, "m", XYZ), ("v_i", self.v_i, "m/s", XYZ),
                      ("q_ib", self.q_ib, "1", WXYZ), ("omega_b", self.omega_b, "rad/s", XYZ)],
                     "SixDofResult.to_pandas", frames="r_i, v_i: inertial frame i; q_ib: body → i; omega_b: body "
                     "rate relative to i, in body axes")

    def _repr_html_(self) -> str:
        """Jupyter's view: the span and the final state."""
        rows = [("samples", float(len(self.t)), ""), ("t", self.t[[0, -1]], "s"), ("final r_i", self.r_i[-1], "m"),
                ("final v_i", self.v_i[-1], "m/s"), ("final q_ib", self.q_ib[-1], "1"),
                ("final omega_b", self.omega_b[-1], "rad/s"), ("steps", float(self.n_steps), "")]
        return html_table(f"<b>SixDofResult</b>: {len(self.events)} events", rows)

    q = _deprecated_alias("q_ib")


def stop_below_radius(radius: float) -> Callable[[float, F64], float]:
    """A terminal event for :func:`simulate`: ‖r_i‖ falls to ``radius`` (m) — e.g. impact on a spherical Earth.

    Events are found from a sign change of g between accepted steps, as in scipy's ``solve_ivp``: an adaptive
    step on a smooth trajectory can be long enough to cross the radius and come back, so bound ``max_step``.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.simulate(1.0, [1.0, 1.0, 1.0], [0, 0, 100.0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], (0.0, 100.0),
    ...                    gravity=[0.0, 0.0, -9.80665], events=[dyn.stop_below_radius(50.0)], max_step=1.0)
    >>> round(float(res.t[-1]), 4), res.terminated_by                # √(2·50 m/g) = 3.1933 s to fall 50 m
    (3.1933, 0)
    """

    def g(t: float, y: F64) -> float:
        return float(math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) - radius)

    g.terminal = True  # type: ignore[attr-defined]
    g.direction = -1  # type: ignore[attr-defined]
    return g


@_renamed(r0="r0_i", v0="v0_i", q0="q0_ib", omega0="omega0_b")
def simulate(mass: float, inertia: Any, r0_i: ArrayLike, v0_i: ArrayLike, q0_ib: Any, omega0_b: ArrayLike,
             t_span: Sequence[float], *, mu: float | None = None, gravity: ArrayLike | None = None,
             force_b: ArrayLike | None = None, force_i: ArrayLike | None = None, torque_b: ArrayLike | None = None,
             loads: Callable[[float, F64], tuple[ArrayLike, ArrayLike]] | None = None, method: str = "dop853",
             rtol: float = 1e-9, atol: float = 1e-9, dt: float | None = None, stabilization: float = 1.0,
             t_eval: ArrayLike | None = None, events: Sequence[Callable[[float, F64], float]] = (),
             max_step: float = math.inf, max_steps: int = 50_000_000, max_output: int = 20_000_000,
             options: Any = None) -> SixDofResult:
    """Full 6-DOF of a constant-mass rigid body in an inertial frame i.

    State y = [r_i (3), v_i (3), q_ib (4, body → inertial), ω_b (3, relative to i)]. Loads add up: point-mass
    gravity ``mu`` (m³/s², e.g. 3.986004418e14 for the Earth), uniform ``gravity`` (m/s², inertial axes),
    constant ``force_b`` (body axes), ``force_i`` (inertial axes) and ``torque_b`` (about the CG, body axes), and
    an optional callable ``loads(t, y) -> (force_i, torque_b)`` (slow path). Events as in
    :func:`simulate_attitude`, on the 13-state; :func:`stop_below_radius` makes an impact event.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> r0 = [6778137.0, 0.0, 0.0]                                  # a circular orbit at 400 km
    >>> v0 = [0.0, float(np.sqrt(3.986004418e14 / 6778137.0)), 0.0]
    >>> res = dyn.simulate(500.0, [100.0, 120.0, 80.0], r0, v0, [1, 0, 0, 0], [0.0, 0.0, 0.01], (0.0, 5400.0),
    ...                    mu=3.986004418e14, rtol=1e-11, atol=1e-6)
    >>> bool(abs(np.linalg.norm(res.r_i, axis=1) - 6778137.0).max() < 1e-3)   # the radius kept to 1 mm
    True
    """
    j = _inertia(inertia)
    span = _span(t_span)
    opts = _options(options, t_eval, method=method, rtol=rtol, atol=atol, dt=dt, max_step=max_step,
                    max_steps=max_steps, stabilization=stabilization, max_output=max_output)
    y0 = np.concatenate([_vec(r0_i, 3, "r0_i"), _vec(v0_i, 3, "v0_i"), _quat_wxyz(q0_ib, "q0_ib"),
                         _vec(omega0_b, 3, "omega0_b")])
    kw: dict[str, Any] = {}
    for name, val in (("gravity_i", gravity), ("force_b", force_b), ("force_i", force_i), ("torque_b", torque_b)):
        if val is not None:
            kw[name] = _vec(val, 3, name)
    if loads is not None:
        if not callable(loads):
            raise TypeError("`loads` must be a callable loads(t, y) -> (force_i, torque_b)")
        kw["loads_fn"] = loads
    t, y, ev, term, (nfev, nst, nrej) = _k.propagate_sixdof(float(mass), j, y0, span, opts, mu=mu,
                                                           events=_events(events), **kw)
    return SixDofResult(t, y[:, 0:3], y[:, 3:6], y[:, 6:10], y[:, 10:13], y,
                        [EventRecord(i, ti, yi) for i, ti, yi in ev], term, nfev, nst, nrej)


@_renamed(q0="q0_nb")
def torque_free_axisymmetric(i_t: float, i_a: float, omega0_b: ArrayLike, q0_nb: Any, t: ArrayLike) -> dict[str, Any]:
    """Closed-form torque-free motion of an axisymmetric body (symmetry axis = body z).

    Returns ``q_nb`` (N, 4; also under the old key ``q``) and ``omega_b`` (N, 3) at times ``t``, the body-frame precession rate
    λ = (I_a − I_t)n/I_t, the inertial coning rate ‖h‖/I_t and the nutation (space-cone half-) angle, rad.

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> sol = dyn.torque_free_axisymmetric(2.0, 1.0, [0.1, 0.0, 1.0], [1, 0, 0, 0], [0.0, 1.0])
    >>> round(sol["body_precession_rate"], 12)                        # λ = (I_a − I_t) n / I_t
    -0.5
    >>> num = dyn.simulate_attitude([2.0, 2.0, 1.0], [1, 0, 0, 0], [0.1, 0.0, 1.0], (0.0, 1.0), t_eval=[0.0, 1.0],
    ...                             rtol=1e-12)
    >>> bool(np.allclose(num.q_nb, sol["q_nb"], atol=1e-9))
    True
    """
    q, w, lam, rate, nut = _k.torque_free_axisymmetric(float(i_t), float(i_a), _vec(omega0_b, 3, "omega0_b").tolist(),
                                                       _quat_wxyz(q0_nb, "q0_nb").tolist(),
                                                       np.asarray(t, dtype=np.float64))
    return {"q_nb": q, "q": q, "omega_b": w, "body_precession_rate": lam, "inertial_precession_rate": rate,
            "nutation_angle": nut}


@_renamed(q0="q0_nb")
def torque_free_jacobi(moments: ArrayLike, omega0_b: ArrayLike, t: ArrayLike,
                       q0_nb: Any = (1.0, 0.0, 0.0, 0.0)) -> dict[str, Any]:
    """Closed-form torque-free motion of an asymmetric body: ω_b(t) by Jacobi elliptic functions and the attitude by
    Landau & Lifshitz's Euler angles about h (Mechanics §37), φ by quadrature of its analytic rate.

    ``moments``: the three distinct principal moments along body x, y, z; ``q0_nb`` the initial attitude
    (scalar-first, body → inertial reference). Returns ``omega_b`` (N, 3), ``q_nb`` (N, 4; also as ``q``), the period 4K(k)/r of ω (the
    intermediate-axis component changes sign twice per period) and the parameter m = k².

    Examples
    --------
    >>> import numpy as np
    >>> import quatdyn.dynamics as dyn
    >>> t = np.linspace(0.0, 20.0, 5)
    >>> sol = dyn.torque_free_jacobi([1.0, 2.0, 3.0], [0.1, 2.0, 0.1], t)
    >>> num = dyn.simulate_attitude([1.0, 2.0, 3.0], [1, 0, 0, 0], [0.1, 2.0, 0.1], (0.0, 20.0), t_eval=t, rtol=1e-12)
    >>> bool(np.allclose(num.omega_b, sol["omega_b"], atol=1e-8))
    True
    >>> bool(np.allclose(np.abs(np.sum(num.q_nb * sol["q_nb"], axis=1)), 1.0))   # the same rotations (q or −q)
    True
    """
    w, q, period, m = _k.torque_free_jacobi(_vec(moments, 3, "moments").tolist(),
                                            _vec(omega0_b, 3, "omega0_b").tolist(), np.asarray(t, dtype=np.float64),
                                            _quat_wxyz(q0_nb, "q0_nb").tolist())
    return {"omega_b": w, "q_nb": q, "q": q, "period": period, "parameter": m}


def _angle_between(q: F64, q_ref: F64) -> F64:
    """Rotation angle of q_ref* ⊗ q (rad), both scalar-first; Rotation.magnitude keeps small angles exact."""
    r = Rotation.from_quat(q, scalar_first=True)
    return (Rotation.from_quat(q_ref, scalar_first=True).inv() * r).magnitude()


def kinematics_accuracy(t_end: float = 600.0, dt: float = 0.02, *, i_t: float = 3.0, i_a: float = 1.2,
                        omega0_b: ArrayLike = (0.02, 0.5, 0.15), stabilization: float = 1.0) -> dict[str, Any]:
    """Seed 001's "Why are quaternions more accurate": the same torque-free body propagated with fixed-step RK4 by
    quaternions (with and without the stabilizing term), by a direction-cosine matrix (Ȧ = A·S(ω)) and by
    yaw-pitch-roll angles, against the closed-form attitude of an axisymmetric body. The default body tumbles
    end over end (mostly about body y), so the pitch angle passes through ±90° every revolution.

    Returns ``t`` and, per method, ``attitude_error`` (rad) and ``constraint_error`` (‖q‖ − 1 for quaternions,
    ‖AᵀA − I‖_F for the DCM; the Euler angles have none), plus ``pitch`` (rad) of the exact solution.

    Examples
    --------
    >>> import quatdyn.dynamics as dyn
    >>> res = dyn.kinematics_accuracy(t_end=60.0, dt=0.02)
    >>> worst = {k: float(res[k]["attitude_error"].max()) for k in ("quaternion_stabilized", "dcm", "euler")}
    >>> worst["quaternion_stabilized"] < worst["dcm"] < worst["euler"]
    True
    """
    if not (math.isfinite(dt) and dt > 0 and math.isfinite(t_end) and t_end > dt):
        raise InputError(f"need 0 < dt < t_end, got dt = {dt}, t_end = {t_end}")
    if t_end / dt > _ACCURACY_MAX_STEPS:
        # five methods keep several arrays of n samples each: 10⁷ steps is already ≈ 3 GB
        raise InputError(f"t_end/dt = {t_end / dt:.3g} steps; at most {_ACCURACY_MAX_STEPS:.0e} (shorten t_end or "
                         "lengthen dt)")
    j = np.diag([i_t, i_t, i_a])
    w0 = _vec(omega0_b, 3, "omega0_b")
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    t_eval = np.arange(0.0, t_end + 0.5 * dt, dt)
    exact = torque_free_axisymmetric(i_t, i_a, w0, q0, t_eval)
    out: dict[str, Any] = {"t": t_eval, "dt": dt}
    span = (0.0, float(t_eval[-1]))
    def rk4(k: float) -> Any:
        return PropagationOptions(method="rk4", dt=dt, stabilization=k, t_eval=t_eval)

    for name, k in (("quaternion", 0.0), ("quaternion_stabilized", stabilization)):
        t, y, *_ = _k.propagate_attitude(j, np.concatenate([q0, w0]), span, rk4(k))
        out[name] = {"attitude_error": _angle_between(y[:, :4], exact["q"]),
                     "constraint_error": np.linalg.norm(y[:, :4], axis=1) - 1.0}
    t, y, *_ = _k.propagate_dcm(j, np.concatenate([np.eye(3).ravel(), w0]), span, rk4(0.0))
    a = y[:, :9].reshape(-1, 3, 3)
    ata = np.einsum("nki,nkj->nij", a, a) - np.eye(3)
    q_dcm = _k.from_matrix(np.ascontiguousarray(a), False)
    q_dcm = np.asarray(q_dcm)[:, [3, 0, 1, 2]]
    out["dcm"] = {"attitude_error": _angle_between(q_dcm, exact["q"]),
                  "constraint_error": np.linalg.norm(ata, axis=(1, 2))}
    try:
        t, y, *_ = _k.propagate_euler_angles(j, np.concatenate([[0.0, 0.0, 0.0], w0]), span, rk4(0.0))
        n = len(t)
        ypr = y[:, :3]
        q_e = Rotation.from_euler("ZYX", ypr).as_quat(scalar_first=True)
        err = np.full(len(t_eval), np.nan)
        err[:n] = _angle_between(q_e, exact["q"][:n])
        out["euler"] = {"attitude_error": err, "constraint_error": None}
    except ValueError as e:  # the angles blew up at the ±90° pitch singularity
        out["euler"] = {"attitude_error": np.full(len(t_eval), np.nan), "constraint_error": None, "failure": str(e)}
    out["pitch"] = np.arcsin(np.clip(2 * (exact["q"][:, 0] * exact["q"][:, 2] - exact["q"][:, 3] * exact["q"][:, 1]),
                                     -1, 1))
    return out
