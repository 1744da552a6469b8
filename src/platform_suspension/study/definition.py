"""A study as data: a TOML file a user writes, read into a :class:`StudyDefinition`.

Format (see :data:`~platform_suspension.study.template.STUDY_TEMPLATE` for a commented file)::

    [study]        name, platform ("two-unit" | "plate-3dof"), weight (w of Eq. 27),
                   integration_time_s (T of Eq. 28-29), window_start_s, and optionally title,
                   citation, weighting ("Wd"), total_value_factors ("comfort"), compare_with
    [excitation]   record ("default", a path relative to the study file, or an ISO 7096 class
                   "EM1" ... "EM9" for its synthetic vertical record), fs, units, columns,
                   highpass_hz (cut-off of the band removed before integration; default 1 Hz
                   on the embedded record, the paper's, and 0 on a record file or an ISO
                   7096 class's record: only their mean and linear trend removed)
    [platform]     options of the platform (the plate: geometry; a platform file: output,
                   stroke_m of its objective output's travel)
    [directions.x] mass_kg, springs (default 4), part, record_axis, stroke_m (end stop to
                   end stop: the optimum's peak relative displacement is at most half of it)
                   (and [directions.y])
    [suspensions.NAME.DIRECTION]
                   model ("passive" | "skyhook" | "mr-bouc-wen" | "mr-lugre"), the search
                   interval [lower, upper] of each of its design variables (k, c / c_sky /
                   command), and for an MR model parameter_set and force_scale (optional)
    [optimiser]    population_size, max_generations, tol, polish (optional)
    [paper]        the published values (only the packaged paper studies print them)

A study that lists only some suspensions or directions runs those. Every problem is a
one-line :class:`~platform_suspension.errors.InputError` naming the key and the fix.
"""

from __future__ import annotations

import difflib
import math
import os
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from ..errors import InputError, in_context
from ..excitation import is_iso7096_class_name
from ..optimization import DesignVariable, DifferentialEvolution, Termination, validate_weight
from ..platforms.files import packaged_platforms, platform_path

#: Folder of the packaged study files (the paper's studies).
DATA_DIR = Path(__file__).with_name("data")
#: The paper's studies, by name: the files ``reproduce`` runs.
PAPER_STUDIES = {"two-unit": "two_unit.toml", "plate-3dof": "plate_3dof.toml"}
#: Every packaged study, by name: the paper's and the seat's (a study of a platform file).
PACKAGED_STUDIES = {**PAPER_STUDIES, "seat": "seat.toml"}

_SECTIONS = ("study", "excitation", "platform", "directions", "suspensions", "optimiser", "paper")
_STUDY_KEYS = ("name", "title", "citation", "platform", "weight", "integration_time_s", "window_start_s",
               "weighting", "total_value_factors", "compare_with")
_EXCITATION_KEYS = ("record", "fs", "units", "columns", "highpass_hz")
#: The study's high-pass cut-off on the embedded record when the file names none [Hz] (SPEC 4:
#: 0-1 Hz removed, the paper's method). A record file or an ISO 7096 class's record has none
#: (:data:`~platform_suspension.excitation.record.USER_RECORD_HIGHPASS_HZ`).
DEFAULT_HIGHPASS_HZ = 1.0
_DIRECTION_KEYS = ("mass_kg", "springs", "part", "record_axis", "stroke_m")
_OPTIMISER_KEYS = ("population_size", "max_generations", "tol", "polish")


