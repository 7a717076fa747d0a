"""Mass properties: mass, CG and inertia about the CG in body axes, their algebra (sums, differences, parallel axes,
rotation) and the principal axes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike

from quatdyn import _quatdyn as _k
from quatdyn._core.arrays import floats
from quatdyn._core.tables import frame
from quatdyn.transform.quaternion import Quaternion
from quatdyn.transform.rotation import Rotation
from quatdyn.errors import InputError
from quatdyn.dynamics._common import F64, _quat_wxyz, _rad, _vec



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
