"""What a run of a platform of :mod:`.structure` returns: histories and their ISO 2631-1 metrics."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np


def _frozen(arr) -> np.ndarray:
    out = np.array(arr, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class OutputMetrics:
    """One output over the window.

    Attributes
    ----------
    weighted_rms_acceleration_m_s2 : float
        Its weighted RMS absolute acceleration times its factor [m/s^2] (Wd for x, y; Wk for z).
    rms_travel_m, peak_travel_m : float
        RMS and peak magnitude of its travel about the static equilibrium [m].
    """

    axis: str
    weighting: str
    factor: float
    weighted_rms_acceleration_m_s2: float
    rms_travel_m: float
    peak_travel_m: float

    def to_dict(self) -> dict:
        return {"axis": self.axis, "weighting": self.weighting, "factor": self.factor,
                "weighted_rms_acceleration_m_s2": self.weighted_rms_acceleration_m_s2,
                "rms_travel_m": self.rms_travel_m, "peak_travel_m": self.peak_travel_m}


@dataclass(frozen=True)
class ElementMetrics:
    """One element over the window.

    Attributes
    ----------
    rms_relative_displacement_m, peak_relative_displacement_m : float
        Of its deflection about the static equilibrium [m].
    rms_force_N, peak_force_N : float or None
        Of its force [N], its count included (a spring's k d, a viscous damper's c d', the
        others' as the scheme integrates them).
    contacts : int or None
        Contacts of an end stop (entries into contact).
    """

    kind: str
    rms_relative_displacement_m: float
    peak_relative_displacement_m: float
    rms_force_N: float | None = None
    peak_force_N: float | None = None
    contacts: int | None = None

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "rms_relative_displacement_m": self.rms_relative_displacement_m,
               "peak_relative_displacement_m": self.peak_relative_displacement_m}
        if self.peak_force_N is not None:
            out.update(rms_force_N=self.rms_force_N, peak_force_N=self.peak_force_N)
        if self.contacts is not None:
            out["contacts"] = self.contacts
        return out


@dataclass(frozen=True)
class StructureMetrics:
    """Every output's and element's metrics of one run, and the points the outputs are axes of."""

    outputs: Mapping[str, OutputMetrics]
    elements: Mapping[str, ElementMetrics]
    points: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    def total_values(self) -> dict[str, float]:
        """The vibration total value of each point of more than one output, sqrt of the sum of
        its outputs' squared weighted RMS accelerations (their factors included) [m/s^2] (ISO
        2631-1 8.2.3, the study's Eq. 30)."""
        return {p: float(np.sqrt(sum(self.outputs[o].weighted_rms_acceleration_m_s2 ** 2 for o in names)))
                for p, names in self.points.items() if len(names) > 1}

    def to_dict(self) -> dict:
        totals = self.total_values()
        out = {"outputs": {k: v.to_dict() for k, v in self.outputs.items()},
               "elements": {k: v.to_dict() for k, v in self.elements.items()}}
        if totals:
            out["points"] = {p: {"outputs": list(self.points[p]), "total_value_m_s2": v} for p, v in totals.items()}
        return out


@dataclass(frozen=True, eq=False)
class StructureRun:
    """One design of a platform over a window, sampled at the record's rate.

    Attributes
    ----------
    structure : Structure
    fs : float
        Sampling rate [1/s]; `start_s` the window's start in the record [s].
    substeps : int
        Sub-steps per sample interval.
    base_acceleration : (m, N) array
        The base's accelerations it was driven with [m/s^2].
    base_velocity0 : (m,) array
        The base's velocity at the first sample [m/s].
    relative_coordinates : (n, N) array
        Coordinates relative to the base about the static equilibrium [m, rad].
    relative_velocities : (n, N) array
        Their rates [m/s, rad/s].
    output_acceleration : (no, N) array
        Each output's absolute acceleration (interval means) [m/s^2].
    output_travel : (no, N) array
        Each output's travel about the equilibrium [m].
    element_deflection : (ne, N) array
        Every element's deflection about the equilibrium [m], in the structure's order.
    scheme_elements : tuple of str
        The elements the scheme integrates, the rows of `element_force` [N],
        `element_command` (their law's command) and `element_internal` (their stiff internal
        state z: Bouc-Wen's hysteretic variable [m], LuGre's bristle deflection [m]; 0 for others).
    element_stats : (ns, 4) array
        Their scheme statistics (sum of squares and peak of the deflection, peak force, contacts).
    """

    structure: object
    fs: float
    start_s: float
    substeps: int
    base_acceleration: np.ndarray = field(repr=False)
    base_velocity0: np.ndarray = field(repr=False)
    relative_coordinates: np.ndarray = field(repr=False)
    relative_velocities: np.ndarray = field(repr=False)
    output_acceleration: np.ndarray = field(repr=False)
    output_travel: np.ndarray = field(repr=False)
    element_deflection: np.ndarray = field(repr=False)
    scheme_elements: tuple[str, ...] = ()
    element_force: np.ndarray = field(default=None, repr=False)
    element_command: np.ndarray = field(default=None, repr=False)
    element_stats: np.ndarray = field(default=None, repr=False)
    element_internal: np.ndarray = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("base_acceleration", "base_velocity0", "relative_coordinates", "relative_velocities", "output_acceleration", "output_travel",
                     "element_deflection", "element_force", "element_command", "element_stats",
                     "element_internal"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))

    @property
    def time(self) -> np.ndarray:
        """Sample times in the record [s]."""
        return self.start_s + np.arange(self.output_acceleration.shape[1]) / self.fs

    @property
    def base_velocity(self) -> np.ndarray:
        """The base's velocity at the samples [m/s], as the scheme integrates it (and a skyhook
        law measures it): the exact integral of the acceleration's first-order hold from the
        first sample's velocity, summed sample by sample as the scheme sums it."""
        a = self.base_acceleration
        steps = 0.5 * (1.0 / self.fs) * (a[:, :-1] + a[:, 1:])
        return np.cumsum(np.concatenate((self.base_velocity0[:, np.newaxis], steps), axis=1), axis=1)

    def acceleration(self, output: str) -> np.ndarray:
        """An output's absolute acceleration [m/s^2]."""
        return self.output_acceleration[self._index(output)]

    def deflection(self, element: str) -> np.ndarray:
        """An element's deflection about the static equilibrium [m]."""
        return self.element_deflection[[e.name for e in self.structure.elements].index(element)]

    def force(self, element: str) -> np.ndarray:
        """An element's force [N] (its count included): a spring's k d, a viscous damper's c d' (d'
        from the coordinates' rates), the scheme's force of any other."""
        e = self.structure.element(element)
        if e.kind == "spring":
            return e.count * e.values["k"] * self.deflection(element)
        if e.linear:
            return e.count * e.values["c"] * (self.structure.coordinate_row(e.row) @ self.relative_velocities)
        return self.element_force[self.scheme_elements.index(element)]

    def _index(self, output: str) -> int:
        return [o.name for o in self.structure.outputs].index(output)

    def linear_structure(self):
        """The structure whose transfer function this run followed, or None: the structure itself
        when its elements are all linear; its linear elements alone when the others are end stops
        that never made contact (no force inside their gap); None for any other run."""
        return self.structure.linear_part(name for i, name in enumerate(self.scheme_elements)
                                          if self.element_stats[i, 3] == 0)

    def resonance(self, output: str, band_hz: tuple[float, float] | None = None):
        """An output's resonance over the base axis it is weighted for: ``(Resonance, method)``.

        A design whose elements are all linear has a transfer function
        (:meth:`~.structure.Structure.transmissibility`): its peak, exact (``"transfer
        function"``); so has a run whose only other elements are end stops that never made
        contact (:meth:`linear_structure`). Any other run: the peak of its H1 estimate
        (:func:`~platform_suspension.iso2631.transmissibility`, at least eight averages over the
        run and at most 0.1 Hz resolution) over the bins the floor resolves
        (:func:`~platform_suspension.iso2631.resonance`, ``resolved_only``; ``"H1 estimate"``).

        References
        ----------
        .. [1] ISO 10326-1:1992 (transmissibility, resonance).

        Parameters
        ----------
        output : str
        band_hz : (float, float), optional
            Frequencies searched [Hz]; default 0.5 Hz to 20 Hz or 0.45 fs.

        Returns
        -------
        Resonance, str
        """
        from scipy.optimize import minimize_scalar

        from ..iso2631 import Resonance, resonance, transmissibility

        lower, upper = band_hz or (0.5, min(20.0, 0.45 * self.fs))
        s = self.linear_structure()
        if s is not None:
            f = np.geomspace(lower, upper, 4001)
            magnitude = np.abs(s.transmissibility(f, output))
            i = int(np.argmax(magnitude))
            if 0 < i < f.size - 1:  # the peak between the grid's neighbours
                best = minimize_scalar(lambda x: -abs(s.transmissibility(x, output)[0]), bounds=(f[i - 1], f[i + 1]),
                                       method="bounded", options={"xatol": 1e-9})
                return Resonance(float(best.x), float(-best.fun)), "transfer function"
            return Resonance(float(f[i]), float(magnitude[i]), "lower" if i == 0 else "upper"), "transfer function"
        o = self.structure.outputs[self._index(output)]
        floor = self.base_acceleration[self.structure.base.index(o.axis)]
        h = transmissibility(self.acceleration(output), floor, self.fs, resolution_hz=max(0.1, 8.0 * self.fs / floor.size))
        return resonance(h, (lower, upper), resolved_only=True), "H1 estimate"

    def metrics(self) -> StructureMetrics:
        """Each output's weighted RMS acceleration (exact weighting) and travel, each element's
        deflection, force and contacts."""
        from ..iso2631 import weighted_rms

        outputs = {}
        for i, o in enumerate(self.structure.outputs):
            a_w = float(weighted_rms(self.output_acceleration[i][np.newaxis], self.fs, o.weighting, axis=-1)[0])
            t = self.output_travel[i]
            outputs[o.name] = OutputMetrics(o.axis, o.weighting, o.factor, o.factor * a_w,
                                            float(np.sqrt(np.mean(t * t))), float(np.max(np.abs(t))))
        elements = {}
        for i, e in enumerate(self.structure.elements):
            d = self.element_deflection[i]
            extra = {}
            if e.linear:
                f = self.force(e.name)
                extra = dict(rms_force_N=float(np.sqrt(np.mean(f * f))), peak_force_N=float(np.max(np.abs(f))))
            elif e.name in self.scheme_elements:
                j = self.scheme_elements.index(e.name)
                f = self.element_force[j]
                extra = dict(rms_force_N=float(np.sqrt(np.mean(f * f))),
                             peak_force_N=float(max(np.max(np.abs(f)), self.element_stats[j, 2])))
                if e.kind == "end-stop":
                    extra["contacts"] = int(self.element_stats[j, 3])
            elements[e.name] = ElementMetrics(e.kind, float(np.sqrt(np.mean(d * d))), float(np.max(np.abs(d))),
                                              **extra)
        return StructureMetrics(MappingProxyType(outputs), MappingProxyType(elements),
                                MappingProxyType(self.structure.points()))