@dataclass(frozen=True)
class ExcitationSource:
    """Where a study's excitation comes from.

    Attributes
    ----------
    record : str
        ``"default"`` (the embedded synthetic cabin record), a path (absolute, or made
        absolute from the study file's folder), or an ISO 7096 class name (``"EM6"``: its
        synthetic vertical record, :func:`~platform_suspension.excitation.iso7096_named_record`).
    fs : float or None
        Sampling rate of a file that does not state it [1/s].
    units : str or None
        Unit of acceleration columns without a unit tag.
    columns : str or None
        Column names of a file without a header row (e.g. ``"t,x,y,z"``).
    highpass_hz : float or None
        Cut-off of the band removed before integration [Hz]; None where the file names none:
        then the record's own (1 Hz on the embedded record, 0 on a record file).
    """

    record: str = "default"
    fs: float | None = None
    units: str | None = None
    columns: str | None = None
    highpass_hz: float | None = None

    @property
    def is_default(self) -> bool:
        return self.record == "default"

    @property
    def resolved_highpass_hz(self) -> float:
        """The cut-off on this source's own record [Hz]: the given one, else 1 Hz on the embedded
        record (the paper's) and 0 on a record file or class name (mean and trend only)."""
        if self.highpass_hz is not None:
            return float(self.highpass_hz)
        from ..excitation.record import USER_RECORD_HIGHPASS_HZ

        return DEFAULT_HIGHPASS_HZ if self.is_default else USER_RECORD_HIGHPASS_HZ


