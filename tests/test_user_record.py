"""A user's record, honestly answered: no band removal by default, the two-unit engine checked
against the acceleration-driven platform-file scheme on it, the high-pass and rigid-mount
warnings, and strokes as constraints (study, optimiser, Pareto front, fleet)."""

import json
import math
import re

import numpy as np
import pytest
from tram import FS, tram_record, write_tram

from platform_suspension.cli import main
from platform_suspension.excitation import from_arrays, load
from platform_suspension.iso2631 import weighted_rms
from platform_suspension.models import Passive, Skyhook
from platform_suspension.optimization import NSGA2, DesignVariable, Problem, Termination, WeightedSum, minimize, pareto
from platform_suspension.platforms.files import load_platform
from platform_suspension.simulation import simulate, simulate_batch
from platform_suspension.simulation.structure_run import simulate_structure
from platform_suspension.study import load_study, run_study
from platform_suspension.study.template import STUDY_TEMPLATE

#: One unit of the user's platform as a platform file, driven by the base acceleration.
UNIT_TOML = """
[platform]
name = "tram-unit"
coordinates = ["platform"]
masses = [{mass}]
base = ["{axis}"]

[elements.springs]
kind = "spring"
k = {k}
count = 3
coordinate = {{ platform = 1.0, {axis} = -1.0 }}

[elements.damper]
kind = "damper"
model = "{model}"
{level_name} = {level}
coordinate = {{ platform = 1.0, {axis} = -1.0 }}

[outputs.platform]
acceleration = {{ platform = 1.0 }}
axis = "{axis}"
travel = {{ platform = 1.0, {axis} = -1.0 }}
"""

#: The studies' window on the tram record: 10-60 s, the first curve (y), the braking before the
#: first stop and the start after it (x).
START_S, DURATION_S = 10.0, 50.0

STUDY = """
[study]
name = "tram-platform"
platform = "two-unit"
weight = {weight}
integration_time_s = 50.0
window_start_s = 10.0

[excitation]
record = "tram.txt"
fs = 500.0
columns = "x,y,z"
{highpass}

[directions.x]
mass_kg = 300.0
springs = 3
{stroke_x}

[directions.y]
mass_kg = 250.0
springs = 3
{stroke_y}

[suspensions.passive.x]
model = "passive"
k = [1000.0, 8000.0]
c = [100.0, 3000.0]

[suspensions.passive.y]
model = "passive"
k = [1000.0, 8000.0]
c = [100.0, 3000.0]

[optimiser]
population_size = {population}
max_generations = {generations}
polish = {polish}
"""

MASS = {"x": 300.0, "y": 250.0}


@pytest.fixture(scope="module")
def tram_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tram")
    write_tram(folder / "tram.txt", 120.0)
    return folder


@pytest.fixture(scope="module")
def tram(tram_dir):
    return load(tram_dir / "tram.txt", fs=FS, columns="x,y,z")


def _run(argv, capsys):
    """Exit status and standard output (whitespace folded) of a command."""
    with pytest.raises(SystemExit) as exc:
        main(argv)
    captured = capsys.readouterr()
    return exc.value.code, " ".join(captured.out.split()), captured.err


def _study(folder, name, *, weight=0.9, stroke=0.1, highpass=None, population=8, generations=40, polish=True,
           directions="xy"):
    line = "" if stroke is None else f"stroke_m = {stroke}"
    text = STUDY.format(weight=weight, stroke_x=line, stroke_y=line, population=population, generations=generations,
                        polish=str(polish).lower(),
                        highpass="" if highpass is None else f"highpass_hz = {highpass}")
    for axis in set("xy") - set(directions):
        text = re.sub(rf"^\[(directions|suspensions\.passive)\.{axis}\]\n(?:(?!\[).*\n)*", "", text, flags=re.M)
    path = folder / name
    path.write_text(text)
    return path


def _unit(folder, axis, k, level, model="passive"):
    path = folder / f"unit_{axis}_{model}.toml"
    path.write_text(UNIT_TOML.format(mass=MASS[axis], axis=axis, k=k, model=model,
                                     level_name="c" if model == "passive" else "c_sky", level=level))
    return load_platform(str(path))


# ----------------------------------------------------------------------------- no band removal by default

