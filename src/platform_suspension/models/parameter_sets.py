"""Damper parameter sets: identified (or assumed, or calibrated) MR damper models as data.

Every set is a TOML file, one per source, in ``models/data`` (shipped with the package)
or anywhere else (pass its path). A file states the model it parametrises, its source, its
status, the unit and identified range of its command, and the parameter values in SI units::

    name = "spencer_1997_sd1000"          # optional; defaults to the file stem
    model = "bouc-wen"                    # or "lugre"
    status = "published"                  # "published" | "assumed" | "calibrated" | "identified"
    citation = "Spencer, Dyke, Sain, Carlson (1997) ..."
    command_unit = "V"
    command_range = [0.0, 2.25]
    notes = "..."
    [parameters]
    c0a = 2100.0  # N s/m
    ...

A *calibrated* set derives from another one and records how it was obtained::

    status = "calibrated"
    derived_from = "spencer_1997_sd1000"  # a set name or a path (relative to this file)
    force_scale = 0.052                   # relative to the parent set
    [calibration]                         # free-form record of the calibration inputs
    target = "27.1 % improvement of the MR suspension in x"
    ...

The loader resolves ``derived_from``: model, command unit and range, citation and parameters
come from the parent unless the file overrides them (a ``[parameters]`` table in the derived
file overrides single values), and the force scales multiply. A user adds a set by dropping a
file into ``models/data`` (it is then listed by :func:`available_parameter_sets` and can
be named) or by passing the path of a file anywhere.

An *identified* set (``status = "identified"``, written by ``platform-suspension damper
identify``) is a stand-alone set fitted to measured damper tests; its ``[identification]``
table records the records, the fit settings and the errors it came from.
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

#: Folder of the parameter sets shipped with the package.
DATA_DIR = Path(__file__).with_name("data")

#: Damper models a set can parametrise, with the parameters each one needs.
MODEL_PARAMETERS = {
    "bouc-wen": ("c0a", "c0b", "c1a", "c1b", "k0", "k1", "x0", "alpha_a", "alpha_b",
                 "gamma", "beta", "A", "n"),
    "lugre": ("sigma0a", "sigma0b", "sigma1a", "sigma1b", "sigma2a", "sigma2b",
              "F0", "A_C", "B_C", "F_SA", "F_SB", "v_sA", "v_sB"),
}

#: Optional parameters (identified command dynamics): Spencer's first-order filter rate eta
#: [1/s] and a pure command delay [s].
OPTIONAL_PARAMETERS = ("eta", "delay")

#: Parameters that are forces per unit of motion or command; the force-size factor scales them.
#: Scaling all of them by f multiplies the damper force by f for any motion and keeps the
#: hysteresis shape: in the Bouc-Wen model y' = (alpha z + c0 r' + k0 (r - y)) / (c0 + c1)
#: is a ratio of scaled coefficients, so y, w = r' - y' and z (whose own parameters gamma,
#: beta, A, n are not forces) evolve exactly as before, and F = c1 y' + k1 (r - x0) scales by
#: f. In the LuGre model z' = s - sigma0 |s| z / g(s) holds the ratio sigma0 / g, both
#: scaled, so z is unchanged and F = sigma0 z + sigma1 z' + sigma2 s scales by f. Lengths and
#: velocities (x0, v_S) and the command scale of the Langevin function (B_C) stay.
SCALED_PARAMETERS = {
    "bouc-wen": ("c0a", "c0b", "c1a", "c1b", "k0", "k1", "alpha_a", "alpha_b"),
    "lugre": ("sigma0a", "sigma0b", "sigma1a", "sigma1b", "sigma2a", "sigma2b",
              "F0", "A_C", "F_SA", "F_SB"),
}

STATUSES = ("published", "assumed", "calibrated", "identified")


@dataclass(frozen=True, repr=False)
class DamperParameterSet:
    """One identified, assumed or calibrated parameter set of an MR damper model.

    Attributes
    ----------
    name : str
        Set name (the file stem unless the file names itself).
    model : str
        ``"bouc-wen"`` (modified Bouc-Wen, Spencer et al. 1997) or ``"lugre"``.
    status : str
        ``"published"``, ``"assumed"``, ``"calibrated"`` or ``"identified"``.
    citation : str
        Source of the values.
    command_unit : str
        Unit of the command the set was identified with (``"V"``, ``"A"``).
    command_range : tuple of float
        Command range the set was identified over [command unit].
    parameters : Mapping[str, float]
        Parameter values in SI units, before the force-size factor.
    force_scale : float
        Force-size factor of the set (1 for a published set) [-]: multiplies every force
        coefficient (:data:`SCALED_PARAMETERS`).
    derived_from : str or None
        Name of the parent set of a calibrated set.
    notes : str
        Free text from the file.
    calibration : Mapping or None
        Record of the calibration that produced a calibrated set.
    identification : Mapping or None
        Record of the identification that produced an identified set (records, fit
        settings, errors).
    path : str
        File the set was read from.
    """

    name: str
    model: str
    status: str
    citation: str
    command_unit: str
    command_range: tuple[float, float]
    parameters: Mapping[str, float]
    force_scale: float = 1.0
    derived_from: str | None = None
    notes: str = ""
    calibration: Mapping | None = None
    path: str = field(default="", compare=False)
    identification: Mapping | None = field(default=None, compare=False)

    def __repr__(self) -> str:
        return (f"DamperParameterSet({self.name!r}, model={self.model!r}, status={self.status!r}, "
                f"force_scale={self.force_scale:g})")

    def __hash__(self) -> int:
        # The mappings are read-only views; hash their contents (the calibration record is
        # free-form and left out).
        return hash((self.name, self.model, self.status, self.command_range, self.force_scale,
                     tuple(sorted(self.parameters.items()))))

    def scaled_parameters(self, force_scale: float | None = None) -> dict[str, float]:
        """Parameters with the force coefficients multiplied by a force-size factor.

        Parameters
        ----------
        force_scale : float or None
            Factor [-]; None uses the set's own :attr:`force_scale`.

        Returns
        -------
        dict
            Parameter values in SI units, ready for the force models.
        """
        f = self.force_scale if force_scale is None else float(force_scale)
        scaled = SCALED_PARAMETERS[self.model]
        return {key: (value * f if key in scaled else value) for key, value in self.parameters.items()}

    @property
    def command_lag(self) -> float | None:
        """Time constant of the set's identified first-order command filter, 1/eta [s], or None."""
        eta = self.parameters.get("eta")
        return None if eta is None else 1.0 / eta

    @property
    def command_delay(self) -> float:
        """The set's identified pure command delay [s] (0 when it has none)."""
        return float(self.parameters.get("delay", 0.0))