@dataclass(frozen=True)
class StudyDefinition:
    """A study: its platform, evaluation settings, suspensions and search intervals.

    Attributes
    ----------
    name : str
        Name of the study (also the stem of its output files).
    platform_name : str
        ``"two-unit"`` or ``"plate-3dof"`` (a key of :data:`~platform_suspension.study.platforms.PLATFORMS`).
    platform : TwoUnitPlatform or PlatePlatform
        The platform object.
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
    excitation : ExcitationSource
    directions : Mapping[str, Direction]
    cases : tuple of SuspensionCase
        In file order (suspension-major, then direction).
    algorithm : DifferentialEvolution
    termination : Termination
    paper : Mapping
        The ``[paper]`` section (printed only for a packaged paper study on the default record).
    compare_with : str or None
        Path of a study to compare with (the plate study: the two-unit one).
    path : str
        The file it was read from.
    overrides : tuple of str
        Settings changed from the file's (window, high-pass, intervals, record options): a
        packaged paper study so changed no longer prints the paper's values.
    warnings : tuple of str
        What the file may not mean as written, one line each with what to do (a suspension
        named in some of the study's directions only, :func:`missing_direction_warnings`).
    """

    name: str
    platform_name: str
    platform: object = field(repr=False, compare=False)
    title: str = ""
    citation: str = ""
    weight: float = 0.9
    integration_time_s: float = 20.0
    window_start_s: float = 0.0
    weighting: str = "Wd"
    total_value_factors: str = "comfort"
    excitation: ExcitationSource = field(default_factory=ExcitationSource)
    directions: Mapping[str, Direction] = field(default_factory=dict)
    cases: tuple[SuspensionCase, ...] = ()
    algorithm: DifferentialEvolution = field(default_factory=DifferentialEvolution)
    termination: Termination = field(default_factory=Termination)
    paper: Mapping = field(default_factory=dict, repr=False)
    compare_with: str | None = None
    path: str = field(default="", compare=False)
    overrides: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()

    @property
    def highpass_hz(self) -> float:
        """Cut-off of the band removed from the study's own record before integration [Hz]."""
        return self.excitation.resolved_highpass_hz

    def highpass_for(self, record) -> float:
        """The cut-off a study applies to `record` [Hz]: the file's or the command line's when one
        was given, else the record's own (a record file's 0, the embedded record's 1 Hz)."""
        given = self.excitation.highpass_hz
        return float(record.highpass_hz) if given is None else float(given)

    def with_overrides(self, *, window_start_s=None, integration_time_s=None, highpass_hz=None,
                       intervals=None, record_options=None) -> "StudyDefinition":
        """A copy with some settings replaced (command-line options); unchanged values are not overrides.

        Parameters
        ----------
        window_start_s, integration_time_s : float, optional
            Window of Eq. 28-29 [s].
        highpass_hz : float, optional
            Cut-off of the removed band [Hz].
        intervals : mapping, optional
            ``{(suspension, variable): (lower, upper)}``, applied in every direction of that
            suspension.
        record_options : mapping, optional
            ``{"fs": ..., "units": ..., "columns": ...}`` for the study's record file.

        Raises
        ------
        InputError
            An interval names a suspension or variable the study does not have, or lower >= upper.
        """
        changes, names = {}, list(self.overrides)
        if window_start_s is not None and float(window_start_s) != self.window_start_s:
            changes["window_start_s"] = float(window_start_s)
            names.append("window_start_s")
        if integration_time_s is not None and float(integration_time_s) != self.integration_time_s:
            changes["integration_time_s"] = float(integration_time_s)
            names.append("integration_time_s")
        excitation = self.excitation
        if highpass_hz is not None and (float(highpass_hz) != self.highpass_hz or excitation.highpass_hz is None):
            # Kept as given, so that it applies to a record given on the command line too; a
            # paper study's own 1 Hz given again is no override.
            if float(highpass_hz) != self.highpass_hz:
                names.append("highpass_hz")
            excitation = replace(excitation, highpass_hz=float(highpass_hz))
        given = {k: v for k, v in (record_options or {}).items() if v is not None}
        if given:
            if excitation.is_default:
                raise InputError(f"{', '.join('--' + k for k in given)} apply to a record file; the study "
                                 f"{self.name!r} uses the embedded record, so drop them")
            excitation = replace(excitation, **given)
            names.extend(given)
        if excitation is not self.excitation:
            changes["excitation"] = excitation
        if intervals:
            cases = list(self.cases)
            for (suspension, variable), (lo, hi) in intervals.items():
                hits = [i for i, c in enumerate(cases) if c.suspension == suspension]
                if not hits:
                    raise InputError(f"--interval {suspension}.{variable}: the study has no suspension "
                                     f"{suspension!r}; it has {', '.join(self.suspension_names)}")
                for i in hits:
                    c = cases[i]
                    if variable not in [v.name for v in c.variables]:
                        raise InputError(f"--interval {suspension}.{variable}: {c.label} ({c.model}) has no design "
                                         f"variable {variable!r}; it has {', '.join(v.name for v in c.variables)}")
                    try:
                        new = DesignVariable(variable, lo, hi)
                    except InputError as exc:
                        raise in_context(f"--interval {suspension}.{variable}", exc) from None
                    if new.lower < 0 or (variable == "k" and new.lower <= 0):
                        raise InputError(f"--interval {suspension}.{variable}={lo:g}:{hi:g}: the lower bound must be "
                                         f"{'> 0' if variable == 'k' else '>= 0'}; give a physical interval")
                    cases[i] = replace(c, variables=tuple(
                        replace(v, lower=new.lower, upper=new.upper) if v.name == variable else v
                        for v in c.variables))
                names.append(f"{suspension}.{variable}")
            changes["cases"] = tuple(cases)
        if not changes:
            return self
        return replace(self, overrides=tuple(dict.fromkeys(names)), **changes)

    @property
    def variant(self) -> str:
        """The study's name (the key of its results, e.g. ``"two-unit"``)."""
        return self.name

    @property
    def packaged(self) -> bool:
        """True for the paper studies shipped in ``study/data`` (only they carry paper values)."""
        try:
            p = Path(self.path).resolve()
        except (OSError, ValueError):
            return False
        return p.parent == DATA_DIR.resolve() and p.name in PAPER_STUDIES.values()

    def case(self, suspension: str, direction: str) -> SuspensionCase:
        """The case of one suspension in one direction."""
        for c in self.cases:
            if c.suspension == suspension and c.direction == direction:
                return c
        raise InputError(f"the study has no suspension {suspension!r} in direction {direction!r}; it has "
                         + ", ".join(c.label for c in self.cases))

    def with_case(self, case: SuspensionCase) -> "StudyDefinition":
        """A copy with one case replaced (same suspension and direction)."""
        self.case(case.suspension, case.direction)
        cases = tuple(case if (c.suspension, c.direction) == (case.suspension, case.direction) else c
                      for c in self.cases)
        return replace(self, cases=cases)

    @property
    def suspension_names(self) -> tuple[str, ...]:
        seen: list[str] = []
        for c in self.cases:
            if c.suspension not in seen:
                seen.append(c.suspension)
        return tuple(seen)

    def paper_value(self, suspension: str, direction: str, key: str):
        """A value the paper reports, or None."""
        return self.paper.get(suspension, {}).get(direction, {}).get(key)


