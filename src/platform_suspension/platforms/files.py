"""Platform files: a platform as a TOML file, packaged or a user's, read into a Structure.

The file's sections (the units are SI; a rotation's in rad, kg m^2, N m/rad):

``[platform]``
    ``name``, ``coordinates`` (a list of names), ``masses`` (one per coordinate: a diagonal mass
    matrix) or ``mass_matrix`` (a list of rows), ``base`` (the record axes the base moves in),
    optional ``title`` and ``citation``.
``[elements.NAME]``
    ``kind`` (``spring``, ``damper`` or ``end-stop``), ``coordinate`` (the relative coordinate
    it acts along, ``{ frame = 1.0, z = -1.0 }``), optional ``count`` (identical elements in
    parallel) and ``velocity`` (the absolute velocity a skyhook law measures), and its values:
    a spring's ``k``; an end stop's ``k``, ``gap`` and optional ``c``; a damper's ``model`` and
    that model's values (:data:`platform_suspension.simulation.structure.MODEL_VALUES`).
``[outputs.NAME]``
    ``acceleration`` (the point, ``{ occupant = 1.0 }``), ``axis`` (``x``, ``y`` or ``z``: its
    ISO 2631-1 weighting), optional ``factor``, ``travel``, ``weighting`` (another ISO 2631-1
    weighting than its axis's, e.g. ``"Wc"`` for a seat back) and ``point`` (the outputs of one
    point, an axis each, give its vibration total value: ``point = "seat"`` on ``seat_x`` and
    ``seat_y``).

A vertical platform is written about its static equilibrium under gravity (the ride height a
seat's adjustment sets): its springs are linear about it and its end stops' gaps measured from
it, so gravity does not enter.
"""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Mapping

from ..errors import InputError
from ..simulation.structure import Element, Output, Structure

#: The packaged platform files.
DATA_DIR = Path(__file__).parent / "data"
_PLATFORM_KEYS = ("name", "title", "citation", "coordinates", "masses", "mass_matrix", "base")
_ELEMENT_KEYS = ("kind", "coordinate", "count", "velocity")
_OUTPUT_KEYS = ("acceleration", "axis", "factor", "travel", "weighting", "point")


def packaged_platforms() -> tuple[str, ...]:
    """Names of the packaged platform files (``seat``, ``unit``, ...): the data files with a
    ``[platform]`` table (beside them, data such as the seat tests' occupants)."""
    return tuple(sorted(p.stem for p in DATA_DIR.glob("*.toml") if "platform" in tomllib.loads(p.read_text())))


def platform_path(name_or_path, base_dir=None) -> Path:
    """The file of a packaged platform's name, or a path (relative to `base_dir` if given).

    A bare file name of a packaged platform (``"seat.toml"``) that is not a file there is the
    packaged one."""
    text = os.fspath(name_or_path)
    p = Path(text)
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    if p.suffix == ".toml" and not p.is_file() and Path(text).name == text and p.stem in packaged_platforms():
        return DATA_DIR / text  # "seat.toml" with no such file beside the study: the packaged seat
    if p.suffix == ".toml" or p.is_file():
        if not p.is_file():
            raise InputError(f"platform file {str(p)!r} does not exist; check the path or choose a packaged "
                             f"platform ({', '.join(packaged_platforms())})")
        return p
    if text in packaged_platforms():
        return DATA_DIR / f"{text}.toml"
    raise InputError(f"no platform {text!r}; give a platform file (.toml) or one of {', '.join(packaged_platforms())}")


def load_platform(name_or_path, base_dir=None) -> Structure:
    """Read and check a platform file (a packaged name or a path).

    Raises
    ------
    InputError
        One line naming the file and the key: malformed TOML, unknown keys or coordinates, a
        singular mass matrix, an element a rigid motion with the base would deflect, ...
    """
    path = platform_path(name_or_path, base_dir)
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"platform file {path.name} is not valid TOML ({exc}); fix the file") from None
    except UnicodeDecodeError:
        raise InputError(f"platform file {path.name} is not UTF-8 text; save it as UTF-8") from None
    try:
        return parse_platform(doc, str(path))
    except InputError as exc:
        raise InputError(f"platform file {path.name}: {exc}") from None


