"""A full disk right after the results header: the rerun starts cleanly, or says what is wrong.

The disk fills while the JSON record's header is written, after the text file's header was
(``files.write_atomically`` raising ``ENOSPC`` for the ``.json``): only ``r.txt`` is left, holding
nothing but this run's header. The rerun -- with or without ``--resume`` -- starts the run over
(nothing is lost) and ends with the same files as a run that never failed; a text file holding
more than the header, or another run's, is refused in one line naming the file.
"""

from __future__ import annotations

import errno
import os

import pytest

from suspension import cli, files

SMALL = ["--pop-size", "8", "--generations", "3", "--seed", "1", "--no-progress"]


def _fill_disk_at_json(monkeypatch):
    real = files.write_atomically

    def full(path, data, **options):
        if str(path).endswith(".json"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        return real(path, data, **options)

    monkeypatch.setattr(files, "write_atomically", full)
    return real


def _files(folder) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.fixture()
def header_only(tmp_path, monkeypatch, capsys):
    """The folder a full disk left: r.txt with this run's header, no r.json, no checkpoint."""
    monkeypatch.chdir(tmp_path)
    real = _fill_disk_at_json(monkeypatch)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output", "r.txt"])
    assert stop.value.code == 2
    assert "No space left on device" in capsys.readouterr().err
    monkeypatch.setattr(files, "write_atomically", real)
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == ["r.txt"]
    return tmp_path


@pytest.fixture()
def uninterrupted(tmp_path_factory, monkeypatch):
    folder = tmp_path_factory.mktemp("clean")
    monkeypatch.chdir(folder)
    assert cli.main(["optimize", *SMALL, "--output", "r.txt"]) == 0
    return _files(folder)


@pytest.mark.parametrize("extra", [[], ["--resume"]], ids=["rerun", "resume"])
def test_the_rerun_starts_over_and_equals_an_uninterrupted_run(
    header_only, uninterrupted, monkeypatch, capsys, extra
):
    monkeypatch.chdir(header_only)
    assert cli.main(["optimize", *SMALL, "--output", "r.txt", *extra]) == 0
    assert "wrote r.txt" in capsys.readouterr().out
    assert _files(header_only) == uninterrupted


@pytest.mark.parametrize("extra", [[], ["--resume"]], ids=["rerun", "resume"])
def test_more_than_the_header_without_its_record_is_one_line_naming_the_file(
    header_only, monkeypatch, capsys, extra
):
    monkeypatch.chdir(header_only)
    text = header_only / "r.txt"
    text.write_bytes(text.read_bytes() + b"1 2 3\n")
    before = _files(header_only)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL, "--output", "r.txt", *extra])
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "'r.txt'" in error and "'r.json' is missing" in error
    assert "--force" in error
    assert _files(header_only) == before


def test_a_header_of_other_settings_is_still_refused(header_only, monkeypatch, capsys):
    monkeypatch.chdir(header_only)
    before = _files(header_only)
    with pytest.raises(SystemExit) as stop:
        cli.main(["optimize", *SMALL[:-2], "2", "--no-progress", "--output", "r.txt"])
    assert stop.value.code == 2
    assert "not part of a run with these settings" in capsys.readouterr().err
    assert _files(header_only) == before