def paper_study_file(name: str = "two-unit") -> Path:
    """Path of a packaged study (``"two-unit"``, ``"plate-3dof"``, ``"seat"``)."""
    if name not in PACKAGED_STUDIES:
        raise InputError(f"no packaged study {name!r}; choose one of {', '.join(PACKAGED_STUDIES)}")
    return DATA_DIR / PACKAGED_STUDIES[name]


def load_study(path=None) -> StudyDefinition:
    """Read a study file (default: the packaged two-unit paper study).

    Parameters
    ----------
    path : str or os.PathLike, optional
        A study TOML file, or the name of a packaged study (``"two-unit"``, ``"plate-3dof"``, ``"seat"``;
        a file of that name, where one exists, is read instead).

    Returns
    -------
    StudyDefinition

    Raises
    ------
    InputError
        Missing or malformed file; unknown section or key; unknown platform, model or
        parameter set; missing interval; lower >= upper; weight outside (0, 1);
        non-positive mass or integration time.
    """
    if path is None:
        p = paper_study_file("two-unit")
    elif os.fspath(path) in PACKAGED_STUDIES and not Path(os.fspath(path)).exists():
        p = paper_study_file(os.fspath(path))
    else:
        p = Path(os.fspath(path))
    if not p.is_file():
        raise InputError(f"study file {str(p)!r} does not exist; check the path or write one with "
                         "`platform-suspension study init FILE.toml`")
    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"study file {p.name} is not valid TOML ({exc}); fix the file") from None
    except UnicodeDecodeError:
        raise InputError(f"study file {p.name} is not UTF-8 text; save it as UTF-8") from None
    return parse_study(doc, p)


