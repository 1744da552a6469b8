"""The seat as data, end to end: `simulate --platform` and a study of a platform file."""

import json

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.platforms.files import load_platform
from platform_suspension.simulation.structure_run import simulate_structure
from platform_suspension.study import load_study, run_study
from platform_suspension.study.driver import default_record

SEAT_STUDY = """
[study]
name = "my-seat"
platform = "seat.toml"
weight = 0.5
integration_time_s = 8.0
window_start_s = 10.0

[suspensions.passive]
suspension_spring.k = [4000.0, 20000.0]
suspension_damper.c = [100.0, 2000.0]

[suspensions.semi-active]
suspension_damper.model = "skyhook"
suspension_spring.k = [4000.0, 20000.0]
suspension_damper.c_sky = [200.0, 6000.0]

[optimiser]
population_size = 6
max_generations = 6
polish = false
"""


def _run(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


def test_simulate_platform_writes_outputs_and_elements(tmp_path, capsys):
    path = tmp_path / "seat[final].json"  # brackets in a path are printed as they are (not console markup)
    code, out, err = _run(["simulate", "--platform", "seat", "--param", "suspension_damper.c=1200",
                           "--param", "end_stops.gap=0.002", "--duration", "10", "--json", str(path)], capsys)
    assert code == 0, err
    assert "seat[final].json" in "".join(out.split())
    doc = json.loads(path.read_text())
    seat = load_platform("seat").with_values({"suspension_damper.c": 1200.0, "end_stops.gap": 0.002})
    ref = simulate_structure(seat, default_record(), 10.0, start_s=10.0).metrics()
    assert doc["outputs"]["seat"]["weighted_rms_acceleration_m_s2"] == ref.outputs["seat"].weighted_rms_acceleration_m_s2
    stops = doc["elements"]["end_stops"]
    assert stops["contacts"] == ref.elements["end_stops"].contacts > 0
    assert stops["peak_force_N"] > 0
    assert doc["outputs"]["seat"]["seat_value"] == pytest.approx(
        doc["outputs"]["seat"]["weighted_rms_acceleration_m_s2"]
        / doc["outputs"]["seat"]["floor_weighted_rms_acceleration_m_s2"], rel=1e-12)
    # A spring's force is k d: its peak is k times the peak deflection.
    spring = doc["elements"]["suspension_spring"]
    assert spring["peak_force_N"] == pytest.approx(12000.0 * spring["peak_relative_displacement_m"], rel=1e-12)
    assert "end-stop contacts" in out


@pytest.mark.parametrize("argv, message", [
    (["--platform", "seat", "--param", "suspension_damper=3"], "ELEMENT.VALUE"),
    (["--platform", "seat", "--param", "nothing.k=3"], "nothing"),
    (["--platform", "seat", "--param", "end_stops.gap=-0.01"], "gap"),
    (["--platform", "nosuch"], "no platform"),
    (["--platform", "seat", "--suspension", "passive"], "drop --suspension"),
    ([], "--platform"),
])
def test_simulate_platform_bad_input(argv, message, capsys):
    code, out, err = _run(["simulate", *argv], capsys)
    assert code != 0
    assert message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


@pytest.fixture(scope="module")
def seat_result(tmp_path_factory):
    path = tmp_path_factory.mktemp("seat") / "seat_study.toml"
    path.write_text(SEAT_STUDY)
    return run_study(load_study(path))


def test_the_figures_of_a_study_without_band_removal_say_so(tmp_path):
    """The transmissibility and excitation figures name the record's processing as the tables do
    (a record with only its mean and trend removed: no "0-0 Hz removed", no shaded band)."""
    from platform_suspension.report.figures import plot_excitation
    from platform_suspension.report.figures_suspension import plot_transmissibility

    path = tmp_path / "seat_study.toml"
    path.write_text(SEAT_STUDY.replace("[suspensions.passive]", "[excitation]\nhighpass_hz = 0.0\n\n"
                                       "[suspensions.passive]").replace("max_generations = 6", "max_generations = 2"))
    result = run_study(load_study(path))
    ax = plot_transmissibility(result, "z").axes[0]
    assert "no band removal" in ax.get_title() and "0-0 Hz" not in ax.get_title()
    assert "band removed before integration" not in [t.get_text() for t in ax.get_legend().get_texts()]
    assert "no band removal" in plot_excitation(result.record, ("z",))._suptitle.get_text()
    # The passive optimum never reached its end stops: its curve is its transfer function, here
    # written out from the seat's M, K, C with the optimum's k and c; an end stop's contact ends it.
    import dataclasses
    from types import MappingProxyType

    from platform_suspension.report.figures_suspension import case_transmissibility

    case = next(c for c in result.cases if c.suspension == "passive")
    assert case.extra["elements"]["end_stops"]["contacts"] == 0
    f, magnitude, how = case_transmissibility(result, case)
    k, c = case.parameters["suspension_spring.k"], case.parameters["suspension_damper.c"]
    M, K = np.diag([20.0, 60.0]), np.array([[k + 60000.0, -60000.0], [-60000.0, 60000.0]])
    C = np.array([[c + 1500.0, -1500.0], [-1500.0, 1500.0]])
    w = 2 * np.pi * f
    expected = [abs(1.0 - wi * wi * np.linalg.solve(K + 1j * wi * C - wi * wi * M, -M @ np.ones(2))[1]) for wi in w]
    assert how == "analytic"
    np.testing.assert_allclose(magnitude, expected, rtol=1e-10)
    touched = dict(case.extra, elements={**case.extra["elements"], "end_stops": {"contacts": 3}})
    f, _, how = case_transmissibility(result, dataclasses.replace(case, extra=MappingProxyType(touched)))
    assert how == "Welch H1 estimate"


def test_a_missing_platform_file_is_told_before_the_compiled_models_load():
    """The error names the file; the process has not imported numba (the models' compiled laws
    take seconds to load), nor the study's platform classes."""
    import subprocess
    import sys

    code = ("import sys\nfrom platform_suspension.cli import main\ntry:\n"
            "    main(['simulate', '--platform', 'nosuch.toml'])\nexcept SystemExit as e:\n"
            "    print(e.code, 'numba' in sys.modules, 'platform_suspension.study.platforms.base' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["2", "False", "False"]
    assert "nosuch.toml" in out.stderr and "Traceback" not in out.stderr


def test_seat_study_optimises_element_values(seat_result):
    cases = {c.suspension: c for c in seat_result.cases}
    assert set(cases) == {"passive", "semi-active"}
    seat = load_platform("seat")
    for name, case in cases.items():
        assert case.direction == "z"
        assert set(case.parameters) >= {"suspension_spring.k"}
        opt = case.optimization
        assert np.all(opt.x >= opt.lower) and np.all(opt.x <= opt.upper)
        # The optimum's objectives are those of a single run of its design (the batch's linear
        # fast path or its scheme against the single run's scheme and exact weighting).
        changes = {"suspension_damper.model": "skyhook"} if name == "semi-active" else {}
        changes.update(case.parameters)
        run = simulate_structure(seat.with_values(changes), seat_result.record, 8.0, start_s=10.0).metrics()
        assert case.weighted_rms_acceleration_m_s2 == pytest.approx(
            run.outputs["seat"].weighted_rms_acceleration_m_s2, rel=2e-4)
        assert case.rms_relative_displacement_m == pytest.approx(run.outputs["seat"].rms_travel_m, rel=2e-4)
        # The floor is Wk-weighted, as the seat's output is (axis z).
        assert case.floor.weighting == "Wk"
    # Skyhook on the frame's absolute velocity isolates better than the passive optimum.
    assert cases["semi-active"].weighted_rms_acceleration_m_s2 < cases["passive"].weighted_rms_acceleration_m_s2
    assert seat_result.total_values[0].a_v_m_s2 == pytest.approx(cases["passive"].weighted_rms_acceleration_m_s2)


def test_seat_study_runs_from_the_cli(tmp_path, capsys):
    path = tmp_path / "seat_study.toml"
    path.write_text(SEAT_STUDY.replace("max_generations = 6", "max_generations = 2"))
    code, out, err = _run(["study", "run", str(path), "--out", str(tmp_path / "out"), "--no-figures"], capsys)
    assert code == 0, err
    assert "suspension_spring.k" in out
    docs = list((tmp_path / "out").glob("*.json"))
    assert docs
    doc = json.loads(docs[0].read_text())
    assert {c["suspension"] for c in doc["cases"]} == {"passive", "semi-active"}
    assert all("suspension_spring.k" in c["parameters"] for c in doc["cases"])


@pytest.mark.parametrize("change, message", [
    (lambda s: s.replace('platform = "seat.toml"', 'platform = "chair.toml"'), "chair.toml"),
    (lambda s: s.replace("suspension_damper.c = [100.0, 2000.0]", "suspension_dampr.c = [100.0, 2000.0]"),
     "suspension_dampr"),
    (lambda s: s.replace("suspension_damper.c = [100.0, 2000.0]", "cushion_spring.gap = [0.01, 0.02]"), "gap"),
    (lambda s: s.replace("[optimiser]", "[directions.z]\nmass_kg = 80.0\n[optimiser]"), "directions"),
])
def test_bad_platform_studies_name_the_problem(tmp_path, change, message):
    from platform_suspension.errors import InputError

    path = tmp_path / "bad.toml"
    path.write_text(change(SEAT_STUDY))
    with pytest.raises(InputError, match=message):
        load_study(path)


def test_a_study_sets_the_occupants_mass(tmp_path):
    """[platform] masses = { occupant = 98.0 }: the heavy test person of the seat tests; the seat's
    natural frequencies are those of M, K written out here with 98 kg."""
    path = tmp_path / "heavy.toml"
    path.write_text(SEAT_STUDY.replace("[suspensions.passive]", "[platform]\nmasses = { occupant = 98.0 }\n\n"
                                       "[suspensions.passive]"))
    study = load_study(path)
    M = np.diag([20.0, 98.0])
    K = np.array([[72000.0, -60000.0], [-60000.0, 60000.0]])
    expected = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)
    assert study.platform.structure.natural_frequencies() == pytest.approx(expected, rel=1e-12)
    path.write_text(SEAT_STUDY.replace("[suspensions.passive]", "[platform]\nmasses = { pelvis = 98.0 }\n\n"
                                       "[suspensions.passive]"))
    from platform_suspension.errors import InputError

    with pytest.raises(InputError, match="pelvis"):
        load_study(path)


def test_simulate_platform_writes_the_transmissibility_figure(tmp_path, capsys):
    figures = tmp_path / "figs"
    code, out, err = _run(["simulate", "--platform", "seat", "--duration", "10", "--figures", str(figures)], capsys)
    assert code == 0, err
    assert (figures / "seat_seat_transmissibility.png").stat().st_size > 10_000
    code, out, err = _run(["simulate", "--suspension", "passive", "--param", "k=4000", "--param", "c=1000",
                           "--figures", str(figures)], capsys)
    assert code == 2 and "--figures applies to --platform" in err


def test_default_substeps_respect_the_end_stops_stiffness():
    """RK4 stable to rate x step = 2.78: the default keeps the stiffest contact at <= 0.5."""
    from platform_suspension.simulation.structure_run import MAX_STEP_RATE_PRODUCT, default_substeps

    seat = load_platform("seat").with_values({"end_stops.k": 5e6})
    n = default_substeps(seat, 400.0)
    # The frame's contact frequency alone: sqrt((k_stop + k_spring + k_cushion) / 20 kg).
    rate = np.sqrt((5e6 + 12000.0 + 60000.0) / 20.0)
    assert rate / (400.0 * n) <= MAX_STEP_RATE_PRODUCT
    assert n > default_substeps(load_platform("seat"), 400.0)


def test_the_seat_point_of_the_two_unit_file_totals_both_units(tmp_path, capsys):
    """The two-unit file's seat_x and seat_y are one point: simulate --platform and a study of one
    of its outputs give the seat's total value from both axes (Eq. 30), each axis the unit run of
    simulate() in its direction."""
    from platform_suspension.models import Passive
    from platform_suspension.simulation import simulate

    record = default_record()
    a_x = simulate(Passive(4119.7, 1108.8), 220.0, record.axis("x"), 20.0, start=10.0).metrics()
    a_y = simulate(Passive(3691.4, 1169.1), 170.0, record.axis("y"), 20.0, start=10.0).metrics()
    path = tmp_path / "two_unit.json"
    code, out, err = _run(["simulate", "--platform", "two_unit", "--json", str(path)], capsys)
    assert code == 0, err
    seat = json.loads(path.read_text())["points"]["seat"]
    expected = np.hypot(a_x.weighted_rms_acceleration, a_y.weighted_rms_acceleration)
    assert seat["outputs"] == ["seat_x", "seat_y"]
    assert seat["total_value_m_s2"] == pytest.approx(expected, rel=1e-12)
    assert "vibration total value at seat (seat_x, seat_y)" in out
    # A study of seat_y alone: its optimum's a_w beside the x unit's at the file's values.
    study_file = tmp_path / "two_unit_y.toml"
    study_file.write_text('''
[study]
name = "two-unit-y"
platform = "two_unit"
weight = 0.9
integration_time_s = 20.0
window_start_s = 10.0

[platform]
output = "seat_y"

[suspensions.passive]
springs_y.k = [3000.0, 6000.0]
damper_y.c = [200.0, 2500.0]

[optimiser]
population_size = 6
max_generations = 4
polish = false
''')
    result = run_study(load_study(study_file))
    case, = result.cases
    total, = result.total_values
    assert total.a_v_m_s2 == pytest.approx(np.hypot(a_x.weighted_rms_acceleration,
                                                    case.weighted_rms_acceleration_m_s2), rel=1e-9)