def test_a_record_file_loads_with_only_its_mean_and_trend_removed(tram):
    assert tram.highpass_hz == 0.0
    raw = tram.accelerations["x"]
    t = np.arange(raw.size)
    line = np.polyval(np.polyfit(t, raw, 1), t)
    # The acceleration the platforms are driven by is the record less its least-squares line,
    # quasi-static manoeuvres below 1 Hz and all.
    np.testing.assert_allclose(tram.axis("x").acceleration, raw - line, atol=1e-9)


def test_study_high_pass_defaults(tram_dir, tram):
    user = load_study(_study(tram_dir, "default_hp.toml"))
    assert user.highpass_hz == 0.0 and user.highpass_for(tram) == 0.0
    given = load_study(_study(tram_dir, "given_hp.toml", highpass=0.5))
    assert given.highpass_hz == 0.5 and given.highpass_for(tram) == 0.5
    paper = load_study("two-unit")
    assert paper.highpass_hz == 1.0 and not paper.overrides
    # The paper's study on a user's record: that record's own (no band removal); --highpass wins.
    assert paper.highpass_for(tram) == 0.0
    assert paper.with_overrides(highpass_hz=1.0).highpass_for(tram) == 1.0
    assert not paper.with_overrides(highpass_hz=1.0).overrides


def test_simulate_a_record_file_removes_no_band(tram_dir, capsys):
    path = tram_dir / "sim.json"
    code, out, err = _run(["simulate", "--suspension", "passive", "--param", "k=750", "--param", "c=300",
                           "--mass", "300", "--excitation", str(tram_dir / "tram.txt"), "--fs", "500",
                           "--columns", "x,y,z", "--json", str(path)], capsys)
    assert code == 0, err
    assert "mean and linear trend removed (no band removal)" in out
    doc = json.loads(path.read_text())
    assert doc["excitation"]["highpass_hz"] == 0.0 and abs(doc["removed_band_share"]) < 1e-3


# ----------------------------------------------------------------------------- the engine on a realistic record

@pytest.mark.parametrize("axis, k, c", [("x", 1000.0, 300.0), ("x", 2500.0, 900.0), ("y", 1500.0, 400.0)])
def test_two_unit_engine_matches_the_acceleration_driven_scheme_at_highpass_0(tram, tmp_path, axis, k, c):
    """The displacement-driven two-unit kernel on the record integrated without band removal
    against the platform-file unit driven by its acceleration (another scheme), 3 springs."""
    run = simulate(Passive(k * 3 / 4, c), MASS[axis], tram.axis(axis), 100.0, start=10.0)
    other = simulate_structure(_unit(tmp_path, axis, k, c), tram, 100.0, start_s=10.0, highpass_hz=0.0)
    r, r_other = run.relative_displacement, other.output_travel[0]
    assert np.sqrt(np.mean((r - r_other) ** 2)) < 1e-3 * np.sqrt(np.mean(r_other ** 2))
    assert np.max(np.abs(r)) == pytest.approx(np.max(np.abs(r_other)), rel=1e-3)
    assert weighted_rms(run.acceleration, FS, "Wd") == pytest.approx(
        weighted_rms(other.output_acceleration[0], FS, "Wd"), rel=1e-3)
    # Quasi-static: a braking of about 1 m/s^2 deflects the springs by m a / (3 k).
    assert np.max(np.abs(r)) > 0.8 * MASS[axis] * 0.5 / (3 * k)


def test_skyhook_on_the_undetrended_velocity_matches_the_other_scheme(tram, tmp_path):
    run = simulate(Skyhook(2500.0 * 3 / 4, 900.0), 300.0, tram.axis("x"), 100.0, start=10.0)
    other = simulate_structure(_unit(tmp_path, "x", 2500.0, 900.0, "skyhook"), tram, 100.0, start_s=10.0,
                               highpass_hz=0.0)
    assert weighted_rms(run.acceleration, FS, "Wd") == pytest.approx(
        weighted_rms(other.output_acceleration[0], FS, "Wd"), rel=3e-3)


def test_batch_peak_is_the_single_run_peak(tram):
    k = np.array([750.0, 1500.0, 4000.0])
    c = np.array([300.0, 600.0, 1200.0])
    batch = simulate_batch(Passive(750.0, 300.0), {"k": k, "c": c}, 300.0, tram.axis("x"), 100.0, start=10.0)
    for i in range(3):
        run = simulate(Passive(k[i], c[i]), 300.0, tram.axis("x"), 100.0, start=10.0)
        # The batch's exact discretisation against the single run's RK4.
        assert batch.peak_relative_displacement[i] == pytest.approx(np.max(np.abs(run.relative_displacement)), rel=1e-9)


