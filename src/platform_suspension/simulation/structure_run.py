"""Any platform of :mod:`.structure` over a record: its arrays, one run, a batch of designs.

:func:`structure_arrays` turns a :class:`~.structure.Structure` into the plain arrays the
compiled scheme (:mod:`.scheme`) and the linear fast path (:mod:`.linear`) read;
:func:`simulate_structure` runs one design with its histories, and
:func:`simulate_structure_batch` many designs that differ in element values (a design whose
elements are all linear by its exact discretisation, the others by the scheme in parallel).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .._validate import substep_count
from ..errors import InputError, SimulationError
from ..models import end_stop
from ..models.damper_model import GENERIC, PARAMETER_VECTOR_SIZE
from . import element_laws as el
from .structure import Structure
from .structure_results import StructureBatchMetrics, StructureRun

#: Integration rate every design gets at least [1/s] (as the unit's, SPEC 5).
INTEGRATION_RATE = 800.0
#: Largest product of the sub-step and the fastest rate of a design (its highest natural
#: frequency in rad/s with the end stops in contact, its fastest damping rate) the default
#: sub-steps allow; RK4 is stable to 2.78.
MAX_STEP_RATE_PRODUCT = 0.5
#: Design values a batch may vary (they change the matrices or the commands, not the models).
BATCH_VALUES = {"spring": ("k",), "passive": ("c",), "skyhook": ("c_sky",), "mr-bouc-wen": ("command",),
                "mr-lugre": ("command",), "custom": ("level",)}
#: Designs a batch integrates at a time: their accelerations stay below about 64 MB.
BLOCK_BYTES = 64e6


class DesignDiverged(SimulationError):
    """A design of a batch diverged: which (`design`, its index), when (`time_s` [s]) and with
    how many sub-steps per sample (`substeps`)."""

    def __init__(self, message: str, design: int, time_s: float, substeps: int):
        super().__init__(message)
        self.design, self.time_s, self.substeps = int(design), float(time_s), int(substeps)


@dataclass(frozen=True, eq=False)
class StructureArrays:
    """The arrays of one design (:func:`.scheme.integrate` names them)."""

    AK: np.ndarray
    AC: np.ndarray
    E: np.ndarray
    F: np.ndarray
    G: np.ndarray
    S: np.ndarray
    SE: np.ndarray
    O: np.ndarray
    OE: np.ndarray
    D: np.ndarray
    EI: np.ndarray
    ER: np.ndarray
    P: np.ndarray
    scheme_elements: tuple[str, ...]
    #: The laws of the models written outside the package (``DamperModel.laws``, by EI_LAW), or None.
    laws: tuple | None = None

    @property
    def linear(self) -> bool:
        return self.EI.shape[0] == 0


def batch_key(e) -> str:
    """An element's key of :data:`BATCH_VALUES`: its model's name, ``custom`` for a model
    written outside the package, or its kind."""
    return "custom" if e.custom_model else (e.model or e.kind)


def _level_is_command(model) -> bool:
    """Whether a model's design level is its command while its law is on (MR models); otherwise
    the command is 1 while on and the level enters the force law as it is (a skyhook's c_sky)."""
    return model.level == "command"


def _scheme_element(structure: Structure, e, substep_s: float, law: int = 0):
    """(EI row, ER row, parameter vector) of an element the scheme integrates; `law` is the
    index of its model's laws (a model written outside the package)."""
    ei = np.zeros(el.EI_SIZE, dtype=np.int64)
    er = np.zeros(el.ER_SIZE)
    er[el.ER_COUNT] = e.count
    if e.kind == "end-stop":
        ei[el.EI_KIND] = el.KIND_END_STOP
        ei[el.EI_COMMAND] = el.COMMAND_NONE
        p = end_stop.end_stop_vector(e.values["k"], e.values["gap"], e.values.get("c", 0.0))
        return ei, er, p
    s = e.suspension(warn=False)
    model = s.damper_model
    if e.custom_model and e.values.get("force_scale") is not None:
        er[el.ER_COUNT] = e.count * e.values["force_scale"]  # its force factor (the built-in MR's is in p)
    ei[el.EI_KIND] = model.kernel_code
    ei[el.EI_LAW] = law
    switching = model.switching
    ei[el.EI_COMMAND] = el.COMMAND_SWITCHED if switching else el.COMMAND_CONSTANT
    ei[el.EI_DELAY] = int(round(s.delay / substep_s))
    er[el.ER_LEVEL] = s.level
    er[el.ER_ON] = s.level if _level_is_command(model) else 1.0
    er[el.ER_LAG] = s.lag
    return ei, er, s.parameter_vector()


def structure_arrays(structure: Structure, substep_s: float) -> StructureArrays:
    """The scheme's arrays of a structure; `substep_s` [s] sets the delays in whole sub-steps."""
    Minv = np.linalg.inv(structure.mass_matrix)
    E = np.ascontiguousarray(structure.rigid_motion)
    nonlinear = [e for e in structure.elements if not e.linear]
    n = len(structure.coordinates)
    G = np.array([structure.coordinate_row(e.row) for e in nonlinear]).reshape(len(nonlinear), n)
    S = np.array([structure.velocity_row(e) for e in nonlinear]).reshape(len(nonlinear), n)
    # The laws of models without a built-in code, called as function values (EI_LAW: by model).
    law_of = {}
    for e in nonlinear:
        if e.custom_model and e.model.kernel_code == GENERIC:
            law_of.setdefault(id(e.model), (len(law_of), e.model))
    rows = [_scheme_element(structure, e, substep_s, law_of.get(id(e.model), (0,))[0]) for e in nonlinear]
    EI = np.array([r[0] for r in rows], dtype=np.int64).reshape(len(rows), el.EI_SIZE)
    ER = np.array([r[1] for r in rows]).reshape(len(rows), el.ER_SIZE)
    P = np.array([r[2] for r in rows]).reshape(len(rows), PARAMETER_VECTOR_SIZE)
    O = np.array([structure.coordinate_row(o.acceleration) for o in structure.outputs])
    D = np.array([structure.travel_row(o) for o in structure.outputs]
                 + [structure.coordinate_row(e.row) for e in structure.elements])
    return StructureArrays(
        AK=Minv @ structure.stiffness_matrix(), AC=Minv @ structure.damping_matrix(), E=E,
        F=np.ascontiguousarray((Minv @ G.T).reshape(n, len(nonlinear))), G=G, S=S, SE=np.ascontiguousarray(S @ E),
        O=O, OE=np.ascontiguousarray(O @ E), D=D, EI=EI, ER=ER, P=np.ascontiguousarray(P),
        scheme_elements=tuple(e.name for e in nonlinear), laws=tuple(m.laws for _, m in law_of.values()) or None)


def fastest_rate(structure: Structure) -> float:
    """The fastest rate of a design [1/s]: its highest natural frequency [rad/s] with every end stop
    in contact, and its fastest damping rate (viscous, skyhook and the MR models' own)."""
    Minv = np.linalg.inv(structure.mass_matrix)
    K = structure.stiffness_matrix()
    C = structure.damping_matrix()
    rates = [0.0]
    for e in structure.elements:
        g = structure.coordinate_row(e.row)
        if e.kind == "end-stop":
            K = K + e.count * e.values["k"] * np.outer(g, g)
            C = C + e.count * e.values.get("c", 0.0) * np.outer(g, g)
        elif e.model == "skyhook":
            C = C + e.count * e.values["c_sky"] * np.outer(g, g)
        elif not e.linear:
            mass = 1.0 / float(g @ Minv @ g)
            rates.append(e.suspension(warn=False).fastest_rate(mass / e.count))
    rates.append(math.sqrt(max(0.0, float(np.max(np.linalg.eigvals(Minv @ K).real)))))
    rates.append(float(np.max(np.abs(np.linalg.eigvals(Minv @ C)))))
    return max(rates)


def default_substeps(structure: Structure, fs: float) -> int:
    """Sub-steps per sample interval: at least :data:`INTEGRATION_RATE` / fs, and enough that the
    sub-step times :func:`fastest_rate` is at most :data:`MAX_STEP_RATE_PRODUCT`; even."""
    n = math.ceil(INTEGRATION_RATE / fs - 1e-9)
    n = max(n, math.ceil(fastest_rate(structure) / (MAX_STEP_RATE_PRODUCT * fs) - 1e-9), 1)
    return int(n + n % 2)


def base_motion(structure: Structure, record, start_s: float, duration_s: float | None, highpass_hz=None):
    """The base's accelerations (m, N) [m/s^2] over the window and velocities at its start (m,)."""
    missing = [a for a in structure.base if a not in record.axes]
    if missing:
        raise InputError(f"the platform's base moves in {', '.join(structure.base)} but record {record.name!r} has "
                         f"no axis {missing[0]}; give a record with it")
    axes = [record.axis(a, highpass_hz).window(start_s, duration_s) for a in structure.base]
    acc = np.ascontiguousarray(np.array([ax.acceleration for ax in axes]).reshape(len(axes), -1))
    vel0 = np.array([ax.velocity[0] for ax in axes])
    return acc, vel0, record.fs


def _substeps(structure, fs, substeps) -> int:
    return default_substeps(structure, fs) if substeps is None else substep_count(substeps)


def simulate_structure(structure: Structure, record, duration_s: float | None = None, *, start_s: float = 0.0,
                       highpass_hz: float | None = None, substeps: int | None = None) -> StructureRun:
    """One design of a platform over a window of a record, with its histories.

    Parameters
    ----------
    structure : Structure
        The platform and its design.
    record : Record
        Its base's record; the base axes band-limited as :meth:`Record.axis` gives them.
    duration_s, start_s : float
        The window [s] (default to the end of the record).
    highpass_hz : float, optional
        Cut-off of the band removed from the record [Hz]; default the record's.
    substeps : int, optional
        Sub-steps per sample interval; default :func:`default_substeps`.

    Returns
    -------
    StructureRun
    """
    acc, vel0, fs = base_motion(structure, record, start_s, duration_s, highpass_hz)
    return run_on_base(structure, acc, vel0, fs, start_s=start_s, substeps=substeps)


def run_on_base(structure: Structure, base_acceleration, base_velocity0, fs: float, *, start_s: float = 0.0,
                substeps: int | None = None) -> StructureRun:
    """One design driven by given base accelerations (:func:`simulate_structure` without the record).

    Parameters
    ----------
    structure : Structure
    base_acceleration : (m, N) array
        The base's acceleration in each of its axes at the samples [m/s^2].
    base_velocity0 : (m,) array
        The base's velocity at the first sample [m/s] (a skyhook law measures it).
    fs : float
        Sampling rate [1/s]; `start_s` [s] the first sample's time in its record.
    substeps : int, optional
        Sub-steps per sample interval; default :func:`default_substeps`.
    """
    from .scheme import STATUS_OK

    acc, vel0 = _base_arrays(structure, base_acceleration, base_velocity0)
    n_steps = _substeps(structure, fs, substeps)
    a = structure_arrays(structure, 1.0 / (fs * n_steps))
    status, index, rows, acc_out, element_stats = _stored_run(a, acc, vel0, np.zeros((0, 0)), fs, n_steps)
    if status != STATUS_OK:
        raise SimulationError(diverged_message(structure.name, start_s + index / fs, n_steps))
    no_travel = len(structure.outputs)
    return StructureRun(
        structure=structure, fs=fs, start_s=float(start_s), substeps=n_steps, base_acceleration=acc,
        base_velocity0=vel0,
        relative_coordinates=rows["r"], relative_velocities=rows["rd"], output_acceleration=acc_out,
        output_travel=rows["travel"][:no_travel], element_deflection=rows["travel"][no_travel:],
        scheme_elements=a.scheme_elements, element_force=rows["force"], element_command=rows["command"],
        element_stats=element_stats, element_internal=rows["internal"])


def _read_only(values, shape=None) -> np.ndarray:
    """A read-only C-contiguous copy. The base motion reaches the scheme read-only from every
    caller: numba compiles a form per mutability, and a batch of the scheme runs about a third
    faster on it (the linear path, about a tenth faster on a writable copy, gets one)."""
    out = np.array(values, dtype=float, order="C")
    out = out.reshape(shape) if shape is not None else out
    out.setflags(write=False)
    return out


def _base_arrays(structure: Structure, base_acceleration, base_velocity0):
    """The base's accelerations (m, N) and first velocities (m,) as the scheme reads them."""
    m = len(structure.base)
    return _read_only(base_acceleration, (m, -1)), _read_only(base_velocity0, (m,))


def diverged_message(label: str, t: float, substeps: int) -> str:
    """What a run of `label` that diverged at `t` [s] with `substeps` sub-steps per sample says."""
    return (f"{label} diverged at t = {t:.4g} s; reduce the time step (substeps={2 * substeps} or more) "
            f"or check that the design values are physical")


def _stored_run(a: StructureArrays, base_acc, base_vel0, imposed, fs: float, substeps: int, history=None,
                history_shift: float = 0.0):
    """One run of the scheme with its history: status, index, the history's row blocks by name
    (``r``, ``rd``, ``travel``: the D rows, ``deflection``, ``force``, ``command``, ``internal``;
    :func:`.scheme.integrate` fills them in that order), the output accelerations and the
    elements' statistics. `history` and `history_shift` [samples]: the imposed command of the
    COMMAND_HISTORY elements and its delay."""
    from .scheme import integrate, run_kernel

    n, no, ne, nt, N = a.AK.shape[0], a.O.shape[0], a.G.shape[0], a.D.shape[0], base_acc.shape[1]
    sizes = {"r": n, "rd": n, "travel": nt, "deflection": ne, "force": ne, "command": ne, "internal": ne}
    hist = np.zeros((sum(sizes.values()), N))
    acc_out = np.zeros((no, N))
    element_stats = np.zeros((ne, 4))
    # Writable, as a batch's (one compiled form of integrate serves both).
    history = np.zeros(1) if history is None else np.array(history, dtype=float, order="C")
    status, index = run_kernel(integrate, (a.AK, a.AC, a.E, a.F, a.G, a.S, a.SE, a.O, a.OE, a.D, a.EI, a.ER, a.P,
                                           base_acc, base_vel0, imposed, history, float(history_shift), float(fs),
                                           int(substeps), True, acc_out, np.zeros((nt, 2)), element_stats, hist),
                               a.laws)
    rows, start = {}, 0
    for name, size in sizes.items():
        rows[name] = hist[start:start + size].copy()
        start += size
    return status, index, rows, acc_out, element_stats


def imposed_motion_arrays(structure: Structure, fs: float, substeps: int, *, commanded: bool = False):
    """The scheme's arrays of a structure for imposed-motion runs (:func:`imposed_motion_run`).

    Every element's command is held at its level from the start (no lag, no delay), or, with
    `commanded`, follows the run's command history through the lag in ``ER[:, ER_LAG]`` (none
    here). Built once, the arrays serve many runs: a caller may change the parameter rows ``P``
    and the lags between them (the candidates of an identification).
    """
    a = structure_arrays(structure, 1.0 / (fs * substeps))
    a.ER[:, el.ER_LAG] = 0.0
    a.EI[:, el.EI_DELAY] = 0
    if commanded:
        a.EI[:, el.EI_COMMAND] = el.COMMAND_HISTORY
    return a


def imposed_motion_run(structure: Structure, coordinates, rates, fs: float, substeps: int, *, arrays=None,
                       command=None, command_delay_s: float = 0.0):
    """The elements of a structure whose coordinates follow imposed samples (a damper test).

    The coordinates relative to the base follow `coordinates` and `rates` at the samples (each
    linear between them) instead of the equations of motion; the elements' internal states are
    integrated by the scheme from rest (Bouc-Wen y at the first deflection, z = 0), each element's
    command held at its level from the start, or following `command`.

    Parameters
    ----------
    structure : Structure
    coordinates, rates : (n, N) array_like
        The coordinates relative to the base [m, rad] and their rates [m/s, rad/s] at the samples.
    fs : float
        Sampling rate [1/s]; `substeps` per sample interval.
    arrays : StructureArrays, optional
        The structure's arrays from :func:`imposed_motion_arrays` (default: built here, commanded
        when `command` is given).
    command : (N,) array_like, optional
        The imposed command at the samples [V or A], linear between them, `command_delay_s` [s]
        later, through each element's lag (its state starting at the command's first value).

    Returns
    -------
    force, internal, command : (ne, N) arrays
        Force [N] (count included), stiff internal state z and command (delayed and lagged) of
        each element the scheme integrates (:attr:`StructureArrays.scheme_elements`).

    Raises
    ------
    SimulationError
        The run diverged.
    """
    from .scheme import STATUS_OK

    imposed = np.ascontiguousarray(np.vstack([np.array(coordinates, dtype=float, ndmin=2),
                                              np.array(rates, dtype=float, ndmin=2)]))
    a = arrays if arrays is not None else imposed_motion_arrays(structure, fs, substeps, commanded=command is not None)
    m, N = a.E.shape[1], imposed.shape[1]
    at_rest = _read_only(np.zeros((m, N))), _read_only(np.zeros(m))  # the base, in the scheme's form
    status, index, rows, _, _ = _stored_run(a, *at_rest, imposed, fs, substeps, command, command_delay_s * fs)
    if status != STATUS_OK:
        raise SimulationError(f"{structure.name}: the imposed-motion run diverged at sample {index} "
                              f"({substeps} sub-steps per sample); give more sub-steps")
    return rows["force"], rows["internal"], rows["command"]


def _design_columns(structure: Structure, designs: Mapping) -> tuple[dict[str, np.ndarray], int]:
    columns = {}
    size = None
    for key, values in designs.items():
        name, _, var = str(key).partition(".")
        e = structure.element(name)
        allowed = BATCH_VALUES.get(batch_key(e), ())
        if var not in allowed:
            raise InputError(f"{key} cannot vary in a batch; a {batch_key(e)} element varies in "
                             f"{', '.join(allowed) or 'nothing'}")
        arr = np.atleast_1d(np.asarray(values, dtype=float))
        if size is not None and arr.size != size:
            raise InputError(f"design columns differ in length ({size} and {arr.size}); give one value per design")
        size = arr.size
        columns[str(key)] = arr
    if not columns:
        raise InputError("a batch needs at least one design column, e.g. {'suspension_spring.k': [...]}")
    return columns, int(size)


def _batch_arrays(structure: Structure, columns: Mapping[str, np.ndarray], nd: int, substep_s: float):
    """AK, AC (nd, n, n) and ER (nd, ne, 4) of every design, each from its own values alone (so a
    design's numbers do not depend on the batch it runs in), and the shared arrays."""
    structure.with_values({k: float(v[0]) for k, v in columns.items()})  # checks the values' kinds
    shared = structure_arrays(structure, substep_s)
    Minv = np.linalg.inv(structure.mass_matrix)
    n = len(structure.coordinates)
    varied = {key.partition(".")[0]: (key.partition(".")[2], values) for key, values in columns.items()}
    K = np.zeros((nd, n, n))
    C = np.zeros((nd, n, n))
    ER = np.repeat(shared.ER[np.newaxis], nd, axis=0)
    for e in structure.elements:  # the order of Structure.stiffness_matrix / damping_matrix
        var, values = varied.get(e.name, (None, None))
        if e.linear:
            key = "k" if e.kind == "spring" else "c"
            value = values if var == key else np.full(nd, float(e.values[key]))
            g = structure.coordinate_row(e.row)
            (K if key == "k" else C)[...] += (e.count * value)[:, np.newaxis, np.newaxis] * np.outer(g, g)
        elif var is not None:
            i = shared.scheme_elements.index(e.name)
            ER[:, i, el.ER_LEVEL] = values
            if _level_is_command(e.suspension(warn=False).damper_model):
                ER[:, i, el.ER_ON] = values
    return Minv @ K, Minv @ C, ER, shared


def simulate_structure_batch(structure: Structure, designs: Mapping, record, duration_s: float | None = None, *,
                             start_s: float = 0.0, highpass_hz: float | None = None,
                             substeps: int | None = None) -> StructureBatchMetrics:
    """Many designs of a platform over one window: each output's weighted RMS and each travel's.

    Parameters
    ----------
    structure : Structure
        The platform; `designs` changes some of its element values.
    designs : Mapping[str, array_like]
        ``"element.value"`` -> one value per design (:data:`BATCH_VALUES`).
    record, duration_s, start_s, highpass_hz, substeps
        As :func:`simulate_structure`; the default sub-steps are those of the design with the
        fastest rate, so every design of a batch is integrated alike.

    Returns
    -------
    StructureBatchMetrics
        A design whose elements are all linear by its exact discretisation (:mod:`.linear`, the
        weighting recursive), and so is one whose only other elements are end stops that its
        linear run keeps inside their gaps (they exert no force there); the others by the
        scheme (the weighting exact, as a single run's).
    """
    acc, vel0, fs = base_motion(structure, record, start_s, duration_s, highpass_hz)
    return batch_on_base(structure, designs, acc, vel0, fs, start_s=start_s, substeps=substeps)


def batch_on_base(structure: Structure, designs: Mapping, base_acceleration, base_velocity0, fs: float, *,
                  start_s: float = 0.0, substeps: int | None = None) -> StructureBatchMetrics:
    """Many designs driven by given base accelerations (:func:`simulate_structure_batch` without
    the record; the base's arrays as :func:`run_on_base` takes them)."""
    columns, nd = _design_columns(structure, designs)
    acc, vel0 = _base_arrays(structure, base_acceleration, base_velocity0)
    N = acc.shape[1]
    if substeps is None:
        fastest = {k: (float(v.max()) if k.endswith((".k", ".c", ".c_sky")) else float(v[np.argmax(v)]))
                   for k, v in columns.items()}
        substeps = default_substeps(structure.with_values(fastest), fs)
    n_steps = _substeps(structure, fs, substeps)
    AK, AC, ER, a = _batch_arrays(structure, columns, nd, 1.0 / (fs * n_steps))
    factors = np.array([o.factor for o in structure.outputs])
    no, nt = a.O.shape[0], a.D.shape[0]
    if a.linear:
        weighted, travel = _linear_batch(structure, a, AK, AC, acc, fs)
    else:
        weighted = np.zeros((no, nd))
        travel = np.zeros((nt, 2, nd))
        todo = np.arange(nd)
        if np.all(a.EI[:, el.EI_KIND] == el.KIND_END_STOP):
            # Linear but for end stops: a design whose stops stay inside their gaps (no force there)
            # is the linear design exactly; only those that reach a stop need the scheme.
            weighted, travel = _linear_batch(structure, a, AK, AC, acc, fs)
            rows = [no + i for i, e in enumerate(structure.elements) if e.kind == "end-stop"]
            gaps = a.P[:, end_stop.STOP_GAP]
            todo = np.flatnonzero(np.any(travel[rows, 1, :] > gaps[:, np.newaxis], axis=0))
        if todo.size:
            w, t = _scheme_batch(structure, a, AK[todo], AC[todo], ER[todo], acc, vel0, fs, n_steps,
                                 {k: v[todo] for k, v in columns.items()}, start_s)
            weighted[:, todo] = w
            travel[:, :, todo] = t
    return StructureBatchMetrics(
        structure=structure, designs=columns, substeps=n_steps,
        weighted_rms_acceleration=factors[:, np.newaxis] * weighted,
        rms_travel=np.sqrt(travel[:, 0, :] / N), peak_travel=travel[:, 1, :], linear=a.linear)


def _scheme_batch(structure, a: StructureArrays, AK, AC, ER, acc, vel0, fs, n_steps, columns, start_s):
    """Weighted RMS (no, nd) and travel statistics (nt, 2, nd) of designs by the scheme, in blocks.

    Each design is one run of :func:`.scheme.integrate` without its history, the designs of a
    block on numba's number of threads (Python threads: the compiled scheme releases the GIL, so
    one compiled form serves single runs and batches, a model written outside the package's too).
    """
    from ..iso2631 import weighted_rms
    from .compiled_cache import quiet_compilation
    from .scheme import STATUS_OK, integrate, kernel_form

    nd, N = AK.shape[0], acc.shape[1]
    no, nt, ne = a.O.shape[0], a.D.shape[0], a.G.shape[0]
    weighted = np.zeros((no, nd))
    travel = np.zeros((nt, 2, nd))
    no_imposed, no_command_history, no_history = np.zeros((0, 0)), np.zeros(1), np.zeros((0, 0))
    block = max(1, int(BLOCK_BYTES // (8 * no * N)))
    for lo in range(0, nd, block):
        hi = min(nd, lo + block)
        acc_out = np.zeros((hi - lo, no, N))
        travel_stats = np.zeros((hi - lo, nt, 2))
        element_stats = np.zeros((hi - lo, ne, 4))
        AKb, ACb, ERb = (np.ascontiguousarray(x[lo:hi]) for x in (AK, AC, ER))

        def args(i):
            return (AKb[i], ACb[i], a.E, a.F, a.G, a.S, a.SE, a.O, a.OE, a.D, a.EI, ERb[i], a.P, acc, vel0,
                    no_imposed, no_command_history, 0.0, fs, n_steps, False, acc_out[i], travel_stats[i],
                    element_stats[i], no_history)

        form, laws = kernel_form(integrate, args(0), a.laws)
        with quiet_compilation():
            runs = _in_threads(lambda i: form(*args(i), laws), hi - lo)
        bad = [i for i, (status, _) in enumerate(runs) if status != STATUS_OK]
        if bad:
            i = bad[0]
            design = ", ".join(f"{k} = {v[lo + i]:.6g}" for k, v in columns.items())
            time_s = start_s + runs[i][1] / fs
            raise DesignDiverged(f"{structure.name}: design {design} diverged at t = {time_s:.3f} s ({n_steps} "
                                 f"sub-steps); narrow its interval or give more sub-steps", lo + i, time_s, n_steps)
        for o, out in enumerate(structure.outputs):
            weighted[o, lo:hi] = weighted_rms(acc_out[:, o, :], fs, out.weighting, axis=-1)
        travel[:, :, lo:hi] = np.moveaxis(travel_stats, 0, -1)
    return weighted, travel


def _in_threads(run, count: int) -> list:
    """``[run(i) for i in range(count)]`` on numba's number of threads; an interrupt cancels the
    calls not yet started and waits for the running ones."""
    import numba
    from concurrent.futures import ThreadPoolExecutor

    threads = min(numba.get_num_threads(), count)
    if threads <= 1:
        return [run(i) for i in range(count)]
    pool = ThreadPoolExecutor(threads)
    try:
        return list(pool.map(run, range(count)))
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _linear_batch(structure, a: StructureArrays, AK, AC, acc, fs):
    """Weighted RMS (no, nd) and travel statistics (nt, 2, nd) of linear designs (:mod:`.linear`)."""
    from ..iso2631 import weighting_sections
    from .linear import discretisations, run_linear

    nd = AK.shape[0]
    N = acc.shape[1]
    n = a.AK.shape[0]
    (Phi, Ga, Gb), (Ph, Hga, Hgb) = discretisations(AK, AC, a.E, 1.0 / fs)
    # The outputs' velocities O r' at the half-sample instant, from the half-step.
    Ch = np.einsum("oj,djk->odk", a.O, Ph[:, n:, :])
    Ha = np.einsum("oj,dja->oda", a.O, Hga[:, n:, :])
    Hb = np.einsum("oj,dja->oda", a.O, Hgb[:, n:, :])
    sections = [weighting_sections(o.weighting, fs) for o in structure.outputs]
    nsec = max(len(s) for s, _ in sections)
    sos = np.zeros((len(sections), nsec, 6))
    sos[:, :, 0] = 1.0
    sos[:, :, 3] = 1.0
    for i, (s, _) in enumerate(sections):
        sos[i, :len(s)] = s
    gains = np.array([g for _, g in sections])
    last = lambda x: np.ascontiguousarray(np.moveaxis(x, 0, -1))  # noqa: E731 (the design index last)
    weighted_sq = np.zeros((len(sections), nd))
    travel = np.zeros((a.D.shape[0], 2, nd))
    run_linear(last(Phi), last(Ga), last(Gb), np.ascontiguousarray(np.moveaxis(Ch, 1, -1)),
               np.ascontiguousarray(np.moveaxis(Ha, 1, -1)), np.ascontiguousarray(np.moveaxis(Hb, 1, -1)), a.O,
               a.OE, a.D, np.array(acc), fs, sos, gains, np.zeros((0, 0, 0)), weighted_sq, travel, np.zeros((0, 0, 0)))
    return np.sqrt(weighted_sq / N), travel


def compile_kernels(part: str = "all") -> None:
    """Compile (or load from numba's cache) the kernels every platform uses, on a small seat over
    1 s: ``"scheme"`` one run of the element scheme, ``"linear"`` a batch of the
    linear fast path, ``"all"`` both (:mod:`.precompile` runs the two parts in two processes)."""
    from ..excitation import from_arrays
    from .structure import Element, Output

    if part not in ("all", "scheme", "linear"):
        raise InputError(f"part {part!r} is unknown; choose all, scheme or linear")
    row = {"frame": 1.0, "z": -1.0}
    cushion = {"occupant": 1.0, "frame": -1.0}
    linear = Structure("seat", ("frame", "occupant"), [[20.0, 0.0], [0.0, 60.0]], ("z",), (
        Element("spring", "spring", row, {"k": 12000.0}), Element("damper", "damper", row, {"model": "passive", "c": 800.0}),
        Element("cushion", "spring", cushion, {"k": 60000.0})), (Output("seat", {"occupant": 1.0}, "z"),))
    stops = Element("stops", "end-stop", row, {"k": 2e5, "gap": 0.01, "c": 500.0})
    seat = dataclasses.replace(linear, elements=linear.elements + (stops,))
    record = from_arrays(200.0, z=np.sin(np.arange(400) / 20.0), highpass_hz=0.0)
    if part in ("all", "scheme"):
        simulate_structure(seat, record, 1.0)  # (a batch of the scheme runs the same compiled form)
    if part in ("all", "linear"):
        simulate_structure_batch(linear, {"spring.k": [8000.0, 12000.0]}, record, 1.0)
