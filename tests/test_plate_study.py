"""The plate platform in a study: joint problem, finished result, outputs and the comparison."""

import dataclasses
import json

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.excitation import excavator_cabin, from_arrays
from platform_suspension.optimization import OptimizationResult
from platform_suspension.study.platforms import direction_view
from platform_suspension.simulation.plate import simulate_plate
from platform_suspension.study import CaseResult, StudyResult, TotalValue, compare_platforms, load_study, run_study


def test_joint_problem_has_both_directions_intervals():
    plate = load_study("plate-3dof")
    unit = next(u for u in plate.platform.units(plate) if u.suspension == "mr")
    problem = plate.platform.problem(plate, unit, excavator_cabin(duration_s=40.0))
    assert problem.names == ("k_x", "command_x", "k_y", "command_y")
    assert problem.objectives == ("f_acc", "f_disp")
    expected = [(v.lower, v.upper) for axis in "xy" for v in plate.case("mr", axis).variables]
    assert list(zip(problem.lower, problem.upper)) == expected
    assert [v.unit for v in problem.variables] == ["N/m", "V", "N/m", "A"]


def test_joint_objectives_are_total_value_and_resultant_travel():
    plate = dataclasses.replace(load_study("plate-3dof"), integration_time_s=2.0, window_start_s=1.0)
    record = excavator_cabin(duration_s=8.0)
    unit = plate.platform.units(plate)[0]
    problem = plate.platform.problem(plate, unit, record)
    F = problem.evaluate(problem.midpoint[None, :])
    template = problem.evaluate_function.template
    m = simulate_plate(template.replace(**dict(zip(problem.names, problem.midpoint))), record, 2.0, start=1.0).metrics()
    # The passive designs' batch runs by the exact discretisation, its weighting recursive from
    # rest (on this 2 s window 4.0e-4 from the single run's exact weighting, measured; 1e-6 on
    # 6 s); the travel is the same quantity to the RK4 scheme's error.
    assert F[0, 0] == pytest.approx(np.hypot(m.weighted_rms_acceleration_x, m.weighted_rms_acceleration_y), rel=1e-3)
    assert F[0, 1] == pytest.approx(np.hypot(m.rms_relative_displacement_x, m.rms_relative_displacement_y), rel=1e-9)


def _case(suspension, direction, a_w, d, rotation=None):
    extra = {} if rotation is None else {"rotation_rms_rad": rotation}
    return CaseResult(suspension, direction, suspension, {"k": 1.0}, {}, d, a_w, 0.0, None, extra=extra)


def _result(variant, values, rotation=None):
    cases = tuple(_case(s, ax, a, d, rotation) for s, per in values.items() for ax, (a, d) in per.items())
    totals = tuple(TotalValue(s, float(np.hypot(per["x"][0], per["y"][0])), "c") for s, per in values.items())
    return StudyResult(variant, variant, {}, 0.9, 20.0, cases, totals, 0, None, None)


def test_comparison_numbers():
    two = _result("two-unit", {"passive": {"x": (0.3, 0.003), "y": (0.4, 0.004)}})
    plate = _result("plate-3dof", {"passive": {"x": (0.3, 0.006), "y": (0.3, 0.008)}}, rotation=1e-3)
    row = compare_platforms(two, plate).row("passive")
    assert row.a_v_m_s2[0] == pytest.approx(0.5)
    assert row.a_v_change_percent == pytest.approx(100 * (np.hypot(0.3, 0.3) / 0.5 - 1))
    assert row.travel_m == pytest.approx((0.005, 0.010))
    assert row.travel_change_percent == pytest.approx(100.0)
    assert row.better == "plate-3dof" and row.rotation_rms_rad == 1e-3
    with pytest.raises(InputError, match="no suspension 'mr'"):
        compare_platforms(two, plate).row("mr")


def test_direction_view_splits_the_joint_optimum():
    joint = OptimizationResult(
        x=np.array([3000.0, 500.0, 4000.0, 2500.0]), fun=0.8, nfev=10, nit=2, success=True, message="",
        history=np.array([1.0, 0.8]), variables=("k_x", "c_x", "k_y", "c_y"),
        units=("N/m", "N s/m", "N/m", "N s/m"), lower=np.array([3000.0, 200, 3000, 200]),
        upper=np.array([6000.0, 2500, 6000, 2500]), objectives={"f_acc": 0.4, "f_disp": 0.004},
        nominal_x=np.array([4500.0, 1350, 4500, 1350]), nominal={"f_acc": 0.5, "f_disp": 0.005}, weight=0.9)
    y = direction_view(joint, "y")
    assert y.parameters == {"k": 4000.0, "c": 2500.0}
    assert y.at_bound == ("c",) and direction_view(joint, "x").at_bound == ("k",)
    assert y.fun == joint.fun and y.nfev == joint.nfev and list(y.nominal_x) == [4500.0, 1350.0]