# ----------------------------------------------------------------------------- warnings

def test_a_low_natural_frequency_under_a_high_pass_is_flagged(tram_dir, capsys):
    code, out, err = _run(["simulate", "--suspension", "passive", "--param", "k=750", "--param", "c=300",
                           "--mass", "300", "--excitation", str(tram_dir / "tram.txt"), "--fs", "500",
                           "--columns", "x,y,z", "--highpass", "1"], capsys)
    assert code == 0, err
    f_n = math.sqrt(4 * 750.0 / 300.0) / (2 * math.pi)  # 0.503 Hz
    assert f"f_n = {f_n:.3g} Hz is below twice the 1 Hz high-pass" in out and "not representative" in out


def test_a_design_worse_than_a_rigid_mount_is_flagged(tmp_path, capsys):
    """A floor swaying at the design's own natural frequency (0.5 Hz, where Wd passes it): the
    lightly damped platform amplifies it."""
    t = np.arange(int(60 * FS)) / FS
    sway = 0.3 * np.sin(2 * np.pi * 0.5 * t) + 0.02 * np.random.default_rng(1).standard_normal(t.size)
    path = tmp_path / "sway.csv"
    np.savetxt(path, np.column_stack([t, sway]), delimiter=",", header="time_s,x", comments="")
    code, out, err = _run(["simulate", "--suspension", "passive", "--param", "k=740", "--param", "c=30",
                           "--mass", "300", "--excitation", str(path)], capsys)
    assert code == 0, err
    assert "worse than a rigid mount" in out and "floor's own" in out


# ----------------------------------------------------------------------------- strokes: the optimiser

def _toy(constraint_at):
    def evaluate(X):
        x = X[:, 0]
        return {"f_acc": x, "f_disp": 2.0 - x, "stroke": constraint_at - x}
    return Problem([DesignVariable("x", 0.0, 1.0)], evaluate, objectives=("f_acc", "f_disp"), constraints=("stroke",))


def test_feasibility_first_no_weight_outweighs_the_constraint():
    for weight in (0.5, 0.9, 0.999):
        res = minimize(_toy(0.3), scalarization=WeightedSum(weight), seed=1)
        # The unconstrained optimum is x = 0 for every weight here.
        assert res.feasible and res.x[0] == pytest.approx(0.3, abs=5e-3)


def test_no_feasible_design_gives_the_least_infeasible():
    res = minimize(_toy(1.5), scalarization=WeightedSum(0.9), seed=1)
    assert not res.feasible and res.x[0] == pytest.approx(1.0, abs=1e-6)
    assert res.constraints["stroke"] == pytest.approx(0.5, abs=1e-6)


def test_a_constrained_front_holds_feasible_designs_only():
    def evaluate(X):
        x, y = X[:, 0], X[:, 1]
        return {"a": x, "b": (1.0 + y) / (x + 0.1), "g": 0.4 - x}
    problem = Problem([DesignVariable("x", 0.0, 1.0), DesignVariable("y", 0.0, 1.0)], evaluate,
                      objectives=("a", "b"), constraints=("g",))
    front = pareto(problem, NSGA2(population_size=20), Termination(max_generations=15), seed=0)
    assert front.feasible and np.all(front.X[:, 0] >= 0.4) and front.X[:, 0].min() == pytest.approx(0.4, abs=0.02)
    free = pareto(Problem(problem.variables, lambda X: {k: v for k, v in evaluate(X).items() if k != "g"},
                          objectives=("a", "b")), NSGA2(population_size=20), Termination(max_generations=15), seed=0)
    assert free.X[:, 0].min() < 0.4


# ----------------------------------------------------------------------------- strokes: the user's study

@pytest.fixture(scope="module")
def stroke_study(tram_dir):
    return run_study(_study(tram_dir, "tram_stroke.toml"))