def parse_study(doc: Mapping, path: Path) -> StudyDefinition:
    """A :class:`StudyDefinition` from a parsed TOML document read from `path`."""
    # The platform classes import the compiled models (seconds): only when a file is parsed.
    from .platforms import PLATFORMS, FilePlatform

    where = f"study file {path.name}"
    _no_unknown(doc, _SECTIONS, where, "section", prefix="[", suffix="]")

    def table(mapping, key, label):
        value = mapping.get(key, {})
        if not isinstance(value, Mapping):
            raise InputError(f"{where}: {label} must be a table; write it as [{label}]")
        return value

    study = table(doc, "study", "study")
    if not study:
        raise InputError(f"{where}: missing [study] section; add name, platform, weight, integration_time_s, "
                         "window_start_s")
    _no_unknown(study, _STUDY_KEYS, where, "key", prefix="[study].")

    def need(mapping, key, label):
        if key not in mapping:
            raise InputError(f"{where}: missing {label}; add it")
        return mapping[key]

    def number(value, label, *, positive=True):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InputError(f"{where}: {label} must be a number, got {value!r}; fix the file")
        if positive and value <= 0:
            raise InputError(f"{where}: {label} must be positive, got {value!r}; fix the file")
        if not positive and value < 0:
            raise InputError(f"{where}: {label} must be >= 0, got {value!r}; fix the file")
        return float(value)

    name = str(need(study, "name", "[study].name"))
    platform_name = str(need(study, "platform", "[study].platform"))
    if platform_name not in PLATFORMS and not _platform_file(platform_name, path.parent):
        raise InputError(f"{where}: unknown platform {platform_name!r} in [study].platform; "
                         f"choose one of {', '.join(PLATFORMS)}, a packaged platform file "
                         f"({', '.join(packaged_platforms())}) or a path to a platform file (.toml)")
    weight = need(study, "weight", "[study].weight")
    try:
        weight = validate_weight(weight)
    except InputError as exc:
        raise in_context(f"{where}: [study].weight", exc, subject=where) from None
    T = number(need(study, "integration_time_s", "[study].integration_time_s"), "[study].integration_time_s")
    start = number(need(study, "window_start_s", "[study].window_start_s"), "[study].window_start_s", positive=False)

    options = table(doc, "platform", "platform")
    if platform_name not in PLATFORMS:
        platform = FilePlatform.from_file(platform_name, options, where, base_dir=path.parent)
    elif PLATFORMS[platform_name].options:
        platform = PLATFORMS[platform_name].from_options(options, where, base_dir=path.parent)
    else:
        platform = PLATFORMS[platform_name].from_options(options, where)

    excitation = _excitation(table(doc, "excitation", "excitation"), path, where, number)
    if isinstance(platform, FilePlatform):
        directions = platform.default_directions()
        if "directions" in doc:
            raise InputError(f"{where}: a platform file's study takes no [directions]; its direction is its "
                             f"output's axis ({', '.join(directions)})")
        cases = platform.parse_cases(table(doc, "suspensions", "suspensions"), directions, where)
        if study.get("weighting", platform.weighting) != platform.weighting:
            raise InputError(f"{where}: [study].weighting {study['weighting']!r} differs from the {platform.weighting} of "
                             f"output {platform.output!r} (its axis's); drop the key")
    else:
        directions = _directions(table(doc, "directions", "directions"), platform, where, number)
        cases = _cases(table(doc, "suspensions", "suspensions"), directions, where, path.parent)

    opt = table(doc, "optimiser", "optimiser")
    _no_unknown(opt, _OPTIMISER_KEYS, where, "key", prefix="[optimiser].")
    for key in ("population_size", "max_generations", "tol"):
        if key in opt:
            number(opt[key], f"[optimiser].{key}", positive=False)  # a number; the optimiser checks its range
    try:
        algorithm = DifferentialEvolution(population_size=opt.get("population_size", 10),
                                          polish=bool(opt.get("polish", True)))
        termination = Termination(max_generations=opt.get("max_generations", 100), tol=opt.get("tol", 1e-3))
    except InputError as exc:
        raise in_context(f"{where}: [optimiser]", exc, subject=where) from None

    compare_with = study.get("compare_with")
    if compare_with is not None:
        target = Path(os.fspath(path.parent / str(compare_with)))
        if not target.is_file():
            raise InputError(f"{where}: [study].compare_with {str(compare_with)!r} not found; give a study file "
                             "path relative to this file")
        compare_with = str(target)

    definition = StudyDefinition(
        name=name, platform_name=platform_name, platform=platform, title=str(study.get("title", "")),
        citation=str(study.get("citation", "")), weight=weight, integration_time_s=T, window_start_s=start,
        weighting=platform.weighting if isinstance(platform, FilePlatform) else str(study.get("weighting", "Wd")), total_value_factors=str(study.get("total_value_factors", "comfort")),
        excitation=excitation, directions=MappingProxyType(directions), cases=cases, algorithm=algorithm,
        termination=termination, paper=MappingProxyType(dict(doc.get("paper", {}))), compare_with=compare_with,
        path=str(path), warnings=missing_direction_warnings(cases, tuple(directions)),
    )
    platform.validate(definition, where)
    return definition


def _platform_file(name: str, base_dir: Path) -> bool:
    """True when `name` is a packaged platform file's name or a platform file's path."""
    try:
        platform_path(name, base_dir)
    except InputError:
        return False
    return True


def missing_direction_warnings(cases, directions) -> tuple[str, ...]:
    """A warning for each suspension named in some of the study's directions only.

    Such a suspension runs in the directions it has, but has no vibration total value a_V
    (Eq. 30 needs every direction). A misspelt table (``[suspensions.pasive.y]`` beside
    ``[suspensions.passive.x]``) would otherwise be taken silently as a new suspension and the
    intended one lose its a_V, so the warning names the nearest suspension name given in the
    missing direction (:func:`difflib.get_close_matches`), when there is one.

    Parameters
    ----------
    cases : sequence of SuspensionCase
    directions : sequence of str
        The study's directions (``[directions.*]``).

    Returns
    -------
    tuple of str
        One line per suspension and missing direction, in file order.
    """
    present: dict[str, list[str]] = {}
    for c in cases:
        present.setdefault(c.suspension, []).append(c.direction)
    out = []
    for name, have in present.items():
        for direction in (d for d in directions if d not in have):
            there = [n for n, h in present.items() if direction in h and n != name]
            near = difflib.get_close_matches(name, there, n=1)
            text = (f"suspension {name!r} is given for {', '.join(have)} only, not for {direction}, so it has no "
                    f"total value a_V; ")
            if near:
                text += (f"{direction} has the near name {near[0]!r}: if they are one suspension, give both one "
                         f"name ([suspensions.{near[0]}.{direction}] -> [suspensions.{name}.{direction}], or the "
                         f"other way round)")
            else:
                text += f"add [suspensions.{name}.{direction}] if it should have one"
            out.append(text)
    return tuple(out)


