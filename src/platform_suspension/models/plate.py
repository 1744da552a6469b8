"""The 3-DOF plate platform: geometry, mass properties and its small-angle linear model.

The study compares its two-unit platform with an earlier variant (SPEC 7): one rectangular
plate on ball bearings that translates in x and y and rotates about the vertical axis (yaw,
angle theta), suspended to the cabin floor by spring and damper attachments. Its geometry is not
published; :func:`default_plate_geometry` loads the assumed default from
``data/plate_3dof_default.toml``, where every number is given with its reason.

Conventions
-----------
Plate frame: origin at the plate centre, x forward, y to the operator's left, z up. The
generalised coordinates are the displacement of the plate's centre of mass in the cabin's
x and y directions, ``(x_c, y_c)`` [m], and the yaw angle ``theta`` [rad]. Each unit joins an
attachment point ``p_i`` of the plate (plate frame) to the cabin floor and acts along one
fixed cabin axis ``a_i`` (x or y). The floor translates with the record, ``w = (u, v)``, and
does not rotate. With ``d_i = p_i - e`` the point's position relative to the centre of mass
``e``, the point moves by ``r_c + (R(theta) - 1) d_i`` and the unit deflects by

    delta_i = a_i . (r_c + (R(theta) - 1) d_i - w).

The unit is taken to stay aligned with its cabin axis (a unit long compared with the plate's
travel, or one ending in a slider), so it transmits force along ``a_i`` only. For small
theta, ``R(theta) - 1 ~ theta J`` with ``J d = (-d_y, d_x)``, which makes delta linear in
``q = (x_c, y_c, theta)``: ``delta_i ~ g_i . q - a_i . w`` with the row
``g_i = (a_x, a_y, a_x (-d_y) + a_y d_x)`` (:func:`attachment_jacobian`). The linear model
``M q'' + C q' + K q = ...`` has ``M = diag(m, m, J_c)``, ``K = sum k_i g_i g_i^T`` and
``C = sum c_i g_i g_i^T``.

Sharing rule: the attachments of one direction together are the 1-DOF unit of the two-unit
platform (SPEC 2, 3). The direction's total stiffness 4k is shared equally among its springs
and its damping among its dampers, so that a plate whose centre of mass is at the centre of a
symmetric layout translates exactly like the 1-DOF unit.
"""

from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from ..errors import InputError
from .suspensions import SPRINGS_PER_UNIT, DamperSuspension, MRBoucWen, MRLuGre, Passive, Skyhook

#: The default geometry file, shipped with the package.
DEFAULT_PLATE_GEOMETRY_FILE = Path(__file__).with_name("data") / "plate_3dof_default.toml"

#: Cabin axes a unit can act along, and their unit vectors.
PLATE_AXES = {"x": (1.0, 0.0), "y": (0.0, 1.0)}


def _point(value, what: str) -> tuple[float, float]:
    try:
        x, y = (float(c) for c in value)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a pair of coordinates [x, y] in m, got {value!r}; give two numbers") from None
    if not (np.isfinite(x) and np.isfinite(y)):
        raise InputError(f"{what} is not finite: [{x:g}, {y:g}]; give finite coordinates in m")
    return (x, y)


