"""A user's own machine as a study file, end to end through the command line."""

import json

import pytest

from platform_suspension.cli import main

#: A user's platform: other masses and intervals, three springs in x, only passive and MR in x,
#: a short window and a small search so the test runs in seconds.
USER_STUDY = """
[study]
name = "loader-seat"
platform = "two-unit"
weight = 0.8
integration_time_s = 4.0
window_start_s = 5.0

[excitation]
record = "default"

[directions.x]
mass_kg = 140.0
springs = 3

[suspensions.passive.x]
model = "passive"
k = [2000.0, 9000.0]
c = [100.0, 3000.0]

[suspensions.mr.x]
model = "mr-bouc-wen"
parameter_set = "spencer_1997_sd1000_calibrated"
k = [2000.0, 9000.0]
command = [0.0, 2.0]

[optimiser]
population_size = 5
max_generations = 4
"""

PAPER_NUMBERS = ("0.3063", "0.3361", "0.4547", "4119.7", "3005.4", "6904.5", "27.1", "0.0872")


def run(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    out, err = capsys.readouterr()
    return exit_info.value.code, out, err


def _keys(doc):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield k
            yield from _keys(v)
    elif isinstance(doc, list):
        for v in doc:
            yield from _keys(v)


def test_a_users_study_runs_end_to_end_and_borrows_no_paper_values(tmp_path, capsys):
    study = tmp_path / "loader.toml"
    study.write_text(USER_STUDY)
    out_dir = tmp_path / "out"
    code, out, err = run(["study", "run", str(study), "--json", str(tmp_path / "r.json"), "--out", str(out_dir),
                          "--seed", "2", "--quiet"], capsys)
    assert code == 0, err
    assert "optimised 2 cases of loader-seat in " in out
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["variant"] == "loader-seat" and doc["weight"] == 0.8 and doc["integration_time_s"] == 4
    assert [(c["suspension"], c["direction"]) for c in doc["cases"]] == [("passive", "x"), ("mr", "x")]
    assert doc["total_values"] == []  # a_V needs x and y
    assert not any("paper" in k for k in _keys(doc))
    text = (tmp_path / "r.json").read_text() + out
    assert not [n for n in PAPER_NUMBERS if n in text.replace(doc["cases"][0]["model"], "")], "paper values leaked"
    assert "paper" not in out
    mr, passive = doc["cases"][1], doc["cases"][0]
    assert mr["intervals"] == {"k": [2000.0, 9000.0], "command": [0.0, 2.0]}
    assert mr["improvement_percent"] == pytest.approx(
        100 * (1 - mr["weighted_rms_acceleration_m_s2"] / passive["weighted_rms_acceleration_m_s2"]))
    assert (out_dir / "loader_seat.csv").is_file()
    assert sorted(p.name for p in (out_dir / "loader_seat_figures").iterdir()) == [
        "convergence.png", "excitation.png", "time_histories_x.png", "transmissibility_x.png"]


def test_springs_and_mass_reach_the_simulation(tmp_path):
    """Three springs of k are 3/4 of the model's four: the same unit as k' = 3k/4 on four springs."""
    import numpy as np

    from platform_suspension.models import Passive
    from platform_suspension.simulation import simulate_batch
    from platform_suspension.study import default_record, load_study

    study = tmp_path / "loader.toml"
    study.write_text(USER_STUDY)
    s = load_study(study)
    unit = s.platform.units(s)[0]
    problem = s.platform.problem(s, unit, default_record())
    F = problem.evaluate(np.array([[4000.0, 800.0]]))
    m = simulate_batch(Passive(3000.0, 800.0), {"k": np.array([3000.0]), "c": np.array([800.0])}, 140.0,
                       default_record().axis("x"), 4.0, start=5.0)
    assert F[0, 0] == m.weighted_rms_acceleration[0] and F[0, 1] == m.rms_relative_displacement[0]


def test_study_init_writes_a_template_that_parses_and_runs(tmp_path, capsys):
    path = tmp_path / "mine.toml"
    code, out, err = run(["study", "init", str(path)], capsys)
    assert code == 0 and path.is_file() and "study run" in out
    code, _, err = run(["study", "init", str(path)], capsys)
    assert code == 2 and "--force" in err and len(err.strip().splitlines()) == 1
    code, _, _ = run(["study", "init", str(path), "--force"], capsys)
    assert code == 0
    # Shrink it to run in seconds; everything else is the template as written.
    text = path.read_text()
    for old, new in (("integration_time_s = 20.0", "integration_time_s = 3.0"),
                     ("population_size = 10", "population_size = 5"), ("max_generations = 60", "max_generations = 2")):
        assert old in text
        text = text.replace(old, new)
    path.write_text(text)
    code, out, err = run(["study", "run", str(path), "--json", str(tmp_path / "t.json"), "--quiet"], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "t.json").read_text())
    assert [t["suspension"] for t in doc["total_values"]] == ["passive", "mr"]
    assert "paper" not in doc


