"""Safe outputs: checked targets, 0644 files, folders swapped in whole."""

import os
import stat

import pytest

from platform_suspension._io import (
    RUN_MARKER,
    atomic_dir,
    check_output_dir,
    check_output_path,
    default_file_mode,
    write_json_atomic,
    write_text_atomic,
)
from platform_suspension.errors import InputError


def _message(exc_info):
    message = str(exc_info.value)
    assert "\n" not in message and ";" in message, message
    return message


def test_atomic_file_has_ordinary_permissions(tmp_path):
    old = os.umask(0o022)
    try:
        write_json_atomic(tmp_path / "a.json", {"a": 1})
        write_text_atomic(tmp_path / "b.txt", "x")
        assert default_file_mode() == 0o644
    finally:
        os.umask(old)
    for name in ("a.json", "b.txt"):
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "b.txt"]


def test_check_output_path(tmp_path):
    assert check_output_path(tmp_path / "out.json") == tmp_path / "out.json"
    with pytest.raises(InputError) as info:
        check_output_path(tmp_path / "missing" / "out.json")
    assert "does not exist" in _message(info)
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    with pytest.raises(InputError) as info:  # under a regular file: unwritable even for root
        check_output_path(blocker / "out.json")
    assert "is a file, not a folder" in _message(info)
    with pytest.raises(InputError) as info:
        check_output_path(tmp_path)
    assert "is a folder" in _message(info)
    with pytest.raises(InputError, match="must end in .json"):
        check_output_path(tmp_path / "out.txt", suffix=".json")


def test_check_output_dir(tmp_path):
    check_output_dir(tmp_path / "new")
    (tmp_path / "empty").mkdir()
    check_output_dir(tmp_path / "empty")
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    with pytest.raises(InputError, match="is a file"):
        check_output_dir(blocker)
    with pytest.raises(InputError, match="is a file, not a folder"):
        check_output_dir(blocker / "run")
    with pytest.raises(InputError, match="does not exist"):
        check_output_dir(tmp_path / "a" / "b")
    (tmp_path / "theirs").mkdir()
    (tmp_path / "theirs" / "thesis.tex").write_text("x")
    with pytest.raises(InputError) as info:
        check_output_dir(tmp_path / "theirs")
    assert "already holds other files" in _message(info)


def test_atomic_dir_replaces_a_previous_run_whole(tmp_path):
    target = tmp_path / "run"
    with atomic_dir(target) as tmp:
        (tmp / "a.txt").write_text("old")
        (tmp / "stale.txt").write_text("old")
    assert (target / RUN_MARKER).is_file()
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o777 & ~_umask()
    with atomic_dir(target) as tmp:
        (tmp / "a.txt").write_text("new")
    assert sorted(p.name for p in target.iterdir()) == sorted([RUN_MARKER, "a.txt"])
    assert (target / "a.txt").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no temporary left behind


def test_interrupted_run_leaves_the_old_folder_intact(tmp_path):
    target = tmp_path / "run"
    with atomic_dir(target) as tmp:
        (tmp / "a.txt").write_text("old")
        (tmp / "b.txt").write_text("old")
    with pytest.raises(KeyboardInterrupt):
        with atomic_dir(target) as tmp:
            (tmp / "a.txt").write_text("new")
            raise KeyboardInterrupt
    assert (target / "a.txt").read_text() == "old" and (target / "b.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def _umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