@dataclass(frozen=True, eq=False)
class StructureBatchMetrics:
    """Many designs of a platform over one window.

    Attributes
    ----------
    designs : Mapping[str, numpy.ndarray]
        ``"element.value"`` -> the value of each design.
    weighted_rms_acceleration : (no, nd) array
        Each output's weighted RMS acceleration times its factor [m/s^2].
    rms_travel, peak_travel : (nt, nd) arrays
        Of the travels: the outputs' first, then every element's deflection [m].
    linear : bool
        True when the designs ran by their exact discretisation.
    """

    structure: object
    designs: Mapping[str, np.ndarray]
    substeps: int
    weighted_rms_acceleration: np.ndarray
    rms_travel: np.ndarray
    peak_travel: np.ndarray
    linear: bool = False

    def output(self, name: str) -> np.ndarray:
        """An output's weighted RMS acceleration per design [m/s^2]."""
        return self.weighted_rms_acceleration[[o.name for o in self.structure.outputs].index(name)]

    def travel_row(self, name: str) -> int:
        """The travel row of an output's travel or an element's deflection, by name."""
        outputs = [o.name for o in self.structure.outputs]
        if name in outputs:
            return outputs.index(name)
        return len(outputs) + [e.name for e in self.structure.elements].index(name)

    def rms(self, name: str) -> np.ndarray:
        return self.rms_travel[self.travel_row(name)]

    def peak(self, name: str) -> np.ndarray:
        return self.peak_travel[self.travel_row(name)]