@dataclass(frozen=True)
class Body:
    """A rigid body carried by the plate (the plate itself, the seat, the operator).

    Attributes
    ----------
    name : str
        Label.
    mass : float
        Mass [kg], > 0.
    yaw_inertia : float
        Moment of inertia about the vertical axis through the body's own centre of mass
        [kg m^2], >= 0.
    position : tuple of float
        Position of the body's centre of mass in the plate frame [m].
    """

    name: str
    mass: float
    yaw_inertia: float
    position: tuple[float, float]

    def __post_init__(self) -> None:
        m, j = float(self.mass), float(self.yaw_inertia)
        if not (np.isfinite(m) and m > 0):
            raise InputError(f"body {self.name!r}: mass must be positive, got {self.mass!r} kg; give its mass in kg")
        if not (np.isfinite(j) and j >= 0):
            raise InputError(
                f"body {self.name!r}: yaw inertia must be >= 0, got {self.yaw_inertia!r} kg m^2; "
                "give the moment of inertia about its own vertical axis"
            )
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "yaw_inertia", j)
        object.__setattr__(self, "position", _point(self.position, f"body {self.name!r}: position"))


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and yaw inertia of a set of rigid bodies.

    Attributes
    ----------
    mass : float
        Total mass [kg].
    com : tuple of float
        Centre of mass in the plate frame [m].
    yaw_inertia : float
        Moment of inertia about the vertical axis through the centre of mass [kg m^2].
    """

    mass: float
    com: tuple[float, float]
    yaw_inertia: float


def rigid_body_properties(bodies: Iterable[Body]) -> MassProperties:
    """Total mass, centre of mass and yaw inertia of rigidly joined bodies (parallel-axis theorem).

    .. math:: J_c = \\sum_b \\left(J_b + m_b |r_b - r_c|^2\\right)

    Parameters
    ----------
    bodies : iterable of Body
        The bodies, each with its own yaw inertia about its own centre of mass.

    Returns
    -------
    MassProperties
    """
    bodies = tuple(bodies)
    if not bodies:
        raise InputError("the plate carries no body; list at least the plate itself with its mass and yaw inertia")
    m = np.array([b.mass for b in bodies])
    r = np.array([b.position for b in bodies])
    mass = float(m.sum())
    com = (m[:, None] * r).sum(axis=0) / mass
    yaw = float(sum(b.yaw_inertia for b in bodies) + np.sum(m * np.sum((r - com) ** 2, axis=1)))
    return MassProperties(mass, (float(com[0]), float(com[1])), yaw)


@dataclass(frozen=True)
class Attachment:
    """Where a spring or damper unit joins the plate, and the cabin axis it acts along.

    Attributes
    ----------
    axis : str
        ``"x"`` or ``"y"``: the fixed cabin direction of the unit.
    point : tuple of float
        Attachment point in the plate frame [m].
    """

    axis: str
    point: tuple[float, float]

    def __post_init__(self) -> None:
        if self.axis not in PLATE_AXES:
            raise InputError(f"unit axis must be 'x' or 'y', got {self.axis!r}; a unit acts along one cabin axis")
        object.__setattr__(self, "point", _point(self.point, f"{self.axis} unit attachment point"))


@dataclass(frozen=True)
class PlateGeometry:
    """Mass properties and unit layout of the 3-DOF plate.

    Attributes
    ----------
    mass : float
        Moving mass: plate, seat and operator [kg].
    yaw_inertia : float
        Moment of inertia about the vertical axis through the centre of mass [kg m^2].
    com : tuple of float
        Centre of mass in the plate frame, i.e. its offset from the plate centre [m].
    springs, dampers : tuple of Attachment
        Spring and damper attachments; each direction needs at least one of each.
    seat_point : tuple of float
        Seat reference point, where x and y are evaluated (plate frame) [m].
    length, width : float
        Plate dimensions along x and y [m] (for plots and checks).
    name, status, source : str
        Provenance of the geometry.

    Raises
    ------
    InputError
        On a non-positive mass or yaw inertia, a direction without springs or dampers, or a
        spring layout that leaves a motion unrestrained (springs all acting through one
        point, so the plate could rotate freely about it).
    """

    mass: float
    yaw_inertia: float
    com: tuple[float, float]
    springs: tuple[Attachment, ...]
    dampers: tuple[Attachment, ...]
    seat_point: tuple[float, float] = (0.0, 0.0)
    length: float = float("nan")
    width: float = float("nan")
    name: str = "plate"
    status: str = "assumed"
    source: str = ""

    def __post_init__(self) -> None:
        m, j = float(self.mass), float(self.yaw_inertia)
        if not (np.isfinite(m) and m > 0):
            raise InputError(f"plate mass must be positive, got {self.mass!r} kg; give the moving mass in kg")
        if not (np.isfinite(j) and j > 0):
            raise InputError(
                f"plate yaw inertia must be positive, got {self.yaw_inertia!r} kg m^2; "
                "give the moment of inertia about the vertical axis through the centre of mass"
            )
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "yaw_inertia", j)
        object.__setattr__(self, "com", _point(self.com, "centre of mass"))
        object.__setattr__(self, "seat_point", _point(self.seat_point, "seat reference point"))
        for field in ("springs", "dampers"):
            attachments = tuple(getattr(self, field))
            if not all(isinstance(u, Attachment) for u in attachments):
                raise InputError(f"plate {field} must be Attachment(axis, point) entries; build them with Attachment")
            object.__setattr__(self, field, attachments)
            for axis in PLATE_AXES:
                if not any(u.axis == axis for u in attachments):
                    raise InputError(f"the plate has no {field[:-1]} acting along {axis}; add at least one")
        # K = G^T diag(k) G is positive definite for positive k exactly when the rows of G span
        # R^3; when every spring's line of action passes through one point, G has rank 2 and
        # the plate rotates freely about that point.
        g = attachment_jacobian(self.springs, self.com)
        s = np.linalg.svd(g, compute_uv=False)
        scale = max(1.0, float(np.max(np.abs(g))))
        if s[-1] <= 1e-9 * scale:
            raise InputError(
                "the springs' lines of action all pass through one point, so the plate's rotation "
                "about it is unrestrained; spread the spring attachment points (e.g. to the plate corners)"
            )

    @property
    def spring_axes(self) -> tuple[str, ...]:
        return tuple(u.axis for u in self.springs)

    @property
    def damper_axes(self) -> tuple[str, ...]:
        return tuple(u.axis for u in self.dampers)

    def count(self, kind: str, axis: str) -> int:
        """Number of ``"springs"`` or ``"dampers"`` acting along `axis`."""
        return sum(u.axis == axis for u in getattr(self, kind))

    def centred(self) -> "PlateGeometry":
        """The same plate with its centre of mass moved to the plate centre (inertia kept)."""
        return dataclasses.replace(self, com=(0.0, 0.0), name=f"{self.name} (centred)")

    def with_com(self, com: Sequence[float]) -> "PlateGeometry":
        """The same plate with its centre of mass at `com` [m] (yaw inertia about it kept)."""
        return dataclasses.replace(self, com=_point(com, "centre of mass"))


def plate_geometry_from_bodies(bodies: Iterable[Body], springs: Iterable[Attachment],
                               dampers: Iterable[Attachment], seat_point=(0.0, 0.0), **kwargs) -> PlateGeometry:
    """A :class:`PlateGeometry` whose mass properties are those of the carried `bodies`.

    Parameters
    ----------
    bodies : iterable of Body
        Plate, seat, operator, ...; combined by :func:`rigid_body_properties`.
    springs, dampers : iterable of Attachment
        The unit layout.
    seat_point : pair of float
        Seat reference point in the plate frame [m].
    **kwargs
        ``length``, ``width``, ``name``, ``status``, ``source`` of :class:`PlateGeometry`.
    """
    props = rigid_body_properties(bodies)
    return PlateGeometry(props.mass, props.yaw_inertia, props.com, tuple(springs), tuple(dampers),
                         seat_point, **kwargs)


def load_plate_geometry(path=None) -> PlateGeometry:
    """Read a plate geometry file (TOML; the format of ``data/plate_3dof_default.toml``).

    Parameters
    ----------
    path : str or path-like, optional
        The file; the shipped default when omitted.

    Returns
    -------
    PlateGeometry
    """
    path = Path(DEFAULT_PLATE_GEOMETRY_FILE if path is None else path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"plate geometry file {str(path)!r} not found; check the path") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"plate geometry file {str(path)!r} is not valid TOML ({exc}); fix its syntax") from None
    try:
        bodies = [Body(b["name"], b["mass"], b["yaw_inertia"], b["position"]) for b in data["body"]]
        springs = [Attachment(u["axis"], u["point"]) for u in data["spring"]]
        dampers = [Attachment(u["axis"], u["point"]) for u in data["damper"]]
        seat = data["seat"]["point"]
    except KeyError as exc:
        raise InputError(
            f"plate geometry file {str(path)!r} lacks {exc}; see data/plate_3dof_default.toml for the format"
        ) from None
    plate = data.get("plate", {})
    return plate_geometry_from_bodies(
        bodies, springs, dampers, seat,
        length=float(plate.get("length", "nan")), width=float(plate.get("width", "nan")),
        name=str(data.get("name", path.stem)), status=str(data.get("status", "assumed")),
        source=str(data.get("source", "")),
    )


def default_plate_geometry() -> PlateGeometry:
    """The assumed default plate: 170 kg, 10.7 kg m^2, operator 10 cm forward and 5 cm to the right.

    See ``data/plate_3dof_default.toml`` for every number and its reason.
    """
    return load_plate_geometry(DEFAULT_PLATE_GEOMETRY_FILE)


# --- small-angle linear model -------------------------------------------------------------


def attachment_jacobian(attachments: Sequence[Attachment], com) -> np.ndarray:
    """Rows ``g_i`` of the small-angle unit deflections, ``delta_i ~ g_i . q - a_i . w``.

    Parameters
    ----------
    attachments : sequence of Attachment
        Springs or dampers.
    com : pair of float
        Centre of mass in the plate frame [m].

    Returns
    -------
    numpy.ndarray, shape (n_attachments, 3)
        ``g_i = (a_x, a_y, -a_x d_y + a_y d_x)`` with ``d = p_i - com``; in [-], [-], [m].
    """
    ex, ey = com
    rows = []
    for u in attachments:
        ax, ay = PLATE_AXES[u.axis]
        dx, dy = u.point[0] - ex, u.point[1] - ey
        rows.append((ax, ay, -ax * dy + ay * dx))
    return np.array(rows, dtype=float).reshape(-1, 3)


def attachment_shares(attachments: Sequence[Attachment], per_unit: int = 1) -> np.ndarray:
    """Share of its direction's 1-DOF element that each unit carries.

    Each of the ``N`` attachments acting along one axis carries ``per_unit / N`` of the 1-DOF unit's
    element: ``per_unit = 4`` for springs (each plate spring then has stiffness ``4k/N``,
    i.e. ``k`` with four springs per direction) and the 1-DOF unit's damper count for dampers.
    """
    axes = [u.axis for u in attachments]
    return np.array([per_unit / axes.count(a) for a in axes], dtype=float)


def plate_mass_matrix(geometry: PlateGeometry) -> np.ndarray:
    """Mass matrix ``diag(m, m, J_c)`` in centre-of-mass coordinates [kg, kg, kg m^2]."""
    return np.diag([geometry.mass, geometry.mass, geometry.yaw_inertia])


def _per_axis(attachments: Sequence[Attachment], value_x: float, value_y: float) -> np.ndarray:
    return np.array([value_x if u.axis == "x" else value_y for u in attachments], dtype=float)


def plate_stiffness_matrix(geometry: PlateGeometry, k_x: float, k_y: float) -> np.ndarray:
    """Small-angle stiffness matrix ``K = sum k_i g_i g_i^T`` of the plate's springs.

    Parameters
    ----------
    geometry : PlateGeometry
    k_x, k_y : float
        Stiffness ``k`` of one of the four springs of the 1-DOF unit in x and y [N/m]; the
        direction's total ``4k`` is shared equally among the plate's springs.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        [N/m], [N], [N m/rad] blocks for ``q = (x_c, y_c, theta)``.
    """
    g = attachment_jacobian(geometry.springs, geometry.com)
    k = _per_axis(geometry.springs, k_x, k_y) * attachment_shares(geometry.springs, SPRINGS_PER_UNIT)
    return g.T @ (k[:, None] * g)


def plate_damping_matrix(geometry: PlateGeometry, c_x: float, c_y: float) -> np.ndarray:
    """Small-angle damping matrix ``C = sum c_i g_i g_i^T`` of linear (passive) dampers.

    Parameters
    ----------
    geometry : PlateGeometry
    c_x, c_y : float
        Damping coefficient of the 1-DOF unit in x and y [N s/m], shared equally among the
        plate's dampers of that direction.
    """
    g = attachment_jacobian(geometry.dampers, geometry.com)
    c = _per_axis(geometry.dampers, c_x, c_y) * attachment_shares(geometry.dampers)
    return g.T @ (c[:, None] * g)


@dataclass(frozen=True)
class PlateModes:
    """Undamped modes of the small-angle linear plate model.

    Attributes
    ----------
    frequencies_hz : numpy.ndarray, shape (3,)
        Natural frequencies, ascending [Hz].
    shapes : numpy.ndarray, shape (3, 3)
        Mass-normalised mode shapes as columns, in ``q = (x_c, y_c, theta)``.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray


