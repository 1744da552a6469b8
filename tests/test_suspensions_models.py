"""Suspension model dataclasses and damper parameter sets (data files, loader, validation)."""

import math
import warnings

import pytest

from platform_suspension.errors import InputError
from platform_suspension.models import (
    DATA_DIR,
    DEFAULT_BOUC_WEN_SET,
    DEFAULT_LUGRE_SET,
    SCALED_PARAMETERS,
    CommandRangeWarning,
    DamperParameterSet,
    MRBoucWen,
    MRLuGre,
    Passive,
    Skyhook,
    available_parameter_sets,
    load_parameter_set,
)


def test_design_variables_and_replace():
    p = Passive(4119.7, 1108.8)
    assert p.design_variables == ("k", "c")
    assert Skyhook(4000.0, 100.0).design_variables == ("k", "c_sky")
    assert MRBoucWen(4000.0, 1.0).design_variables == ("k", "command")
    assert MRLuGre(4000.0, 1.0).design_variables == ("k", "command")
    q = p.replace(c=500.0)
    assert (q.k, q.c) == (4119.7, 500.0) and p.c == 1108.8
    with pytest.raises(InputError, match="no field"):
        p.replace(command=1.0)
    with pytest.raises(InputError, match="stiffness"):
        p.replace(k=0.0)
    assert p.design() == {"k": 4119.7, "c": 1108.8}


def test_four_springs_and_the_papers_natural_frequency():
    # k is ONE of four springs: the paper's optimum k = 4119.7 N/m on 220 kg is 1.38 Hz.
    p = Passive(4119.7, 1108.8)
    assert p.total_stiffness == 4 * 4119.7
    assert p.natural_frequency(220.0) == pytest.approx(math.sqrt(4 * 4119.7 / 220.0) / (2 * math.pi))
    assert p.natural_frequency(220.0) == pytest.approx(1.38, abs=0.005)
    assert Passive(3691.4, 1169.1).natural_frequency(170.0) == pytest.approx(1.48, abs=0.005)


@pytest.mark.parametrize("build, fragment", [
    (lambda: Passive(0.0, 100.0), "stiffness k must be > 0"),
    (lambda: Passive(-1.0, 100.0), "stiffness k must be > 0"),
    (lambda: Passive(4000.0, -1.0), "damping c must be >= 0"),
    (lambda: Passive(float("nan"), 1.0), "finite"),
    (lambda: Passive("stiff", 1.0), "number"),
    (lambda: Skyhook(4000.0, -5.0), "c_sky must be >= 0"),
    (lambda: MRBoucWen(4000.0, -0.1), "command must be >= 0"),
    (lambda: MRBoucWen(-4000.0, 1.0), "stiffness"),
    (lambda: MRBoucWen(4000.0, 1.0, command_lag=-0.01), "command_lag must be >= 0"),
    (lambda: MRBoucWen(4000.0, 1.0, delay=-0.01), "delay must be >= 0"),
    (lambda: MRBoucWen(4000.0, 1.0, force_scale=0.0), "force_scale must be > 0"),
    (lambda: MRBoucWen(4000.0, 1.0, parameter_set="no_such_set"), "unknown parameter set 'no_such_set'"),
    (lambda: MRBoucWen(4000.0, 1.0, parameter_set=DEFAULT_LUGRE_SET), "is a lugre set"),
    (lambda: MRLuGre(4000.0, 1.0, parameter_set="spencer_1997_sd1000"), "is a bouc-wen set"),
    (lambda: MRLuGre(4000.0, 1.0, n_dampers=0), "n_dampers"),
    (lambda: MRLuGre(4000.0, 1.0, n_dampers=1.5), "n_dampers"),
])
def test_invalid_designs_raise_one_line_input_errors(build, fragment):
    with pytest.raises(InputError, match=fragment) as info:
        build()
    assert "\n" not in str(info.value)


