"""Pareto fronts: the NSGA-II adapter, the front of a case against a brute-force grid, the command."""

import json
from dataclasses import replace

import numpy as np
import pytest

from platform_suspension import excitation
from platform_suspension.cli import main
from platform_suspension.errors import InputError
from platform_suspension.optimization import (NSGA2, DifferentialEvolution, DesignVariable, Problem, Termination, grid_front,
                                              hypervolume, non_dominated, pareto)
from platform_suspension.study import load_study
from platform_suspension.study.pareto import FRONT_OBJECTIVES, case_problem, pareto_case


def _dominated_pairs(F):
    n = 0
    for i in range(len(F)):
        n += int(np.sum(np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)))
    return n


def test_non_dominated_filters_and_sorts():
    F = np.array([[1.0, 5.0], [2.0, 2.0], [1.5, 6.0], [3.0, 1.0], [2.0, 2.0], [1.0, 5.5]])
    assert list(non_dominated(F)) == [0, 1, 3]


def test_nsga2_on_an_analytic_problem_is_seeded_and_non_dominated():
    # ZDT1-like, two variables: the front is f2 = 1 - sqrt(f1) at x2 = 0.
    problem = Problem([DesignVariable("a", 0, 1), DesignVariable("b", 0, 1)],
                      lambda X: np.column_stack([X[:, 0], (1 + X[:, 1]) * (1 - np.sqrt(X[:, 0] / (1 + X[:, 1])))]),
                      objectives=("f1", "f2"))
    # Seeded: two short runs of the same seed (every random draw of the search) give the same front.
    first, again = (pareto(problem, NSGA2(population_size=30), Termination(max_generations=3), seed=3)
                    for _ in range(2))
    np.testing.assert_array_equal(first.X, again.X)
    one = pareto(problem, NSGA2(population_size=30), Termination(max_generations=30), seed=3)
    assert len(one) >= 20 and _dominated_pairs(one.F) == 0
    # Up to (1.1, 1.1): the integral of 1.1 - (1 - sqrt(f1)) over [0, 1], plus 0.1 x 1.1 beyond f1 = 1.
    exact = 0.1 + 2 / 3 + 0.11
    assert one.hypervolume([1.1, 1.1]) == pytest.approx(exact, rel=0.01)
    assert hypervolume(one.F, [1.1, 1.1]) == one.hypervolume([1.1, 1.1])


def test_pareto_refuses_a_single_objective_algorithm_and_problem():
    problem = Problem([DesignVariable("a", 0, 1)], lambda X: X[:, :1], objectives=("f",))
    with pytest.raises(InputError, match="two objectives"):
        pareto(problem)
    two = Problem([DesignVariable("a", 0, 1)], lambda X: np.column_stack([X[:, 0], -X[:, 0]]), objectives=("f", "g"))
    with pytest.raises(InputError, match="handles 1 objectives"):
        pareto(two, DifferentialEvolution())


@pytest.fixture(scope="module")
def short_study():
    return replace(load_study(), integration_time_s=4.0)


@pytest.fixture(scope="module")
def passive_front(short_study, record):
    # 24 x 24 is enough: its hypervolume is within 0.3 % of the 61 x 61 grid's (a 101 x 101 grid's
    # within 0.15 %), at seeds 0-2.
    return pareto_case(short_study, "passive", "x", record, population_size=24, generations=24, seed=0)


def test_passive_front_matches_a_brute_force_grid(short_study, record, passive_front):
    problem, _ = case_problem(short_study, "passive", "x", record)
    grid = grid_front(problem, 61)  # the same batch evaluation over the same intervals
    ref = 1.1 * np.maximum(passive_front.front.F.max(axis=0), grid.F.max(axis=0))
    hv_nsga, hv_grid = passive_front.hypervolume(ref), grid.hypervolume(ref)
    assert abs(hv_nsga / hv_grid - 1) < 0.01
    assert _dominated_pairs(passive_front.front.F) == 0
    assert len(passive_front.front) >= 20


