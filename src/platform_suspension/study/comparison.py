"""Two finished studies side by side per suspension type (the plate against the two-unit platform).

No simulation: the comparison reads the two results' a_V, travel and rotation.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class ComparisonRow:
    """One suspension type on two designs, ``a`` (the reference) and ``b``.

    Attributes
    ----------
    suspension : str
    names : (str, str)
        The two studies' names, e.g. ``("two-unit", "plate-3dof")``.
    a_v_m_s2 : (float, float)
        Vibration total value at the seat (Eq. 30) [m/s^2].
    travel_m : (float, float)
        RMS of the seat's resultant relative displacement ``sqrt(d_x^2 + d_y^2)`` [m].
    a_w : (Mapping, Mapping)
        Weighted RMS acceleration per direction [m/s^2].
    d : (Mapping, Mapping)
        RMS relative displacement per direction [m].
    rotation_rms_rad : float
        RMS yaw of design b [rad] (0 when it does not rotate).
    comfort : (str, str)
        ISO 2631-1 Annex C comfort classes.
    """

    suspension: str
    names: tuple[str, str]
    a_v_m_s2: tuple[float, float]
    travel_m: tuple[float, float]
    a_w: tuple[Mapping, Mapping]
    d: tuple[Mapping, Mapping]
    rotation_rms_rad: float
    comfort: tuple[str, str]

    @property
    def a_v_change_percent(self) -> float:
        """``100 (a_V,b / a_V,a - 1)`` [%]: negative where b isolates better."""
        return 100.0 * (self.a_v_m_s2[1] / self.a_v_m_s2[0] - 1.0)

    @property
    def travel_change_percent(self) -> float:
        """``100 (travel_b / travel_a - 1)`` [%]."""
        return 100.0 * (self.travel_m[1] / self.travel_m[0] - 1.0)

    @property
    def better(self) -> str:
        """The design with the lower a_V, or ``"equal"`` within 0.5 %."""
        if abs(self.a_v_change_percent) < 0.5:
            return "equal"
        return self.names[1] if self.a_v_change_percent < 0 else self.names[0]

    def to_dict(self) -> dict:
        a, b = self.names
        return {
            "suspension": self.suspension,
            "a_v_m_s2": {a: float(self.a_v_m_s2[0]), b: float(self.a_v_m_s2[1])},
            "a_v_change_percent": float(self.a_v_change_percent),
            "comfort": {a: self.comfort[0], b: self.comfort[1]},
            "rms_travel_m": {a: float(self.travel_m[0]), b: float(self.travel_m[1])},
            "rms_travel_change_percent": float(self.travel_change_percent),
            "weighted_rms_acceleration_m_s2": {a: dict(self.a_w[0]), b: dict(self.a_w[1])},
            "rms_relative_displacement_m": {a: dict(self.d[0]), b: dict(self.d[1])},
            "rotation_rms_rad": float(self.rotation_rms_rad),
            "better": self.better,
        }


def comparison_note(a: str, b: str) -> str:
    """What a comparison holds equal and what differs."""
    return (f"Same excitation, window, weight, intervals, damper sets and optimiser seed. Change = 100 ({b} / "
            f"{a} - 1): negative is better for {b}. The two-unit platform optimises x and y separately (each unit "
            "its own Eq. 27); the plate optimises them together (a_V and resultant travel, with its yaw).")


@dataclass(frozen=True)
class PlatformComparison:
    """Two designs side by side, per suspension type.

    Attributes
    ----------
    names : (str, str)
    rows : tuple of ComparisonRow
    note : str
        What is held equal and what differs.
    """

    names: tuple[str, str]
    rows: tuple[ComparisonRow, ...]
    note: str = ""

    def row(self, suspension: str) -> ComparisonRow:
        for r in self.rows:
            if r.suspension == suspension:
                return r
        raise InputError(f"no suspension {suspension!r} in the comparison; it has "
                         + ", ".join(r.suspension for r in self.rows))

    def to_dict(self) -> dict:
        return {"rows": [r.to_dict() for r in self.rows], "note": self.note}

    def to_csv(self) -> str:
        """One line per suspension type: a_V, travel and rotation of both designs."""
        a, b = (n.replace("-", "_") for n in self.names)
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(("suspension", f"a_v_{a}_m_s2", f"a_v_{b}_m_s2", "a_v_change_percent",
                         f"rms_travel_{a}_m", f"rms_travel_{b}_m", "rms_travel_change_percent",
                         "rotation_rms_rad", "better"))
        for r in self.rows:
            writer.writerow([r.suspension, repr(r.a_v_m_s2[0]), repr(r.a_v_m_s2[1]), repr(r.a_v_change_percent),
                             repr(r.travel_m[0]), repr(r.travel_m[1]), repr(r.travel_change_percent),
                             repr(r.rotation_rms_rad), r.better])
        return buffer.getvalue()


def compare_platforms(a, b) -> PlatformComparison:
    """Compare two finished studies per suspension type: a_V, travel, rotation, which is better.

    Parameters
    ----------
    a : StudyResult
        The reference (the two-unit platform).
    b : StudyResult
        The other design (the plate; its cases carry ``rotation_rms_rad``).

    Returns
    -------
    PlatformComparison
    """
    totals_a = {t.suspension: t for t in a.total_values}
    rows = []
    for tb in b.total_values:
        ta = totals_a.get(tb.suspension)
        if ta is None:
            continue
        name = tb.suspension
        per = []
        for result in (a, b):
            cases = [c for c in result.cases if c.suspension == name]
            per.append(({c.direction: c.weighted_rms_acceleration_m_s2 for c in cases},
                        {c.direction: c.rms_relative_displacement_m for c in cases},
                        max(c.rotation_rms_rad for c in cases)))
        rows.append(ComparisonRow(
            name, (a.variant, b.variant), (ta.a_v_m_s2, tb.a_v_m_s2),
            (float(np.hypot(*per[0][1].values())), float(np.hypot(*per[1][1].values()))),
            (MappingProxyType(per[0][0]), MappingProxyType(per[1][0])),
            (MappingProxyType(per[0][1]), MappingProxyType(per[1][1])),
            float(per[1][2]), (ta.comfort, tb.comfort),
        ))
    if not rows:
        raise InputError("the two studies share no suspension type; nothing to compare")
    return PlatformComparison((a.variant, b.variant), tuple(rows), comparison_note(a.variant, b.variant))