def test_the_optimum_respects_the_stroke_and_the_unfiltered_record_confirms_it(stroke_study, tram, tram_dir):
    for case in stroke_study.cases:
        assert case.stroke_m == 0.1 and case.within_stroke
        assert case.peak_relative_displacement_m <= 0.05
        k, c = case.parameters["k"], case.parameters["c"]
        other = simulate_structure(_unit(tram_dir, case.direction, k, c), tram, DURATION_S, start_s=START_S,
                                   highpass_hz=0.0)
        assert weighted_rms(other.output_acceleration[0], FS, "Wd") == pytest.approx(
            case.weighted_rms_acceleration_m_s2, rel=1e-3)
        assert np.max(np.abs(other.output_travel[0])) == pytest.approx(case.peak_relative_displacement_m, rel=1e-3)
        assert np.sqrt(np.mean(other.output_travel[0] ** 2)) == pytest.approx(case.rms_relative_displacement_m,
                                                                             rel=1e-3)
    assert not any("no stroke" in n for n in stroke_study.notes)
    doc = stroke_study.to_dict()
    for entry in doc["cases"]:
        assert entry["stroke_m"] == 0.1 and 0 < entry["peak_relative_displacement_m"] <= 0.05
    from platform_suspension.report.tables import table_csv

    rows = table_csv(stroke_study).splitlines()
    header = rows[0].split(",")
    for row, case in zip(rows[1:], stroke_study.cases):
        cells = dict(zip(header, row.split(",")))
        assert float(cells["stroke_m"]) == 0.1
        assert float(cells["peak_relative_displacement_m"]) == case.peak_relative_displacement_m


def test_the_stroke_decides_where_the_free_optimum_would_not_hold_it(stroke_study, tram_dir):
    free = run_study(_study(tram_dir, "tram_free.toml", stroke=None, directions="x"))
    free_x = next(c for c in free.cases if c.direction == "x")
    held_x = next(c for c in stroke_study.cases if c.direction == "x")
    assert free_x.peak_relative_displacement_m > 0.05  # the constraint is active in x
    assert held_x.peak_relative_displacement_m == pytest.approx(0.05, rel=2e-2)
    assert free_x.stroke_m is None
    assert any("no stroke given for direction x" in n for n in free.notes)


def test_no_feasible_design_says_so_in_one_line(tram_dir):
    result = run_study(_study(tram_dir, "tram_tight.toml", stroke=0.02))
    lines = [w for w in result.warnings if "no design of the intervals keeps the peak travel" in w]
    infeasible = [c for c in result.cases if not c.within_stroke]
    assert len(lines) == len(infeasible) and all("\n" not in w for w in lines)
    assert any(w.startswith("passive x:") for w in lines)
    # The least infeasible design: no design of a grid over the intervals travels less.
    x = next(c for c in result.cases if c.direction == "x")
    grid_k, grid_c = np.meshgrid(np.linspace(1000.0, 8000.0, 8), np.linspace(100.0, 3000.0, 8))
    tram = result.record
    batch = simulate_batch(Passive(750.0, 300.0), {"k": grid_k.ravel() * 3 / 4, "c": grid_c.ravel()}, 300.0,
                           tram.axis("x"), DURATION_S, start=START_S)
    assert x.peak_relative_displacement_m <= 1.001 * batch.peak_relative_displacement.min()
    assert not x.within_stroke


def test_study_init_writes_the_stroke_with_a_comment():
    lines = [line for line in STUDY_TEMPLATE.splitlines() if line.startswith("stroke_m")]
    assert lines and all("#" in line for line in lines)
    assert "end stop to end stop" in STUDY_TEMPLATE


# ----------------------------------------------------------------------------- a platform file's study

SEAT_STUDY = """
[study]
name = "my-seat"
platform = "seat"
weight = 0.9
integration_time_s = 10.0
window_start_s = 5.0

[excitation]
record = "EM6"

[platform]
{platform}

[suspensions.passive]
{fixed}
suspension_spring.k = [4000.0, 30000.0]
suspension_damper.c = [100.0, 2500.0]

[optimiser]
population_size = 5
max_generations = 6
"""


def _seat_study(folder, name, platform="", fixed=""):
    path = folder / name
    path.write_text(SEAT_STUDY.format(platform=platform, fixed=fixed))
    return path


def test_a_platform_file_study_holds_its_stroke(tmp_path):
    free = run_study(_seat_study(tmp_path, "free.toml"))
    (case,) = free.cases
    assert case.stroke_m is None and any("no stroke given ([platform] stroke_m)" in n for n in free.notes)
    stroke = 1.6 * case.peak_relative_displacement_m  # the free optimum needs more than half of it
    held = run_study(_seat_study(tmp_path, "held.toml", platform=f"stroke_m = {stroke!r}"))
    (case,) = held.cases
    assert case.stroke_m == stroke and case.peak_relative_displacement_m <= 0.5 * stroke
    # The reported peak is the output's travel of the optimum, simulated again.
    structure = held.study.platform.structure_of(held.study.cases[0], dict(case.parameters))
    run = simulate_structure(structure, held.record, 10.0, start_s=5.0)
    assert run.metrics().outputs["seat"].peak_travel_m == pytest.approx(case.peak_relative_displacement_m, rel=1e-9)
    assert held.to_dict()["cases"][0]["stroke_m"] == stroke