def plate_modes(geometry: PlateGeometry, k_x: float, k_y: float) -> PlateModes:
    """Natural frequencies and mode shapes of the small-angle plate model, ``K phi = w^2 M phi``.

    Parameters
    ----------
    geometry : PlateGeometry
    k_x, k_y : float
        Spring stiffness k of the 1-DOF unit in x and y [N/m] (total 4k per direction).

    Returns
    -------
    PlateModes

    Notes
    -----
    With the centre of mass at the centre of a symmetric layout the three modes decouple:
    ``sqrt(4k/m)`` in x and y, and yaw at ``sqrt(K_tt / J_c)``. An offset couples them.
    """
    from scipy.linalg import eigh

    for label, k in (("k_x", k_x), ("k_y", k_y)):
        if not (np.isfinite(k) and k > 0):
            raise InputError(f"{label} must be positive, got {k!r} N/m; give the spring stiffness in N/m")
    w2, phi = eigh(plate_stiffness_matrix(geometry, k_x, k_y), plate_mass_matrix(geometry))
    return PlateModes(np.sqrt(w2) / (2.0 * np.pi), phi)


# --- suspension --------------------------------------------------------------------------

_UNIT_MODELS = (Passive, Skyhook, MRBoucWen, MRLuGre, DamperSuspension)