def _no_unknown(mapping: Mapping, allowed, where: str, what: str, *, prefix: str = "", suffix: str = "") -> None:
    extra = [k for k in mapping if k not in allowed]
    if extra:
        raise InputError(f"{where}: unknown {what} {prefix}{extra[0]}{suffix}; allowed: {', '.join(allowed)}")


def _excitation(table: Mapping, path: Path, where: str, number) -> ExcitationSource:
    _no_unknown(table, _EXCITATION_KEYS, where, "key", prefix="[excitation].")
    record = str(table.get("record", "default"))
    fs = table.get("fs")
    fs = None if fs is None else number(fs, "[excitation].fs")
    units = table.get("units")
    columns = table.get("columns")
    highpass = table.get("highpass_hz")
    highpass = None if highpass is None else number(highpass, "[excitation].highpass_hz", positive=False)
    if highpass is not None and highpass >= 20.0:
        raise InputError(f"{where}: [excitation].highpass_hz = {highpass:g} Hz removes the band the platform "
                         "isolates; give a cut-off below 20 Hz (the study: 1)")
    if record == "default":
        if fs is not None or units is not None or columns is not None:
            raise InputError(f"{where}: [excitation].fs / units / columns apply to a record file only; "
                             "drop them or give record = \"path/to/record.csv\"")
        return ExcitationSource(highpass_hz=highpass)
    p = Path(record)
    if not p.is_absolute():
        p = path.parent / p
    if not p.is_file() and is_iso7096_class_name(record) and len(Path(record).parts) == 1:
        # An ISO 7096 class name: its synthetic vertical record (excitation.load generates it).
        if fs is not None or units is not None or columns is not None:
            raise InputError(f"{where}: [excitation].fs / units / columns apply to a record file only; "
                             f"{record!r} is the synthetic ISO 7096 record of that class, so drop them")
        return ExcitationSource(record.strip().upper(), highpass_hz=highpass)
    if not p.is_file():
        raise InputError(f"{where}: [excitation].record {record!r} not found (looked for {str(p)!r}); "
                         "give a path relative to the study file, or \"default\"")
    return ExcitationSource(str(p), fs, None if units is None else str(units),
                            None if columns is None else str(columns), highpass)


def _directions(table: Mapping, platform, where: str, number) -> dict[str, Direction]:
    from .platforms import Direction

    if not table:
        raise InputError(f"{where}: missing [directions.x] / [directions.y]; add at least one direction")
    out = {}
    for name, d in table.items():
        if name not in platform.directions:
            raise InputError(f"{where}: unknown direction [directions.{name}]; the {platform.name} platform has "
                             f"{', '.join(platform.directions)}")
        if not isinstance(d, Mapping):
            raise InputError(f"{where}: [directions.{name}] must be a table; write it as [directions.{name}]")
        _no_unknown(d, _DIRECTION_KEYS, where, "key", prefix=f"[directions.{name}].")
        mass = d.get("mass_kg")
        mass = None if mass is None else number(mass, f"[directions.{name}].mass_kg")
        springs = d.get("springs", 4)
        if isinstance(springs, bool) or not isinstance(springs, int) or springs < 1:
            raise InputError(f"{where}: [directions.{name}].springs must be a positive integer, got {springs!r}; "
                             "give the number of springs of stiffness k (the study: 4)")
        stroke = d.get("stroke_m")
        if stroke is not None:
            if not platform.unit_per_direction:
                raise InputError(f"{where}: [directions.{name}].stroke_m applies to a platform of one unit per direction; the "
                                 f"{platform.name} platform takes none, so drop it")
            stroke = number(stroke, f"[directions.{name}].stroke_m")
        out[name] = Direction(name, mass, int(springs), str(d.get("part", "")), str(d.get("record_axis", name)),
                              stroke)
    return out


