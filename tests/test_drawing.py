"""drawing: the schematics put the parts where the models say they are."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from suspension.drawing import draw_half_car, draw_quarter_car, spring  # noqa: E402


@pytest.fixture
def ax():
    figure, axes = plt.subplots()
    yield axes
    plt.close(figure)


def test_a_spring_spans_its_two_ends(ax):
    spring(ax, 0.5, 1.0, 2.0, label="k")
    ys = np.concatenate([line.get_ydata() for line in ax.lines])
    xs = np.concatenate([line.get_xdata() for line in ax.lines])
    assert ys.min() == 1.0 and ys.max() == 2.0
    assert np.allclose(xs.mean(), 0.5, atol=0.06)
    assert [text.get_text() for text in ax.texts] == ["k"]


def test_the_quarter_car_labels_its_parameters(ax):
    draw_quarter_car(ax)
    labels = " ".join(text.get_text() for text in ax.texts)
    for name in ("m_s", "k_s", "c_s", "k_t"):
        assert name in labels
    assert len(ax.patches) >= 2  # body and wheel


def test_the_half_car_moves_with_its_coordinates(ax):
    draw_half_car(ax, a=1.0, b=1.5)
    at_rest = [line.get_ydata().copy() for line in ax.lines]
    ax.clear()
    draw_half_car(ax, a=1.0, b=1.5, z=(0.1, 0.05, 0.0, 0.0), labels=False)
    moved = [line.get_ydata() for line in ax.lines]
    assert len(ax.texts) < 20
    assert any(len(r) == len(m) and not np.allclose(r, m) for r, m in zip(at_rest, moved))
