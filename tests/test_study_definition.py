"""Studies as files: what the packaged paper studies state, and the validation of a user's file."""

import math
from pathlib import Path

import pytest

from platform_suspension.errors import InputError
from platform_suspension.study.platforms import PlatePlatform, TwoUnitPlatform
from platform_suspension.study import STUDY_TEMPLATE, load_study, paper_study_file


def test_two_unit_study_states_the_papers_setup(two_unit_study):
    s = two_unit_study
    assert s.name == "two-unit" and s.platform_name == "two-unit" and isinstance(s.platform, TwoUnitPlatform)
    assert s.weight == 0.9 and s.integration_time_s == 20.0 and s.weighting == "Wd" and s.packaged
    assert s.directions["x"].mass_kg == 220.0 and s.directions["y"].mass_kg == 170.0
    assert s.directions["x"].springs == s.directions["y"].springs == 4
    assert [(c.suspension, c.direction, c.model) for c in s.cases] == [
        ("passive", "x", "passive"), ("passive", "y", "passive"), ("skyhook", "x", "skyhook"),
        ("skyhook", "y", "skyhook"), ("mr", "x", "mr-bouc-wen"), ("mr", "y", "mr-lugre")]
    p = s.paper
    assert p["passive"]["x"]["weighted_rms_acceleration_m_s2"] == 0.3063
    assert p["passive"]["y"]["rms_relative_displacement_m"] == 0.00240
    # Table 1 complete (SPEC 6): the idealised semi-active rows and optima are the paper's too.
    assert p["skyhook"]["x"]["c_sky"] == 6904.5 and p["skyhook"]["y"]["k"] == 3260.3
    assert p["skyhook"]["x"]["improvement_percent"] == 71.5 and p["skyhook"]["y"]["rms_relative_displacement_m"] == 0.00097
    assert p["mr"]["x"]["weighted_rms_acceleration_m_s2"] == 0.2234 and p["mr"]["y"]["improvement_percent"] == 25.6
    assert {k: v["a_v_m_s2"] for k, v in p["total_values"].items()} == {"passive": 0.4547, "skyhook": 0.1328,
                                                                        "mr": 0.3352}
    assert "not given" not in paper_study_file("two-unit").read_text()


def test_plate_study_has_table_2_and_the_two_unit_settings(two_unit_study):
    plate = load_study("plate-3dof")
    assert isinstance(plate.platform, PlatePlatform) and plate.compare_with == str(paper_study_file("two-unit"))
    for key in ("weight", "integration_time_s", "window_start_s", "weighting", "total_value_factors",
                "algorithm", "termination"):
        assert getattr(plate, key) == getattr(two_unit_study, key), key
    assert plate.cases == two_unit_study.cases  # same models, damper sets and intervals
    assert all(d.mass_kg is None for d in plate.directions.values())  # the geometry's mass
    assert plate.paper["skyhook"]["x"]["weighted_rms_acceleration_m_s2"] == 0.1855
    assert plate.paper["total_values"]["mr"]["a_v_m_s2"] == 0.2947


def test_intervals_contain_the_papers_optima_with_margin_and_start_at_3000_n_per_m(two_unit_study):
    s = two_unit_study
    for suspension in ("passive", "mr"):
        for d in ("x", "y"):
            case = s.case(suspension, d)
            paper = s.paper[suspension][d]
            for v in case.variables:
                assert v.lower < paper[v.name] < v.upper
                if v.name == "k":
                    assert v.lower == 3000.0  # the clue of the MR optima (3005.4 and 3010.7 N/m)
                if suspension == "passive":  # at least 20 % of the interval on each side
                    assert 0.2 < (paper[v.name] - v.lower) / (v.upper - v.lower) < 0.8
    # The skyhook cap: the paper's x optimum lies above it, its y optimum inside (stated in the file).
    cap = {d: dict((v.name, v.upper) for v in s.case("skyhook", d).variables)["c_sky"] for d in "xy"}
    assert s.paper["skyhook"]["x"]["c_sky"] > cap["x"] and s.paper["skyhook"]["y"]["c_sky"] < cap["y"]
    for d, fn in (("x", 1.38), ("y", 1.48)):
        m = s.directions[d].mass_kg
        lo, hi = (math.sqrt(4 * k / m) / (2 * math.pi) for k in (3000.0, 6000.0))
        assert lo < fn < hi