def _cases(table: Mapping, directions: Mapping, where: str, base_dir: Path) -> tuple[SuspensionCase, ...]:
    from ..models import available_parameter_sets
    from .platforms import MODEL_VARIABLES, MR_MODELS, SuspensionCase

    if not table:
        raise InputError(f"{where}: no [suspensions.NAME.DIRECTION] table; add e.g. [suspensions.passive.x] "
                         "with model = \"passive\", k = [lo, hi], c = [lo, hi]")
    cases = []
    for suspension, per in table.items():
        if not isinstance(per, Mapping) or not per:
            raise InputError(f"{where}: [suspensions.{suspension}] needs a table per direction, e.g. "
                             f"[suspensions.{suspension}.x]")
        for direction, spec in per.items():
            label = f"[suspensions.{suspension}.{direction}]"
            if direction not in directions:
                raise InputError(f"{where}: {label}: no [directions.{direction}] in the study; add it or remove "
                                 "the table")
            if not isinstance(spec, Mapping):
                raise InputError(f"{where}: {label} must be a table with model and intervals")
            model = spec.get("model")
            if model is None:
                raise InputError(f"{where}: missing {label}.model; choose one of {', '.join(MODEL_VARIABLES)}")
            if model not in MODEL_VARIABLES:
                raise InputError(f"{where}: unknown model {model!r} in {label}; choose one of "
                                 f"{', '.join(MODEL_VARIABLES)}")
            names = MODEL_VARIABLES[model]
            allowed = ("model",) + names + (("parameter_set", "force_scale") if model in MR_MODELS else ())
            extra = [k for k in spec if k not in allowed]
            if extra:
                hint = (" (a damper parameter set applies to an MR model only)"
                        if extra[0] in ("parameter_set", "force_scale") else "")
                raise InputError(f"{where}: unknown key {label}.{extra[0]}{hint}; {model} takes "
                                 f"{', '.join(allowed[1:])}")
            variables = []
            for var in names:
                if var not in spec:
                    raise InputError(f"{where}: missing interval {label}.{var}; add {var} = [lower, upper]")
                bounds = spec[var]
                if not isinstance(bounds, list) or len(bounds) != 2:
                    raise InputError(f"{where}: {label}.{var} must be [lower, upper], got {bounds!r}; fix the file")
                try:
                    variables.append(DesignVariable(var, bounds[0], bounds[1]))
                except InputError as exc:
                    raise in_context(f"{where}: {label}.{var}", exc, subject=where) from None
            pset = spec.get("parameter_set")
            if pset is not None:
                pset = str(pset)
                if Path(pset).suffix:
                    p = Path(pset) if Path(pset).is_absolute() else base_dir / pset
                    if not p.is_file():
                        raise InputError(f"{where}: {label}.parameter_set file {str(p)!r} not found; give a path "
                                         "relative to the study file or a packaged set name")
                    pset = str(p)
                elif pset not in available_parameter_sets():
                    raise InputError(f"{where}: unknown parameter set {pset!r} in {label}.parameter_set; choose one "
                                     f"of {', '.join(available_parameter_sets())} or give a path to a set file")
            scale = spec.get("force_scale")
            if scale is not None:
                if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not (math.isfinite(scale)
                                                                                        and scale > 0):
                    raise InputError(f"{where}: {label}.force_scale must be a positive number, got {scale!r}; "
                                     "give the factor on the set's forces, e.g. 1")
                scale = float(scale)
            cases.append(SuspensionCase(str(suspension), direction, model, tuple(variables), pset, scale))
    return tuple(cases)