def test_front_is_deterministic_for_a_seed(short_study, record):
    # Two short runs of the same seed (a few generations exercise every random draw of the search).
    first, again = (pareto_case(short_study, "skyhook", "x", record, population_size=12, generations=4, seed=5)
                    for _ in range(2))
    np.testing.assert_array_equal(again.front.X, first.front.X)
    np.testing.assert_array_equal(again.front.F, first.front.F)
    other = pareto_case(short_study, "skyhook", "x", record, population_size=12, generations=4, seed=6)
    assert not np.array_equal(other.front.X, first.front.X)  # the seed is what fixes it


def test_front_dict_and_table(passive_front):
    d = passive_front.to_dict()
    assert d["intervals"] == {"k": [3000.0, 6000.0], "c": [200.0, 2500.0]}
    assert d["window_start_s"] == 10.0 and d["window_duration_s"] == 4.0
    assert set(d["points"][0]) == {"parameters", *FRONT_OBJECTIVES}
    assert d["hypervolume"] == pytest.approx(passive_front.hypervolume()) and len(d["reference_point"]) == 2
    df = passive_front.to_pandas()
    assert list(df.columns) == ["k", "c", *FRONT_OBJECTIVES] and len(df) == len(d["points"])
    json.dumps(d)


def test_intervals_replace_the_study_s(short_study, record):
    cf = pareto_case(short_study, "passive", "x", record, intervals={"c": (500.0, 1500.0)},
                     population_size=12, generations=3, seed=1)
    assert cf.to_dict()["intervals"]["c"] == [500.0, 1500.0]
    assert np.all((cf.front.X[:, 1] >= 500.0) & (cf.front.X[:, 1] <= 1500.0))
    with pytest.raises(InputError, match="not a design variable"):
        pareto_case(short_study, "passive", "x", record, intervals={"c_sky": (1.0, 2.0)})


def test_pareto_command_writes_json_and_figure(tmp_path, capsys):
    out = tmp_path / "fronts"
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "passive", "--direction", "y", "--population", "20", "--generations", "5",
              "--interval", "c=300:2000", "--json", str(tmp_path / "p.json"), "--out", str(out)])
    assert exc.value.code == 0
    d = json.loads((tmp_path / "p.json").read_text())
    assert d["intervals"]["c"] == [300.0, 2000.0] and d["points"]
    assert d["paper"]["parameters"] == {"k": 3691.4, "c": 1169.1}  # the packaged study on the embedded record
    assert "eq27_optimum" in d
    assert (out / "pareto_y.png").stat().st_size > 0


def test_pareto_command_one_line_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "passive", "--direction", "x", "--interval", "c=5:1"])
    assert exc.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "passive", "--direction", "x", "--json", str(tmp_path / "no" / "p.json")])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "passive", "--direction", "x", "--fs", "100"])
    assert exc.value.code == 2 and "--excitation" in capsys.readouterr().err


USER_STUDY = """
[study]
name = "user-fronts"
platform = "two-unit"
weight = 0.9
integration_time_s = 4.0
window_start_s = 2.0
[excitation]
record = "default"
[directions.y]
mass_kg = 180.0
[suspensions.soft.y]
model = "passive"
k = [2500.0, 7000.0]
c = [200.0, 3000.0]
[suspensions.lord.y]
model = "mr-lugre"
parameter_set = "lord_rd1097_lugre_calibrated"
k = [2500.0, 7000.0]
command = [0.0, 4.0]
[optimiser]
population_size = 5
max_generations = 4
"""


def test_pareto_all_takes_the_suspensions_a_users_study_names(tmp_path, capsys):
    study = tmp_path / "user.toml"
    study.write_text(USER_STUDY)
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "all", "--direction", "y", "--study", str(study), "--population", "12",
              "--generations", "3", "--json", str(tmp_path / "p.json")])
    assert exc.value.code == 0
    d = json.loads((tmp_path / "p.json").read_text())
    assert list(d["fronts"]) == ["soft", "lord"]
    assert set(d["fronts"]["lord"]["intervals"]) == {"k", "command"}
    assert all(f["points"] and "eq27_optimum" in f and "paper" not in f for f in d["fronts"].values())
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "skyhook", "--direction", "y", "--study", str(study)])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "soft y, lord y" in err