def available_parameter_sets() -> tuple[str, ...]:
    """Names of the parameter sets in the package's data folder, sorted.

    Returns
    -------
    tuple of str
        Names accepted by :func:`load_parameter_set` (file stems of ``models/data/*.toml``
        that hold a damper set).
    """
    names = []
    for path in sorted(DATA_DIR.glob("*.toml")):
        try:
            with path.open("rb") as fh:
                doc = tomllib.load(fh)
        except (OSError, tomllib.TOMLDecodeError):
            continue
        if "model" in doc or "derived_from" in doc:
            names.append(path.stem)
    return tuple(names)


def load_parameter_set(name_or_path) -> DamperParameterSet:
    """Read a damper parameter set by name (from the package's data folder) or from a path.

    Parameters
    ----------
    name_or_path : str, os.PathLike or DamperParameterSet
        A set name listed by :func:`available_parameter_sets`, the path of a TOML set file,
        or a set already loaded (returned as is).

    Returns
    -------
    DamperParameterSet

    Raises
    ------
    InputError
        Unknown name, missing file, malformed file, missing or invalid parameter, or a
        ``derived_from`` chain that is circular.
    """
    if isinstance(name_or_path, DamperParameterSet):
        return name_or_path
    path = _resolve(name_or_path, base=None)
    stat = path.stat()
    return _load_cached(str(path), stat.st_mtime_ns, stat.st_size)


