"""The study's cases as data: masses, integration time, weight, search intervals, paper values.

:func:`load_study` reads a study definition file (``data/two_unit.toml`` for the paper's
two-unit platform) into a :class:`StudyDefinition`: every case is one suspension type in one
direction, with the model that realises it and the search interval of each design variable.
"""

from __future__ import annotations

import math
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from ..errors import InputError
from ..optimization import DesignVariable, DifferentialEvolution, Termination, validate_weight

#: Suspension names of the study, in the order of its tables.
SUSPENSIONS = ("passive", "skyhook", "mr")
#: Directions of the two-unit platform.
DIRECTIONS = ("x", "y")
#: Models a study case may name (keys of ``platform_suspension.models.SUSPENSION_TYPES``)
#: and their design variables, in order.
MODEL_VARIABLES = {
    "passive": ("k", "c"),
    "skyhook": ("k", "c_sky"),
    "mr-bouc-wen": ("k", "command"),
    "mr-lugre": ("k", "command"),
}

#: Folder of the packaged study definitions.
DATA_DIR = Path(__file__).with_name("data")
_FILES = {"two-unit": "two_unit.toml"}


@dataclass(frozen=True)
class Direction:
    """One unit of the platform.

    Attributes
    ----------
    name : str
        ``"x"`` or ``"y"``.
    part : str
        Which part moves (``"lower part"``, ``"upper part"``).
    mass_kg : float
        Moving mass [kg].
    record_axis : str
        Axis of the excitation record that drives it.
    """

    name: str
    part: str
    mass_kg: float
    record_axis: str


@dataclass(frozen=True)
class CaseDefinition:
    """One optimisation case: a suspension type in one direction.

    Attributes
    ----------
    suspension : str
        The study's name: ``"passive"``, ``"skyhook"`` or ``"mr"``.
    direction : str
        ``"x"`` or ``"y"``.
    model : str
        Model realising it: ``"passive"``, ``"skyhook"``, ``"mr-bouc-wen"``, ``"mr-lugre"``.
    variables : tuple of DesignVariable
        Design variables with their search intervals.
    """

    suspension: str
    direction: str
    model: str
    variables: tuple[DesignVariable, ...]

    @property
    def label(self) -> str:
        return f"{self.suspension} {self.direction}"


@dataclass(frozen=True)
class StudyDefinition:
    """A study: its platform, evaluation settings, cases and the paper's reported values.

    Attributes
    ----------
    variant : str
        Name of the platform variant (``"two-unit"``).
    title, citation : str
        What it is and where it comes from.
    weight : float
        w of Eq. 27.
    integration_time_s : float
        T of Eq. 28-29 [s].
    window_start_s : float
        Start of the T-second window in the record [s].
    weighting : str
        ISO 2631-1 weighting of the accelerations (``"Wd"``).
    total_value_factors : str
        Multiplying factors of the total value (``"comfort"``).
    directions : Mapping[str, Direction]
        The units.
    cases : tuple of CaseDefinition
        The cases in table order (suspension-major, then direction).
    paper : Mapping
        The paper's reported values (section ``[paper]`` of the file).
    algorithm : DifferentialEvolution
        Optimiser settings of the reproduction (section ``[optimiser]``).
    termination : Termination
        Its stopping criteria.
    path : str
        File the definition was read from.
    """

    variant: str
    title: str
    citation: str
    weight: float
    integration_time_s: float
    window_start_s: float
    weighting: str
    total_value_factors: str
    directions: Mapping[str, Direction]
    cases: tuple[CaseDefinition, ...]
    paper: Mapping
    algorithm: DifferentialEvolution = field(default_factory=DifferentialEvolution)
    termination: Termination = field(default_factory=Termination)
    path: str = field(default="", compare=False)

    def case(self, suspension: str, direction: str) -> CaseDefinition:
        """The case of one suspension name in one direction."""
        for c in self.cases:
            if c.suspension == suspension and c.direction == direction:
                return c
        names = sorted({c.suspension for c in self.cases})
        raise InputError(
            f"unknown suspension {suspension!r} in direction {direction!r}; choose one of {', '.join(names)} "
            f"and a direction among {', '.join(self.directions)}"
        )

    def paper_value(self, suspension: str, direction: str, key: str):
        """A value the paper reports, or None if it reports none."""
        return self.paper.get(suspension, {}).get(direction, {}).get(key)

    @property
    def suspension_names(self) -> tuple[str, ...]:
        seen = []
        for c in self.cases:
            if c.suspension not in seen:
                seen.append(c.suspension)
        return tuple(seen)


def study_file(variant: str = "two-unit") -> Path:
    """Path of the packaged definition file of a variant."""
    if variant not in _FILES:
        raise InputError(f"no study definition for variant {variant!r}; choose one of {', '.join(_FILES)}")
    return DATA_DIR / _FILES[variant]


