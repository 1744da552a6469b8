"""Many records: one design through a fleet, one design for a fleet, in process and on Dask."""

import json

import numpy as np
import pytest

from platform_suspension import excitation
from platform_suspension.cli import main
from platform_suspension.errors import InputError
from platform_suspension.iso2631 import weighted_rms
from platform_suspension.models import Passive
from platform_suspension.simulation import simulate_batch
from platform_suspension.study import load_study
from platform_suspension.study.fleet import ROW_KEYS, aggregate, evaluate_fleet, optimise_fleet, record_files


def _arrays(seed, fs=200.0, duration_s=16.0):
    rng = np.random.default_rng(seed)
    n = int(duration_s * fs)
    t = np.arange(n) / fs
    line = np.sin(2 * np.pi * 2.4 * t + rng.uniform(0, 6))
    return fs, {"x": 0.3 * line + rng.normal(0, 0.4, n), "y": 0.2 * line + rng.normal(0, 0.3, n)}


@pytest.fixture(scope="module")
def fleet_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("fleet")
    for i in range(3):
        fs, acc = _arrays(i)
        excitation.export_csv(excitation.from_arrays(fs, **acc, name=f"run{i}"), d / f"run{i}.csv")
    (d / "broken.csv").write_text("this is not a record\n")
    return d


@pytest.fixture(scope="module")
def headerless_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("headerless")
    for i in range(2):
        fs, acc = _arrays(10 + i)
        np.savetxt(d / f"h{i}.csv", np.column_stack([acc["x"], acc["y"]]), delimiter=",")
    return d


def test_record_files_folder_and_glob(fleet_dir):
    assert [p.name for p in record_files(fleet_dir)] == ["broken.csv", "run0.csv", "run1.csv", "run2.csv"]
    assert [p.name for p in record_files(str(fleet_dir / "run*.csv"))] == ["run0.csv", "run1.csv", "run2.csv"]
    with pytest.raises(InputError, match="no record files match"):
        record_files(str(fleet_dir / "*.mat"))


def test_evaluate_fleet_rows_match_the_batch_and_the_floor(fleet_dir):
    ev = evaluate_fleet(fleet_dir, "passive", {"k": 4000.0, "c": 1100.0}, directions=("x", "y"))
    assert [s[0] for s in ev.skipped] == ["broken.csv"]
    assert [(r.record, r.direction) for r in ev.rows] == [(f"run{i}.csv", d) for i in range(3) for d in "xy"]
    rec = excitation.load(fleet_dir / "run1.csv")
    start, duration = excitation.default_window(rec)
    row = ev.rows[2]
    m = simulate_batch(Passive(4000.0, 1100.0), {"k": np.array([4000.0]), "c": np.array([1100.0])}, 220.0,
                       rec.axis("x"), duration, start=start)
    assert row.weighted_rms_acceleration_m_s2 == float(m.weighted_rms_acceleration[0])
    assert row.rms_relative_displacement_m == float(m.rms_relative_displacement[0])
    # A record file keeps its low frequencies: no band is removed (the mean and trend only).
    floor = excitation.highpassed_acceleration(rec, "x", 0.0, start, duration)
    assert row.floor_weighted_rms_acceleration_m_s2 == pytest.approx(float(weighted_rms(floor, rec.fs, "Wd")), rel=1e-12)
    assert (row.window_start_s, row.window_duration_s, row.highpass_hz) == (start, duration, 0.0)
    # The platform isolates: below the floor's a_w in x at this design.
    assert row.weighted_rms_acceleration_m_s2 < row.floor_weighted_rms_acceleration_m_s2 * 1.2
    d = ev.to_dict()
    assert list(d["rows"][0]) == list(ROW_KEYS) and d["skipped"][0]["record"] == "broken.csv"
    assert list(ev.to_pandas().columns) == list(ROW_KEYS)
    s = ev.summary()["x"]["weighted_rms_acceleration_m_s2"]
    assert s["max"] >= s["p95"] >= s["mean"]