def test_a_plate_front_is_joint_and_its_points_are_the_plates_own_metrics(record, tmp_path, capsys):
    # A plate study optimises each suspension over x and y at once: its front is in (RMS resultant
    # travel, a_V), and every point is what a single simulation of that design gives (the passive
    # batch by the exact discretisation, its weighting recursive, in the cabin's axes: a_V within
    # 1e-4 on this 4 s window, 2e-5 measured; the travel within the RK4 scheme's error, 1e-9).
    from platform_suspension.simulation.plate import simulate_plate

    study = replace(load_study("plate-3dof"), integration_time_s=4.0)
    cf = pareto_case(study, "passive", None, record, population_size=12, generations=3, seed=0)
    assert cf.direction is None and cf.front.objectives == ("rms_travel_m", "total_value_m_s2")
    assert list(cf.front.variables) == ["k_x", "c_x", "k_y", "c_y"]
    assert _dominated_pairs(cf.front.F) == 0
    unit, = (u for u in study.platform.units(study) if u.suspension == "passive")
    template = study.platform.template(study, unit)
    for p in cf.points[:2]:
        m = simulate_plate(template.replace(**p.parameters), record, 4.0, start=study.window_start_s).metrics()
        assert p.objectives["rms_travel_m"] == pytest.approx(m.rms_travel, rel=1e-8)
        assert p.objectives["total_value_m_s2"] == pytest.approx(m.total_value, rel=1e-4)
    with pytest.raises(InputError, match="its front has no direction"):
        pareto_case(study, "passive", "x", record)
    with pytest.raises(InputError, match="k_x, c_x, k_y, c_y"):
        pareto_case(study, "passive", None, record, intervals={"k": (3000.0, 4000.0)})
    narrowed = pareto_case(study, "passive", None, record, intervals={"c_y": (500.0, 600.0)}, population_size=8,
                           generations=1)
    assert narrowed.front.to_dict()["intervals"]["c_y"] == [500.0, 600.0]
    assert np.all((narrowed.front.X[:, 3] >= 500.0) & (narrowed.front.X[:, 3] <= 600.0))


def test_pareto_command_on_a_plate_study(small_study, tmp_path, capsys):
    plate = small_study("plate-3dof")
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "skyhook", "--study", str(plate), "--population", "8", "--generations", "2",
              "--out", str(tmp_path / "fronts")])
    assert exc.value.code == 0
    d = json.loads((tmp_path / "fronts" / "pareto_plate.json").read_text())
    assert d["direction"] is None and set(d["intervals"]) == {"k_x", "c_sky_x", "k_y", "c_sky_y"}
    assert set(d["eq27_optimum"]) == {"parameters", "rms_travel_m", "total_value_m_s2"}
    assert (tmp_path / "fronts" / "pareto_plate.png").stat().st_size > 0
    capsys.readouterr()
    for argv in (["--direction", "x"], ["--scheduler", "dask"]):
        with pytest.raises(SystemExit) as exc:
            main(["pareto", "--suspension", "passive", "--study", str(plate)] + argv)
        assert exc.value.code == 2 and capsys.readouterr().err.count("\n") == 1
    two_unit = small_study("two-unit")
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "passive", "--study", str(two_unit)])
    assert exc.value.code == 2 and "give --direction x or y" in capsys.readouterr().err


def test_pareto_command_on_a_record_file(tmp_path):
    fs, n = 200.0, 8000
    rng = np.random.default_rng(5)
    rec = excitation.from_arrays(fs, x=rng.normal(0, 0.4, n), y=rng.normal(0, 0.3, n))
    np.savetxt(tmp_path / "r.csv", np.column_stack([rec.accelerations["x"], rec.accelerations["y"]]), delimiter=",")
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "skyhook", "--direction", "x", "--excitation", str(tmp_path / "r.csv"),
              "--columns", "x,y", "--fs", "200", "--population", "12", "--generations", "3",
              "--json", str(tmp_path / "p.json")])
    assert exc.value.code == 0
    d = json.loads((tmp_path / "p.json").read_text())
    assert "paper" not in d and set(d["intervals"]) == {"k", "c_sky"}


