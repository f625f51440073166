"""Schematic drawings of the vehicle models with matplotlib (no image files needed)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Polygon, Rectangle


def spring(
    ax: Axes, x: float, y0: float, y1: float, width: float = 0.12, coils: int = 6, label: str = ""
) -> None:
    """Draw a vertical zig-zag spring from (x, y0) up to (x, y1), with an optional label."""
    ends = 0.15 * (y1 - y0)
    zig = np.linspace(y0 + ends, y1 - ends, 2 * coils + 1)
    xs = x + width / 2 * np.array([0] + [(-1) ** i for i in range(1, len(zig) - 1)] + [0])
    ax.plot([x, x], [y0, y0 + ends], color="k", lw=1.5)
    ax.plot(xs, zig, color="k", lw=1.5)
    ax.plot([x, x], [y1 - ends, y1], color="k", lw=1.5)
    if label:
        ax.text(x - width, (y0 + y1) / 2, label, ha="right", va="center", fontsize=11)


def damper(ax: Axes, x: float, y0: float, y1: float, width: float = 0.12, label: str = "") -> None:
    """Draw a vertical dashpot from (x, y0) up to (x, y1), with an optional label."""
    middle = (y0 + y1) / 2
    ax.plot([x, x], [y0, middle - 0.1 * (y1 - y0)], color="k", lw=1.5)
    ax.plot(
        [x - width / 2, x - width / 2, x + width / 2, x + width / 2],
        [
            middle + 0.15 * (y1 - y0),
            middle - 0.15 * (y1 - y0),
            middle - 0.15 * (y1 - y0),
            middle + 0.15 * (y1 - y0),
        ],
        color="k",
        lw=1.5,
    )
    ax.plot([x - width / 3, x + width / 3], [middle - 0.1 * (y1 - y0)] * 2, color="k", lw=2.5)
    ax.plot([x, x], [middle - 0.1 * (y1 - y0), y1], color="k", lw=1.5)
    if label:
        ax.text(x + width, middle, label, ha="left", va="center", fontsize=11)


def mass(
    ax: Axes, x: float, y: float, width: float, height: float, label: str, color: str = "#cfe2f3"
) -> None:
    """Draw a labelled block centred at x with its bottom at y."""
    ax.add_patch(
        Rectangle((x - width / 2, y), width, height, facecolor=color, edgecolor="k", lw=1.5)
    )
    ax.text(x, y + height / 2, label, ha="center", va="center", fontsize=12)


def coordinate(ax: Axes, x: float, y: float, label: str) -> None:
    """Draw an upward arrow marking a displacement coordinate."""
    ax.annotate("", xy=(x, y + 0.25), xytext=(x, y), arrowprops={"arrowstyle": "->", "lw": 1.5})
    ax.text(x + 0.05, y + 0.2, label, fontsize=12, va="center")


def road(ax: Axes, x0: float, x1: float, y: float) -> None:
    """Draw a hatched road surface at height y."""
    ax.plot([x0, x1], [y, y], color="k", lw=2)
    for xs in np.linspace(x0, x1, 12):
        ax.plot([xs, xs - 0.08], [y, y - 0.08], color="k", lw=0.8)


def draw_quarter_car(ax: Axes) -> None:
    """Schematic of the quarter-car: body ms on ks and cs, wheel mu on the tyre spring kt."""
    mass(ax, 0.0, 1.6, 1.0, 0.45, r"body $m_s$")
    spring(ax, -0.2, 0.95, 1.6, label=r"$k_s$")
    damper(ax, 0.2, 0.95, 1.6, label=r"$c_s$")
    mass(ax, 0.0, 0.6, 0.8, 0.35, r"wheel $m_u$", color="#d9ead3")
    spring(ax, 0.0, 0.0, 0.6, label=r"$k_t$")
    road(ax, -0.6, 0.6, 0.0)
    coordinate(ax, 0.65, 1.75, r"$z_s$")
    coordinate(ax, 0.45, 0.7, r"$z_u$")
    coordinate(ax, 0.45, -0.05, r"$q$")
    ax.set_xlim(-1.0, 1.2)
    ax.set_ylim(-0.2, 2.2)
    ax.set_aspect("equal")
    ax.axis("off")


def _body_outline(ax: Axes, x0: float, x1: float, zs: float, theta: float, **style) -> None:
    """The body as a bar from x0 to x1 whose bottom is at 1.6 + zs + theta x (small angles)."""
    xs = np.array([x0, x1, x1, x0])
    bottom = 1.6 + zs + theta * xs
    ys = bottom + np.array([0.0, 0.0, 0.45, 0.45])
    ax.add_patch(Polygon(np.column_stack([xs, ys]), closed=True, **style))


def draw_half_car(ax: Axes, a: float = 1.0, b: float = 1.5, z=None, labels: bool = True) -> None:
    """Schematic of the half-car, seen from the side, driving to the right (front on the right).

    The body (``ms``, ``Iy``) rests on the front suspension (spring ``k3``, damper ``c1``) at ``a``
    ahead of the centre of gravity and on the rear one (``k4``, ``c2``) at ``b`` behind it; the
    wheels ``m1`` and ``m2`` sit on the tyre springs ``k1`` and ``k2``. Horizontal lengths are in
    metres, to scale.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    a, b : float
        Distances from the centre of gravity to the front and rear axle, m.
    z : sequence of 4 floats, optional
        A displaced position ``(zs, theta, z1, z2)`` in drawing units (m and rad, already scaled
        for visibility): the body is drawn raised by ``zs`` and pitched nose-up by ``theta``, the
        wheels raised by ``z1`` and ``z2``, over a dashed outline of the equilibrium.
    labels : bool
        Write the names of the masses, springs and dampers, the coordinates and the dimensions.
    """
    zs, theta, z1, z2 = (0.0, 0.0, 0.0, 0.0) if z is None else (float(value) for value in z)
    front, rear = float(a), -float(b)
    x0, x1 = rear - 0.55, front + 0.55
    ghost = {"fill": False, "edgecolor": "0.45", "ls": "--", "lw": 1.0, "zorder": 4}
    if z is not None:
        _body_outline(ax, x0, x1, 0.0, 0.0, **ghost)
        for x in (front, rear):
            ax.add_patch(Rectangle((x - 0.25, 0.6), 0.5, 0.35, **ghost))
    _body_outline(ax, x0, x1, zs, theta, facecolor="#cfe2f3", edgecolor="k", lw=1.5)
    corners = (
        (front, z1, r"$k_3$", r"$c_1$", r"$k_1$", r"$m_1$", r"$z_1$", r"$q_1$"),
        (rear, z2, r"$k_4$", r"$c_2$", r"$k_2$", r"$m_2$", r"$z_2$", r"$q_2$"),
    )
    for x, wheel, k_label, c_label, tyre_label, mass_label, z_label, q_label in corners:
        show = labels or None
        for offset, element, label in ((-0.13, spring, k_label), (0.13, damper, c_label)):
            top = 1.6 + zs + theta * (x + offset)
            element(ax, x + offset, 0.95 + wheel, top, width=0.1, label=label if show else "")
        mass(ax, x, 0.6 + wheel, 0.5, 0.35, mass_label if labels else "", color="#d9ead3")
        spring(ax, x, 0.0, 0.6 + wheel, width=0.1, coils=5, label=tyre_label if show else "")
        if labels:
            coordinate(ax, x - 0.6, 0.7 + wheel, z_label)
            coordinate(ax, x + 0.2, -0.05, q_label)
    road(ax, x0 - 0.2, x1 + 0.2, 0.0)
    centre = 1.825 + zs
    ax.plot([0.0], [centre], marker="o", markersize=9, markerfacecolor="w", markeredgecolor="k")
    ax.plot([0.0], [centre], marker="+", markersize=9, color="k")
    if labels:
        ax.text(rear / 2 - 0.1, centre, r"body $m_s$, $I_y$", ha="center", va="center", fontsize=12)
        coordinate(ax, 0.0, 2.1 + zs, r"$z_s$")
        ax.annotate(
            "",
            xy=(0.5 * np.cos(0.7), centre + 0.5 * np.sin(0.7)),
            xytext=(0.5 * np.cos(-0.7), centre + 0.5 * np.sin(-0.7)),
            arrowprops={"arrowstyle": "->", "lw": 1.5, "connectionstyle": "arc3,rad=0.45"},
        )
        ax.text(0.62, centre, r"$\theta$", fontsize=12, va="center")
        for start, end, name in ((0.0, front, "$a$"), (rear, 0.0, "$b$")):
            ax.annotate(
                "",
                xy=(end, -0.3),
                xytext=(start, -0.3),
                arrowprops={"arrowstyle": "<->", "lw": 1.0},
            )
            ax.text((start + end) / 2, -0.42, name, ha="center", va="top", fontsize=12)
        ax.plot([0.0, 0.0], [-0.38, 1.6], color="0.5", lw=0.8, ls=":")
        ax.annotate(
            "",
            xy=(x1 + 0.1, 2.45),
            xytext=(x1 - 0.5, 2.45),
            arrowprops={"arrowstyle": "->", "lw": 1.5},
        )
        ax.text(x1 - 0.2, 2.52, r"$v$", ha="center", va="bottom", fontsize=12)
    ax.set_xlim(x0 - 0.35, x1 + 0.35)
    ax.set_ylim(-0.65 if labels else -0.1, 2.75)
    ax.set_aspect("equal")
    ax.axis("off")