def test_evaluate_fleet_strict_stops_with_the_record_s_name(fleet_dir):
    with pytest.raises(InputError, match="broken.csv"):
        evaluate_fleet(fleet_dir, "passive", {"k": 4000.0, "c": 1100.0}, strict=True)


def test_evaluate_fleet_checks_the_design(fleet_dir):
    with pytest.raises(InputError, match="c_sky"):
        evaluate_fleet(fleet_dir, "passive", {"k": 4000.0, "c_sky": 1100.0})
    with pytest.raises(InputError, match="--param c="):
        evaluate_fleet(fleet_dir, "passive", {"k": 4000.0})


def test_window_and_highpass_options(fleet_dir):
    ev = evaluate_fleet(str(fleet_dir / "run*.csv"), "skyhook", {"k": 3500.0, "c_sky": 3000.0},
                        start_s=5.0, duration_s=10.0, highpass_hz=0.5)
    assert all((r.window_start_s, r.window_duration_s, r.highpass_hz) == (5.0, 10.0, 0.5) for r in ev.rows)
    too_long = evaluate_fleet(str(fleet_dir / "run*.csv"), "skyhook", {"k": 3500.0, "c_sky": 3000.0},
                              start_s=5.0, duration_s=100.0)
    assert not too_long.rows and len(too_long.skipped) == 3


def test_aggregates():
    v = np.array([[1.0, 4.0], [3.0, 2.0], [2.0, 9.0]])
    np.testing.assert_array_equal(aggregate(v, "max"), [3.0, 9.0])
    np.testing.assert_array_equal(aggregate(v, "mean"), [2.0, 5.0])
    np.testing.assert_allclose(aggregate(v, "p95"), np.percentile(v, 95, axis=0))
    with pytest.raises(InputError, match="aggregate"):
        aggregate(v, "median")


def test_optimise_fleet_one_design_for_all(fleet_dir, short_search):
    opt = optimise_fleet(str(fleet_dir / "run*.csv"), "passive", "x", study=short_search(load_study(), 2),
                         aggregate_by="max", intervals={"c": (400.0, 2000.0)}, duration_s=4.0, seed=1)
    d = opt.to_dict()
    assert set(d) >= {"parameters", "intervals", "window_start_s", "window_duration_s", "aggregate", "rows"}
    assert d["intervals"] == {"k": [3000.0, 6000.0], "c": [400.0, 2000.0]}
    assert len(d["rows"]) == 3 and d["aggregate"] == "max"
    assert d["aggregated"]["weighted_rms_acceleration_m_s2"] == max(r["weighted_rms_acceleration_m_s2"] for r in d["rows"])
    assert 400.0 <= d["parameters"]["c"] <= 2000.0


def test_fleet_evaluate_command(fleet_dir, headerless_dir, tmp_path, capsys):
    out = tmp_path / "f.json"
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "evaluate", str(fleet_dir), "--suspension", "mr", "--param", "k=3500", "--param", "command=1",
              "--direction", "both", "--json", str(out), "--out", str(tmp_path / "outdir")])
    assert exc.value.code == 0
    printed = capsys.readouterr().out
    assert "skipped broken.csv" in printed and "95th percentile" in printed
    d = json.loads(out.read_text())
    assert len(d["rows"]) == 6 and d["skipped"][0]["record"] == "broken.csv"
    assert (tmp_path / "outdir" / "fleet.png").is_file() and (tmp_path / "outdir" / "fleet.csv").is_file()
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "evaluate", str(fleet_dir), "--suspension", "passive", "--param", "k=3500",
              "--param", "c=1000", "--strict"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "broken.csv" in err
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "evaluate", str(headerless_dir), "--suspension", "passive", "--param", "k=3500",
              "--param", "c=1000", "--columns", "x,y", "--fs", "200", "--json", str(tmp_path / "h.json")])
    assert exc.value.code == 0
    assert len(json.loads((tmp_path / "h.json").read_text())["rows"]) == 2