def test_front_draws_on_given_axes(passive_front):
    from platform_suspension.report.tradeoff import plot_front, plot_fronts

    fig = plot_front(passive_front)
    assert fig.axes[0].get_xlabel() == FRONT_OBJECTIVES[0]
    ax = fig.axes[0]
    assert passive_front.front.plot(ax, color="k") is ax
    with pytest.raises(InputError, match="axes"):
        passive_front.front.plot(None)
    assert len(plot_fronts({"passive": passive_front}, "x").axes) == 1


def test_a_users_suspension_keeps_one_colour_and_none_of_the_papers(passive_front):
    from matplotlib.colors import to_hex

    from platform_suspension.report.figures import COLOURS
    from platform_suspension.report.tradeoff import plot_fronts

    p = passive_front.points[0]
    optimum = {"parameters": dict(p.parameters), **dict(p.objectives)}
    fronts = {"passive": passive_front, "soft": replace(passive_front, suspension="soft", optimum=optimum),
              "firm": replace(passive_front, suspension="firm", optimum=optimum)}
    ax = plot_fronts(fronts, "x").axes[0]
    colours = {line.get_label(): to_hex(line.get_color()) for line in ax.lines}
    assert colours["passive front"] == to_hex(COLOURS["passive"])
    for name in ("soft", "firm"):
        assert colours[f"{name} front"] == colours[f"{name} Eq. 27 optimum"]
        assert colours[f"{name} front"] not in {to_hex(COLOURS[k]) for k in ("passive", "skyhook", "mr")}
    assert colours["soft front"] != colours["firm front"]


def test_a_front_over_a_command_interval_beyond_the_sets_range_warns_once(small_study, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "mr", "--direction", "x", "--study", str(small_study("two-unit")),
              "--interval", "command=0:9", "--population", "8", "--generations", "2"])
    assert exc.value.code == 0
    err = capsys.readouterr().err
    assert err.count("above the range") == 1 and "candidates command" not in err, err
    assert err.startswith("warning: mr x: command interval [0, 9] V reaches 6.75 V (300.0 %) above the range 0-2.25 V")


def test_pareto_takes_the_record_options_and_prints_full_width_tables_off_a_terminal(tmp_path, capsys):
    import re

    with pytest.raises(SystemExit) as exc:
        main(["pareto", "--suspension", "all", "--direction", "x", "--population", "6", "--generations", "2",
              "--start", "12", "--duration", "3", "--highpass", "0.5", "--json", str(tmp_path / "p.json")])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    d = json.loads((tmp_path / "p.json").read_text())
    for front in d["fronts"].values():
        assert (front["window_start_s"], front["window_duration_s"], front["highpass_hz"]) == (12.0, 3.0, 0.5)
    assert "paper" not in d["fronts"]["passive"]  # the paper's point holds for its window and high-pass only
    assert "window 12 s + 3 s, 0-0.5 Hz removed" in out
    import hashlib

    from platform_suspension.study import paper_study_file

    provenance = d["provenance"]
    assert provenance["study"]["sha256"] == hashlib.sha256(paper_study_file("two-unit").read_bytes()).hexdigest()
    assert provenance["record"]["path"] == "embedded" and provenance["record"]["fs"] == 400.0
    # Captured output is no terminal: each table row keeps every cell on one line, uncut.
    rows = [line for line in out.splitlines() if line.startswith("│")]
    assert len(rows) == 3 and all(re.search(r"\(\d+\.\d+ mm, \d\.\d+\) │$", r) for r in rows), out
    assert max(len(line) for line in out.splitlines()) > 80 and "…" not in out