@dataclass(frozen=True)
class PlateSuspension:
    """Suspension of the 3-DOF plate: one 1-DOF unit design per direction, spread over the plate.

    Each direction is a unit model of the two-unit platform (:class:`Passive`,
    :class:`Skyhook`, :class:`MRBoucWen`, :class:`MRLuGre`): its four springs of stiffness k
    (total 4k) are shared equally among the plate's springs of that direction, and its damping
    among the plate's dampers of that direction (see :func:`attachment_shares`). Every damper is
    switched by its own local skyhook law, with the absolute velocity of its own attachment
    point along its axis.

    Parameters
    ----------
    x, y : Passive, Skyhook, MRBoucWen or MRLuGre
        Unit design acting along x and along y. The two may be of different types (the
        study's MR platform: a Bouc-Wen damper in x, LuGre dampers in y).
    geometry : PlateGeometry, optional
        Mass properties and unit layout; :func:`default_plate_geometry` when omitted.

    Notes
    -----
    The design variables are those of the two unit models with the direction appended, e.g.
    ``("k_x", "c_x", "k_y", "c_y")`` for passive units.
    """

    x: Passive | Skyhook | MRBoucWen | MRLuGre
    y: Passive | Skyhook | MRBoucWen | MRLuGre
    geometry: PlateGeometry | None = None

    def __post_init__(self) -> None:
        for axis in PLATE_AXES:
            unit = getattr(self, axis)
            if not isinstance(unit, _UNIT_MODELS):
                raise InputError(
                    f"plate suspension {axis}: must be a Passive, Skyhook, MRBoucWen, MRLuGre or DamperSuspension model, "
                    f"got {type(unit).__name__}; build one from platform_suspension.models"
                )
        if self.geometry is None:
            object.__setattr__(self, "geometry", default_plate_geometry())
        elif not isinstance(self.geometry, PlateGeometry):
            raise InputError(
                f"plate geometry must be a PlateGeometry, got {type(self.geometry).__name__}; "
                "load one with load_plate_geometry()"
            )

    @property
    def design_variables(self) -> tuple[str, ...]:
        """Names of the design variables, ``<unit variable>_<axis>``."""
        return tuple(f"{name}_{axis}" for axis in PLATE_AXES for name in getattr(self, axis).design_variables)

    def design(self) -> dict[str, float]:
        """The design variables and their values."""
        return {f"{name}_{axis}": float(value) for axis in PLATE_AXES
                for name, value in getattr(self, axis).design().items()}

    def replace(self, **changes) -> "PlateSuspension":
        """A copy with design variables (``k_x=...``) or ``x``, ``y``, ``geometry`` changed."""
        fields = {name: changes.pop(name) for name in ("x", "y", "geometry") if name in changes}
        per_axis: dict[str, dict[str, float]] = {axis: {} for axis in PLATE_AXES}
        allowed = self.design_variables
        for name, value in changes.items():
            if name not in allowed:
                raise InputError(
                    f"PlateSuspension has no design variable {name!r}; its design variables are {', '.join(allowed)}"
                )
            base, axis = name.rsplit("_", 1)
            per_axis[axis][base] = value
        for axis, unit_changes in per_axis.items():
            if unit_changes:
                fields[axis] = fields.get(axis, getattr(self, axis)).replace(**unit_changes)
        return dataclasses.replace(self, **fields)

    def spring_stiffnesses(self) -> np.ndarray:
        """Stiffness of each of the plate's springs, ``4k / N`` for N springs of its direction [N/m]."""
        g = self.geometry
        return _per_axis(g.springs, self.x.k, self.y.k) * attachment_shares(g.springs, SPRINGS_PER_UNIT)

    def damper_shares(self) -> np.ndarray:
        """Share of its direction's unit damping each plate damper carries [-].

        ``n_unit / N``: the unit's damper count (:class:`MRLuGre`: ``n_dampers``; otherwise 1)
        over the number N of plate dampers of that direction.
        """
        g = self.geometry
        per_unit = {axis: getattr(getattr(self, axis), "n_dampers", 1) for axis in PLATE_AXES}
        counts = {axis: g.count("dampers", axis) for axis in PLATE_AXES}
        return np.array([per_unit[u.axis] / counts[u.axis] for u in g.dampers], dtype=float)

    def modes(self) -> PlateModes:
        """Undamped modes of the small-angle model on the springs (:func:`plate_modes`)."""
        return plate_modes(self.geometry, self.x.k, self.y.k)

    def label(self) -> str:
        """Short description, e.g. ``"Plate(x: Passive(k=..., c=...), y: Passive(...))"``."""
        return f"Plate(x: {self.x.label()}, y: {self.y.label()})"
