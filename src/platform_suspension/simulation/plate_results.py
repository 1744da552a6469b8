"""Results of a simulated 3-DOF plate: metrics at the seat, seat motion, full histories."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..models.plate import PLATE_AXES, PlateSuspension

@dataclass(frozen=True)
class PlateMetrics:
    """Metrics of the plate at the seat reference point, for one design or a batch.

    Attributes
    ----------
    weighted_rms_acceleration_x, weighted_rms_acceleration_y : float or numpy.ndarray
        RMS of the Wd-weighted seat acceleration in the plate's x and y axes (Eq. 28) [m/s^2]
        (from :func:`~platform_suspension.simulation.plate.simulate_plate_batch`: in the
        cabin's axes).
    rms_relative_displacement_x, rms_relative_displacement_y : float or numpy.ndarray
        RMS of the seat's displacement relative to the cabin floor in x and y, about the
        static equilibrium (Eq. 29) [m].
    rotation_rms : float or numpy.ndarray
        RMS of the plate's yaw about the static equilibrium [rad].
    weighting : str
        Frequency weighting of the accelerations, e.g. ``"Wd"``.
    """

    weighted_rms_acceleration_x: float | np.ndarray
    weighted_rms_acceleration_y: float | np.ndarray
    rms_relative_displacement_x: float | np.ndarray
    rms_relative_displacement_y: float | np.ndarray
    rotation_rms: float | np.ndarray
    weighting: str = "Wd"

    @property
    def total_value(self):
        """Vibration total value at the seat, ``a_V = sqrt(a_wx^2 + a_wy^2)`` (Eq. 30; k = 1) [m/s^2].

        The comfort metric f_acc of the plate's combined optimisation.
        """
        from ..iso2631 import total_value

        return total_value(self.weighted_rms_acceleration_x, self.weighted_rms_acceleration_y)

    @property
    def rms_travel(self):
        """RMS of the seat's resultant relative displacement, ``sqrt(d_x^2 + d_y^2)`` [m].

        The RMS length of the seat's travel vector, the travel metric f_disp of the plate's
        combined optimisation.
        """
        return np.hypot(self.rms_relative_displacement_x, self.rms_relative_displacement_y)

    def to_dict(self) -> dict:
        """The metrics of one design as a plain dict (for JSON)."""
        return {
            "weighted_rms_acceleration_x_m_s2": float(self.weighted_rms_acceleration_x),
            "weighted_rms_acceleration_y_m_s2": float(self.weighted_rms_acceleration_y),
            "total_value_m_s2": float(self.total_value),
            "rms_relative_displacement_x_m": float(self.rms_relative_displacement_x),
            "rms_relative_displacement_y_m": float(self.rms_relative_displacement_y),
            "rms_travel_m": float(self.rms_travel),
            "rotation_rms_rad": float(self.rotation_rms),
            "weighting": self.weighting,
        }


@dataclass(frozen=True)
class SeatMotion:
    """Motion of the seat reference point along one axis (the fields of a 1-DOF unit's result).

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s].
    displacement : numpy.ndarray
        Absolute seat displacement about its static position, cabin floor plus relative [m].
    relative_displacement : numpy.ndarray
        Seat displacement relative to the cabin floor about the static equilibrium [m].
    acceleration : numpy.ndarray
        Absolute seat acceleration in the plate's axis [m/s^2].
    base_displacement : numpy.ndarray
        Cabin floor displacement [m].
    """

    time: np.ndarray
    displacement: np.ndarray
    relative_displacement: np.ndarray
    acceleration: np.ndarray
    base_displacement: np.ndarray


@dataclass(frozen=True)
class PlateResult:
    """Time histories of one simulated plate, sampled at the base record's rate.

    The run starts at the static equilibrium, at rest relative to the cabin floor;
    displacements and rotation are measured from it.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s].
    seat_relative_displacement : numpy.ndarray, shape (2, n)
        Seat reference point's displacement relative to the cabin floor, cabin x and y [m].
    seat_acceleration : numpy.ndarray, shape (2, n)
        Seat absolute acceleration in the plate's x and y axes (turned by the yaw at each
        sample), mean over the sample interval centred on each sample [m/s^2].
    rotation, yaw_rate, yaw_acceleration : numpy.ndarray
        Plate yaw about the equilibrium [rad], its rate [rad/s] and acceleration (interval
        mean) [rad/s^2].
    com_displacement : numpy.ndarray, shape (2, n)
        Absolute displacement of the centre of mass about its initial static position [m].
    damper_force, damper_deflection, damper_relative_velocity, damper_absolute_velocity,
    damper_command : numpy.ndarray, shape (n_dampers, n)
        Per damper (order of ``geometry.dampers``): force opposing its relative motion [N]
        (Bouc-Wen: including the accumulator force), deflection about the equilibrium [m],
        relative velocity [m/s], absolute velocity of its attachment point along its axis
        [m/s] (what its skyhook law uses: the floor's velocity as the scheme integrates it from
        the acceleration), command [V or A; skyhook on/off; 0 passive].
    base_displacement : numpy.ndarray, shape (2, n)
        Cabin floor displacement u, v [m].
    fs : float
        Sampling rate [1/s].
    suspension : PlateSuspension
        The design simulated.
    static_equilibrium : numpy.ndarray, shape (3,)
        Equilibrium ``(x_c - u, y_c - v, theta)`` [m, m, rad].
    substeps : int
        Integration sub-steps per sample interval.
    """

    time: np.ndarray
    seat_relative_displacement: np.ndarray
    seat_acceleration: np.ndarray
    rotation: np.ndarray
    yaw_rate: np.ndarray
    yaw_acceleration: np.ndarray
    com_displacement: np.ndarray
    damper_force: np.ndarray
    damper_deflection: np.ndarray
    damper_relative_velocity: np.ndarray
    damper_absolute_velocity: np.ndarray
    damper_command: np.ndarray
    base_displacement: np.ndarray
    fs: float
    suspension: PlateSuspension
    static_equilibrium: np.ndarray
    substeps: int

    @property
    def n_samples(self) -> int:
        return int(self.time.size)

    def metrics(self, weighting: str = "Wd") -> PlateMetrics:
        """Metrics at the seat reference point.

        Parameters
        ----------
        weighting : str, default "Wd"
            ISO 2631-1 frequency weighting of the horizontal accelerations.

        References
        ----------
        .. [1] The study, Eq. 28-30; ISO 2631-1:1997, 6.1, 6.5.
        """
        from ..iso2631 import weighted_rms

        a_w = weighted_rms(self.seat_acceleration, self.fs, weighting, axis=-1)
        d = self.seat_relative_displacement
        rms = np.sqrt(np.mean(d * d, axis=1))
        return PlateMetrics(float(a_w[0]), float(a_w[1]), float(rms[0]), float(rms[1]),
                            float(np.sqrt(np.mean(self.rotation ** 2))), weighting)

    def seat_motion(self, axis: str) -> SeatMotion:
        """The seat's motion along ``"x"`` or ``"y"``, in the form of a 1-DOF unit's result."""
        if axis not in PLATE_AXES:
            raise InputError(f"axis must be 'x' or 'y', got {axis!r}")
        i = 0 if axis == "x" else 1
        return SeatMotion(self.time, self.base_displacement[i] + self.seat_relative_displacement[i],
                          self.seat_relative_displacement[i], self.seat_acceleration[i], self.base_displacement[i])

    def damper_power(self) -> np.ndarray:
        """Power each damper absorbs from the motion, ``F_i delta_i'`` [W], shape (n_dampers, n).

        Non-negative where a damper dissipates; a negative value is power it supplies.
        """
        return self.damper_force * self.damper_relative_velocity

    def plot(self, axes=None):
        """Seat relative displacement, seat acceleration and plate rotation against time.

        Parameters
        ----------
        axes : sequence of three matplotlib Axes, optional
            Axes to draw on; a new figure when None.

        Returns
        -------
        matplotlib.figure.Figure
        """
        import matplotlib.pyplot as plt

        if axes is None:
            fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 7.0), constrained_layout=True)
        else:
            axes = list(axes)
            if len(axes) != 3:
                raise InputError(f"plot needs three axes, got {len(axes)}; pass three or none")
            fig = axes[0].figure
        for i, axis in enumerate(PLATE_AXES):
            axes[0].plot(self.time, 1e3 * self.seat_relative_displacement[i], lw=0.8, label=f"seat {axis}")
            axes[1].plot(self.time, self.seat_acceleration[i], lw=0.8, label=f"seat {axis}")
        axes[2].plot(self.time, 1e3 * self.rotation, lw=0.8)
        axes[0].set_ylabel("relative displacement [mm]")
        axes[1].set_ylabel("acceleration [m/s$^2$]")
        axes[2].set_ylabel("rotation [mrad]")
        axes[2].set_xlabel("time [s]")
        axes[0].legend(loc="upper right", fontsize="small", ncol=2)
        axes[1].legend(loc="upper right", fontsize="small", ncol=2)
        axes[0].set_title(self.suspension.label(), fontsize="small")
        for a in axes:
            a.grid(True, lw=0.3)
        return fig