def test_a_platform_file_optimum_on_its_end_stops_is_warned_of(tmp_path):
    result = run_study(_seat_study(tmp_path, "stops.toml", fixed="end_stops.gap = 0.002"))
    (case,) = result.cases
    contacts = case.extra["elements"]["end_stops"]["contacts"]
    assert contacts > 0
    assert any("reaches its end stops" in w and f"end_stops {contacts} contacts" in w for w in result.warnings)


def test_pareto_of_a_platform_file_names_its_direction_and_removal(tmp_path, capsys):
    path = _seat_study(tmp_path, "front.toml", platform="stroke_m = 0.2")
    code, out, err = _run(["pareto", "--study", str(path), "--suspension", "passive", "--population", "8",
                           "--generations", "3", "--json", str(tmp_path / "front.json")], capsys)
    assert code == 0, err
    assert "direction z (output 'seat' of seat)" in out and "x and y together" not in out
    assert "mean and linear trend removed (no band removal)" in out
    assert "within half the stroke" in out
    doc = json.loads((tmp_path / "front.json").read_text())
    assert doc["stroke_m"] == 0.2 and doc["feasible"] is True


def test_fleet_optimise_holds_the_stroke_on_every_record(tram_dir):
    from platform_suspension.study.fleet import optimise_fleet

    write_tram(tram_dir / "tram_b.txt", 120.0, seed=7)
    files = [tram_dir / "tram.txt", tram_dir / "tram_b.txt"]
    # A small search without polish: the stroke holds for whichever design it finds (without the
    # stroke, this search finds designs that travel more than half of it).
    study = load_study(_study(tram_dir, "fleet.toml", population=5, generations=4, polish=False))
    best = optimise_fleet(files, "passive", "x", study=study, fs=FS, columns="x,y,z", aggregate_by="mean",
                          start_s=START_S, duration_s=DURATION_S)
    assert best.optimization.feasible and best.stroke_m == 0.1
    # Every record's own simulation of the design keeps within half the stroke.
    for path in files:
        record = load(path, fs=FS, columns="x,y,z")
        row = next(r for r in best.rows if r.record == path.name)
        run = simulate(Passive(best.parameters["k"] * 3 / 4, best.parameters["c"]), 300.0, record.axis("x"),
                       row.window_duration_s, start=row.window_start_s)
        assert np.max(np.abs(run.relative_displacement)) == pytest.approx(row.peak_relative_displacement_m, rel=1e-12)
        assert row.peak_relative_displacement_m <= 0.05
    assert best.to_dict()["stroke_constraint"] == "every record"


def test_a_study_under_a_high_pass_flags_each_soft_case(tram_dir, stroke_study):
    # The warnings follow each case's optimum, whatever the search found: a small one, without polish.
    result = run_study(_study(tram_dir, "tram_hp.toml", highpass=1.0, population=5, generations=3, polish=False))
    assert result.record.highpass_hz == 1.0
    for case in result.cases:
        f_n = math.sqrt(3 * case.parameters["k"] / MASS[case.direction]) / (2 * math.pi)
        assert case.natural_frequency_hz == pytest.approx(f_n, rel=1e-12)
        flagged = [w for w in result.warnings if w.startswith(f"passive {case.direction}: not representative")]
        assert (len(flagged) == 1) == (f_n < 2.0)
        if flagged:
            assert f"f_n = {f_n:.3g} Hz" in flagged[0] and "1 Hz high-pass" in flagged[0]
    assert not any("not representative" in w for w in stroke_study.warnings)  # no cut-off, no flag


def test_a_case_above_the_floor_is_flagged_whatever_its_improvement(stroke_study):
    import dataclasses

    from platform_suspension.study.warnings import worse_than_rigid_warning

    case = stroke_study.cases[0]
    assert worse_than_rigid_warning(case) is None  # the optimum isolates
    worse = dataclasses.replace(case, weighted_rms_acceleration_m_s2=1.01 * case.floor_weighted_rms_acceleration_m_s2,
                                improvement_percent=50.0)
    text = worse_than_rigid_warning(worse)
    assert "worse than a rigid mount" in text and "floor's own" in text and "whatever its improvement" in text
    assert "\n" not in text
