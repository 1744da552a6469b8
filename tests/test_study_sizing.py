"""Damper sizing on the study's platform (study/sizing.py): the physics it must show."""

import json

import pytest
from click.testing import CliRunner

from platform_suspension.cli.damper import damper
from platform_suspension.errors import InputError
from platform_suspension.study.sizing import damper_sizing, default_force_scales
from platform_suspension.models import load_parameter_set

CALIBRATED_X = load_parameter_set("spencer_1997_sd1000_calibrated").force_scale


# One worker computes the module's fixture once.
pytestmark = pytest.mark.xdist_group("study-sizing")


@pytest.fixture(scope="module")
def x_sizing():
    # Three sizes: the calibrated damper, one twice its size, the full-size SD-1000; one delay. Two
    # generations, not the default 20: the polish that follows the search finds the same optima, the
    # improvements agree with the default's to 1e-3 points (27.11, 35.13, -44.32 %; delayed 13.98 %).
    return damper_sizing("x", force_scales=(CALIBRATED_X, 2 * CALIBRATED_X, 1.0), off_state_factors=None,
                         delays_s=(0.02,), max_generations=2)


def test_full_size_sd1000_is_worse_than_passive(x_sizing):
    assert x_sizing.point(1.0).improvement_percent < 0


def test_calibrated_size_gives_the_studys_improvement(x_sizing):
    assert x_sizing.point(CALIBRATED_X).improvement_percent == pytest.approx(27.1, abs=3.0)


def test_improvement_peaks_above_the_calibrated_size(x_sizing):
    assert x_sizing.point(2 * CALIBRATED_X).improvement_percent > x_sizing.point(CALIBRATED_X).improvement_percent + 2
    assert x_sizing.peak.force_scale > CALIBRATED_X


def test_a_command_delay_costs_improvement(x_sizing):
    delayed, = x_sizing.delay_points
    assert delayed.delay_s == 0.02
    assert delayed.improvement_percent < x_sizing.point(CALIBRATED_X).improvement_percent - 3


def test_default_sweep_spans_the_required_range():
    scales = default_force_scales("x", CALIBRATED_X)
    assert len(scales) >= 8 and max(scales) == 1.0 and min(scales) <= 10 ** -1.5
    assert CALIBRATED_X in scales


def test_bad_sizing_inputs():
    with pytest.raises(InputError, match="direction"):
        damper_sizing("z")
    with pytest.raises(InputError, match="force scale must be > 0"):
        damper_sizing("x", force_scales=(0.0,))


def test_sizing_command_writes_json_and_figure(tmp_path):
    res = CliRunner().invoke(damper, ["sizing", "--direction", "y", "--out", str(tmp_path), "--scales", "0.3,1",
                                      "--off-state", "0.5", "--delays-ms", "none", "--generations", "1"])
    assert res.exit_code == 0, res.output
    doc = json.loads((tmp_path / "damper_sizing_y.json").read_text())
    assert [p["force_scale"] for p in doc["points"]] == [0.3, 1.0]
    assert set(doc["points"][0]) >= {"force_scale", "improvement_percent", "command", "command_at_bound"}
    assert len(doc["off_state_points"]) == 1 and doc["delay_points"] == []
    assert (tmp_path / "damper_sizing_y.png").stat().st_size > 10000


#: A user's machine: 140 kg on 3 springs in x, its own record and window, passive and MR in x.
USER_STUDY = """
[study]
name = "loader-seat"
platform = "two-unit"
weight = 0.8
integration_time_s = 4.0
window_start_s = 4.0

[excitation]
record = "cab.csv"

[directions.x]
mass_kg = {mass}
springs = {springs}

[suspensions.passive.x]
model = "passive"
k = [2000.0, 9000.0]
c = [{c_lo}, {c_hi}]

[suspensions.mr.x]
model = "mr-bouc-wen"
parameter_set = "spencer_1997_sd1000"
k = [2000.0, 9000.0]
command = [0.0, 2.0]
"""


def _user_study(folder, *, mass=140.0, springs=3, c=(100.0, 3000.0)):
    from platform_suspension.excitation import excavator_cabin, export_csv

    folder.mkdir()
    export_csv(excavator_cabin(duration_s=12.0, seed=7), folder / "cab.csv")
    path = folder / "study.toml"
    path.write_text(USER_STUDY.format(mass=mass, springs=springs, c_lo=c[0], c_hi=c[1]))
    return path