def load_study(path=None, variant: str = "two-unit") -> StudyDefinition:
    """Read a study definition (default: the packaged two-unit study).

    Parameters
    ----------
    path : str or os.PathLike, optional
        A TOML file in the format of ``study/data/two_unit.toml``; default the packaged file
        of `variant`.
    variant : str, default "two-unit"
        Which packaged definition to read when `path` is None.

    Returns
    -------
    StudyDefinition

    Raises
    ------
    InputError
        Missing or malformed file, unknown suspension or model, bad interval, weight outside
        (0, 1), non-positive mass or integration time.
    """
    p = study_file(variant) if path is None else Path(os.fspath(path))
    if not p.is_file():
        raise InputError(f"study definition {str(p)!r} does not exist; check the path")
    try:
        with p.open("rb") as fh:
            doc = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"study definition {p.name} is not valid TOML ({exc}); fix the file") from None
    where = f"study definition {p.name}"

    def need(mapping, key, what=None):
        if key not in mapping:
            raise InputError(f"{where}: missing {what or key!r}; add it")
        return mapping[key]

    def positive(value, what):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise InputError(f"{where}: {what} must be a positive number, got {value!r}; fix the file")
        return float(value)

    weight = validate_weight(need(doc, "weight"))
    T = positive(need(doc, "integration_time_s"), "integration_time_s")
    start = need(doc, "window_start_s")
    if isinstance(start, bool) or not isinstance(start, (int, float)) or not math.isfinite(start) or start < 0:
        raise InputError(f"{where}: window_start_s must be >= 0, got {start!r}; fix the file")

    directions = {}
    for name, d in need(doc, "directions").items():
        if name not in DIRECTIONS:
            raise InputError(f"{where}: unknown direction {name!r}; directions are {', '.join(DIRECTIONS)}")
        directions[name] = Direction(name, str(d.get("part", "")), positive(need(d, "mass_kg", f"directions.{name}.mass_kg"),
                                                                        f"directions.{name}.mass_kg"),
                                     str(need(d, "record_axis", f"directions.{name}.record_axis")))

    models = need(doc, "suspensions")
    intervals = need(doc, "intervals")
    units = doc.get("units", {})
    cases = []
    for suspension in models:
        if suspension not in SUSPENSIONS:
            raise InputError(f"{where}: unknown suspension {suspension!r}; the study's are {', '.join(SUSPENSIONS)}")
        for direction in directions:
            model = need(models[suspension], direction, f"suspensions.{suspension}.{direction}")
            if model not in MODEL_VARIABLES:
                raise InputError(f"{where}: unknown model {model!r} for {suspension} {direction}; "
                                 f"choose one of {', '.join(MODEL_VARIABLES)}")
            box = need(intervals.get(suspension, {}), direction, f"intervals.{suspension}.{direction}")
            variables = []
            for var in MODEL_VARIABLES[model]:
                bounds = need(box, var, f"intervals.{suspension}.{direction}.{var}")
                if not isinstance(bounds, list) or len(bounds) != 2:
                    raise InputError(f"{where}: intervals.{suspension}.{direction}.{var} must be [lower, upper]; fix the file")
                variables.append(DesignVariable(var, bounds[0], bounds[1], str(units.get(var, ""))))
            extra = sorted(set(box) - set(MODEL_VARIABLES[model]))
            if extra:
                raise InputError(f"{where}: intervals.{suspension}.{direction} has unknown variable {extra[0]!r}; "
                                 f"{model} takes {', '.join(MODEL_VARIABLES[model])}")
            cases.append(CaseDefinition(suspension, direction, model, tuple(variables)))

    opt = doc.get("optimiser", {})
    try:
        algorithm = DifferentialEvolution(population_size=opt.get("population_size", 10),
                                          polish=bool(opt.get("polish", True)))
        termination = Termination(max_generations=opt.get("max_generations", 100), tol=opt.get("tol", 1e-3))
    except InputError as exc:
        raise InputError(f"{where}: [optimiser]: {exc}") from None

    return StudyDefinition(
        variant=str(doc.get("variant", variant)),
        title=str(doc.get("title", "")),
        citation=str(doc.get("citation", "")),
        weight=weight,
        integration_time_s=T,
        window_start_s=float(start),
        weighting=str(doc.get("weighting", "Wd")),
        total_value_factors=str(doc.get("total_value_factors", "comfort")),
        directions=MappingProxyType(directions),
        cases=tuple(cases),
        paper=MappingProxyType(dict(doc.get("paper", {}))),
        algorithm=algorithm,
        termination=termination,
        path=str(p),
    )