@pytest.mark.parametrize("edit, message", [
    (("k = [2000.0, 9000.0]", "k = [9000.0, 2000.0]"), "inverted"),
    (("model = \"passive\"", "model = \"hydraulic\""), "unknown model 'hydraulic'"),
    (("springs = 3", "springs = 3\nstiffness = 1"), "unknown key [directions.x].stiffness"),
])
def test_bad_user_study_exits_2_with_one_line(tmp_path, capsys, edit, message):
    study = tmp_path / "bad.toml"
    study.write_text(USER_STUDY.replace(*edit, 1))
    code, _, err = run(["study", "run", str(study)], capsys)
    assert code == 2 and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0]


def test_a_study_names_its_own_record_file_relative_to_itself(tmp_path, capsys):
    """[excitation] record is a path beside the study file; the JSON names that record."""
    from platform_suspension.excitation import excavator_cabin, export_csv

    folder = tmp_path / "machine"
    folder.mkdir()
    export_csv(excavator_cabin(duration_s=12.0), folder / "cab.csv")
    (folder / "s.toml").write_text(USER_STUDY.replace('record = "default"', 'record = "cab.csv"')
                                   .replace("window_start_s = 5.0", "window_start_s = 4.0"))
    code, _, err = run(["study", "run", str(folder / "s.toml"), "--json", str(tmp_path / "r.json"), "--quiet"], capsys)
    assert code == 0, err
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["excitation"]["duration_s"] == 12 and "paper" not in doc


def test_paper_values_appear_only_for_the_packaged_study_on_its_default_record(two_unit_study):
    """The same packaged definition: on its own (default) record it carries the paper, on a given record not."""
    import dataclasses

    from platform_suspension.excitation import excavator_cabin
    from platform_suspension.optimization import DifferentialEvolution, Termination
    from platform_suspension.study import run_study

    quick = dataclasses.replace(two_unit_study, integration_time_s=2.0, window_start_s=1.0,
                                algorithm=DifferentialEvolution(population_size=5, polish=False),
                                termination=Termination(max_generations=2))
    with_paper = run_study(quick)
    assert with_paper.paper is not None and with_paper.to_dict()["cases"][0]["paper"]["k"] == 4119.7
    other = run_study(quick, excavator_cabin(duration_s=6.0))
    assert other.paper is None and "paper" not in json.dumps(other.to_dict())