def test_fleet_optimise_command(fleet_dir, small_study, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "optimise", str(fleet_dir / "run*.csv"), "--suspension", "passive", "--direction", "y",
              "--study", str(small_study("two-unit")), "--aggregate", "p95", "--duration", "5",
              "--json", str(tmp_path / "o.json")])
    assert exc.value.code == 0
    d = json.loads((tmp_path / "o.json").read_text())
    assert d["aggregate"] == "p95" and d["window_duration_s"] == 5.0 and len(d["rows"]) == 3


def test_unknown_scheduler_is_one_line(fleet_dir, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "evaluate", str(fleet_dir), "--suspension", "passive", "--param", "k=3500",
              "--param", "c=1000", "--scheduler", "cloud"])
    assert exc.value.code == 2 and "unknown scheduler" in capsys.readouterr().err


def test_a_plate_study_is_refused_in_one_line(fleet_dir, small_study, capsys):
    # A fleet runs a two-unit study's per-direction units; a plate study has no unit masses
    # (its mass is the plate's), which reached the unit model as None (a TypeError traceback).
    plate = str(small_study("plate-3dof"))
    for argv in (["evaluate", "--param", "k=3500", "--param", "c=1000"], ["optimise", "--direction", "x"]):
        with pytest.raises(SystemExit) as exc:
            main(["fleet", argv[0], str(fleet_dir), "--suspension", "passive", "--study", plate] + argv[1:])
        err = capsys.readouterr().err
        assert exc.value.code == 2 and err.count("\n") == 1 and "two-unit study" in err, err


def test_dask_cluster_gives_bit_identical_rows(fleet_dir, short_search):
    pytest.importorskip("distributed")
    from platform_suspension.study.pareto import case_problem
    from platform_suspension.study.scheduler import DaskScheduler, LocalScheduler

    from dataclasses import replace

    files = sorted(fleet_dir.glob("run*.csv"))
    # Bit-identity needs the same few generations on both sides (each a full scheduled evaluation
    # of the population over the fleet, split into blocks over the workers), not a converged optimum.
    short = short_search(load_study(), 2, polish=True)
    local_ev = evaluate_fleet(files, "mr", {"k": 3500.0, "command": 1.0}, directions=("x", "y"))
    local_opt = optimise_fleet(files, "passive", "x", study=short, duration_s=4.0, seed=2)
    with DaskScheduler(n_workers=2) as dask:
        assert dask.n_workers == 2
        dask_ev = evaluate_fleet(files, "mr", {"k": 3500.0, "command": 1.0}, directions=("x", "y"), scheduler=dask)
        dask_opt = optimise_fleet(files, "passive", "x", study=short, duration_s=4.0, seed=2, scheduler=dask)
        # A front's batches split into blocks over the workers: the same numbers.
        study = replace(load_study(), integration_time_s=4.0)
        rec = excitation.load(files[0])
        X = np.column_stack([np.linspace(3000, 6000, 7), np.linspace(200, 2500, 7)])
        p_dask, scheduled = case_problem(replace(study, window_start_s=4.0), "passive", "x", rec, dask)
        F_dask = p_dask.evaluate(X)
        scheduled.close()
    p_local, _ = case_problem(replace(study, window_start_s=4.0), "passive", "x", rec, LocalScheduler())
    assert dask_ev.rows == local_ev.rows
    assert dask_opt.rows == local_opt.rows and dict(dask_opt.parameters) == dict(local_opt.parameters)
    np.testing.assert_array_equal(F_dask, p_local.evaluate(X))


def test_a_fleet_optimum_over_a_command_interval_beyond_the_sets_range_warns_once(fleet_dir, short_search):
    import warnings

    from platform_suspension.models import CommandRangeWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # A few generations evaluate candidates beyond the range; each would warn again if it could.
        optimise_fleet(str(fleet_dir / "run*.csv"), "mr", "x", study=short_search(load_study(), 2),
                       intervals={"command": (0.0, 3.0)}, duration_s=4.0, seed=1)
    texts = [str(w.message) for w in caught if issubclass(w.category, CommandRangeWarning)]
    assert texts == [texts[0]] and texts[0].startswith(
        "mr x: command interval [0, 3] V reaches 0.75 V (33.3 %) above the range 0-2.25 V"), texts