@pytest.fixture(scope="module")
def small_plate(tmp_path_factory):
    """A plate study with a short window and a tiny optimiser (numbers are not the study's), run once."""
    from platform_suspension.study import paper_study_file

    text = paper_study_file("plate-3dof").read_text()
    for old, new in (("integration_time_s = 20.0", "integration_time_s = 3.0"), ("window_start_s = 10.0",
                     "window_start_s = 2.0"), ("population_size = 10", "population_size = 5"),
                     ("max_generations = 60", "max_generations = 2"), ("polish = true", "polish = false"),
                     ('compare_with = "two_unit.toml"', "")):
        text = text.replace(old, new)
    path = tmp_path_factory.mktemp("plate") / "plate.toml"
    path.write_text(text)
    record = excavator_cabin(duration_s=10.0)
    return run_study(path, record, seed=3), (path, record)


def test_result_table_json_and_stored_histories(small_plate):
    result, _ = small_plate
    doc = json.loads(json.dumps(result.to_dict()))
    assert doc["variant"] == "plate-3dof" and "paper" not in doc
    assert [(c["suspension"], c["direction"]) for c in doc["cases"]] == [
        (s, a) for s in ("passive", "skyhook", "mr") for a in ("x", "y")]
    for name, totals in zip(("passive", "skyhook", "mr"), doc["total_values"]):
        x, y = (c for c in doc["cases"] if c["suspension"] == name)
        assert x["rotation_rms_rad"] == y["rotation_rms_rad"] > 0
        assert set(x["nominal"]) == {"parameters", "total_value_m_s2", "rms_travel_m"}
        assert totals["a_v_m_s2"] == pytest.approx(np.hypot(x["weighted_rms_acceleration_m_s2"],
                                                            y["weighted_rms_acceleration_m_s2"]), rel=1e-12)
        plate = doc["plate"]["suspensions"][name]
        assert plate["total_value_m_s2"] == pytest.approx(totals["a_v_m_s2"], rel=1e-12)
        assert plate["rms_travel_m"] == pytest.approx(np.hypot(x["rms_relative_displacement_m"],
                                                               y["rms_relative_displacement_m"]), rel=1e-12)
    assert doc["comparison"] is None
    # What the figures need is stored: the seat histories over the window and the yaw.
    for c in result.cases:
        assert c.history.time[0] == pytest.approx(2.0) and c.history.time.size == result.rotations[c.suspension].size


def test_outputs_of_a_result_without_comparison_are_written_without_simulating(small_plate, tmp_path, monkeypatch):
    """The compare=False result writes its files (once a TypeError); the report never simulates."""
    import platform_suspension.simulation as simulation
    import platform_suspension.simulation.plate as plate_simulation
    from platform_suspension.report import write_outputs

    result, _ = small_plate

    def forbidden(*args, **kwargs):
        raise AssertionError("a report ran a simulation")

    for module, name in ((simulation, "simulate"), (simulation, "simulate_batch"), (plate_simulation, "simulate_plate"),
                         (plate_simulation, "simulate_plate_batch")):
        monkeypatch.setattr(module, name, forbidden)
    written = write_outputs(result, tmp_path)
    names = sorted(p.name for p in written)
    # A user's copy of the paper's study: its files are named for the study.
    assert "plate_3dof_comparison.csv" not in names and "plate_3dof.json" in names
    figures = sorted(p.name for p in (tmp_path / "plate_3dof_figures").iterdir())
    assert figures == ["convergence.png", "excitation.png", "plate_layout.png", "rotation.png",
                       "skyhook_force_surface.png", "time_histories_x.png", "time_histories_y.png",
                       "transmissibility_x.png", "transmissibility_y.png"]


def test_run_is_deterministic(small_plate):
    result, (path, record) = small_plate
    again = run_study(path, record, seed=3)
    assert json.dumps(again.to_dict()) == json.dumps(result.to_dict())


def test_plate_needs_x_and_y(small_plate):
    _, (path, _) = small_plate
    with pytest.raises(InputError, match="has no y axis"):
        run_study(path, from_arrays(400.0, x=np.zeros(4000)))


def test_the_run_line_counts_joint_optimisations_and_comparison_runs(small_plate):
    from platform_suspension.cli.outputs import optimised_line

    result, _ = small_plate
    # Six cases (three suspensions, two directions), optimised jointly: three searches.
    assert optimised_line([result], [], 12.3) == (
        "optimised 6 cases of plate-3dof in 3 joint optimisations (x and y together) in 12.3 s")
    assert optimised_line([result], [("two-unit", 6)], 1.0).endswith(
        "(x and y together), 6 cases of two-unit for the comparison in 1.0 s")


def _printed_report(result) -> str:
    import io

    from rich.console import Console

    from platform_suspension.report import print_report

    buffer = io.StringIO()
    print_report(result, Console(file=buffer, width=400))
    return buffer.getvalue()


