"""The paper's values beside ours, and where we cannot match them (with the evidence).

Only a packaged paper study run on its default record gets a :class:`PaperView`: the paper's
numbers describe its own platform and cabin record, so a user's study or another record
never borrows them.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from ..errors import InputError
from .results import PaperView

#: Case keys whose deviation is a relative difference [%] (the MR command is not compared:
#: the paper gives amperes, our x damper set is commanded in volts).
_RELATIVE = ("rms_relative_displacement_m", "weighted_rms_acceleration_m_s2", "k", "c", "c_sky")
_CASE_KEYS = _RELATIVE + ("command", "improvement_percent")


def paper_view(study, result) -> PaperView:
    """The paper's values of `study` (its ``[paper]`` section) set beside `result`.

    Parameters
    ----------
    study : StudyDefinition
        A packaged paper study.
    result : StudyResult
        Its finished run on the default record.

    Returns
    -------
    PaperView
    """
    paper = study.paper
    cases, deviations = {}, {}
    for c in result.cases:
        values = {k: v for k, v in paper.get(c.suspension, {}).get(c.direction, {}).items() if k in _CASE_KEYS}
        if not values:
            continue
        ours = {"rms_relative_displacement_m": c.rms_relative_displacement_m,
                "weighted_rms_acceleration_m_s2": c.weighted_rms_acceleration_m_s2, **c.parameters}
        dev = {}
        for key in _RELATIVE:
            if key in values and key in ours:
                dev[f"{key}_percent"] = 100.0 * (ours[key] / values[key] - 1.0)
        if "improvement_percent" in values and c.improvement_percent is not None:
            dev["improvement_points"] = c.improvement_percent - values["improvement_percent"]
        cases[(c.suspension, c.direction)] = MappingProxyType(values)
        deviations[(c.suspension, c.direction)] = MappingProxyType(dev)
    totals = {}
    for t in result.total_values:
        p = paper.get("total_values", {}).get(t.suspension)
        if p:
            totals[t.suspension] = MappingProxyType({**p, "deviation_percent": 100.0 * (t.a_v_m_s2 / p["a_v_m_s2"] - 1.0)})
    findings = tuple(_findings(study, result)) + tuple(str(s) for s in paper.get("findings", ()))
    return PaperView(str(paper.get("citation", study.citation)), MappingProxyType(cases),
                     MappingProxyType(deviations), MappingProxyType(totals), findings)


def _findings(study, result):
    """Computed statements of where the reproduction cannot match the paper, with evidence."""
    from .spectral import displacement_ratio_bound

    paper = study.paper
    if study.platform.unit_per_direction:
        for d, direction in study.directions.items():
            p = paper.get("passive", {}).get(d)
            if not p or "rms_relative_displacement_m" not in p:
                continue
            bound, f = displacement_ratio_bound(p["k"], p["c"], direction.mass_kg, weighting=study.weighting)
            ratio = p["rms_relative_displacement_m"] / p["weighted_rms_acceleration_m_s2"]
            yield (f"passive {d}: for the linear unit f_disp / f_acc >= {bound:.5f} s^2 on any spectrum at the "
                   f"paper's passive optimum (Eq. 1-2 with Wd, reached at {f:.2f} Hz), but the paper's row has "
                   f"{ratio:.5f} s^2: its displacement and acceleration cannot both hold, so the default record "
                   f"matches the acceleration and the displacement comes out higher.")
        for d in study.directions:
            p = paper.get("skyhook", {}).get(d)
            try:
                c = result.case("skyhook", d)
            except InputError:
                continue
            if not p:
                continue
            upper = dict(zip(c.optimization.variables, c.optimization.upper)).get("c_sky")
            if "c_sky" in p and upper is not None and p["c_sky"] > upper:
                yield (f"skyhook {d}: the paper's optimum c_sky = {p['c_sky']:g} N s/m lies above our interval's "
                       f"cap of {upper:g} N s/m; the idealised skyhook's metrics fall monotonically with c_sky and "
                       "saturate, so the cap, not a trade-off, decides our row.")
            elif "c_sky" in p and "c_sky" in c.optimization.at_bound:
                yield (f"skyhook {d}: our optimum runs to the cap of {upper:g} N s/m, past the paper's "
                       f"{p['c_sky']:g} N s/m: in Eq. 3-7 both metrics fall monotonically with c_sky, so our model "
                       "has no interior optimum to match.")
            if "rms_relative_displacement_m" in p and result.record is not None:
                base = result.record.axis(study.directions[d].record_axis).window(
                    study.window_start_s, study.integration_time_s)
                base_rms = float(np.sqrt(np.mean(np.asarray(base.displacement) ** 2)))
                passive = paper.get("passive", {}).get(d, {}).get("rms_relative_displacement_m")
                share = f" (a third of its passive {passive:g} m)" if passive else ""
                yield (f"skyhook {d}: the paper's travel {p['rms_relative_displacement_m']:g} m{share} is not "
                       f"reachable by Eq. 5: as c_sky grows the travel saturates near the cabin floor's own RMS "
                       f"displacement over the window ({base_rms:.5f} m here); ours is "
                       f"{c.rms_relative_displacement_m:.5f} m.")
        for d in study.directions:
            p = paper.get("mr", {}).get(d)
            try:
                c = result.case("mr", d)
            except InputError:
                continue
            if p and "command" in p and "command" in c.optimization.at_bound:
                unit = c.units.get("command", "")
                yield (f"mr {d}: our optimum command sits on the bound of the set's range "
                       f"({c.parameters['command']:g} {unit}), not at the paper's {p['command']:g} A: with the "
                       "discrete skyhook, more command lowers f_op in our model across the whole range.")
    elif getattr(study.platform, "geometry", None) is not None:  # the plate
        from .definition import load_study

        two = load_study("two-unit").paper.get("total_values", {})
        mine = paper.get("total_values", {})
        if "skyhook" in mine and "skyhook" in two and "passive" in mine and "passive" in two:
            ours = ""
            if result.comparison is not None:
                try:
                    row = result.comparison.row("skyhook")
                    ours = (f"; ours: skyhook a_V {row.a_v_m_s2[1]:.4f} (plate) vs {row.a_v_m_s2[0]:.4f} m/s^2 "
                            "(two-unit), the same ordering as the other suspensions")
                except InputError:
                    ours = ""
            yield (f"semi-active rows: the paper's plate is better than its two-unit platform in passive (a_V "
                   f"{mine['passive']['a_v_m_s2']:g} vs {two['passive']['a_v_m_s2']:g} m/s^2) and much worse in "
                   f"semi-active ({mine['skyhook']['a_v_m_s2']:g} vs {two['skyhook']['a_v_m_s2']:g}); its plate's "
                   "geometry, masses and damper layout are not published, and our plate, with the same three "
                   f"suspension types, does not show that reversal{ours}.")