# Models are built often (one per design when an optimiser uses replace()); a set is read
# once per file version.
_CACHE: dict[tuple[str, int, int], DamperParameterSet] = {}


def _load_cached(path: str, mtime_ns: int, size: int) -> DamperParameterSet:
    key = (path, mtime_ns, size)
    if key not in _CACHE:
        _CACHE[key] = _load(Path(path), chain=())
    return _CACHE[key]


def _resolve(name_or_path, base: Path | None) -> Path:
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise InputError(
            f"parameter set must be a name or a path, got {type(name_or_path).__name__}; "
            f"give one of {', '.join(available_parameter_sets())} or a .toml file"
        )
    text = os.fspath(name_or_path)
    looks_like_path = text.endswith(".toml") or os.sep in text or "/" in text
    if looks_like_path:
        path = Path(text).expanduser()
        if not path.is_absolute() and base is not None:
            path = base / path
        if not path.is_file():
            raise InputError(f"parameter set file {text!r} not found; check the path")
        return path.resolve()
    path = DATA_DIR / f"{text}.toml"
    if not path.is_file():
        raise InputError(
            f"unknown parameter set {text!r}; choose one of {', '.join(available_parameter_sets())} "
            f"or pass the path of a .toml set file"
        )
    return path.resolve()


def _number(value, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where}: parameter {key!r} must be a number, got {value!r}; fix the set file")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{where}: parameter {key!r} is not finite; fix the set file")
    return value


def _load(path: Path, chain: tuple[str, ...]) -> DamperParameterSet:
    where = f"parameter set {path.name}"
    if str(path) in chain:
        raise InputError(f"{where}: derived_from chain is circular ({' -> '.join(chain)}); fix derived_from")
    try:
        with path.open("rb") as fh:
            doc = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{where} is not valid TOML ({exc}); fix the file") from None

    parent = None
    derived_from = doc.get("derived_from")
    if derived_from is not None:
        if not isinstance(derived_from, str):
            raise InputError(f"{where}: derived_from must be a set name or path; fix the set file")
        parent = _load(_resolve(derived_from, base=path.parent), chain + (str(path),))

    def get(key, default=None):
        if key in doc:
            return doc[key]
        if parent is not None and hasattr(parent, key):
            return getattr(parent, key)
        return default

    model = get("model")
    if model not in MODEL_PARAMETERS:
        raise InputError(f"{where}: model must be one of {', '.join(MODEL_PARAMETERS)}, got {model!r}; fix the set file")
    if parent is not None and parent.model != model:
        raise InputError(f"{where}: model {model!r} differs from its parent's {parent.model!r}; fix the set file")
    status = doc.get("status", "calibrated" if parent is not None else None)
    if status not in STATUSES:
        raise InputError(f"{where}: status must be one of {', '.join(STATUSES)}, got {status!r}; fix the set file")

    params: dict[str, float] = dict(parent.parameters) if parent is not None else {}
    table = doc.get("parameters", {})
    if not isinstance(table, dict):
        raise InputError(f"{where}: [parameters] must be a table; fix the set file")
    allowed = MODEL_PARAMETERS[model] + OPTIONAL_PARAMETERS
    for key, value in table.items():
        if key not in allowed:
            raise InputError(f"{where}: unknown parameter {key!r} for model {model}; the model takes {', '.join(allowed)}")
        params[key] = _number(value, key, where)
    missing = [key for key in MODEL_PARAMETERS[model] if key not in params]
    if missing:
        raise InputError(f"{where}: missing parameters {', '.join(missing)}; add them to [parameters]")
    _check_physical(model, params, where)

    command_range = get("command_range")
    try:
        lo, hi = (float(v) for v in command_range)
    except (TypeError, ValueError):
        raise InputError(f"{where}: command_range must be [low, high]; fix the set file") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise InputError(f"{where}: command_range must satisfy 0 <= low < high, got [{lo:g}, {hi:g}]; fix the set file")
    unit = get("command_unit")
    if not isinstance(unit, str) or not unit:
        raise InputError(f"{where}: command_unit is missing (e.g. \"V\" or \"A\"); add it")

    own_scale = _number(doc.get("force_scale", 1.0), "force_scale", where)
    if own_scale <= 0:
        raise InputError(f"{where}: force_scale must be > 0, got {own_scale:g}; fix the set file")
    force_scale = own_scale * (parent.force_scale if parent is not None else 1.0)

    calibration = doc.get("calibration")
    if calibration is not None and not isinstance(calibration, dict):
        raise InputError(f"{where}: [calibration] must be a table; fix the set file")

    identification = doc.get("identification")
    if identification is not None and not isinstance(identification, dict):
        raise InputError(f"{where}: [identification] must be a table; fix the set file")

    return DamperParameterSet(
        name=str(doc.get("name", path.stem)),
        model=model,
        status=status,
        citation=str(get("citation", "")),
        command_unit=unit,
        command_range=(lo, hi),
        parameters=MappingProxyType(params),
        force_scale=force_scale,
        derived_from=parent.name if parent is not None else None,
        notes=str(doc.get("notes", "")),
        calibration=MappingProxyType(dict(calibration)) if calibration is not None else None,
        path=str(path),
        identification=MappingProxyType(dict(identification)) if identification is not None else None,
    )