def _table(mapping: Mapping, key: str) -> Mapping:
    value = mapping.get(key, {})
    if not isinstance(value, Mapping):
        raise InputError(f"{key} must be a table; write it as [{key}]")
    return value


def _unknown(mapping: Mapping, allowed, where: str) -> None:
    extra = [k for k in mapping if k not in allowed]
    if extra:
        raise InputError(f"unknown key {where}.{extra[0]}; allowed: {', '.join(allowed)}")


def parse_platform(doc: Mapping, path: str = "") -> Structure:
    """A :class:`Structure` from a parsed platform document."""
    extra = [k for k in doc if k not in ("platform", "elements", "outputs")]
    if extra:
        raise InputError(f"unknown section [{extra[0]}]; a platform file has [platform], [elements.NAME], "
                         "[outputs.NAME]")
    head = _table(doc, "platform")
    if not head:
        raise InputError("missing [platform]; give name, coordinates, masses and base")
    _unknown(head, _PLATFORM_KEYS, "[platform]")
    for key in ("name", "coordinates", "base"):
        if key not in head:
            raise InputError(f"missing [platform].{key}; add it")
    coordinates = head["coordinates"]
    if not isinstance(coordinates, list) or not all(isinstance(c, str) for c in coordinates):
        raise InputError("[platform].coordinates must be a list of names, e.g. [\"frame\", \"occupant\"]")
    base = head["base"]
    if not isinstance(base, list) or not all(isinstance(a, str) for a in base):
        raise InputError("[platform].base must be a list of record axes, e.g. [\"z\"]")
    if ("masses" in head) == ("mass_matrix" in head):
        raise InputError("[platform] needs masses (one per coordinate) or mass_matrix (rows), not both")
    if "masses" in head:
        masses = head["masses"]
        if not isinstance(masses, list) or len(masses) != len(coordinates):
            raise InputError(f"[platform].masses must list one mass per coordinate ({len(coordinates)})")
        matrix = [[masses[i] if i == j else 0.0 for j in range(len(masses))] for i in range(len(masses))]
    else:
        matrix = head["mass_matrix"]
    try:
        matrix = [[float(v) for v in row] for row in matrix]
    except (TypeError, ValueError):
        raise InputError("[platform].masses / mass_matrix must hold numbers [kg, kg m^2]") from None
    elements = []
    for name, spec in _table(doc, "elements").items():
        if not isinstance(spec, Mapping):
            raise InputError(f"[elements.{name}] must be a table")
        for key in ("kind", "coordinate"):
            if key not in spec:
                raise InputError(f"missing elements.{name}.{key}; add it")
        values = {k: v for k, v in spec.items() if k not in _ELEMENT_KEYS}
        elements.append(Element(str(name), str(spec["kind"]), spec["coordinate"], values, spec.get("count", 1),
                                spec.get("velocity")))
    outputs = []
    for name, spec in _table(doc, "outputs").items():
        if not isinstance(spec, Mapping):
            raise InputError(f"[outputs.{name}] must be a table")
        _unknown(spec, _OUTPUT_KEYS, f"outputs.{name}")
        for key in ("acceleration", "axis"):
            if key not in spec:
                raise InputError(f"missing outputs.{name}.{key}; add it")
        outputs.append(Output(str(name), spec["acceleration"], str(spec["axis"]), spec.get("factor", 1.0),
                              spec.get("travel"), str(spec.get("weighting", "")), str(spec.get("point", ""))))
    return Structure(str(head["name"]), tuple(coordinates), matrix, tuple(base), tuple(elements), tuple(outputs),
                     title=str(head.get("title", "")), citation=str(head.get("citation", "")), path=path)
