"""A kernel module is recompiled when a file its kernels inline changes (numba tracks only its own file)."""

from numba.core import config

from platform_suspension.simulation import compiled_cache
from platform_suspension.simulation.compiled_cache import refresh_if_dependencies_changed


def test_a_changed_dependency_removes_the_modules_cache_indexes_once(tmp_path, monkeypatch):
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path / "cache"))
    module = tmp_path / "kernels_module.py"
    module.write_text("# a kernel module\n")
    dependency = tmp_path / "inlined.py"
    dependency.write_text("A = 1\n")
    folder = compiled_cache._cache_folder(str(module))
    assert str(folder).startswith(str(tmp_path / "cache"))  # numba's folder for this file
    folder.mkdir(parents=True, exist_ok=True)
    index = folder / "kernels_module.kernel-10.py311.nbi"
    other = folder / "other_module.kernel-10.py311.nbi"
    other.write_bytes(b"other")

    index.write_bytes(b"compiled from who knows what")
    refresh_if_dependencies_changed(str(module), [str(dependency)])  # first sight: no digest yet
    assert not index.exists()

    index.write_bytes(b"compiled from A = 1")
    refresh_if_dependencies_changed(str(module), [str(dependency)])  # nothing changed
    assert index.exists()

    dependency.write_text("A = 2\n")
    refresh_if_dependencies_changed(str(module), [str(dependency)])  # numba must compile afresh
    assert not index.exists()
    assert other.exists() and module.read_text() == "# a kernel module\n"


def test_a_missing_dependency_leaves_the_cache_alone(tmp_path, monkeypatch):
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path / "cache"))
    module = tmp_path / "kernels_module.py"
    module.write_text("# a kernel module\n")
    folder = compiled_cache._cache_folder(str(module))
    folder.mkdir(parents=True, exist_ok=True)
    index = folder / "kernels_module.kernel-10.py311.nbi"
    index.write_bytes(b"compiled")
    refresh_if_dependencies_changed(str(module), [str(tmp_path / "absent.py")])
    assert index.exists()