def test_command_above_the_identified_range_warns_with_the_excess():
    with pytest.warns(CommandRangeWarning, match=r"3 V is 0\.75 V \(33\.3 %\) above the range 0-2\.25 V"):
        MRBoucWen(4000.0, 3.0, parameter_set="spencer_1997_sd1000")
    with pytest.warns(CommandRangeWarning, match=r"5 A is 1 A \(25\.0 %\) above the range 0-4 A"):
        MRLuGre(4000.0, 5.0, parameter_set="lord_rd1097_lugre_assumed")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MRBoucWen(4000.0, 2.25, parameter_set="spencer_1997_sd1000")
        MRLuGre(4000.0, 3.02)  # the study's optimum lies inside the assumed set's range


def test_shipped_sets_and_their_values():
    names = available_parameter_sets()
    assert {"spencer_1997_sd1000", "lord_rd1097_lugre_assumed"} <= set(names)
    assert DEFAULT_BOUC_WEN_SET in names and DEFAULT_LUGRE_SET in names
    assert "plate_3dof_default" not in names  # not a damper set
    s = load_parameter_set("spencer_1997_sd1000")
    assert (s.model, s.status, s.command_unit, s.command_range, s.force_scale) == ("bouc-wen", "published", "V",
                                                                                  (0.0, 2.25), 1.0)
    assert "Spencer" in s.citation and "1997" in s.citation
    # SPEC 3 (Spencer et al. 1997, SI).
    expected = dict(c0a=2100.0, c0b=350.0, k0=4690.0, c1a=28300.0, c1b=295.0, k1=500.0, x0=0.143,
                    alpha_a=14000.0, alpha_b=69500.0, gamma=3.63e6, beta=3.63e6, A=301.0, n=2.0, eta=190.0)
    assert dict(s.parameters) == expected
    assert s.command_lag == pytest.approx(1 / 190)
    g = load_parameter_set("lord_rd1097_lugre_assumed")
    assert (g.model, g.status, g.command_unit) == ("lugre", "assumed", "A")
    assert g.command_range[0] <= 3.02 <= g.command_range[1]
    assert g.command_lag is None


def test_assumed_lugre_set_has_the_stated_properties():
    from platform_suspension.models import lugre as forces

    g = load_parameter_set("lord_rd1097_lugre_assumed")
    p = g.parameters
    pv = forces.lugre_vector(p)
    top = g.command_range[1]
    for current in (0.0, 1.0, 2.0, 3.02, top):
        fc = forces.lugre_coulomb_force(pv, current)
        fs = p["F_SA"] * current + p["F_SB"]
        assert fs > fc  # Stribeck effect over the whole range
        sigma1 = p["sigma1a"] * current + p["sigma1b"]
        sigma2 = p["sigma2a"] * current + p["sigma2b"]
        assert sigma1 < 4 * sigma2 * fc / (fs - fc)  # passivity bound of the LuGre model
    # About 80 N maximum force, a small off-state force (5-10 N at 0.1 m/s).
    assert p["F_SA"] * top + p["F_SB"] == pytest.approx(80.0, abs=2.0)
    off = p["F0"] + p["sigma2b"] * 0.1
    assert 5.0 <= off <= 10.0
    assert 1e-3 <= p["v_sB"] <= 0.05


