"""Figures for simulation results, one function per figure of the paper.

Every function takes one result of :func:`quadsmc.simulate` or a sequence of
them (the controllers are then overlaid, each labelled with its
``result.controller``) and returns a :class:`matplotlib.figure.Figure`.

Headless use: this module never selects a backend and never calls
``plt.show()``. ``matplotlib.pyplot`` is only imported when a function has to
create a new figure, so a script can still call ``matplotlib.use("Agg")``
after importing this module. In a notebook the figures appear like any other
pyplot figure; in a script, save them (``fig.savefig(...)``, or
:func:`save_all`) and close them (``plt.close(fig)``).

Drawing into your own figure: pass ``ax=`` (one Axes for single-panel
figures, a sequence with one Axes per panel for multi-panel figures) or
``fig=`` (an empty Figure the panels are added to).

The paper's figures carry no numbers; the titles name them by what its
Results section says they show.

Sign conventions follow the paper: errors are actual minus desired
(``e_x = x − x_d``); angle errors are wrapped to (−π, π].
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from .errors import InputError, InputTypeError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "trajectory_3d",
    "position_errors",
    "velocity_errors",
    "attitude",
    "attitude_errors",
    "inputs",
    "estimates",
    "save_all",
]

# Column indices in `state` / `reference` (DESIGN.md: state order everywhere).
_POS = (0, 1, 2)
_ATT = (3, 4, 5)
_VEL = (6, 7, 8)

# One colour per controller, stable across figures; unknown names cycle on.
_COLOURS = {"sbc": "C0", "bsmc": "C1", "asmc": "C2", "pc": "C3", "se3": "C4", "px4": "C5"}
_OTHER_COLOURS = ["C6", "C7", "C8", "C9"]

_PAPER = "paper, Results"


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------

def _as_list(results: Any) -> list:
    """One result or an iterable of results -> a non-empty list."""
    if hasattr(results, "t") and hasattr(results, "state"):
        return [results]
    if isinstance(results, (str, bytes, Mapping)) or not isinstance(results, Iterable):
        raise InputTypeError(f"results: expected a quadsmc Result or a list of them, got {type(results).__name__}")
    out = list(results)
    if not out:
        raise InputError("results: no results to plot")
    for r in out:
        if not (hasattr(r, "t") and hasattr(r, "state")):
            raise InputTypeError(
                f"results: expected quadsmc results (with .t and .state), got {type(r).__name__}"
            )
    return out


def _colour(results: list, i: int) -> str:
    name = str(getattr(results[i], "controller", "")).lower()
    if name in _COLOURS:
        return _COLOURS[name]
    unknown = [j for j, r in enumerate(results)
               if str(getattr(r, "controller", "")).lower() not in _COLOURS]
    return _OTHER_COLOURS[unknown.index(i) % len(_OTHER_COLOURS)]


def _label(result: Any) -> str:
    return str(getattr(result, "controller", "?"))


def _new_figure(**kwargs: Any) -> "Figure":
    import matplotlib.pyplot as plt  # lazily: never pick a backend at import

    return plt.figure(**kwargs)


def _panels(n: int, ax: Any, fig: Optional["Figure"], figsize: tuple,
            sharex: bool = True) -> tuple:
    """Return (figure, list of n Axes), stacked vertically unless given."""
    if ax is not None:
        axes = list(ax) if isinstance(ax, (list, tuple, np.ndarray)) else [ax]
        axes = list(np.ravel(np.asarray(axes, dtype=object)))
        if len(axes) != n:
            raise InputError(f"ax: this figure has {n} panels; got {len(axes)} Axes")
        return axes[0].figure, axes
    if fig is None:
        fig = _new_figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(n, 1, sharex=sharex, squeeze=False)[:, 0]
    return fig, list(axes)


def _wrap(a: np.ndarray) -> np.ndarray:
    """Wrap angles to (−π, π]."""
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def _finish_time_axes(axes: Sequence["Axes"], results: list) -> None:
    for a in axes:
        a.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].legend(loc="upper right", fontsize="small", ncol=min(4, len(results)))


def _errors_figure(results: Any, cols: Sequence[int], names: Sequence[str],
                   unit: str, title: str, angles: bool, ax: Any,
                   fig: Optional["Figure"]) -> "Figure":
    rs = _as_list(results)
    fig, axes = _panels(len(cols), ax, fig, figsize=(8, 7))
    for i, r in enumerate(rs):
        t = np.asarray(r.t)
        x = np.asarray(r.state)
        xd = np.asarray(r.reference)
        for a, c in zip(axes, cols):
            e = x[:, c] - xd[:, c]
            if angles:
                e = _wrap(e)
            a.plot(t, e, color=_colour(rs, i), lw=1.0, label=_label(r))
    for a, n in zip(axes, names):
        a.set_ylabel(f"{n} [{unit}]")
        a.axhline(0.0, color="k", lw=0.5)
    _finish_time_axes(axes, rs)
    fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------

def trajectory_3d(results: Any, ax: Optional["Axes"] = None,
                  fig: Optional["Figure"] = None) -> "Figure":
    """3D path of each result against the desired trajectory.

    ``ax`` must be a 3D Axes (``fig.add_subplot(projection="3d")``).
    """
    rs = _as_list(results)
    if ax is None:
        if fig is None:
            fig = _new_figure(figsize=(7, 6), layout="constrained")
        ax = fig.add_subplot(projection="3d")
    elif not hasattr(ax, "plot3D"):
        raise ValueError("trajectory_3d needs a 3D Axes (projection='3d')")
    fig = ax.figure

    drawn_refs: List[np.ndarray] = []
    for i, r in enumerate(rs):
        ref = np.asarray(r.reference)[:, _POS]
        if not any(d.shape == ref.shape and np.allclose(d, ref, equal_nan=True)
                   for d in drawn_refs):
            first = not drawn_refs
            ax.plot(ref[:, 0], ref[:, 1], ref[:, 2],
                    color="k" if first else _colour(rs, i), ls="--", lw=1.0,
                    label="reference" if first else f"reference ({_label(r)})")
            drawn_refs.append(ref)
    for i, r in enumerate(rs):
        p = np.asarray(r.state)[:, _POS]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=_colour(rs, i), lw=1.2,
                label=_label(r))
    p0 = np.asarray(rs[0].state)[0, _POS]
    ax.scatter([p0[0]], [p0[1]], [p0[2]], color="k", marker="o", s=20,
               label="start")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(loc="upper left", fontsize="small")
    ax.set_title(f"3D trajectory tracking ({_PAPER}: 3D trajectory figure)")
    return fig


def position_errors(results: Any, ax: Any = None,
                    fig: Optional["Figure"] = None) -> "Figure":
    """Position tracking errors e_x, e_y, e_z against time, 3 stacked axes."""
    return _errors_figure(
        results, _POS, [r"$e_x$", r"$e_y$", r"$e_z$"], "m",
        f"Position tracking errors ({_PAPER}: position-error figure)",
        angles=False, ax=ax, fig=fig)


def velocity_errors(results: Any, ax: Any = None,
                    fig: Optional["Figure"] = None) -> "Figure":
    """Velocity tracking errors e_vx, e_vy, e_vz against time."""
    return _errors_figure(
        results, _VEL, [r"$e_{vx}$", r"$e_{vy}$", r"$e_{vz}$"], "m/s",
        f"Velocity tracking errors ({_PAPER}: velocity-error figure)",
        angles=False, ax=ax, fig=fig)


def attitude(results: Any, ax: Any = None,
             fig: Optional["Figure"] = None) -> "Figure":
    """Roll, pitch, yaw (solid) and their references (dashed).

    φ_d and θ_d are produced by each controller's position loop, so every
    result has its own reference, drawn in its colour.
    """
    rs = _as_list(results)
    fig, axes = _panels(3, ax, fig, figsize=(8, 7))
    names = [r"$\phi$", r"$\theta$", r"$\psi$"]
    for i, r in enumerate(rs):
        t = np.asarray(r.t)
        x = np.asarray(r.state)
        xd = np.asarray(r.reference)
        c = _colour(rs, i)
        for a, k in zip(axes, _ATT):
            a.plot(t, x[:, k], color=c, lw=1.0, label=_label(r))
            a.plot(t, xd[:, k], color=c, lw=0.9, ls="--", alpha=0.9,
                   zorder=3.0)
    for a, n in zip(axes, names):
        a.set_ylabel(f"{n} [rad]")
    _finish_time_axes(axes, rs)
    handles, labels = axes[0].get_legend_handles_labels()
    from matplotlib.lines import Line2D

    handles.append(Line2D([], [], color="k", lw=0.9, ls="--"))
    labels.append("reference")
    axes[0].legend(handles, labels, loc="upper right", fontsize="small",
                   ncol=min(5, len(labels)))
    fig.suptitle(f"Attitude and its reference, dashed ({_PAPER}: attitude-tracking figure)")
    return fig


def attitude_errors(results: Any, ax: Any = None,
                    fig: Optional["Figure"] = None) -> "Figure":
    """Attitude tracking errors e_φ, e_θ, e_ψ against time."""
    return _errors_figure(
        results, _ATT, [r"$e_\phi$", r"$e_\theta$", r"$e_\psi$"], "rad",
        f"Attitude tracking errors ({_PAPER}: roll, pitch and yaw error figure)",
        angles=True, ax=ax, fig=fig)


def inputs(results: Any, ax: Any = None,
           fig: Optional["Figure"] = None) -> "Figure":
    """Control inputs u1 (N), u2, u3 (N) and u4 (N·m), 4 stacked axes."""
    rs = _as_list(results)
    fig, axes = _panels(4, ax, fig, figsize=(8, 8.5))
    labels = [r"$u_1$ [N]", r"$u_2$ [N]", r"$u_3$ [N]", r"$u_4$ [N$\cdot$m]"]
    # Stack the smoothest signals on top so a chattering one cannot hide them.
    for i, r in enumerate(rs):
        t = np.asarray(r.t)
        u = np.asarray(r.inputs)
        for k, a in enumerate(axes):
            tv = float(np.nansum(np.abs(np.diff(u[:, k])))) if len(u) > 1 else 0.0
            a.plot(t, u[:, k], color=_colour(rs, i), lw=0.8, label=_label(r),
                   zorder=2.0 + 1.0 / (1.0 + tv))
    for a, lab in zip(axes, labels):
        a.set_ylabel(lab)
    _finish_time_axes(axes, rs)
    fig.suptitle(f"Control inputs ({_PAPER}: control-input figure)")
    return fig


_DELTA_UNITS = ["N", "N", r"N$\cdot$m", r"m/s$^2$", r"m/s$^2$", r"m/s$^2$"]


def _pick_estimating(results: Any) -> Any:
    rs = _as_list(results)
    for r in rs:
        if str(getattr(r, "controller", "")).lower() == "pc":
            return r
    for r in rs:
        if getattr(r, "estimates", None):
            return r
    raise ValueError(
        "none of the results has estimates (only PC and ASMC adapt): "
        + ", ".join(_label(r) for r in rs))


def estimates(result: Any, ax: Any = None,
              fig: Optional["Figure"] = None) -> "Figure":
    """Adaptive predictions of one result against what was injected.

    PC: Δ̂1..Δ̂6 each on its own axis against the injected Δ1..Δ6 from
    ``result.disturbance``, then â9..â11 and μ̂x, μ̂y, μ̂z, and (when
    present) the attitude parameter estimates d̂1..d̂4 of each axis.
    ASMC: its switching gains k̂. Given a sequence, the PC result is used
    (else the first result that has estimates). ``ax``, if given, is a
    sequence with one Axes per panel (PC: 6 + 2 + 3 when d̂ is logged).
    """
    r = _pick_estimating(result)
    est = {str(k): np.asarray(v) for k, v in dict(r.estimates).items()}
    if not est:
        raise ValueError(f"result {_label(r)!r} has no estimates")
    t = np.asarray(r.t)
    colour = _COLOURS.get(_label(r).lower(), "C3")
    has_delta = any(f"delta{i}_hat" in est for i in range(1, 7))

    if not has_delta:  # e.g. ASMC: one panel with every estimate
        fig, axes = _panels(1, ax, fig, figsize=(8, 4))
        for j, (name, v) in enumerate(sorted(est.items())):
            axes[0].plot(t, v, lw=1.0, color=f"C{j % 10}", label=_hat_label(name))
        axes[0].set_ylabel("estimate [-]")
        axes[0].set_xlabel("t [s]")
        axes[0].grid(True, alpha=0.3)
        axes[0].legend(fontsize="small", ncol=3)
        fig.suptitle(f"Adaptive estimates of {_label(r)}")
        return fig

    d_axes = [a for a in ("phi", "theta", "psi")
              if any(f"d{i}_{a}" in est for i in range(1, 5))]
    n_panels = 6 + 2 + len(d_axes)
    if ax is not None:
        fig, axes = _panels(n_panels, ax, fig, figsize=(0, 0))
    else:
        if fig is None:
            fig = _new_figure(figsize=(11, 12 if d_axes else 10),
                              layout="constrained")
        rows = 4 + (1 if d_axes else 0)
        gs = fig.add_gridspec(rows, 6)
        axes = []
        for i in range(6):  # Δ1..Δ3 left column, Δ4..Δ6 right column
            row, col = i % 3, i // 3
            axes.append(fig.add_subplot(gs[row, 3 * col:3 * col + 3]))
        axes.append(fig.add_subplot(gs[3, 0:3]))
        axes.append(fig.add_subplot(gs[3, 3:6]))
        w = 6 // max(1, len(d_axes))
        for j in range(len(d_axes)):
            axes.append(fig.add_subplot(gs[4, j * w:(j + 1) * w]))

    dist = np.asarray(r.disturbance) if getattr(r, "disturbance", None) is not None else None
    for i in range(6):
        a = axes[i]
        n = i + 1
        if dist is not None and dist.ndim == 2 and dist.shape[1] > i:
            a.plot(t, dist[:, i], color="k", lw=1.0, ls="--",
                   label=rf"$\Delta_{n}$ injected")
        key = f"delta{n}_hat"
        if key in est:
            a.plot(t, est[key], color=colour, lw=1.2, label=rf"$\hat\Delta_{n}$")
        a.set_ylabel(rf"$\Delta_{n}$ [{_DELTA_UNITS[i]}]")
        a.legend(loc="upper right", fontsize="x-small")

    a = axes[6]
    for j, n in enumerate((9, 10, 11)):
        key = f"a{n}_hat"
        if key in est:
            a.plot(t, est[key], lw=1.0, color=f"C{j}", label=rf"$\hat a_{{{n}}}$")
    a.set_ylabel(r"$\hat a_9, \hat a_{10}, \hat a_{11}$ [1/s]")
    a.legend(loc="upper right", fontsize="x-small")

    a = axes[7]
    for j, ch in enumerate("xyz"):
        key = f"mu_{ch}_hat"
        if key in est:
            a.plot(t, est[key], lw=1.0, color=f"C{j}", label=rf"$\hat\mu_{ch}$")
    a.set_ylabel(r"$\hat\mu$ [1/s]")
    a.legend(loc="upper right", fontsize="x-small")

    sym = {"phi": r"\phi", "theta": r"\theta", "psi": r"\psi"}
    for a, axis in zip(axes[8:], d_axes):
        for i in range(1, 5):
            key = f"d{i}_{axis}"
            if key in est:
                a.plot(t, est[key], lw=1.0, color=f"C{i - 1}",
                       label=rf"$\hat d_{i}$")
        a.set_ylabel(rf"$\hat d_i$, ${sym[axis]}$ axis [-]")
        a.legend(loc="upper right", fontsize="x-small")

    for a in axes:
        a.grid(True, alpha=0.3)
        a.set_xlabel("t [s]")
    fig.suptitle(f"Adaptive predictions of {_label(r)}: disturbances and parameters "
                 f"({_PAPER}: adaptive-prediction figure)")
    return fig


def _hat_label(name: str) -> str:
    base = name[:-4] if name.endswith("_hat") else name
    if "_" in base:
        head, sub = base.split("_", 1)
        sub = {"phi": r"\phi", "theta": r"\theta", "psi": r"\psi"}.get(sub, sub)
        return rf"$\hat {head}_{{{sub}}}$"
    return rf"$\hat{{{base}}}$"


# --------------------------------------------------------------------------
# all at once
# --------------------------------------------------------------------------

FIGURES = (
    ("trajectory_3d.png", trajectory_3d),
    ("position_errors.png", position_errors),
    ("velocity_errors.png", velocity_errors),
    ("attitude.png", attitude),
    ("attitude_errors.png", attitude_errors),
    ("inputs.png", inputs),
)


def save_all(results: Any, outdir: Union[str, Path], dpi: int = 120) -> List[Path]:
    """Write one PNG per figure into ``outdir`` (created if missing).

    Writes trajectory_3d.png, position_errors.png, velocity_errors.png,
    attitude.png, attitude_errors.png, inputs.png and, when one of the
    results is PC, estimates_pc.png. Returns the paths written, in that
    order. Each figure is closed once saved.
    """
    import matplotlib.pyplot as plt

    rs = _as_list(results)
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    written: List[Path] = []

    def _save(fig: "Figure", name: str) -> None:
        path = out / name
        try:
            fig.savefig(path, dpi=dpi)
        finally:
            plt.close(fig)
        written.append(path)

    for name, func in FIGURES:
        _save(func(rs), name)
    pcs = [r for r in rs if str(getattr(r, "controller", "")).lower() == "pc"]
    if pcs:
        _save(estimates(pcs[0]), "estimates_pc.png")
    return written
