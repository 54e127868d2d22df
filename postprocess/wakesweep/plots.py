"""The paper's figures and the study plots, with matplotlib's object API (no pyplot, so no
display and no global state: figures render through Agg when saved).

Every function returns the ``matplotlib.figure.Figure`` it drew and, when ``out`` is given,
saves it there (PNG by the file's suffix, ``dpi`` 150).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from . import labels, theory
from .case import WakeSnapshot, case_params, column, load_case, wake_snapshot

if TYPE_CHECKING:
    import pandas as pd

PathLike = Union[str, "os.PathLike[str]"]
# One case or several: paths, or what load_case returned.
Cases = Union[PathLike, Any, Sequence[Any]]
# Where to draw: a new figure (None), one Axes, or one Axes per panel.
AxesArg = Union[Axes, Sequence[Axes], None]

DPI = 150
# Paper's headline parameters, shown in titles when they do not vary between the cases.
_HEADLINE_KEYS = ("flow.u_inf", "motion.initial.alpha_deg", "motion.initial.Hx_dot",
                  "motion.initial.Hz_dot", "motion.free")


def _finish(fig: Figure, out: PathLike | None) -> Figure:
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI, bbox_inches="tight", pad_inches=0.1)
    return fig


def _axes_list(ax: AxesArg, n: int, figsize: tuple[float, float],
               sharex: bool = True) -> tuple[Figure, list[Axes]]:
    """The figure and the n panels to draw on: new ones, or the caller's (one Axes for n = 1,
    or a sequence of n)."""
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig, list(fig.subplots(n, 1, sharex=sharex, squeeze=False)[:, 0])
    axes = [ax] if isinstance(ax, Axes) else list(ax)
    if len(axes) != n:
        raise ValueError(f"ax: this plot has {n} panel(s), got {len(axes)} axes")
    return axes[0].figure, axes


def _wake_axes(ax: Axes, xlim: tuple[float, float], zlim: tuple[float, float]) -> None:
    """The frame of a wake picture (plot_wake, animate): limits, equal scales, x and z in metres."""
    ax.set_xlim(*xlim)
    ax.set_ylim(*zlim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.grid(True, alpha=0.3)


def _colorbar(fig: Figure, ax: Axes, mappable: Any, label: str, **kwargs: Any) -> Any:
    """A colour bar for ``ax``; the one this package put there before is removed first, so
    that drawing again on the same axes does not stack colour bars."""
    old = getattr(ax, "_wakesweep_colorbar", None)
    if old is not None:
        try:
            old.remove()
        except (AttributeError, ValueError, KeyError):
            pass
    cbar = fig.colorbar(mappable, ax=ax, **kwargs)
    cbar.set_label(label)
    ax._wakesweep_colorbar = cbar  # type: ignore[attr-defined]
    return cbar


def _color_values(cases: Sequence[Any], color_by: str) -> np.ndarray:
    values = []
    for c in cases:
        v = case_params(c).get(color_by)
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise KeyError(f"color_by: {color_by!r} is not a numeric parameter of "
                           f"{_case_name(c)}")
        values.append(float(v))
    return np.asarray(values)


def _line_colors(fig: Figure, ax: Axes, cases: Sequence[Any],
                 color_by: str | None) -> list[Any]:
    """Line colours: matplotlib's cycle, or by the parameter ``color_by`` (viridis, with a
    colour bar on ``ax``)."""
    if color_by is None:
        return [f"C{i % 10}" for i in range(len(cases))]
    from matplotlib.cm import ScalarMappable

    values = _color_values(cases, color_by)
    lo, hi = float(values.min()), float(values.max())
    norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    sm = ScalarMappable(norm=norm, cmap="viridis")
    _colorbar(fig, ax, sm, labels.axis_label(color_by))
    return [sm.to_rgba(v) for v in values]


def _as_cases(cases: Cases) -> list[Any]:
    if isinstance(cases, (str, os.PathLike)) or hasattr(cases, "attrs"):
        cases = [cases]
    return [load_case(c) if isinstance(c, (str, os.PathLike)) else c for c in cases]


def _case_name(case: Any) -> str:
    path = getattr(case, "path", None) or getattr(case, "encoding", {}).get("source", "")
    return Path(path).stem if path else "case"


def varying_keys(params_list: Sequence[Mapping[str, Any]]) -> list[str]:
    """The parameter keys whose values differ between the cases (output settings excluded),
    in the order of the first case."""
    if len(params_list) < 2:
        return []
    keys = []
    for key in params_list[0]:
        if key.startswith(labels.IGNORED_KEYS_PREFIXES):
            continue
        values = [p.get(key) for p in params_list]
        if any(v != values[0] for v in values[1:]):
            keys.append(key)
    for p in params_list[1:]:  # keys only some cases have
        for key in p:
            if key not in params_list[0] and key not in keys:
                keys.append(key)
    return keys


def legend_keys(params_list: Sequence[Mapping[str, Any]]) -> list[str]:
    """The varying keys worth a legend: the paper's headline keys first, and a key left out
    when it equals one already kept in every case (e.g. α_e set to α0)."""
    keys = varying_keys(params_list)
    keys.sort(key=lambda k: _HEADLINE_KEYS.index(k) if k in _HEADLINE_KEYS else len(_HEADLINE_KEYS))
    kept = []
    for k in keys:
        if not any(all(p.get(k) == p.get(j) for p in params_list) for j in kept):
            kept.append(k)
    return kept


def _legend_labels(cases: Sequence[Any],
                   label_by: str | Sequence[str] | None) -> tuple[list[str], str]:
    params = [case_params(c) for c in cases]
    keys = legend_keys(params) if label_by is None else (
        [label_by] if isinstance(label_by, str) else list(label_by))
    if keys:
        out = [", ".join(labels.param_text(k, p.get(k)) for k in keys) for p in params]
    else:
        out = [_case_name(c) for c in cases]
    if len(set(out)) < len(out):  # still ambiguous: add the file name
        out = [f"{lab} ({_case_name(c)})" for lab, c in zip(out, cases)]
    return out, headline(params[0], exclude=set(keys) | set(varying_keys(params)))


def headline(params: Mapping[str, Any], exclude: Iterable[str] = ()) -> str:
    """'u∞ = 10 m/s, α0 = 5°, free: x, z (no pitch)': the paper's headline parameters of a
    case, those in ``exclude`` left out."""
    parts = []
    for k in _HEADLINE_KEYS:
        v = params.get(k)
        if k in exclude or v in (0.0, None):
            continue
        if k == "motion.free":
            if params.get("motion.type") != "aeroelastic":
                continue
            dofs = str(v).strip("[]").replace(" ", "").split(",")
            parts.append("free: " + ", ".join(dofs) + ("" if "alpha" in dofs else " (no pitch)"))
        else:
            parts.append(labels.param_text(k, v))
    return ", ".join(parts)


def plot_histories(cases: Cases, variables: str | Sequence[str] = ("Hz", "alpha"),
                   label_by: str | Sequence[str] | None = None, relative: bool = False,
                   title: str | None = None, ax: AxesArg = None, color_by: str | None = None,
                   out: PathLike | None = None) -> Figure:
    """Time histories of one case or a set of cases (paper Figs. 4, 5, 7).

    One panel per variable (default H_z [m] and α [deg]; angles shown in degrees), one line per
    case, legend by the parameters that vary between the cases (or ``label_by``, a key or list
    of keys). ``relative=True`` plots the change from t = 0, e.g. the displacement from the
    equilibrium an impulse case starts in (Fig. 7). ``ax``: draw on these axes (one per
    variable) instead of a new figure; ``color_by``: colour the lines by this numeric parameter
    (viridis, colour bar on the last panel) instead of the colour cycle.
    """
    cases = _as_cases(cases)
    if not cases:
        raise ValueError("no case to plot")
    if isinstance(variables, str):
        variables = [v for v in variables.split(",") if v]
    names, auto_title = _legend_labels(cases, label_by)
    longest = max(len(n) for n in names) if len(cases) > 1 else 0
    fig, axes = _axes_list(ax, len(variables),
                           (min(6.5 + 0.065 * longest, 13.0), 2.6 * len(variables) + 0.6))
    colors = _line_colors(fig, axes[-1], cases, color_by)
    for panel, var in zip(axes, variables):
        for case, name, color in zip(cases, names, colors):
            t = column(case, "time")
            if var not in case:
                raise KeyError(f"{_case_name(case)} has no history {var!r}")
            y = column(case, var).astype(float) * labels.history_factor(var)
            if relative and len(y):
                y = y - y[0]
            panel.plot(t, y, lw=1.2, label=name, color=color)
        panel.set_ylabel(labels.history_label(var, relative))
        panel.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    if color_by is None and (len(cases) > 1 or names[0] != _case_name(cases[0])):
        axes[0].legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if ax is None:
        fig.suptitle(title if title is not None else auto_title, fontsize="medium")
    elif title:
        axes[0].set_title(title, fontsize="medium")
    return _finish(fig, out)


def plot_wake(snapshot: WakeSnapshot | Any, t: float | None = None,
              clip_percentile: float = 98.0, ax: Axes | None = None, title: str | None = None,
              color_by: str = "gamma", out: PathLike | None = None) -> Figure:
    """A wake snapshot (paper Figs. 6, 8, 9): vortices coloured by their circulation with a
    diverging colormap centred at 0 (red counter-clockwise, blue clockwise), and the plate as a
    segment of chord l through the midchord at the angle of that time.

    ``snapshot``: a :class:`WakeSnapshot`, or a case / case file, with ``t`` the time wanted
    (nearest stored snapshot; None = the last). The colour scale is symmetric, ±the
    ``clip_percentile`` of |Γ| (the starting vortex would otherwise wash out the rest); the
    colour bar is extended where it clips. ``color_by="age"`` colours by shedding order
    instead (0 = the oldest vortex, the starting one). Drawing again on the same ``ax``
    replaces the colour bar instead of adding one.
    """
    if color_by not in ("gamma", "age"):
        raise ValueError(f"plot_wake: color_by must be 'gamma' or 'age', not {color_by!r}")
    if not isinstance(snapshot, WakeSnapshot):
        snapshot = wake_snapshot(snapshot, t)
    (xl, zl), (xt, zt) = snapshot.plate()
    xs = np.concatenate([snapshot.x, [xl, xt]])
    zs = np.concatenate([snapshot.z, [zl, zt]])
    pad = 0.05 * max(float(np.ptp(xs)), float(np.ptp(zs)), snapshot.chord)
    xlim = (float(xs.min()) - pad, float(xs.max()) + pad)
    zlim = (float(zs.min()) - pad, float(zs.max()) + pad)
    if ax is None:
        width = 9.0
        ratio = (zlim[1] - zlim[0]) / (xlim[1] - xlim[0])
        fig = Figure(figsize=(width, float(np.clip(0.75 * width * ratio + 2.4, 3.0, 8.0))),
                     layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    gamma = snapshot.gamma
    wide = (xlim[1] - xlim[0]) > 2.5 * (zlim[1] - zlim[0])
    bar = dict(orientation="horizontal" if wide else "vertical", shrink=0.5 if wide else 0.9,
               aspect=40 if wide else 20)
    if color_by == "age":
        age = np.arange(len(gamma), dtype=float)
        sc = ax.scatter(snapshot.x, snapshot.z, c=age, cmap="viridis", s=9, edgecolors="none")
        _colorbar(fig, ax, sc, "shedding order (0 = oldest)", **bar)
    else:
        vmax = float(np.percentile(np.abs(gamma), clip_percentile)) if len(gamma) else 1.0
        if not vmax > 0:
            vmax = float(np.max(np.abs(gamma), initial=0.0)) or 1.0
        norm = Normalize(vmin=-vmax, vmax=vmax)
        sc = ax.scatter(snapshot.x, snapshot.z, c=gamma, cmap="RdBu_r", norm=norm, s=9,
                        edgecolors="none")
        clipped = np.max(np.abs(gamma), initial=0.0) > vmax
        _colorbar(fig, ax, sc, "vortex circulation Γ [m²/s] (counter-clockwise +)",
                  extend="both" if clipped else "neither", **bar)
    ax.plot([xl, xt], [zl, zt], color="black", lw=2.5, solid_capstyle="butt", label="plate")
    ax.plot([snapshot.Hx], [snapshot.Hz], "o", color="black", ms=3)
    _wake_axes(ax, xlim, zlim)
    if title is None:
        head = ""
        if snapshot.path:
            try:
                head = headline(case_params(snapshot.path)) + "\n"
            except (OSError, ValueError):
                head = ""
        title = (f"{head}wake at t = {snapshot.time:.3g} s: {len(gamma)} vortices, "
                 f"α = {np.degrees(snapshot.alpha):.2f}°")
    ax.set_title(title, fontsize="medium")
    return _finish(fig, out)


_LOAD_NAMES = {"Fn": "Fn", "Fn_rk": "Fn_rk (RK mean over the step)"}


def wagner_response(case: Any, load: str = "Fn") -> tuple[np.ndarray, np.ndarray]:
    """(s, load / (ρ π l U² α)) of a sudden start: s = 2Ut/l, α = the case's
    motion.initial.alpha_deg; normalised by the linearised steady normal force as in the paper
    (Fig. 3). ``load``: the history to use, ``"Fn"`` or ``"Fn_rk"`` (the Runge-Kutta-weighted
    mean of Fn over the step ending at each time; docs/case-file.md)."""
    if isinstance(case, (str, os.PathLike)):
        case = load_case(case)
    p = case_params(case)
    u = float(p.get("flow.u_inf"))
    chord = float(p.get("section.chord") or 1.0)
    rho = float(p.get("flow.rho"))
    alpha = np.radians(float(p.get("motion.initial.alpha_deg")))
    if alpha == 0:
        raise ValueError(f"{_case_name(case)}: alpha0 = 0, the Wagner normalisation needs α ≠ 0")
    s = 2.0 * u * column(case, "time") / chord
    return s, column(case, load) / (rho * np.pi * chord * u * u * alpha)


def plot_wagner(cases: Cases, label_by: str | Sequence[str] | None = None,
                loads: str | Sequence[str] = ("Fn", "Fn_rk"), exact: bool = True,
                jones: bool = True, ax: Axes | None = None, color_by: str | None = None,
                out: PathLike | None = None) -> Figure:
    """The Wagner comparison (paper Fig. 3): the normal force of sudden-start cases,
    Fn/(ρ π l U² α), against s = 2Ut/l, with the exact Wagner function (computed here from
    C(p) = K1/(K0+K1), see :func:`wakesweep.theory.wagner_exact`) and R. T. Jones'
    approximation. ``loads``: which load histories to draw per case (``Fn`` and its RK step
    mean ``Fn_rk`` by default; a discrete-vortex run starts from 0, not from Wagner's 1/2, so
    compare from s ≈ 1 on). ``ax``: draw there; ``color_by``: colour each case by this numeric
    parameter (colour bar) instead of the colour cycle."""
    cases = _as_cases(cases)
    if isinstance(loads, str):
        loads = [v for v in loads.split(",") if v]
    names, auto_title = _legend_labels(cases, label_by)
    if len(cases) == 1:
        p = case_params(cases[0])
        names = [f"{p.get('solver.wake')} wake, dt = {labels.format_value(p.get('solver.dt'))} s"]
    fig, (ax,) = _axes_list(ax, 1, (7.0, 4.4))
    colors = _line_colors(fig, ax, cases, color_by)
    s_max = 0.0
    markers = {"Fn": "o-", "Fn_rk": "^:"}
    for n, (case, name) in enumerate(zip(cases, names)):
        for load in loads:
            s, ratio = wagner_response(case, load)
            s_max = max(s_max, float(np.max(s, initial=0.0)))
            ax.plot(s, ratio, markers.get(load, "o-"), ms=3, lw=1.2, color=colors[n], zorder=3,
                    markevery=max(1, len(s) // 40), label=f"wakesweep, {name}: {_LOAD_NAMES.get(load, load)}")
    s_grid = np.linspace(0.0, max(s_max, 1.0), 400)
    if exact:
        ax.plot(s_grid, theory.wagner_exact(s_grid), color="black", lw=1.6,
                label="Wagner φ(s), exact (computed from C(p) = K₁/(K₀+K₁))")
    if jones:
        ax.plot(s_grid, theory.wagner_jones(s_grid), color="gray", lw=1.2, ls="--",
                label="R. T. Jones: 1 − 0.165e^(−0.0455s) − 0.335e^(−0.3s)")
    ax.set_xlabel("s = 2Ut/l [semichords]")
    ax.set_ylabel("F_n / (ρ π l U² α)")
    ax.set_xlim(0.0, max(s_max, 1.0))
    ax.set_ylim(0.0, 1.1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    ax.set_title("Sudden start: normal force against Wagner's function"
                 + (f" ({auto_title})" if auto_title else ""), fontsize="medium")
    return _finish(fig, out)


def _study_frame(obj: Any, loader: Any) -> Any:
    if isinstance(obj, (str, os.PathLike)):
        return loader(obj)
    return obj


# Result columns of the flutter table; everything else is a swept parameter.
_FLUTTER_RESULTS = ("flutter_speed", "flutter_frequency_hz", "linear_flutter_speed_pk",
                    "linear_flutter_frequency_hz_pk", "ratio")


def flutter_parameter_columns(df: "pd.DataFrame") -> list[str]:
    """The swept-parameter columns of a flutter table (not results, not bookkeeping)."""
    skip = set(_FLUTTER_RESULTS) | {"point", "status", "message", "kind", "n_evaluations"}
    out = []
    for col in df.columns:
        name = str(col)
        if name in skip or name.startswith(("flutter_", "linear_", "divergence")):
            continue
        if "uncertainty" in name or name.endswith(("_lo", "_hi", "_low", "_high")):
            continue
        if df[col].dtype.kind in "fiu":
            out.append(col)
    return out


def _uncertainty(df: "pd.DataFrame", base: str) -> np.ndarray | None:
    """Half-width of the bracket of a flutter result, whichever way the index names it."""
    for name in (f"{base}_uncertainty", f"{base}_unc", f"{base}_error", f"{base}_err"):
        if name in df.columns:
            return np.asarray(df[name], dtype=float)
    lo = [c for c in (f"{base}_lo", f"{base}_low", f"{base}_min") if c in df.columns]
    hi = [c for c in (f"{base}_hi", f"{base}_high", f"{base}_max") if c in df.columns]
    if lo and hi:
        return 0.5 * (np.asarray(df[hi[0]], float) - np.asarray(df[lo[0]], float))
    return None


def plot_flutter_map(flutter: "pd.DataFrame | PathLike", x: str | None = None,
                     ax: AxesArg = None, color_by: str | None = None,
                     out: PathLike | None = None) -> Figure:
    """The flutter map, three panels against a swept parameter ``x`` (default the first
    parameter column; the point number when nothing is swept), its own key and unit on the
    axis:

    1. the onset speed [m/s]: nonlinear free wake (error bars: the bracket) and linear p-k
       flutter speed, the linear divergence speed (dotted), and the points whose onset is a
       static divergence;
    2. the ratio nonlinear / linear − 1 [%] with the bracket as error bar (the two speeds agree
       to a fraction of a percent, which panel 1 cannot show);
    3. the flutter frequency [Hz], nonlinear and linear.

    ``flutter``: the DataFrame of :func:`wakesweep.load_flutter` or a study directory. ``ax``:
    three axes to draw on. ``color_by``: another parameter column; one series per value of it
    (a map over two parameters)."""
    from .study import load_flutter

    df = _study_frame(flutter, load_flutter)
    if df is None or len(df) == 0:
        raise LookupError("no flutter boundary in this study (no group 'flutter')")
    if x is None:
        cols = [c for c in flutter_parameter_columns(df) if c != color_by]
        x = cols[0] if cols else None
    for col in [c for c in (x, color_by) if c is not None]:
        if col not in df.columns:
            raise KeyError(f"no column {col!r} in the flutter table; have: {list(df.columns)}")
    fig, axes = _axes_list(ax, 3, (7.0, 8.0))
    ax_speed, ax_ratio, ax_freq = axes
    groups = [(None, np.ones(len(df), bool))]
    if color_by is not None:
        groups = [(v, (df[color_by] == v).to_numpy()) for v in sorted(df[color_by].unique())]

    def arr(name: str, sel: np.ndarray) -> np.ndarray | None:
        return np.asarray(df[name], dtype=float)[sel] if name in df.columns else None

    for g, (value, sel) in enumerate(groups):
        xs = (np.asarray(df[x], dtype=float) if x is not None
              else np.arange(len(df), dtype=float))[sel]
        order = np.argsort(xs, kind="stable")
        xs = xs[order]
        color = f"C{g % 10}"
        tag = "" if value is None else f" ({labels.param_text(color_by, value)})"

        def pick(name: str) -> np.ndarray | None:
            v = arr(name, sel)
            return None if v is None else v[order]

        def err(name: str) -> np.ndarray | None:
            e = _uncertainty(df, name)
            return None if e is None else e[sel][order]

        u, ul = pick("flutter_speed"), pick("linear_flutter_speed_pk")
        if u is not None:
            ax_speed.errorbar(xs, u, yerr=err("flutter_speed"), fmt="o-", ms=4, capsize=3,
                              color=color, label="nonlinear free wake (bracket)" + tag)
        if ul is not None:
            ax_speed.plot(xs, ul, "s--", ms=4, color="black" if value is None else color,
                          mfc="none", label="linear p-k flutter speed" + tag)
        div = pick("divergence_speed")
        if div is not None and np.isfinite(div).any():
            ax_speed.errorbar(xs, div, yerr=err("divergence_speed"), fmt="v", ms=6, capsize=3,
                              color="tab:red", label="nonlinear free wake: divergence" + tag)
        dl = pick("linear_divergence_speed")
        if dl is not None and np.isfinite(dl).any():
            ax_speed.plot(xs, dl, ":", lw=1.6, color="tab:red",
                          label="linear divergence speed" + tag)
        if u is not None and ul is not None:
            e = err("flutter_speed")
            ax_ratio.errorbar(xs, 100.0 * (u / ul - 1.0),
                              yerr=None if e is None else 100.0 * e / ul, fmt="o-", ms=4,
                              capsize=3, color=color, label="flutter speed" + tag)
        f, fl = pick("flutter_frequency_hz"), pick("linear_flutter_frequency_hz_pk")
        if f is not None:
            ax_freq.errorbar(xs, f, yerr=err("flutter_frequency_hz"), fmt="o-", ms=4,
                             capsize=3, color=color, label="nonlinear free wake" + tag)
        if fl is not None:
            ax_freq.plot(xs, fl, "s--", ms=4, color="black" if value is None else color,
                         mfc="none", label="linear p-k" + tag)
    ax_ratio.axhline(0.0, color="black", lw=0.8)
    ax_speed.set_ylabel("onset speed [m/s]")
    ax_ratio.set_ylabel("nonlinear / linear − 1 [%]")
    ax_freq.set_ylabel("flutter frequency f_F [Hz]")
    for a in axes:
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize="small")
    axes[-1].set_xlabel(labels.axis_label(str(x)) if x is not None else "boundary point")
    if ax is None:
        fig.suptitle("Flutter boundary: nonlinear free wake against linear theory",
                     fontsize="medium")
    return _finish(fig, out)


def _study_column(df: "pd.DataFrame", col: str,
                  units: Mapping[str, str] | None = None) -> tuple[np.ndarray, str]:
    """(values, axis label) of a study column; angles stored in rad are shown in degrees."""
    units = units if units is not None else df.attrs.get("units", {})
    values = np.asarray(df[col], dtype=float)
    unit = units.get(col)
    sym = labels.column_symbol(str(col))
    if not unit:  # no units attribute (swept keys carry none): the key's own unit
        guessed = labels.param_symbol_unit(str(col))[1]
        return values, (f"{sym} [{guessed}]" if guessed else sym)
    if unit == "rad":
        return np.degrees(values), f"{sym} [deg]"
    if unit == "rad/s":
        return np.degrees(values), f"{sym} [deg/s]"
    return values, (f"{sym} [{unit}]" if unit not in ("", "1") else sym)


MAX_GROUPS = 8


def default_groups(df: "pd.DataFrame", x: str, max_groups: int = MAX_GROUPS) -> list[str]:
    """The columns whose combinations make separate series in a scatter against ``x``: the
    motion type, the equilibrium angle and the free degrees of freedom first (prescribed and
    aeroelastic cases, or different α_e, never pool), then the study's other swept keys
    (attribute ``swept_keys``), each kept only when it splits the series further and the
    series stay at most ``max_groups`` (a ``list`` of explicit cases sets many keys at once,
    which would make a series per case)."""
    declared = df.attrs.get("swept_keys", "")
    keys = ["motion.type", "section.equilibrium.alpha_deg", "motion.free"]
    keys += [k for k in (declared.split(",") if isinstance(declared, str) else []) if k]
    out: list[str] = []
    groups = 1
    for k in keys:
        if k == x or k in out or k not in df.columns or df[k].nunique(dropna=True) < 2:
            continue
        n = len(df[out + [k]].astype(str).drop_duplicates())
        if n == groups or n > max_groups:
            continue  # splits nothing further, or too finely
        out.append(k)
        groups = n
    return out


def plot_scatter(study: "pd.DataFrame | PathLike", x: str, y: str | Sequence[str],
                 color_by: str | None = None, group_by: str | Sequence[str] | None = None,
                 ax: AxesArg = None, out: PathLike | None = None) -> Figure:
    """A parameter-metric scatter of any sweep: column(s) ``y`` against column ``x`` of the
    study index, one point per case (completed o, diverged x; failed and interrupted cases left
    out). Points are grouped into one series per combination of ``group_by`` (default
    :func:`default_groups`: the study's other factors, motion type, α_e; ``[]`` pools them),
    joined by a line in x, legend by their values; or coloured by the numeric column
    ``color_by`` (colour bar). ``y`` may be a list: one panel each (``ax``: as many axes).
    Axis labels name the quantity and its unit (angles in rad drawn in degrees)."""
    from .study import load_study

    df = _study_frame(study, load_study)
    ys = [y] if isinstance(y, str) else list(y)
    groups = (default_groups(df, x) if group_by is None else
              [group_by] if isinstance(group_by, str) else list(group_by))
    if color_by is not None:
        groups = []
    for col in [x] + ys + ([color_by] if color_by else []) + groups:
        if col not in df.columns:
            raise KeyError(f"no column {col!r} in the study index; have: {list(df.columns)}")
    units = dict(df.attrs.get("units", {}))
    status = df["status"].astype(str) if "status" in df.columns else None
    keep = (status.isin(["completed", "diverged"]).to_numpy() if status is not None
            else np.ones(len(df), bool))
    legend_fig = None
    if ax is None:
        ncols = 1 if len(ys) == 1 else (2 if len(ys) <= 4 else 3)
        nrows = -(-len(ys) // ncols)
        width = 3.6 * ncols + 2.2 * (ncols == 1)
        fig = Figure(figsize=(width + 3.2 * bool(groups), 3.0 * nrows + 1.2 * (nrows == 1)),
                     layout="constrained")
        panels_fig = fig
        if groups:  # the legend in a column of its own, beside the panels
            panels_fig, legend_fig = fig.subfigures(1, 2, width_ratios=[width, 3.2])
        axes = list(panels_fig.subplots(nrows, ncols, squeeze=False).ravel())
    else:
        axes = [ax] if isinstance(ax, Axes) else list(ax)
        if len(axes) < len(ys):
            raise ValueError(f"ax: {len(ys)} panels, got {len(axes)} axes")
        fig = axes[0].figure
    xs, xlabel = _study_column(df, x, units)
    if groups:
        combos = df[groups].astype(str).agg("\x1f".join, axis=1).to_numpy()
        order = list(dict.fromkeys(combos))
    else:
        combos, order = np.array([""] * len(df)), [""]
    for panel, col in zip(axes, ys):
        yv, ylabel = _study_column(df, col, units)
        if color_by is not None:
            cv, clabel = _study_column(df, color_by, units)
            sc = panel.scatter(xs[keep], yv[keep], c=cv[keep], cmap="viridis", s=22)
            _colorbar(fig, panel, sc, clabel)
        else:
            for g, combo in enumerate(order):
                in_group = (combos == combo) & keep
                if not in_group.any():
                    continue
                first = np.flatnonzero(combos == combo)[0]
                name = ", ".join(labels.param_text(k, df[k].iloc[first]) for k in groups)
                color = f"C{g % 10}"
                idx = np.flatnonzero(in_group)
                idx = idx[np.argsort(xs[idx], kind="stable")]
                if len(order) > 1 and len(idx) > 1:
                    panel.plot(xs[idx], yv[idx], "-", lw=0.8, color=color, alpha=0.5)
                for st, marker in (("completed", "o"), ("diverged", "x")):
                    sel = in_group & ((status == st).to_numpy() if status is not None
                                      else st == "completed")
                    if sel.any():
                        label = f"{name}: {st} ({sel.sum()})" if name else f"{st} ({sel.sum()})"
                        panel.scatter(xs[sel], yv[sel], marker=marker, s=22, color=color,
                                      label=label)
            handles, names = panel.get_legend_handles_labels()
            if panel is axes[0] and handles:
                if legend_fig is not None:
                    legend_fig.legend(handles, names, fontsize="x-small", loc="upper left",
                                      title=", ".join(labels.column_symbol(k) for k in groups),
                                      title_fontsize="small")
                else:
                    panel.legend(fontsize="x-small" if groups else "small")
        panel.set_xlabel(xlabel)
        panel.set_ylabel(ylabel)
        panel.grid(True, alpha=0.3)
    for panel in axes[len(ys):]:
        panel.set_visible(False)
    return _finish(fig, out)


def gust_peaks(case: Any) -> dict[str, float]:
    """Peaks of a gust case: its free-wake (or flat-wake) histories' max |Fn| [N/m] and
    max |Hz − H_ze| [m], and the built-in linear reference's ``linear.gust_peak_lift`` and
    ``linear.gust_peak_Hz`` (Duhamel integrals of Küssner and Wagner; NaN when absent)."""
    if isinstance(case, (str, os.PathLike)):
        case = load_case(case)
    p = case_params(case)
    hz_e = p.get("section.equilibrium.Hz")
    hz_e = float(hz_e) if hz_e is not None else float(p.get("motion.initial.Hz") or 0.0)
    attrs = getattr(case, "attrs", {})
    nan = float("nan")
    return {
        "length": float(p.get("gust.length")),
        "Fn": float(np.nanmax(np.abs(column(case, "Fn")))),
        "Hz": float(np.nanmax(np.abs(column(case, "Hz") - hz_e))),
        "linear_Fn": float(attrs.get("linear.gust_peak_lift", nan)),
        "linear_Hz": float(attrs.get("linear.gust_peak_Hz", nan)),
    }


def plot_gust_envelope(cases: Cases, ax: AxesArg = None,
                       out: PathLike | None = None) -> Figure:
    """Gust envelope: peak |Fn| and peak |Hz| against the gust length L_g/l (log axis), one line
    per group of cases that differ in anything but gust.length (legend: the gust keys and
    whatever else varies), the simulation (markers, solid) beside the built-in linear
    reference (dashed, ``linear.gust_peak_*``). Cases without a gust are left out."""
    cases = [c for c in _as_cases(cases) if case_params(c).get("gust.type") not in (None, "none")]
    if not cases:
        raise ValueError("no gust case (gust.type none or absent in every case)")
    params = [case_params(c) for c in cases]
    keys = [k for k in legend_keys(params) if k not in ("gust.length", "solver.t_end")]
    groups: dict[tuple, list[Any]] = {}
    for c, p in zip(cases, params):
        groups.setdefault(tuple(str(p.get(k)) for k in keys), []).append(c)
    fig, axes = _axes_list(ax, 2, (7.0, 7.0))
    for n, (gkey, members) in enumerate(groups.items()):
        peaks = sorted((gust_peaks(c) for c in members), key=lambda d: d["length"])
        chord = float(case_params(members[0]).get("section.chord") or 1.0)
        x = np.array([d["length"] for d in peaks]) / chord
        p0 = case_params(members[0])
        name = ", ".join(labels.param_text(k, p0.get(k)) for k in keys) or f"gust {p0.get('gust.type')}"
        color = f"C{n % 10}"
        for a, var, unit in ((axes[0], "Fn", "N/m"), (axes[1], "Hz", "m")):
            a.plot(x, [d[var] for d in peaks], "o-", color=color, ms=4,
                   label=f"{p0.get('solver.wake')} wake, {name}")
            a.plot(x, [d["linear_" + var] for d in peaks], "--", color=color,
                   label=f"linear (Küssner/Wagner), {name}")
            a.set_xscale("log")
            a.set_xlabel("gust length L_g / l")
            a.grid(True, alpha=0.3, which="both")
    axes[0].set_ylabel("peak |F_n| [N/m]")
    axes[1].set_ylabel("peak |H_z − H_ze| [m]")
    axes[0].legend(fontsize="small")
    fig.suptitle("Gust envelope: " + (headline(params[0], exclude=set(keys)) or "gust cases"),
                 fontsize="medium")
    return _finish(fig, out)


# Markers of the bifurcation statuses: filled for a limit cycle, hollow otherwise.
_BIFURCATION_MARKERS = {"lco": "o", "aperiodic": "*", "decayed": "o", "not_settled": "s",
                        "diverged": "x", "failed": "x", "pending": "."}


def plot_bifurcation(bifurcation: "pd.DataFrame | PathLike", point: int | None = None,
                     ax: AxesArg = None, out: PathLike | None = None) -> Figure:
    """The bifurcation map of a study: the limit-cycle amplitude of alpha (half peak-to-peak,
    deg) against the continuation parameter, the up branch (solid, triangles up) and the down
    branch (dashed, triangles down) of each point, a marker per step's status (filled: a limit
    cycle; hollow: decayed, to rest or to a static equilibrium; x: diverged), the describing
    function's stable LCO amplitude (dotted) and the linear flutter speed (vertical line, exact
    p method, when the parameter is ``flow.u_inf``).

    ``bifurcation``: the DataFrame of :func:`wakesweep.load_bifurcation` or a study directory;
    ``point``: one point only (default: every point, one color each)."""
    from .study import load_bifurcation

    df = _study_frame(bifurcation, load_bifurcation)
    if df is None or len(df) == 0:
        raise LookupError("no bifurcation map in this study (no group 'bifurcation')")
    parameter = str(df.attrs.get("parameter", "parameter"))
    fig, (axis,) = _axes_list(ax, 1, (7.0, 4.5))
    points = sorted(df["point"].unique()) if point is None else [point]
    for k, p in enumerate(points):
        color = f"C{k % 10}"
        sel = df[df["point"] == p]
        tag = "" if len(points) == 1 else f" (point {p})"
        for branch, style, marker in (("up", "-", "^"), ("down", "--", "v")):
            b = sel[sel["branch"] == branch].sort_values("step")
            if len(b) == 0:
                continue
            x = np.asarray(b["parameter"], dtype=float)
            a = np.asarray(b["alpha_amplitude_deg"], dtype=float)
            axis.plot(x, a, style, color=color, lw=1.2, label=f"{branch} branch{tag}")
            for xi, ai, status in zip(x, a, b["status"]):
                m = _BIFURCATION_MARKERS.get(str(status), ".")
                filled = status in ("lco", "aperiodic")
                axis.plot([xi], [ai], marker if m == "o" else m, color=color, ms=6,
                          mfc=color if filled else "none")
        df_line = sel[sel["branch"] == sel["branch"].iloc[0]].sort_values("parameter")
        if "linear_lco_amplitude_deg" in df_line.columns:
            lco = np.asarray(df_line["linear_lco_amplitude_deg"], dtype=float)
            if np.isfinite(lco).any():
                axis.plot(np.asarray(df_line["parameter"], dtype=float), lco, "d:", ms=5, color="black"
                          if len(points) == 1 else color, lw=1.6,
                          label="describing function" + tag)
        if parameter == "flow.u_inf" and "linear_flutter_speed_p" in sel.columns:
            uf = float(sel["linear_flutter_speed_p"].iloc[0])
            if np.isfinite(uf):
                axis.axvline(uf, color="gray", lw=1.0, ls="-.",
                             label=f"linear flutter speed {uf:.4g} m/s" + tag)
    axis.set_xlabel(labels.axis_label(parameter))
    axis.set_ylabel(r"LCO amplitude of $\alpha$ [deg]")
    axis.set_ylim(bottom=0.0)
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=8)
    return _finish(fig, out)
