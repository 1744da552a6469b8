"""The cabin floor's own weighted vibration over a window: the rigid-mount reference.

A platform model is driven by the floor motion after the integration's high-pass (the band
0-``highpass_hz`` removed, :meth:`~platform_suspension.excitation.Record.axis`), so its
weighted acceleration is comparable only with the floor's weighted acceleration after the
same high-pass, over the same window: what a seat bolted to the floor (a rigid mount) would
feel of the excitation the model saw. :func:`floor_reference` gives that value, the floor's
weighted value of the recorded (detrended) acceleration, and the share the high-pass removed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: A removed-band share above this is reported as a warning (20 %).
REMOVED_BAND_WARNING = 0.20


@dataclass(frozen=True)
class FloorReference:
    """The floor's weighted RMS acceleration over a window, with and without the high-pass.

    Attributes
    ----------
    axis : str
        Record axis.
    start_s, duration_s : float
        The window [s].
    highpass_hz : float
        Cut-off of the removed band [Hz].
    weighting : str
        ISO 2631-1 weighting (``"Wd"``).
    weighted_rms_acceleration_m_s2 : float
        a_w of the high-passed floor acceleration over the window (the rigid-mount reference
        of a platform simulated there) [m/s^2].
    raw_weighted_rms_acceleration_m_s2 : float
        a_w of the recorded floor acceleration over the window, its mean and linear trend
        removed (gravity, offsets, drift) [m/s^2].
    removed_band_share : float
        Energy share of the floor's weighted vibration the high-pass removed,
        ``1 - a_w,highpassed^2 / a_w,raw^2`` (0 when the raw value is 0). Near 0 when the
        record has little weighted content below the cut-off; it can come out slightly
        negative (the high-pass's transition band and the window's edges), never above 1.
    """

    axis: str
    start_s: float
    duration_s: float
    highpass_hz: float
    weighting: str
    weighted_rms_acceleration_m_s2: float
    raw_weighted_rms_acceleration_m_s2: float
    removed_band_share: float

    @property
    def is_large(self) -> bool:
        """True when the removed share exceeds :data:`REMOVED_BAND_WARNING`."""
        return self.removed_band_share > REMOVED_BAND_WARNING

    def warning(self, what: str = "") -> str | None:
        """A one-line warning when the removed share is large, else None."""
        if not self.is_large:
            return None
        where = f"{what}: " if what else ""
        return (f"{where}the {self.highpass_hz:g} Hz high-pass removed {100 * self.removed_band_share:.0f} % of the "
                f"floor's weighted vibration ({self.weighting}) on axis {self.axis} over "
                f"{self.start_s:g}-{self.start_s + self.duration_s:g} s, which no platform result includes; "
                f"lower --highpass (or [excitation].highpass_hz) if that content matters")

    def to_dict(self) -> dict:
        return {"floor_weighted_rms_acceleration_m_s2": float(self.weighted_rms_acceleration_m_s2),
                "floor_raw_weighted_rms_acceleration_m_s2": float(self.raw_weighted_rms_acceleration_m_s2),
                "removed_band_share": float(self.removed_band_share)}


def floor_reference(record, axis: str, start_s: float, duration_s: float, highpass_hz: float | None = None,
                    weighting: str = "Wd") -> FloorReference:
    """The floor's weighted RMS acceleration of one axis over a window (rigid-mount reference).

    Parameters
    ----------
    record : Record
        Excitation record.
    axis : str
        ``"x"``, ``"y"`` or ``"z"``.
    start_s, duration_s : float
        Window [s], as simulated.
    highpass_hz : float, optional
        Cut-off of the removed band [Hz]; default the record's (1 Hz).
    weighting : str, default "Wd"
        ISO 2631-1 weighting.

    Returns
    -------
    FloorReference
        a_w of the high-passed acceleration (the same samples whose double integral drives
        the platform models), a_w of the detrended recorded acceleration, and the removed
        energy share ``1 - a_w,hp^2 / a_w,raw^2``.
    """
    from ..excitation import highpassed_acceleration
    from ..iso2631 import weighted_rms
    from ..iso2631.evaluation import detrend

    hz = record.highpass_hz if highpass_hz is None else float(highpass_hz)
    high = highpassed_acceleration(record, axis, hz, start_s, duration_s)
    motion = record.axis(axis, hz).window(start_s, duration_s)
    raw = detrend(motion.raw_acceleration, record.fs, "linear").signal
    a_hp = float(weighted_rms(high, record.fs, weighting))
    a_raw = float(weighted_rms(raw, record.fs, weighting))
    share = 1.0 - (a_hp / a_raw) ** 2 if a_raw > 0 and math.isfinite(a_raw) else 0.0
    return FloorReference(axis, float(start_s), float(duration_s), hz, weighting, a_hp, a_raw, float(share))
