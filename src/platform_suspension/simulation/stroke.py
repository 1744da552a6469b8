"""One MR damper driven by measured histories: imposed stroke and a time-varying command.

A damper characterisation test imposes a displacement history on the damper, switches or
sweeps its command, and records the force. :func:`damper_force_response` predicts that force
with a damper parameter set, so that a set can be checked against (and identified from,
:mod:`platform_suspension.identification`) measured tests.

Model
-----
Modified Bouc-Wen (Spencer et al. 1997 [1]_, Eq. 1-6 there; the study's Eq. 8-15), with the
command dynamics of [1]_ (Eq. 7 there): the coefficients follow the *filtered* command u of
the applied command v,

    u' = -eta (u - v),

optionally after a pure delay, v(t) = command(t - delay). LuGre (Canudas de Wit et al.
1995 [2]_; the study's Eq. 16-26) takes the same optional filter and delay. Without ``eta``
in the set (and no lag given) the command acts at once.

Integration
-----------
The element scheme's imposed-motion path (:class:`DamperTestRun`: one damper element between
the imposed stroke and a fixed base,
:func:`~platform_suspension.simulation.structure_run.imposed_motion_run`), as for every
platform and :func:`~platform_suspension.simulation.stroke_response`: displacement, velocity
and the (delayed) command each linear between samples; the filtered command solved exactly at
the Runge-Kutta stage times; y by RK4 and the stiff z by the model's stable updates
(:mod:`~platform_suspension.simulation.scheme`).

The internal states start at rest: y = x(0), z = 0, u = v(0) (the filter at rest on the
command the test starts with).

References
----------
.. [1] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). Phenomenological model for
   magnetorheological dampers. J. Eng. Mech. 123(3), 230-238.
.. [2] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). A new model for
   control of systems with friction. IEEE Trans. Autom. Control 40(3), 419-425.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import substep_count
from ..errors import InputError
from ..models.bouc_wen import bouc_wen_vector
from ..models.lugre import lugre_vector

#: Integration rate the default number of sub-steps aims at [1/s].
DEFAULT_INTEGRATION_RATE = 20000.0


class DamperTestRun:
    """A damper test on the element scheme, its arrays built once: the force of one MR damper
    for any parameter vector, command filter and delay (the candidates of an identification).

    Parameters
    ----------
    parameter_set : DamperParameterSet
        A set of the damper's model (Bouc-Wen or LuGre); each run gives its own parameter vector.
    displacement, velocity : numpy.ndarray
        Imposed relative displacement [m] and velocity [m/s] at the samples.
    command : numpy.ndarray
        Applied command at the samples [V or A].
    fs : float
        Sampling rate [1/s]; `substeps` per sample interval (>= 1).
    """

    def __init__(self, parameter_set, displacement, velocity, command, fs: float, substeps: int):
        from ..models import MRBoucWen, MRLuGre
        from ..models.suspensions import command_range_notices_silenced
        from .engine import damper_test_structure
        from .structure_run import imposed_motion_arrays

        model = MRBoucWen if parameter_set.model == "bouc-wen" else MRLuGre
        with command_range_notices_silenced():  # the command is the run's history, not this level
            self.structure = damper_test_structure(model(1.0, 0.0, parameter_set=parameter_set), 0.0)
        self.fs, self.substeps = float(fs), int(substeps)
        self.arrays = imposed_motion_arrays(self.structure, self.fs, self.substeps, commanded=True)
        self.motion = (np.asarray(displacement, dtype=float)[np.newaxis], np.asarray(velocity, dtype=float)[np.newaxis])
        self.command = np.ascontiguousarray(command, dtype=float)

    def run(self, vector, eta: float, delay: float):
        """Force [N], internal variable z [m] and filtered command [V or A] at the samples.

        Parameters
        ----------
        vector : tuple of float
            The model's parameter vector (:func:`damper_vector`).
        eta : float
            Rate of the command filter u' = -eta (u - v) [1/s]; 0 or inf for none.
        delay : float
            Pure delay of the command [s], >= 0.

        Raises
        ------
        SimulationError
            The run diverged.
        """
        from . import element_laws as el
        from .structure_run import imposed_motion_run

        self.arrays.P[0, :] = vector
        self.arrays.ER[0, el.ER_LAG] = 1.0 / eta if 0.0 < eta < math.inf else 0.0
        force, internal, command = imposed_motion_run(self.structure, *self.motion, self.fs, self.substeps,
                                                      arrays=self.arrays, command=self.command, command_delay_s=delay)
        return force[0], internal[0], command[0]


@dataclass(frozen=True)
class DamperForceResponse:
    """Predicted force of one MR damper driven by measured histories.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times from the first sample [s].
    displacement, velocity : numpy.ndarray
        Imposed relative displacement [m] and velocity [m/s].
    command : numpy.ndarray
        Applied command [V or A].
    filtered_command : numpy.ndarray
        Command the coefficients followed: delayed and filtered [V or A].
    force : numpy.ndarray
        Predicted damper force [N].
    internal : numpy.ndarray
        Hysteretic variable (Bouc-Wen) or bristle deflection (LuGre) [m].
    model : str
        ``"bouc-wen"`` or ``"lugre"``.
    parameter_set : str
        Name of the set used.
    force_scale : float
        Force-size factor applied (the set's own times the requested one) [-].
    eta : float
        Command filter rate used [1/s] (0: none).
    delay : float
        Command delay used [s].
    fs : float
        Sampling rate [1/s].
    substeps : int
        Sub-steps per sample interval.
    """

    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    command: np.ndarray
    filtered_command: np.ndarray
    force: np.ndarray
    internal: np.ndarray
    model: str
    parameter_set: str
    force_scale: float
    eta: float
    delay: float
    fs: float
    substeps: int

    def rms_error(self, measured) -> float:
        """RMS of the force error, ``sqrt(mean((F_model - F_measured)^2))`` [N]."""
        return rms_error(self.force, _force_like(measured, self.force.size))

    def normalised_rms_error(self, measured) -> float:
        """RMS force error divided by the standard deviation of the measured force [-]."""
        measured = _force_like(measured, self.force.size)
        return normalised_rms_error(self.force, measured)


def _force_like(measured, n: int) -> np.ndarray:
    measured = np.asarray(measured, dtype=float)
    if measured.shape != (n,):
        raise InputError(f"measured force must have {n} samples like the prediction, got shape {measured.shape}; "
                         "give the record's force column")
    return measured


def rms_error(predicted, measured) -> float:
    """RMS error of a force prediction, ``sqrt(mean((F_pred - F_meas)^2))`` [N]."""
    return float(np.sqrt(np.mean((np.asarray(predicted, dtype=float) - np.asarray(measured, dtype=float)) ** 2)))


def normalised_rms_error(predicted, measured) -> float:
    """Normalised RMS error of a force prediction [-].

    ``sqrt(mean((F_pred - F_meas)^2)) / std(F_meas)``: 0 for a perfect prediction, 1 for a
    prediction no better than the measured mean.

    Parameters
    ----------
    predicted, measured : array_like
        Forces at the same samples [N].

    Returns
    -------
    float
    """
    predicted = np.asarray(predicted, dtype=float)
    measured = np.asarray(measured, dtype=float)
    sd = float(np.std(measured))
    if not sd > 0:
        raise InputError("measured force is constant; the normalised error needs a varying force record")
    return float(np.sqrt(np.mean((predicted - measured) ** 2)) / sd)


def _resolve_damper(damper):
    """(parameter set, force scale, eta, delay) of a set name/path/set or an MR model."""
    from ..models import MRBoucWen, MRLuGre, load_parameter_set

    if isinstance(damper, (MRBoucWen, MRLuGre)):
        # A model carries its own command dynamics (none unless command_lag / delay are set).
        pset = damper.parameter_set
        eta = 1.0 / damper.lag if damper.lag > 0 else 0.0
        return pset, float(damper.scale), float(eta), float(damper.delay)
    pset = load_parameter_set(damper)
    return pset, float(pset.force_scale), float(pset.parameters.get("eta", 0.0)), pset.command_delay


def damper_vector(parameter_set, force_scale: float) -> tuple:
    """Packed parameter vector of a set at a total force-size factor (a row of the scheme's ``P``)."""
    params = parameter_set.scaled_parameters(force_scale)
    return bouc_wen_vector(params) if parameter_set.model == "bouc-wen" else lugre_vector(params)


def default_stroke_substeps(fs: float) -> int:
    """Sub-steps per sample for an integration rate of at least 20 kHz."""
    return max(1, math.ceil(DEFAULT_INTEGRATION_RATE / float(fs) - 1e-9))


def _array(values, name: str, n: int | None) -> np.ndarray:
    a = np.array(values, dtype=float, order="C", copy=True)
    if a.ndim != 1 or a.size < 2:
        raise InputError(f"{name} must be a 1-D array of at least 2 samples, got shape {a.shape}; give the record's column")
    if n is not None and a.size != n:
        raise InputError(f"{name} has {a.size} samples but the displacement has {n}; give histories of equal length")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise InputError(f"{name} is not finite at sample {int(bad[0])}; clean the record")
    return a


def damper_force_response(damper, displacement, velocity, command, fs, *, force_scale: float = 1.0,
                          substeps: int | None = None, eta: float | None = None,
                          delay: float | None = None) -> DamperForceResponse:
    """Force of one MR damper driven by imposed displacement, velocity and command histories.

    Parameters
    ----------
    damper : str, path, DamperParameterSet, MRBoucWen or MRLuGre
        A Bouc-Wen or LuGre parameter set (built-in name, TOML path or loaded set; its
        ``eta`` and ``delay`` give the command dynamics), or an MR model (its set,
        force-size factor, ``command_lag`` and ``delay`` are used: none by default, as in
        the study's Eq. 8-26).
    displacement, velocity : array_like
        Imposed relative displacement [m] and velocity [m/s] at the samples.
    command : array_like or float
        Applied command at the samples [V or A, the set's unit]; a scalar is held.
    fs : float
        Sampling rate [1/s].
    force_scale : float, default 1
        Force-size factor [-] on top of the set's (or model's) own.
    substeps : int, optional
        Sub-steps per sample interval; default enough for 20 kHz.
    eta : float, optional
        Command filter rate u' = -eta (u - v) [1/s] (0: none); default the set's ``eta``
        (Spencer et al. 1997: 190 1/s) or none (a model's ``1 / command_lag``).
    delay : float, optional
        Pure command delay [s]; default the set's (or model's) ``delay`` or 0.

    Returns
    -------
    DamperForceResponse

    Raises
    ------
    InputError
        Histories of unequal length, non-finite values, a non-positive rate, scale or
        number of sub-steps, a negative delay.
    SimulationError
        The force diverged (a set far outside its model's physical range).

    References
    ----------
    .. [1] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). J. Eng. Mech. 123(3),
       230-238, Eq. 1-7.
    .. [2] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). IEEE Trans.
       Autom. Control 40(3), 419-425.
    """
    pset, own_scale, set_eta, set_delay = _resolve_damper(damper)
    x = _array(displacement, "displacement", None)
    v = _array(velocity, "velocity", x.size)
    if np.ndim(command) == 0:
        command = np.full(x.size, float(command))
    c = _array(command, "command", x.size)
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"sampling rate must be > 0, got {fs!r}; give samples per second")
    scale = float(force_scale)
    if not (math.isfinite(scale) and scale > 0):
        raise InputError(f"force_scale must be > 0, got {force_scale!r}; give a positive factor")
    substeps = default_stroke_substeps(fs) if substeps is None else substep_count(substeps)
    eta = set_eta if eta is None else float(eta)
    delay = set_delay if delay is None else float(delay)
    if not (eta >= 0):
        raise InputError(f"command filter rate eta must be >= 0 1/s, got {eta!r}; give 0 for no filter")
    if not (math.isfinite(delay) and delay >= 0):
        raise InputError(f"command delay must be >= 0 s, got {delay!r}; give e.g. 0.01")
    total = own_scale * scale
    force, internal, u = DamperTestRun(pset, x, v, c, fs, substeps).run(damper_vector(pset, total), eta, delay)
    return DamperForceResponse(
        time=np.arange(x.size) / fs, displacement=x, velocity=v, command=c, filtered_command=u,
        force=force, internal=internal, model=pset.model, parameter_set=pset.name, force_scale=total,
        eta=eta, delay=delay, fs=fs, substeps=substeps,
    )