def _size(study, out, scales, figure=True, generations=3):
    """Sizing of `study` into the folder `out` (its figure and JSON), or, without the figure, into
    the JSON file `out`."""
    where = ["--out", str(out)] if figure else ["--json", str(out)]
    res = CliRunner().invoke(damper, ["sizing", "--study", str(study), "--scales", ",".join(map(str, scales)),
                                      "--off-state", "none", "--delays-ms", "none", "--generations", str(generations),
                                      *where])
    assert res.exit_code == 0, res.output
    return res, json.loads((out / "loader-seat_damper_sizing_x.json" if figure else out).read_text())


def test_sizing_a_users_study_uses_its_machine_record_and_window(tmp_path):
    from platform_suspension.excitation import load
    from platform_suspension.models import Passive
    from platform_suspension.simulation import simulate

    study = _user_study(tmp_path / "machine")
    res, doc = _size(study, tmp_path / "out", (0.03, 0.1))
    s = doc["settings"]
    assert (s["mass_kg"], s["springs"], s["window_start_s"], s["integration_time_s"]) == (140.0, 3, 4.0, 4.0)
    assert "140 kg on 3 springs" in res.stdout
    # The passive optimum's a_w, simulated independently on the user's record: 3 springs of k on 140 kg.
    record = load(tmp_path / "machine" / "cab.csv")
    p = doc["passive"]
    run = simulate(Passive(3 * p["k"] / 4, p["c"]), 140.0, record.axis("x"), 4.0, start=4.0)
    # (the study's batch: the exact discretisation, its weighting a recursive filter, ~1e-5 of the exact)
    assert run.metrics().weighted_rms_acceleration == pytest.approx(p["weighted_rms_acceleration_m_s2"], rel=1e-4)
    assert (tmp_path / "out" / "loader-seat_damper_sizing_x.png").stat().st_size > 10000


def test_twice_the_mass_on_twice_the_springs_and_damper_sizes_the_same(tmp_path):
    """m x'' = -n k x - F: doubling the mass, the spring count, the passive damping interval and
    the MR force sizes leaves every motion, and so every a_w and improvement, unchanged; doubling
    the mass alone does not."""
    base = _user_study(tmp_path / "a")
    twice = _user_study(tmp_path / "b", mass=280.0, springs=6, c=(200.0, 6000.0))
    heavy = _user_study(tmp_path / "c", mass=280.0)
    # The identity holds for any search budget (the same search on the same motions): one generation.
    _, a = _size(base, tmp_path / "a.json", (0.03, 0.1), figure=False, generations=1)
    _, b = _size(twice, tmp_path / "b.json", (0.06, 0.2), figure=False, generations=1)
    _, c = _size(heavy, tmp_path / "c.json", (0.03,), figure=False, generations=1)  # only its passive is compared
    assert b["passive"]["weighted_rms_acceleration_m_s2"] == pytest.approx(
        a["passive"]["weighted_rms_acceleration_m_s2"], rel=1e-9)
    assert b["passive"]["k"] == pytest.approx(a["passive"]["k"], rel=1e-9)
    assert b["passive"]["c"] == pytest.approx(2 * a["passive"]["c"], rel=1e-9)
    for pa, pb in zip(a["points"], b["points"]):
        assert pb["improvement_percent"] == pytest.approx(pa["improvement_percent"], abs=1e-7)
        assert pb["k"] == pytest.approx(pa["k"], rel=1e-9)
        assert pb["command"] == pytest.approx(pa["command"], rel=1e-9, abs=1e-12)
    assert c["passive"]["weighted_rms_acceleration_m_s2"] != pytest.approx(
        a["passive"]["weighted_rms_acceleration_m_s2"], rel=1e-3)


def test_sizing_a_study_without_an_mr_case_is_a_one_line_error(tmp_path):
    study = _user_study(tmp_path / "m")
    text = study.read_text()
    study.write_text(text[:text.index("[suspensions.mr.x]")])
    res = CliRunner().invoke(damper, ["sizing", "--study", str(study), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2 and res.output.count("\n") == 1
    assert "no direction with both an MR and a passive suspension" in res.output
    assert not (tmp_path / "out").exists()