def test_a_command_interval_beyond_the_damper_sets_range_is_warned_of_once(small_study, tmp_path, capsys):
    # The Spencer set was identified over 0-2.25 V: [0, 9] V reaches 6.75 V (300 %) above it.
    path = small_study("two-unit")
    text = path.read_text()
    assert text.count("command = [0.0, 2.25]") == 1
    path.write_text(text.replace("command = [0.0, 2.25]", "command = [0.0, 9.0]"))
    code, out, err = run(["study", "run", str(path), "--json", str(tmp_path / "r.json"), "--quiet"], capsys)
    assert code == 0, err
    lines = [line for line in (out + err).splitlines() if "above the range" in line or "candidates command" in line]
    assert len(lines) == 1, lines  # not one per batch of candidates, nor the template's own notice
    assert lines[0].startswith("warning: mr x: command interval [0, 9] V reaches 6.75 V (300.0 %) above the range "
                               "0-2.25 V parameter set 'spencer_1997_sd1000_calibrated'")
    assert ".py:" not in err and "Warning:" not in err
    doc = json.loads((tmp_path / "r.json").read_text())
    assert any(w.startswith("mr x: command interval [0, 9] V") for w in doc["warnings"])


#: A fresh process imports the command line (and numpy: most commands load it, and it loads no
#: numba), then forks one child per command: each command runs in the state of a process that has
#: just started, as if on its own, with its standard output and error in files of its own.
_FORKED_COMMANDS = """
import json, os, sys, traceback
import numpy
from platform_suspension.cli import main
assert 'numba' not in sys.modules
folder, argvs = sys.argv[1], json.loads(sys.argv[2])
for i, argv in enumerate(argvs):
    sys.stdout.flush(); sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        for fd, name in ((1, "out"), (2, "err")):
            os.dup2(os.open(os.path.join(folder, f"{i}.{name}"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC), fd)
        try:
            main(argv)
        except SystemExit as e:
            print(e.code, 'numba' in sys.modules, 'platform_suspension.study.platforms.base' in sys.modules)
        except BaseException:
            traceback.print_exc()
        finally:
            sys.stdout.flush(); sys.stderr.flush()
            os._exit(0)
    os.waitpid(pid, 0)
"""


def test_a_missing_input_is_told_before_the_compiled_models_load(tmp_path):
    """A missing study, record or platform file, a folder without records (an unknown ISO 7096
    class, a missing --param) is named by a process that has imported neither numba nor the study's
    platform classes."""
    import subprocess
    import sys

    cases = (
        (["study", "run", "nosuch.toml"], "nosuch.toml"),
        (["reproduce", "--study", "nosuch.toml"], "nosuch.toml"),
        (["pareto", "--suspension", "passive", "--study", "nosuch.toml"], "nosuch.toml"),
        (["damper", "sizing", "--study", "nosuch.toml"], "nosuch.toml"),
        (["operator", "nosuch.csv"], "nosuch.csv"),
        (["simulate", "--suspension", "passive", "--param", "k=4000", "--param", "c=100", "--excitation",
          "nosuch.csv"], "nosuch.csv"),
        (["simulate", "--platform", "seat", "--excitation", "nosuch.csv"], "nosuch.csv"),
        (["seat-test", "--classes", "EM10"], "EM10"),
        (["simulate", "--suspension", "mr", "--param", "k=4000"], "--param command=..."),
        (["damper", "predict", "spencer_1997_sd1000", "nosuch.csv", "--out", "p.csv"], "nosuch.csv"),
        (["damper", "identify", "nosuch.csv", "--model", "bouc-wen", "--out", "s.toml"], "nosuch.csv"),
        (["fleet", "evaluate", "nosuch_runs", "--suspension", "passive"], "nosuch_runs"),
        (["fleet", "optimise", "nosuch_runs/*.csv", "--suspension", "passive", "--direction", "x"],
         "nosuch_runs/*.csv"))
    argvs = [argv for argv, _ in cases]
    result = subprocess.run([sys.executable, "-c", _FORKED_COMMANDS, str(tmp_path), json.dumps(argvs)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0 and not result.stdout and not result.stderr, result.stderr
    for i, (argv, fragment) in enumerate(cases):
        out, err = ((tmp_path / f"{i}.{name}").read_text() for name in ("out", "err"))
        assert out.split() == ["2", "False", "False"], (argv, err)
        assert fragment in err and "Traceback" not in err and len(err.splitlines()) == 1, argv
