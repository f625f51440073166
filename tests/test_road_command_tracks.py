"""``suspension road`` writes and draws every track of the road (issue 21).

A two-track road (``--road two-track``) gives a CSV with a left and a right column and a plot
with both; a one-track road keeps its two columns ``x_m,height_m``. The heights are checked
against the road objects themselves (the right track by its direct sum of cosines), and the
``--force`` refusal still holds.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.axes import Axes

from suspension import cli
from suspension.road import RandomRoad, TwoTrackRandomRoad


def _read(path):
    lines = path.read_text().splitlines()
    return lines[0].split(","), np.array(
        [[float(v) for v in line.split(",")] for line in lines[1:]]
    )


@pytest.fixture()
def plotted(monkeypatch):
    """The labels of the lines the road command draws."""
    labels = []
    real = Axes.plot

    def plot(self, *args, **kwargs):
        labels.append(kwargs.get("label"))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Axes, "plot", plot)
    return labels


@pytest.mark.parametrize("length", [100.0, 100.03], ids=["fft", "chirp-z"])
def test_two_track_road_writes_and_draws_both_tracks(tmp_path, plotted, capsys, length):
    data, plot = tmp_path / "road.csv", tmp_path / "road.png"
    options = ["--length", str(length), "--road-seed", "3", "--track-width", "1.6"]
    argv = ["road", "--road", "two-track", *options, "--data", str(data), "--plot", str(plot)]
    assert cli.main(argv) == 0
    header, table = _read(data)
    assert header == ["x_m", "left_height_m", "right_height_m"]
    road = TwoTrackRandomRoad(length=length, seed=3, track_width=1.6)
    x, left = road.profile()
    np.testing.assert_array_equal(table[:, 0], x)
    np.testing.assert_array_equal(table[:, 1], left)
    _, right = road.track(1).profile(x)  # independent: the right harmonics' cosines summed
    np.testing.assert_allclose(table[:, 2], right, rtol=0, atol=1e-12)
    assert not np.allclose(table[:, 1], table[:, 2])  # two different tracks
    assert plotted == ["left track", "right track"]
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = capsys.readouterr().out
    assert "two tracks" in out and "left" in out and "right" in out


def test_identical_coherence_writes_two_equal_columns(tmp_path):
    data, plot = tmp_path / "r.csv", tmp_path / "r.png"
    argv = ["road", "--road", "two-track", "--coherence", "identical"]
    assert cli.main([*argv, "--data", str(data), "--plot", str(plot)]) == 0
    _, table = _read(data)
    np.testing.assert_array_equal(table[:, 1], table[:, 2])


def test_one_track_road_is_unchanged(tmp_path, plotted):
    data, plot = tmp_path / "r.csv", tmp_path / "r.png"
    assert cli.main(["road", "--data", str(data), "--plot", str(plot)]) == 0
    header, table = _read(data)
    assert header == ["x_m", "height_m"]
    x, h = RandomRoad().profile()
    np.testing.assert_array_equal(table[:, 0], x)
    np.testing.assert_array_equal(table[:, 1], h)
    assert len(plotted) == 1


def test_two_track_road_still_refuses_existing_files_without_force(tmp_path, capsys):
    data, plot = tmp_path / "r.csv", tmp_path / "r.png"
    data.write_text("mine\n")
    plot.write_bytes(b"my figure")
    argv = ["road", "--road", "two-track", "--data", str(data), "--plot", str(plot)]
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    assert stop.value.code == 2
    assert "--force" in capsys.readouterr().err
    assert data.read_text() == "mine\n" and plot.read_bytes() == b"my figure"
    assert cli.main([*argv, "--force"]) == 0
    assert _read(data)[0] == ["x_m", "left_height_m", "right_height_m"]


@pytest.mark.parametrize("width", ["-1", "0", "nan", "inf"])
def test_a_bad_track_width_is_one_line_naming_the_option(tmp_path, capsys, width):
    argv = ["road", "--road", "two-track", "--track-width", width]
    with pytest.raises(SystemExit) as stop:
        cli.main([*argv, "--data", str(tmp_path / "r.csv"), "--plot", str(tmp_path / "r.png")])
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "--track-width" in error
    assert list(tmp_path.iterdir()) == []