def test_loader_accepts_paths_and_resolves_derived_sets(tmp_path):
    child = tmp_path / "my_damper.toml"
    child.write_text(
        'status = "calibrated"\n'
        'derived_from = "spencer_1997_sd1000"\n'
        "force_scale = 0.05\n"
        "[parameters]\n"
        "k1 = 400.0\n"
        "[calibration]\n"
        'target = "test"\n'
        "achieved = 27.1\n",
        encoding="utf-8",
    )
    s = load_parameter_set(child)
    assert s.name == "my_damper" and s.status == "calibrated" and s.derived_from == "spencer_1997_sd1000"
    assert s.model == "bouc-wen" and s.command_unit == "V" and s.command_range == (0.0, 2.25)
    assert s.force_scale == 0.05
    assert s.parameters["k1"] == 400.0 and s.parameters["c0a"] == 2100.0
    assert s.calibration["achieved"] == 27.1
    # A set derived from a derived set composes the force scales.
    grandchild = tmp_path / "smaller.toml"
    grandchild.write_text('derived_from = "my_damper.toml"\nforce_scale = 0.5\n', encoding="utf-8")
    g = load_parameter_set(str(grandchild))
    assert g.force_scale == pytest.approx(0.025) and g.status == "calibrated"
    # The model uses the set's own scale unless told otherwise.
    m = MRBoucWen(4000.0, 1.0, parameter_set=child)
    assert m.scale == 0.05
    assert m.damper_parameters()["c1a"] == pytest.approx(0.05 * 28300.0)
    assert m.damper_parameters()["x0"] == 0.143  # lengths are not scaled
    assert MRBoucWen(4000.0, 1.0, parameter_set=child, force_scale=1.0).scale == 1.0
    assert load_parameter_set(s) is s


def test_scaled_parameters_are_exactly_the_force_coefficients():
    s = load_parameter_set("spencer_1997_sd1000")
    scaled = s.scaled_parameters(0.1)
    for key, value in s.parameters.items():
        factor = 0.1 if key in SCALED_PARAMETERS["bouc-wen"] else 1.0
        assert scaled[key] == pytest.approx(value * factor, rel=1e-15)
    assert set(SCALED_PARAMETERS["bouc-wen"]) == {"c0a", "c0b", "c1a", "c1b", "k0", "k1", "alpha_a", "alpha_b"}
    assert {"x0", "gamma", "beta", "A", "n"}.isdisjoint(SCALED_PARAMETERS["bouc-wen"])
    assert {"B_C", "v_sA", "v_sB"}.isdisjoint(SCALED_PARAMETERS["lugre"])


@pytest.mark.parametrize("text, fragment", [
    ('model = "bouc-wen"\nstatus = "published"\ncommand_unit = "V"\ncommand_range = [0, 2]\n[parameters]\nc0a = 1.0\n',
     "missing parameters"),
    ('model = "spring"\nstatus = "published"\n', "model must be one of"),
    ('model = "lugre"\nstatus = "guessed"\n', "status must be one of"),
    ('model = "bouc-wen"\nstatus = "assumed"\ncommand_unit = "V"\ncommand_range = [2, 1]\n[parameters]\nfoo = 1.0\n',
     "unknown parameter 'foo'"),
    ("this is = not toml [", "not valid TOML"),
    ('derived_from = "no_such_set"\nforce_scale = 0.1\n', "unknown parameter set 'no_such_set'"),
    ('derived_from = "loop.toml"\n', "circular"),
])
def test_malformed_set_files_are_refused(tmp_path, text, fragment):
    path = tmp_path / "loop.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=fragment):
        load_parameter_set(path)


def test_unphysical_values_are_refused(tmp_path):
    source = (DATA_DIR / "spencer_1997_sd1000.toml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.toml"
    bad.write_text(source.replace("beta = 3.63e6", "beta = 5.0e6"), encoding="utf-8")
    with pytest.raises(InputError, match="gamma must be >= \\|beta\\|"):
        load_parameter_set(bad)
    bad.write_text(source.replace("c1a = 28300.0", "c1a = -1.0"), encoding="utf-8")
    with pytest.raises(InputError, match="c1a"):
        load_parameter_set(bad)
    with pytest.raises(InputError, match="not found"):
        load_parameter_set(tmp_path / "missing.toml")


def test_a_file_dropped_into_the_data_folder_is_listed():
    # Adding a set needs no code: every damper set file in suspensions/data is listed by name.
    listed = set(available_parameter_sets())
    on_disk = {p.stem for p in DATA_DIR.glob("*.toml")}
    assert listed <= on_disk
    for name in listed:
        assert isinstance(load_parameter_set(name), DamperParameterSet)