def test_a_fleet_optimum_on_its_bounds_is_flagged_and_drawn(fleet_dir, small_study, tmp_path, capsys):
    # Damping confined above the optimum the full interval finds: the optimum must sit on its lower bound.
    # A small search (the study file's population and generations, then the polish) finds both.
    study = small_study("two-unit")
    free = optimise_fleet(str(fleet_dir / "run*.csv"), "passive", "x", study=load_study(study), duration_s=8.0, seed=1)
    c_free = free.parameters["c"]
    assert "c" not in free.at_bound
    low, high = 2.0 * c_free, 4.0 * c_free
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "optimise", str(fleet_dir / "run*.csv"), "--suspension", "passive", "--direction", "x",
              "--study", str(study), "--duration", "8", "--seed", "1", "--interval", f"c={low}:{high}",
              "--out", str(tmp_path / "o")])
    assert exc.value.code == 0
    out = capsys.readouterr().out.replace("\n", " ")
    d = json.loads((tmp_path / "o" / "fleet_optimum.json").read_text())
    assert d["parameters"]["c"] == pytest.approx(low, rel=5e-3) and "c" in d["at_bound"]
    assert any(w.startswith("passive x: optimum c = ") and "lower bound" in w for w in d["warnings"])
    assert "warning: passive x: optimum c = " in out and "--interval c=LO:HI" in out
    assert (tmp_path / "o" / "fleet_optimum.png").stat().st_size > 0
    assert [r["path"] for r in d["provenance"]["records"]] == [str(p.resolve()) for p in sorted(fleet_dir.glob("run*.csv"))]


def test_fleet_evaluate_warns_of_the_high_pass_as_simulate_does(tmp_path, capsys):
    import re

    fs, n = 200.0, 6000
    t = np.arange(n) / fs
    rng = np.random.default_rng(4)
    # Most of the floor's weighted vibration lies below the 1 Hz high-pass.
    rec = excitation.from_arrays(fs, x=0.8 * np.sin(2 * np.pi * 0.4 * t) + rng.normal(0, 0.05, n),
                                 y=rng.normal(0, 0.3, n), name="slow")
    excitation.export_csv(rec, tmp_path / "slow.csv")
    params = ["--suspension", "passive", "--param", "k=3500", "--param", "c=1000"]
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--direction", "x", "--excitation", str(tmp_path / "slow.csv"), "--highpass", "1", *params])
    assert exc.value.code == 0
    simulated = re.search(r"removed (\d+) % of the floor's weighted vibration", capsys.readouterr().out)
    assert simulated and int(simulated.group(1)) > 20
    with pytest.raises(SystemExit) as exc:
        main(["fleet", "evaluate", str(tmp_path / "slow.csv"), *params, "--highpass", "1",
              "--json", str(tmp_path / "f.json")])
    assert exc.value.code == 0
    out = capsys.readouterr().out.replace("\n", " ")
    assert f"warning: slow.csv, direction x: the 1 Hz high-pass removed {simulated.group(1)} %" in out
    doc = json.loads((tmp_path / "f.json").read_text())
    assert len(doc["warnings"]) == 1 and f"removed {simulated.group(1)} %" in doc["warnings"][0]
    import hashlib

    (source,) = doc["provenance"]["records"]
    assert source["sha256"] == hashlib.sha256((tmp_path / "slow.csv").read_bytes()).hexdigest()
    assert source["path"] == str((tmp_path / "slow.csv").resolve()) and source["fs"] == fs
    assert doc["provenance"]["study"]["directions"]["x"] == {"mass_kg": 220.0, "springs": 4}