def _check_physical(model: str, p: Mapping[str, float], where: str) -> None:
    """Refuse values for which the model is not defined or not dissipative."""
    def need(cond: bool, what: str) -> None:
        if not cond:
            raise InputError(f"{where}: {what}; fix the set file")

    if model == "bouc-wen":
        for key in ("c0a", "c1a", "k0", "k1", "x0", "alpha_a", "A"):
            need(p[key] >= 0, f"{key} must be >= 0, got {p[key]:g}")
        for key in ("c0b", "c1b", "alpha_b"):
            need(p[key] >= 0, f"{key} must be >= 0 (force grows with command), got {p[key]:g}")
        need(p["c0a"] + p["c1a"] > 0, "c0a + c1a must be > 0 (the internal dashpots carry the motion)")
        need(p["c1a"] > 0, "c1a must be > 0")
        need(p["n"] >= 1, f"n must be >= 1, got {p['n']:g}")
        # gamma >= |beta| keeps the hysteretic variable bounded and the loop dissipative.
        need(p["gamma"] >= abs(p["beta"]), f"gamma must be >= |beta| (got {p['gamma']:g}, {p['beta']:g})")
        need(p["gamma"] + p["beta"] > 0, "gamma + beta must be > 0 (bounded hysteretic variable)")
    else:
        for key in ("sigma0b", "F0", "F_SB", "B_C", "v_sB"):
            need(p[key] > 0, f"{key} must be > 0, got {p[key]:g}")
        for key in ("sigma1b", "sigma2b"):
            need(p[key] >= 0, f"{key} must be >= 0, got {p[key]:g}")
        for key in ("sigma0a", "sigma1a", "sigma2a", "A_C", "F_SA", "v_sA"):
            need(p[key] >= 0, f"{key} must be >= 0 (coefficients must not fall with command), got {p[key]:g}")
    if "eta" in p:
        need(p["eta"] > 0, f"eta must be > 0, got {p['eta']:g}")
    if "delay" in p:
        need(p["delay"] >= 0, f"delay must be >= 0 s, got {p['delay']:g}")
