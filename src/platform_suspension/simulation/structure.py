"""A platform as data: coordinates, a mass matrix, elements on relative coordinates, outputs.

A platform is ``n`` generalised coordinates ``q`` (displacements [m] and rotations [rad] of
rigid bodies) with a mass matrix ``M`` [kg, kg m^2], and a base that moves in named record
axes ``b`` (``"x"``, ``"y"``, ``"z"``). Every spring, damper and end stop is an
:class:`Element` acting along one relative coordinate

    d = g . q + g_b . b        (a row: coefficients keyed by coordinate or base-axis name),

its force ``f`` returned to the coordinates through the same coefficients (``M q'' = ... -
f g``). An :class:`Output` is the absolute acceleration of a point, ``o . q''``, with the record
axis that picks its ISO 2631-1 weighting and its multiplying factor. :class:`Structure` checks
the whole: known names, a symmetric positive definite mass matrix, and that a rigid motion of
the platform with its base (``q = E b``, E solved from the rows) deflects no element.
:func:`platform_suspension.simulation.simulate_structure` integrates any structure.

The damper models are those of :mod:`platform_suspension.models` (``passive``, ``skyhook``,
``mr-bouc-wen``, ``mr-lugre``), their parameters named as the model classes name them.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..iso2631.weightings import WEIGHTINGS

#: Record axes a base may move in.
BASE_AXES = ("x", "y", "z")
#: Element kinds.
ELEMENT_KINDS = ("spring", "damper", "end-stop")
#: Damper models an element may name, and the suspension class that holds each one's parameters.
DAMPER_MODELS = ("passive", "skyhook", "mr-bouc-wen", "mr-lugre")
#: Numeric values each kind takes (a damper: those of its model), required first.
KIND_VALUES = {"spring": (("k",), ()), "end-stop": (("k", "gap"), ("c",))}
MODEL_VALUES = {
    "passive": (("c",), ()),
    "skyhook": (("c_sky",), ()),
    "mr-bouc-wen": (("command",), ("force_scale", "command_lag", "delay")),
    "mr-lugre": (("command",), ("force_scale", "command_lag", "delay")),
}
#: Values of a damper whose model is a DamperModel (one written outside the package; Python only):
#: its level, its parameters (by name or in the model's order), the command's lag and delay, and a
#: factor on its force (force_scale, default 1: a plate damper's share of its direction's damper).
CUSTOM_MODEL_VALUES = ((), ("level", "command_lag", "delay", "force_scale"))
#: Values of an element that are not numbers.
TEXT_VALUES = {"model", "parameter_set", "parameters"}
#: Units of the element values, for reports.
VALUE_UNITS = {"k": "N/m", "c": "N s/m", "c_sky": "N s/m", "gap": "m", "force_scale": "-", "command_lag": "s",
               "delay": "s", "command": "", "level": ""}
#: ISO 2631-1 weighting of an output by its axis (seated, Table 1 of the standard).
AXIS_WEIGHTINGS = {"x": "Wd", "y": "Wd", "z": "Wk"}
#: Relative tolerance of the rigid-motion check (rows whose base part a rigid motion of the
#: platform with its base does not cancel).
RIGID_TOLERANCE = 1e-9


def is_custom_model(model) -> bool:
    """True when `model` is a DamperModel (a model written outside the package), not a name."""
    from ..models import DamperModel

    return isinstance(model, DamperModel)


def _row(mapping, where: str, names: tuple[str, ...]) -> MappingProxyType:
    if not isinstance(mapping, Mapping) or not mapping:
        raise InputError(f"{where} must be a table of coefficients, e.g. {{ frame = 1.0, z = -1.0 }}")
    out = {}
    for key, value in mapping.items():
        if key not in names:
            raise InputError(f"{where}: unknown coordinate or base axis {key!r}; known: {', '.join(names)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InputError(f"{where}.{key} must be a number, got {value!r}")
        if value != 0.0:
            out[str(key)] = float(value)
    if not out:
        raise InputError(f"{where} has only zero coefficients; give the coordinate it acts along")
    return MappingProxyType(out)


def _number(value, where: str, *, positive: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(f"{where} must be a number, got {value!r}")
    if positive and value <= 0:
        raise InputError(f"{where} must be positive, got {value!r}")
    if value < 0:
        raise InputError(f"{where} must be >= 0, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Element:
    """A spring, damper or end stop acting along one relative coordinate.

    Attributes
    ----------
    name : str
    kind : {"spring", "damper", "end-stop"}
    row : Mapping[str, float]
        The relative coordinate ``d = sum(coefficient * value)`` over coordinate and base-axis
        names [m or rad per unit of each].
    values : Mapping
        ``spring``: k [N/m]; ``end-stop``: k [N/m], gap [m] (free travel each side of the static
        position), optional c [N s/m]; ``damper``: model (a name of :data:`DAMPER_MODELS`) and its
        values: passive c [N s/m]; skyhook c_sky [N s/m]; MR command [V or A], parameter_set,
        force_scale, command_lag [s], delay [s]; a DamperModel (Python only) its parameters,
        level, command_lag [s], delay [s] and force_scale (a factor on its force [-]).
    count : int
        Identical elements in parallel (their forces add).
    velocity : Mapping[str, float] or None
        The absolute velocity a skyhook law measures (coordinate names only); default the row's
        coordinate part.
    """

    name: str
    kind: str
    row: Mapping[str, float]
    values: Mapping = field(default_factory=dict)
    count: int = 1
    velocity: Mapping[str, float] | None = None

    @property
    def model(self):
        """The damper model's name, or its DamperModel for one written outside the package (None
        for a spring or an end stop)."""
        return self.values.get("model") if self.kind == "damper" else None

    @property
    def custom_model(self) -> bool:
        """True for a damper whose model is a DamperModel written outside the package."""
        return is_custom_model(self.model)

    @property
    def model_name(self) -> str | None:
        """The damper model's name (a DamperModel's own name for one written outside the package)."""
        return self.model.name if self.custom_model else self.model

    @property
    def linear(self) -> bool:
        """True for a spring or a passive damper (it enters the stiffness or damping matrix)."""
        return self.kind == "spring" or self.model == "passive"

    def value_names(self) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """The numeric values this element requires and those it may take."""
        if self.kind == "damper":
            return CUSTOM_MODEL_VALUES if self.custom_model else MODEL_VALUES[self.model]
        return KIND_VALUES[self.kind]

    def suspension(self, *, warn: bool = True):
        """The damper as a :mod:`platform_suspension.models` suspension object (its k unused).

        `warn` False: without the :class:`~platform_suspension.models.CommandRangeWarning` of a
        command above its set's range, which a :class:`Structure` gives once, when it is built.
        """
        from ..models import SUSPENSION_TYPES, DamperSuspension, command_range_notices_silenced

        kwargs = {k: v for k, v in self.values.items() if k != "model"}
        if self.custom_model:
            kwargs.pop("force_scale", None)  # a factor on the element's force, not the model's
            make, args = DamperSuspension, (self.model, 1.0)
        else:
            if self.model == "mr-lugre":
                kwargs["n_dampers"] = 1
            make, args = SUSPENSION_TYPES[self.model], (1.0,)
        with contextlib.nullcontext() if warn else command_range_notices_silenced():
            try:
                return make(*args, **kwargs)
            except (InputError, TypeError) as exc:
                raise InputError(f"element {self.name}: {exc}") from None


@dataclass(frozen=True)
class Output:
    """The absolute acceleration of a point of the platform, weighted for its axis.

    Attributes
    ----------
    name : str
    acceleration : Mapping[str, float]
        The point's absolute acceleration ``o . q''`` (coordinate names only).
    axis : str
        The record axis it is judged in (its weighting: Wd for x, y; Wk for z).
    factor : float
        Multiplying factor of its weighted RMS [-] (ISO 2631-1 k).
    travel : Mapping[str, float] or None
        The travel tracked for it; default the point relative to the base, ``o . (q - E b)``.
    weighting : str
        Its ISO 2631-1 frequency weighting; default its axis's (Wd for x, y; Wk for z).
    point : str
        The point it is one axis of; the outputs of one point, an axis each, make its vibration
        total value (ISO 2631-1 8.2.3, the study's Eq. 30). Default its own name.
    """

    name: str
    acceleration: Mapping[str, float]
    axis: str
    factor: float = 1.0
    travel: Mapping[str, float] | None = None
    weighting: str = ""
    point: str = ""


@dataclass(frozen=True, eq=False)
class Structure:
    """A platform as data (module docstring); checked when made.

    Attributes
    ----------
    name : str
    coordinates : tuple of str
    mass_matrix : (n, n) numpy.ndarray
        [kg, kg m, kg m^2].
    base : tuple of str
        The record axes the base moves in.
    elements : tuple of Element
    outputs : tuple of Output
    title, citation, path : str
        What it is, where its data come from, the file it was read from.
    """

    name: str
    coordinates: tuple[str, ...]
    mass_matrix: np.ndarray
    base: tuple[str, ...]
    elements: tuple[Element, ...]
    outputs: tuple[Output, ...]
    title: str = ""
    citation: str = ""
    path: str = ""

    def __post_init__(self) -> None:
        coords = tuple(str(c) for c in self.coordinates)
        if not coords:
            raise InputError("a platform needs at least one coordinate; list them in coordinates")
        if len(set(coords)) != len(coords):
            raise InputError(f"coordinates {', '.join(coords)} name one twice; give each coordinate once")
        base = tuple(str(a) for a in self.base)
        for a in base:
            if a not in BASE_AXES:
                raise InputError(f"unknown base axis {a!r}; a base moves in {', '.join(BASE_AXES)}")
        clash = set(coords) & set(BASE_AXES)
        if clash:
            raise InputError(f"coordinate {sorted(clash)[0]!r} has a base axis's name; rename it")
        M = np.array(self.mass_matrix, dtype=float)
        if M.shape != (len(coords), len(coords)) or not np.all(np.isfinite(M)):
            raise InputError(f"the mass matrix must be {len(coords)} x {len(coords)} finite numbers, one row and "
                             "column per coordinate")
        if not np.allclose(M, M.T, rtol=1e-12, atol=0.0):
            raise InputError("the mass matrix is not symmetric; give M[i][j] = M[j][i]")
        if np.min(np.linalg.eigvalsh(M)) <= 1e-12 * max(1.0, float(np.max(np.abs(M)))):
            raise InputError("the mass matrix is singular or not positive definite; give every coordinate a mass "
                             "(or inertia)")
        M.setflags(write=False)
        object.__setattr__(self, "coordinates", coords)
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "mass_matrix", M)
        object.__setattr__(self, "elements", tuple(self._checked_element(e) for e in self.elements))
        object.__setattr__(self, "outputs", tuple(self._checked_output(o) for o in self.outputs))
        names = [e.name for e in self.elements]
        if len(set(names)) != len(names):
            raise InputError("two elements share a name; give each element its own")
        if not self.outputs:
            raise InputError("a platform needs at least one output; add [outputs.NAME] with acceleration and axis")
        seen = {}
        for o in self.outputs:
            other = seen.setdefault((o.point, o.axis), o.name)
            if other != o.name:
                raise InputError(f"outputs {other} and {o.name} of point {o.point!r} are both along {o.axis}; give a "
                                 "point one output per axis")
        object.__setattr__(self, "_rigid", self._rigid_motion())

    # ------------------------------------------------------------------ checks

    def _checked_element(self, e: Element) -> Element:
        where = f"elements.{e.name}"
        if e.kind not in ELEMENT_KINDS:
            raise InputError(f"{where}.kind {e.kind!r} is unknown; choose one of {', '.join(ELEMENT_KINDS)}")
        row = _row(e.row, f"{where}.coordinate", self.coordinates + self.base)
        if not any(k in self.coordinates for k in row):
            raise InputError(f"{where}.coordinate names base axes only; an element acts on the platform's "
                             "coordinates")
        values = dict(e.values)
        if e.kind == "damper":
            model = values.get("model")
            if not is_custom_model(model) and model not in DAMPER_MODELS:
                raise InputError(f"{where}.model {model!r} is unknown; choose one of {', '.join(DAMPER_MODELS)}")
        elif "model" in values:
            raise InputError(f"{where}.model applies to a damper only; drop it")
        probe = dataclasses.replace(e, row=row, values=values)
        required, optional = probe.value_names()
        allowed = set(required) | set(optional) | ({"model", "parameter_set"} if probe.kind == "damper" else set())
        if probe.model == "passive" or probe.model == "skyhook":
            allowed.discard("parameter_set")
        if probe.custom_model:
            allowed = (allowed - {"parameter_set"}) | {"parameters"}
        for key in values:
            if key not in allowed:
                raise InputError(f"{where}.{key} does not apply to a {probe.model_name or probe.kind}; it takes "
                                 f"{', '.join(sorted(allowed - {'model'}))}")
        for key in required:
            if key not in values:
                raise InputError(f"{where} needs {key} [{VALUE_UNITS[key]}]; add it".replace(" []", ""))
        for key, value in values.items():
            if key not in TEXT_VALUES and value is not None:
                values[key] = _number(value, f"{where}.{key}", positive=key in ("gap", "k"))
        count = e.count
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise InputError(f"{where}.count must be a whole number >= 1, got {count!r}")
        velocity = None
        if e.velocity is not None:
            velocity = _row(e.velocity, f"{where}.velocity", self.coordinates)
        checked = dataclasses.replace(e, row=row, values=MappingProxyType(values), velocity=velocity)
        if checked.kind == "damper" and not checked.linear:
            checked.suspension()
        return checked

    def _checked_output(self, o: Output) -> Output:
        where = f"outputs.{o.name}"
        acc = _row(o.acceleration, f"{where}.acceleration", self.coordinates)
        if o.axis not in AXIS_WEIGHTINGS:
            raise InputError(f"{where}.axis {o.axis!r} is unknown; choose one of {', '.join(AXIS_WEIGHTINGS)}")
        factor = _number(o.factor, f"{where}.factor", positive=True)
        travel = None if o.travel is None else _row(o.travel, f"{where}.travel", self.coordinates + self.base)
        weighting = str(o.weighting or AXIS_WEIGHTINGS[o.axis])
        if weighting not in WEIGHTINGS:
            raise InputError(f"{where}.weighting {weighting!r} is unknown; choose one of {', '.join(WEIGHTINGS)}")
        return dataclasses.replace(o, acceleration=acc, factor=factor, travel=travel, weighting=weighting,
                                   point=str(o.point or o.name))

    def _split(self, row: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        g = np.array([row.get(c, 0.0) for c in self.coordinates])
        gb = np.array([row.get(a, 0.0) for a in self.base])
        return g, gb

    def _rigid_motion(self) -> np.ndarray:
        rows = [self._split(e.row) for e in self.elements]
        n, m = len(self.coordinates), len(self.base)
        if not rows:
            raise InputError("a platform needs at least one element between it and its base; add a spring")
        Gq = np.array([g for g, _ in rows])
        Gb = np.array([gb for _, gb in rows])
        if np.linalg.matrix_rank(Gq) < n:
            free = [c for i, c in enumerate(self.coordinates) if not np.any(Gq[:, i])]
            which = f"coordinate {free[0]!r} is held by no element" if free else "the elements leave a motion free"
            raise InputError(f"{which}; connect every coordinate to the base through springs")
        E = np.linalg.lstsq(Gq, -Gb, rcond=None)[0] if m else np.zeros((n, 0))
        scale = max(1.0, float(np.max(np.abs(Gb))) if Gb.size else 1.0)
        for e, (g, gb) in zip(self.elements, rows):
            if m and np.max(np.abs(g @ E + gb)) > RIGID_TOLERANCE * scale:
                raise InputError(f"elements.{e.name}.coordinate: a rigid motion of the whole platform with its base "
                                 "would deflect it; its base coefficients must cancel its coordinates' (e.g. "
                                 "{ frame = 1.0, z = -1.0 })")
        for o in self.outputs:
            if o.travel is not None:
                g, gb = self._split(o.travel)
                if m and np.max(np.abs(g @ E + gb)) > RIGID_TOLERANCE * scale:
                    raise InputError(f"outputs.{o.name}.travel: a rigid motion with the base would change it; "
                                     "give it relative to the base")
        E.setflags(write=False)
        return E

    # ------------------------------------------------------------------ views

    @property
    def rigid_motion(self) -> np.ndarray:
        """E (n, m): the coordinates in a rigid motion with the base, ``q = E b``."""
        return self._rigid

    def points(self) -> dict[str, tuple[str, ...]]:
        """Each point's outputs (:attr:`Output.point`), in the file's order."""
        out: dict[str, tuple[str, ...]] = {}
        for o in self.outputs:
            out[o.point] = out.get(o.point, ()) + (o.name,)
        return out

    def element(self, name: str) -> Element:
        for e in self.elements:
            if e.name == name:
                return e
        raise InputError(f"no element {name!r}; the platform has {', '.join(e.name for e in self.elements)}")

    def coordinate_row(self, row: Mapping[str, float]) -> np.ndarray:
        """A row's coefficients of the coordinates (its base part dropped: relative coordinates)."""
        return self._split(row)[0]

    def velocity_row(self, e: Element) -> np.ndarray:
        """The absolute velocity row of an element (its `velocity`, else its row's coordinates)."""
        return self.coordinate_row(e.velocity if e.velocity is not None else e.row)

    def travel_row(self, o: Output) -> np.ndarray:
        return self.coordinate_row(o.travel if o.travel is not None else o.acceleration)

    def values(self) -> dict[str, object]:
        """Every element value by ``"element.value"``."""
        return {f"{e.name}.{k}": v for e in self.elements for k, v in e.values.items()}

    def with_values(self, changes: Mapping[str, object]) -> "Structure":
        """A copy with element values changed, keyed ``"element.value"`` (checked like a new one).

        Changing an element's ``model`` drops the values the new model does not take; give
        the model before its values."""
        by_name = {e.name: dict(e.values) for e in self.elements}
        for key, value in changes.items():
            name, sep, var = str(key).partition(".")
            if not sep or name not in by_name:
                known = ", ".join(by_name)
                raise InputError(f"{key!r} names no element value; write ELEMENT.VALUE with ELEMENT one of {known}")
            if var == "model" and value != by_name[name].get("model"):
                # A new model keeps only the values it takes (a passive c does not apply to a skyhook).
                required, optional = MODEL_VALUES.get(str(value), ((), ()))
                by_name[name] = {k: v for k, v in by_name[name].items() if k in required + optional}
            by_name[name][var] = value
        elements = tuple(dataclasses.replace(e, values=by_name[e.name]) for e in self.elements)
        return dataclasses.replace(self, elements=elements)

    def with_masses(self, masses: Mapping[str, float]) -> "Structure":
        """A copy with the masses of some coordinates changed [kg, kg m^2], each a coordinate the
        mass matrix holds on its diagonal alone (e.g. a seat's occupant of 55, 75 or 98 kg)."""
        M = np.array(self.mass_matrix)
        for name, value in masses.items():
            if name not in self.coordinates:
                raise InputError(f"no coordinate {name!r} to give a mass; the platform has "
                                 f"{', '.join(self.coordinates)}")
            i = self.coordinates.index(name)
            coupled = np.flatnonzero(M[i])
            if coupled.size > 1:
                raise InputError(f"coordinate {name!r} is coupled in the mass matrix; change the platform file's "
                                 "mass_matrix instead")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value)
                                                                                    and value > 0):
                raise InputError(f"the mass of {name!r} must be a positive number [kg], got {value!r}")
            M[i, i] = float(value)
        return dataclasses.replace(self, mass_matrix=M)

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies on the springs alone [Hz], ascending (0 for a coordinate
        no spring holds)."""
        K = self.stiffness_matrix()
        w2 = np.linalg.eigvals(np.linalg.solve(self.mass_matrix, K)).real
        return np.sqrt(np.clip(np.sort(w2), 0.0, None)) / (2.0 * math.pi)

    def linear_part(self, untouched_end_stops=()) -> "Structure | None":
        """The platform a run followed when its end stops named in `untouched_end_stops` never made
        contact (no force inside their gap): itself if every element is linear, its linear
        elements alone if the others are such end stops, else None (it has no transfer function)."""
        untouched = set(untouched_end_stops)
        nonlinear = [e for e in self.elements if not e.linear]
        if any(e.kind != "end-stop" or e.name not in untouched for e in nonlinear):
            return None
        return dataclasses.replace(self, elements=tuple(e for e in self.elements if e.linear)) if nonlinear else self

    def transmissibility(self, frequency_hz, output: str) -> np.ndarray:
        """Transmissibility of an all-linear design: an output's absolute acceleration over the
        base acceleration along the output's axis, at `frequency_hz` [Hz] (complex [-]).

        With ``b'' = exp(j w t)`` along axis a, the relative coordinates ``r = R exp(j w t)``
        obey ``(K - w^2 M + j w C) R = -M E_a`` (module docstring) and the output
        ``o . r'' + (o . E_a) b''`` gives ``T = o . E_a - w^2 o . R``; for the unit
        ``(4k + j w c) / (4k - m w^2 + j w c)`` (the study's Eq. 1-2).

        Raises
        ------
        InputError
            A non-linear element (its force is no transfer function), an unknown output, or an
            output whose axis the base does not move in.
        """
        nonlinear = [e.name for e in self.elements if not e.linear]
        if nonlinear:
            raise InputError(f"element {nonlinear[0]} is not linear, so the platform has no transfer function; "
                             "estimate it from a run (iso2631.transmissibility)")
        names = [o.name for o in self.outputs]
        if output not in names:
            raise InputError(f"no output {output!r}; the platform has {', '.join(names)}")
        o = self.outputs[names.index(output)]
        if o.axis not in self.base:
            raise InputError(f"output {output!r} is along {o.axis}, which the base does not move in")
        row = self.coordinate_row(o.acceleration)
        rigid = self.rigid_motion[:, self.base.index(o.axis)]
        w = 2.0 * math.pi * np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        dynamic = (self.stiffness_matrix()[None] - w[:, None, None] ** 2 * self.mass_matrix[None]
                   + 1j * w[:, None, None] * self.damping_matrix()[None])
        relative = np.linalg.solve(dynamic, np.broadcast_to(-(self.mass_matrix @ rigid), (w.size, rigid.size))[..., None])
        return row @ rigid - w ** 2 * (relative[..., 0] @ row)

    def stiffness_matrix(self) -> np.ndarray:
        """K of the springs [N/m, N/rad]."""
        return self._matrix("k", lambda e: e.kind == "spring")

    def damping_matrix(self) -> np.ndarray:
        """C of the passive dampers [N s/m]."""
        return self._matrix("c", lambda e: e.model == "passive")

    def _matrix(self, key, selected) -> np.ndarray:
        n = len(self.coordinates)
        out = np.zeros((n, n))
        for e in self.elements:
            if selected(e):
                g = self.coordinate_row(e.row)
                out += e.count * float(e.values[key]) * np.outer(g, g)
        return out

    def describe(self) -> dict:
        """JSON-ready summary."""
        return {"name": self.name, "title": self.title, "citation": self.citation, "path": self.path,
                "coordinates": list(self.coordinates), "base": list(self.base),
                "mass_matrix": self.mass_matrix.tolist(),
                "elements": {e.name: {"kind": e.kind, "count": e.count, "coordinate": dict(e.row),
                                      **{k: (e.model_name if k == "model" else v) for k, v in e.values.items()}}
                             for e in self.elements},
                "outputs": {o.name: {"axis": o.axis, "factor": o.factor, "acceleration": dict(o.acceleration)}
                            for o in self.outputs}}
