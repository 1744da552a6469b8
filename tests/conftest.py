"""Shared fixtures of the test suite."""

# --------------------------------------------------------------------------- studies and records
# (fixtures of the study layer; other blocks may follow)

import pytest


@pytest.fixture(scope="session")
def default_record():
    """The embedded synthetic cabin record (seed 1320, 162 s at 400 samples/s)."""
    from platform_suspension.study import default_record as record

    return record()


@pytest.fixture(scope="session")
def two_unit_study():
    """The packaged two-unit paper study."""
    from platform_suspension.study import load_study

    return load_study("two-unit")


@pytest.fixture
def small_study(tmp_path):
    """Write a packaged paper study with a short window and a tiny search; return its path.

    Call ``small_study("two-unit")`` or ``small_study("plate-3dof")``. The file lives outside
    the package, so it is a user's study: it prints no paper values. Its numbers are not the
    study's; it runs end to end in seconds.
    """
    from platform_suspension.study import paper_study_file

    def make(name="two-unit", *, integration_time_s="4.0", window_start_s="2.0", population="5", generations="4"):
        text = paper_study_file(name).read_text()
        for old, new in (("integration_time_s = 20.0", f"integration_time_s = {integration_time_s}"),
                         ("window_start_s = 10.0", f"window_start_s = {window_start_s}"),
                         ("population_size = 10", f"population_size = {population}"),
                         ("max_generations = 60", f"max_generations = {generations}")):
            assert old in text
            text = text.replace(old, new)
        if 'compare_with = "two_unit.toml"' in text:
            text = text.replace('compare_with = "two_unit.toml"', 'compare_with = "small_two_unit.toml"')
            make("two-unit", integration_time_s=integration_time_s, window_start_s=window_start_s,
                 population=population, generations=generations)
        path = tmp_path / f"small_{name.replace('-', '_')}.toml"
        path.write_text(text)
        return path

    return make