def test_the_level_column_is_headed_with_each_level_s_unit(small_plate):
    from types import SimpleNamespace

    from platform_suspension.report.tables import level_header

    result, _ = small_plate
    # The plate study: passive c and skyhook c_sky in N s/m, the MR commands in V (Bouc-Wen, x) and A (LuGre, y).
    assert {(c.direction, c.units["command"]) for c in result.cases if c.suspension == "mr"} == {("x", "V"), ("y", "A")}
    header = next(line for line in _printed_report(result).splitlines() if "k [N/m]" in line)
    assert "c, c_sky [N s/m] | command [V, A]" in header and "| I" not in header

    def case(level, unit=""):
        return SimpleNamespace(parameters={"k": 1.0, level: 1.0}, units={level: unit})

    assert level_header([case("c", "N s/m")]) == "c [N s/m]"
    assert level_header([case("command", "A"), case("command", "A")]) == "command [A]"
    assert level_header([case("c_sky", "N s/m"), case("command", "V")]) == "c_sky [N s/m] | command [V]"


def test_the_default_plate_s_k_is_that_of_each_of_its_four_springs(small_plate):
    from platform_suspension.report.tables import CSV_COLUMNS, table_csv

    result, _ = small_plate
    assert result.study.platform.geometry.count("springs", "x") == 4
    assert not any("k_per_spring_N_per_m" in c.extra or "springs" in c.extra for c in result.cases)
    assert table_csv(result).splitlines()[0] == ",".join(CSV_COLUMNS)
    assert "k per spring" not in _printed_report(result)


@pytest.fixture(scope="module")
def three_spring_plate(tmp_path_factory):
    """A passive plate whose geometry has three springs per direction, run once (tiny optimiser)."""
    from platform_suspension.models.plate import DEFAULT_PLATE_GEOMETRY_FILE
    from platform_suspension.study import paper_study_file

    folder = tmp_path_factory.mktemp("three_springs")
    geometry = DEFAULT_PLATE_GEOMETRY_FILE.read_text()
    springs = "".join(f'[[spring]]\naxis = "{axis}"\npoint = [{x}, {y}]\n'
                      for axis, points in (("x", ((0.4, 0.35), (0.4, -0.35), (-0.4, 0.0))),
                                           ("y", ((0.4, 0.35), (-0.4, 0.35), (0.0, -0.35))))
                      for x, y in points)
    geometry = geometry[:geometry.index("[[spring]]")] + springs + geometry[geometry.index("[[damper]]"):]
    (folder / "three.toml").write_text(geometry)
    text = paper_study_file("plate-3dof").read_text()
    text = text[:text.index("[suspensions.skyhook.x]")] + text[text.index("[optimiser]"):text.index("[paper]")]
    for old, new in (("integration_time_s = 20.0", "integration_time_s = 3.0"), ("window_start_s = 10.0",
                     "window_start_s = 2.0"), ("population_size = 10", "population_size = 5"),
                     ("max_generations = 60", "max_generations = 2"), ("polish = true", "polish = false"),
                     ('compare_with = "two_unit.toml"', ""), ('geometry = "plate_3dof_default"', 'geometry = "three.toml"')):
        assert old in text
        text = text.replace(old, new)
    path = folder / "plate.toml"
    path.write_text(text)
    return run_study(path, excavator_cabin(duration_s=10.0), seed=3)


def test_a_plate_with_three_springs_per_direction_reports_each_physical_spring_s_k(three_spring_plate):
    from platform_suspension.models.plate import plate_stiffness_matrix
    from platform_suspension.report.tables import table_csv

    result = three_spring_plate
    geometry = result.study.platform.geometry
    assert geometry.count("springs", "x") == geometry.count("springs", "y") == 3
    k = {c.direction: c.parameters["k"] for c in result.cases}
    K = plate_stiffness_matrix(geometry, k["x"], k["y"])
    doc = json.loads(json.dumps(result.to_dict()))
    printed = _printed_report(result)
    rows = list(__import__("csv").DictReader(table_csv(result).splitlines()))
    for case, row, index in zip(doc["cases"], rows, (0, 1)):
        assert case["springs"] == 3 and int(row["springs"]) == 3
        per_spring = case["k_per_spring_N_per_m"]
        # The direction's three springs together are the 1-DOF unit's four springs of k: 3 k_spring = 4 k,
        # the plate's translational stiffness K[i, i].
        assert 3 * per_spring == pytest.approx(4 * case["parameters"]["k"], rel=1e-12)
        assert 3 * per_spring == pytest.approx(K[index, index], rel=1e-12)
        assert float(row["k_per_spring_N_per_m"]) == per_spring
        assert f"{per_spring:.1f} (3 springs)" in printed
    assert "k per spring [N/m]" in printed and "k, 1 of 4 equiv. [N/m]" in printed


def test_optimise_case_refuses_a_case_its_platform_optimises_jointly():
    from platform_suspension.study.driver import optimise_case

    with pytest.raises(InputError, match=r"optimises passive x with other cases .*run it with run_study"):
        optimise_case(load_study("plate-3dof"), "passive", "x", None)