def _edited(tmp_path: Path, old: str, new: str, name: str = "two-unit") -> Path:
    text = paper_study_file(name).read_text()
    assert old in text
    path = tmp_path / "study.toml"
    text = text.replace('compare_with = "two_unit.toml"', "")  # a copy compares with nothing
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, message", [
    ("weight = 0.9", "weight = 1.2", r"\[study\].weight"),
    ("k = [3000.0, 6000.0]\nc = [200.0, 2500.0]", "k = [6000.0, 3000.0]\nc = [200.0, 2500.0]", r"passive.x\].k.*inverted"),
    ("c = [200.0, 2500.0]", "c = [200.0, 200.0]", "empty"),
    ("c = [200.0, 2500.0]", "c = [200.0, nan]", "not finite"),
    ("c = [200.0, 2500.0]", "c = [200.0]", r"must be \[lower, upper\]"),
    ("c = [200.0, 2500.0]\n", "", r"missing interval \[suspensions.passive.x\].c"),
    ('model = "mr-bouc-wen"', 'model = "mr-magic"', "unknown model 'mr-magic'"),
    ('platform = "two-unit"', 'platform = "three-unit"', "unknown platform 'three-unit'"),
    ('parameter_set = "spencer_1997_sd1000_calibrated"', 'parameter_set = "nope"', "unknown parameter set 'nope'"),
    ('parameter_set = "spencer_1997_sd1000_calibrated"', 'parameter_set = "mine.toml"', "mine.toml"),
    ('parameter_set = "spencer_1997_sd1000_calibrated"', 'parameter_set = "lord_rd1097_lugre_calibrated"',
     r"\[suspensions.mr.x\]: "),
    ("mass_kg = 220.0", "mass_kg = -1.0", r"\[directions.x\].mass_kg"),
    ("springs = 4\n\n[directions.y]", "springs = 0\n\n[directions.y]", "springs"),
    ("mass_kg = 220.0", "mass_kg = 220.0\ncolour = 1", r"unknown key \[directions.x\].colour"),
    ("weight = 0.9", "weight = 0.9\nwieght = 0.8", r"unknown key \[study\].wieght"),
    ("[optimiser]", "[optimizer]\n[optimiser]", r"unknown section \[optimizer\]"),
    ('model = "passive"\nk', 'model = "passive"\nc_sky = [1.0, 2.0]\nk', "unknown key"),
    ('model = "passive"\nk', 'model = "passive"\nparameter_set = "x"\nk', "MR model only"),
    ("integration_time_s = 20.0", "integration_time_s = 0.0", "integration_time_s"),
    ("max_generations = 60", "max_generations = 0", "optimiser"),
    ('record = "default"', 'record = "cabin.csv"', r"\[excitation\].record 'cabin.csv' not found"),
    ('[directions.y]\npart = "upper part"', '[directions.z]\npart = "upper part"', r"unknown direction \[directions.z\]"),
])
def test_bad_study_files_are_one_line_input_errors_naming_the_key(tmp_path, old, new, message):
    with pytest.raises(InputError, match=message) as info:
        load_study(_edited(tmp_path, old, new))
    assert "\n" not in str(info.value) and "; " in str(info.value)


@pytest.mark.parametrize("old, new, message", [
    ("[directions.x]\npart = \"plate\"", "[directions.x]\npart = \"plate\"\nmass_kg = 170.0", "does not apply to the plate"),
    ('[suspensions.mr.y]\nmodel = "mr-lugre"\nparameter_set = "lord_rd1097_lugre_calibrated"\nk = [3000.0, 6000.0]\n'
     'command = [0.0, 4.0]\n', "", "suspension 'mr' has no direction y"),
    ('geometry = "plate_3dof_default"', 'geometry = "round_plate"', "geometry 'round_plate' not found"),
])
def test_bad_plate_study_files(tmp_path, old, new, message):
    with pytest.raises(InputError, match=message):
        load_study(_edited(tmp_path, old, new, "plate-3dof"))


def test_a_study_may_list_some_suspensions_and_directions(tmp_path):
    text = STUDY_TEMPLATE
    path = tmp_path / "mine.toml"
    path.write_text(text)
    s = load_study(path)
    assert not s.packaged and s.excitation.is_default and s.name == "my-platform"
    assert [c.label for c in s.cases] == ["passive x", "passive y", "mr x", "mr y"]


def test_missing_or_broken_file(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_study(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("weight = \n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_study(bad)
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    with pytest.raises(InputError, match=r"missing \[study\]"):
        load_study(empty)


def test_a_packaged_studys_name_works_where_a_path_is_given(tmp_path, monkeypatch):
    # The commands pass --study as a path: a packaged study's name still names it, unless a file
    # of that name exists, which is then read (the user's file wins).
    monkeypatch.chdir(tmp_path)
    plate = load_study(Path("plate-3dof"))
    assert plate.platform_name == "plate-3dof" and plate.packaged
    (tmp_path / "plate-3dof").write_text(paper_study_file("two-unit").read_text())
    mine = load_study(Path("plate-3dof"))
    assert mine.platform_name == "two-unit" and not mine.packaged
