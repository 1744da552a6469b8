"""Results of simulations: full histories of one run, metrics of one run or of a batch."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np



@dataclass(frozen=True)
class SimulationMetrics:
    """The study's metrics of one simulated run (Eq. 28-29) and the damper's force demand.

    Attributes
    ----------
    weighted_rms_acceleration : float
        RMS of the frequency-weighted absolute platform acceleration, f_acc (Eq. 28) [m/s^2].
    rms_relative_displacement : float
        RMS of the relative displacement about the static equilibrium, f_disp (Eq. 29) [m].
    peak_relative_displacement : float
        Largest absolute relative displacement about the static equilibrium [m].
    damper_force_rms : float
        RMS of the total damper force [N].
    damper_force_peak : float
        Largest absolute total damper force [N].
    weighting : str
        Frequency weighting used for f_acc (ISO 2631-1), e.g. ``"Wd"``.
    """

    weighted_rms_acceleration: float
    rms_relative_displacement: float
    peak_relative_displacement: float
    damper_force_rms: float
    damper_force_peak: float
    weighting: str = "Wd"

    def to_dict(self) -> dict:
        """The metrics as a plain dict (for JSON)."""
        return {
            "weighted_rms_acceleration_m_s2": self.weighted_rms_acceleration,
            "rms_relative_displacement_m": self.rms_relative_displacement,
            "peak_relative_displacement_m": self.peak_relative_displacement,
            "damper_force_rms_N": self.damper_force_rms,
            "damper_force_peak_N": self.damper_force_peak,
            "weighting": self.weighting,
        }


@dataclass(frozen=True)
class BatchMetrics:
    """The study's metrics for a batch of candidate designs (one value per candidate).

    Attributes
    ----------
    weighted_rms_acceleration : numpy.ndarray
        f_acc of each candidate (Eq. 28) [m/s^2], shape (n_candidates,).
    rms_relative_displacement : numpy.ndarray
        f_disp of each candidate (Eq. 29) [m], shape (n_candidates,).
    n_candidates : int
        Number of candidates.
    peak_relative_displacement : numpy.ndarray or None
        Peak magnitude of each candidate's relative displacement about the static equilibrium
        over the window [m] (what a stroke limits).
    """

    weighted_rms_acceleration: np.ndarray
    rms_relative_displacement: np.ndarray
    n_candidates: int
    peak_relative_displacement: np.ndarray | None = None


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of one simulated platform unit, sampled at the base record's rate.

    The run starts at the static equilibrium, at rest relative to the base. Relative
    displacement (and the absolute displacement) are measured from that equilibrium: the
    Bouc-Wen damper's accumulator preload k1 x0 is a constant force that shifts the platform
    by :attr:`static_offset` on its springs, and the metrics concern the motion about it.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s] (from the start of the record).
    displacement : numpy.ndarray
        Absolute platform displacement x about its static position u + r_eq [m].
    velocity : numpy.ndarray
        Absolute platform velocity x' [m/s], as a skyhook law measures it: x' - u' plus the base
        velocity integrated from the base acceleration (linear between samples) from its first
        sample's value.
    relative_displacement : numpy.ndarray
        Relative displacement x - u about the static equilibrium r_eq [m].
    relative_velocity : numpy.ndarray
        Relative velocity x' - u' [m/s].
    acceleration : numpy.ndarray
        Absolute platform acceleration [m/s^2]: the mean of x'' over the sample interval
        centred on each sample, (x'(t + T/2) - x'(t - T/2)) / T (half intervals at the ends),
        as an ideally anti-aliased accelerometer samples it; within (pi f T)^2 / 6 of the
        instantaneous value at frequency f, and well defined when the force switches.
    damper_force : numpy.ndarray
        Total damper force F of the equation of motion ``m x'' + F + 4k (x - u) = 0`` [N]
        (all dampers of the unit; Bouc-Wen: including the accumulator force k1 (r - x0)).
    command : numpy.ndarray
        Command applied to the damper after delay and lag [V or A per set]; the skyhook's
        on (1) / off (0) state for :class:`~platform_suspension.models.Skyhook`; 0 for
        :class:`~platform_suspension.models.Passive`.
    base_displacement : numpy.ndarray
        Base (cabin floor) displacement u [m].
    fs : float
        Sampling rate [1/s].
    suspension : object
        The suspension model simulated.
    mass : float
        Platform mass [kg].
    static_offset : float
        Static equilibrium relative displacement r_eq [m] (k1 x0 / (4k + k1) for Bouc-Wen).
    substeps : int
        Integration sub-steps per sample interval used.
    """

    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    relative_displacement: np.ndarray
    relative_velocity: np.ndarray
    acceleration: np.ndarray
    damper_force: np.ndarray
    command: np.ndarray
    base_displacement: np.ndarray
    fs: float
    suspension: object
    mass: float
    static_offset: float
    substeps: int

    @property
    def n_samples(self) -> int:
        return int(self.time.size)

    def metrics(self, weighting: str = "Wd") -> SimulationMetrics:
        """The study's metrics of this run (Eq. 28-29) and the damper force demand.

        Parameters
        ----------
        weighting : str, default "Wd"
            ISO 2631-1 frequency weighting of the acceleration (Wd for horizontal axes).

        Returns
        -------
        SimulationMetrics
            As :func:`~platform_suspension.simulation.simulate_batch` gives them for the same
            design (an MR or skyhook design's to the scheme's rounding).

        References
        ----------
        .. [1] The study, Eq. 28-29; ISO 2631-1:1997, 6.1.
        """
        from ..iso2631 import weighted_rms

        # The same call on a one-row block as the batch makes on its blocks.
        a_w = float(weighted_rms(self.acceleration[np.newaxis, :], self.fs, weighting, axis=-1)[0])
        r_rms = float(np.sqrt(np.mean(self.relative_displacement ** 2)))
        f_rms = float(np.sqrt(np.mean(self.damper_force ** 2)))
        return SimulationMetrics(
            weighted_rms_acceleration=a_w,
            rms_relative_displacement=r_rms,
            peak_relative_displacement=float(np.max(np.abs(self.relative_displacement))),
            damper_force_rms=f_rms,
            damper_force_peak=float(np.max(np.abs(self.damper_force))),
            weighting=weighting,
        )

    def plot(self, ax=None):
        """Plot relative displacement, absolute acceleration and damper force against time.

        Parameters
        ----------
        ax : sequence of three matplotlib Axes, optional
            Axes to draw on; a new figure with three stacked axes when None.

        Returns
        -------
        matplotlib.figure.Figure
        """
        import matplotlib.pyplot as plt

        if ax is None:
            fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 7.0), constrained_layout=True)
        else:
            axes = list(ax)
            if len(axes) != 3:
                from ..errors import InputError

                raise InputError(f"plot needs three axes, got {len(axes)}; pass three or none")
            fig = axes[0].figure
        label = getattr(self.suspension, "label", lambda: type(self.suspension).__name__)()
        axes[0].plot(self.time, 1e3 * self.base_displacement, color="0.6", lw=0.8, label="base u")
        axes[0].plot(self.time, 1e3 * self.displacement, lw=0.9, label="platform x")
        axes[0].plot(self.time, 1e3 * self.relative_displacement, lw=0.9, label="relative x - u")
        axes[0].set_ylabel("displacement [mm]")
        axes[0].legend(loc="upper right", fontsize="small", ncol=3)
        axes[1].plot(self.time, self.acceleration, lw=0.8)
        axes[1].set_ylabel("acceleration [m/s$^2$]")
        axes[2].plot(self.time, self.damper_force, lw=0.8)
        axes[2].set_ylabel("damper force [N]")
        axes[2].set_xlabel("time [s]")
        axes[0].set_title(f"{label}, m = {self.mass:g} kg")
        for a in axes:
            a.grid(True, lw=0.3)
        return fig


@dataclass(frozen=True)
class StrokeResponse:
    """Force of a damper driven by an imposed relative motion at a constant command.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s].
    displacement, velocity : numpy.ndarray
        Imposed relative displacement [m] and velocity [m/s].
    force : numpy.ndarray
        Damper force [N] (one damper).
    internal : numpy.ndarray
        Hysteretic variable z (Bouc-Wen) or bristle deflection z (LuGre) [m].
    command : float
        Command [V or A].
    """

    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    internal: np.ndarray
    command: float

    def dissipated_energy(self) -> float:
        """Work done on the damper over the record, integral of F r' dt (trapezoidal) [J]."""
        power = self.force * self.velocity
        return float(np.trapezoid(power, self.time))
