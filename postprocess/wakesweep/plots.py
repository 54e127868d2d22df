"""The paper's figures and the study plots, with matplotlib's object API (no pyplot, so no
display and no global state: figures render through Agg when saved).

Every function returns the ``matplotlib.figure.Figure`` it drew and, when ``out`` is given,
saves it there (PNG by the file's suffix, ``dpi`` 150).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from . import labels, theory
from .case import WakeSnapshot, case_params, column, load_case, wake_snapshot

DPI = 150
# Paper's headline parameters, shown in titles when they do not vary between the cases.
_HEADLINE_KEYS = ("flow.u_inf", "motion.initial.alpha_deg", "motion.initial.Hx_dot",
                  "motion.initial.Hz_dot", "motion.free")


def _finish(fig: Figure, out):
    if out is not None:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI, bbox_inches="tight", pad_inches=0.1)
    return fig


def _as_cases(cases) -> list:
    if isinstance(cases, (str, os.PathLike)) or hasattr(cases, "attrs"):
        cases = [cases]
    return [load_case(c) if isinstance(c, (str, os.PathLike)) else c for c in cases]


def _case_name(case) -> str:
    path = getattr(case, "path", None) or getattr(case, "encoding", {}).get("source", "")
    return Path(path).stem if path else "case"


def varying_keys(params_list) -> list:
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


def legend_keys(params_list) -> list:
    """The varying keys worth a legend: the paper's headline keys first, and a key left out
    when it equals one already kept in every case (e.g. α_e set to α0)."""
    keys = varying_keys(params_list)
    keys.sort(key=lambda k: _HEADLINE_KEYS.index(k) if k in _HEADLINE_KEYS else len(_HEADLINE_KEYS))
    kept = []
    for k in keys:
        if not any(all(p.get(k) == p.get(j) for p in params_list) for j in kept):
            kept.append(k)
    return kept


def _legend_labels(cases, label_by):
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


def headline(params, exclude=()) -> str:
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


def plot_histories(cases, variables=("Hz", "alpha"), label_by=None, relative=False,
                   title=None, out=None) -> Figure:
    """Time histories of one case or a set of cases (paper Figs. 4, 5, 7).

    One panel per variable (default H_z [m] and α [deg]; angles shown in degrees), one line per
    case, legend by the parameters that vary between the cases (or ``label_by``, a key or list
    of keys). ``relative=True`` plots the change from t = 0, e.g. the displacement from the
    equilibrium a case starts in (Fig. 7).
    """
    cases = _as_cases(cases)
    if not cases:
        raise ValueError("no case to plot")
    if isinstance(variables, str):
        variables = [v for v in variables.split(",") if v]
    names, auto_title = _legend_labels(cases, label_by)
    longest = max(len(n) for n in names) if len(cases) > 1 else 0
    fig = Figure(figsize=(min(6.5 + 0.065 * longest, 13.0), 2.6 * len(variables) + 0.6),
                 layout="constrained")
    axes = fig.subplots(len(variables), 1, sharex=True, squeeze=False)[:, 0]
    for ax, var in zip(axes, variables):
        for case, name in zip(cases, names):
            t = column(case, "time")
            if var not in case:
                raise KeyError(f"{_case_name(case)} has no history {var!r}")
            y = column(case, var).astype(float) * labels.history_factor(var)
            if relative and len(y):
                y = y - y[0]
            ax.plot(t, y, lw=1.2, label=name)
        ax.set_ylabel(labels.history_label(var, relative))
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    if len(cases) > 1 or names[0] != _case_name(cases[0]):
        axes[0].legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(title if title is not None else auto_title, fontsize="medium")
    return _finish(fig, out)


def plot_wake(snapshot, t=None, clip_percentile=98.0, ax=None, title=None, out=None) -> Figure:
    """A wake snapshot (paper Figs. 6, 8, 9): vortices coloured by their circulation with a
    diverging colormap centred at 0 (red counter-clockwise, blue clockwise), and the plate as a
    segment of chord l through the midchord at the angle of that time.

    ``snapshot``: a :class:`WakeSnapshot`, or a case / case file, with ``t`` the time wanted
    (nearest stored snapshot; None = the last). The colour scale is symmetric, ±the
    ``clip_percentile`` of |Γ| (the starting vortex would otherwise wash out the rest); the
    colour bar is extended where it clips.
    """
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
    vmax = float(np.percentile(np.abs(gamma), clip_percentile)) if len(gamma) else 1.0
    if not vmax > 0:
        vmax = float(np.max(np.abs(gamma), initial=0.0)) or 1.0
    norm = Normalize(vmin=-vmax, vmax=vmax)
    sc = ax.scatter(snapshot.x, snapshot.z, c=gamma, cmap="RdBu_r", norm=norm, s=9,
                    edgecolors="none")
    clipped = np.max(np.abs(gamma), initial=0.0) > vmax
    wide = (xlim[1] - xlim[0]) > 2.5 * (zlim[1] - zlim[0])
    cbar = fig.colorbar(sc, ax=ax, extend="both" if clipped else "neither",
                        orientation="horizontal" if wide else "vertical",
                        shrink=0.5 if wide else 0.9, aspect=40 if wide else 20)
    cbar.set_label("vortex circulation Γ [m²/s] (counter-clockwise +)")
    ax.plot([xl, xt], [zl, zt], color="black", lw=2.5, solid_capstyle="butt", label="plate")
    ax.plot([snapshot.Hx], [snapshot.Hz], "o", color="black", ms=3)
    ax.set_xlim(*xlim)
    ax.set_ylim(*zlim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.grid(True, alpha=0.3)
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


def wagner_response(case, load="Fn"):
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


def plot_wagner(cases, label_by=None, loads=("Fn", "Fn_rk"), exact=True, jones=True,
                out=None) -> Figure:
    """The Wagner comparison (paper Fig. 3): the normal force of sudden-start cases,
    Fn/(ρ π l U² α), against s = 2Ut/l, with the exact Wagner function (computed here from
    C(p) = K1/(K0+K1), see :func:`wakesweep.theory.wagner_exact`) and R. T. Jones'
    approximation. ``loads``: which load histories to draw per case (``Fn`` and its RK step
    mean ``Fn_rk`` by default; a discrete-vortex run starts from 0, not from Wagner's 1/2, so
    compare from s ≈ 1 on)."""
    cases = _as_cases(cases)
    if isinstance(loads, str):
        loads = [v for v in loads.split(",") if v]
    names, auto_title = _legend_labels(cases, label_by)
    if len(cases) == 1:
        p = case_params(cases[0])
        names = [f"{p.get('solver.wake')} wake, dt = {labels.format_value(p.get('solver.dt'))} s"]
    fig = Figure(figsize=(7.0, 4.4), layout="constrained")
    ax = fig.add_subplot()
    s_max = 0.0
    markers = {"Fn": "o-", "Fn_rk": "^:"}
    for n, (case, name) in enumerate(zip(cases, names)):
        for load in loads:
            s, ratio = wagner_response(case, load)
            s_max = max(s_max, float(np.max(s, initial=0.0)))
            ax.plot(s, ratio, markers.get(load, "o-"), ms=3, lw=1.2, color=f"C{n}", zorder=3,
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


def _study_frame(obj, loader):
    if isinstance(obj, (str, os.PathLike)):
        return loader(obj)
    return obj


# Result columns of the flutter table; everything else is a swept parameter.
_FLUTTER_RESULTS = ("flutter_speed", "flutter_frequency_hz", "linear_flutter_speed",
                    "linear_flutter_frequency_hz", "ratio")


def flutter_parameter_columns(df) -> list:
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


def _uncertainty(df, base):
    """Half-width of the bracket of a flutter result, whichever way the index names it."""
    for name in (f"{base}_uncertainty", f"{base}_unc", f"{base}_error", f"{base}_err"):
        if name in df.columns:
            return np.asarray(df[name], dtype=float)
    lo = [c for c in (f"{base}_lo", f"{base}_low", f"{base}_min") if c in df.columns]
    hi = [c for c in (f"{base}_hi", f"{base}_high", f"{base}_max") if c in df.columns]
    if lo and hi:
        return 0.5 * (np.asarray(df[hi[0]], float) - np.asarray(df[lo[0]], float))
    return None


def plot_flutter_map(flutter, x=None, out=None) -> Figure:
    """The flutter map: flutter speed [m/s] and frequency [Hz] from the nonlinear free-wake
    runs (error bars: the bracket) and from linear p-k theory, against a swept parameter
    (``x``; default the first parameter column; the point number when nothing is swept).
    ``flutter``: the DataFrame of :func:`wakesweep.load_flutter` or a study directory."""
    from .study import load_flutter

    df = _study_frame(flutter, load_flutter)
    if df is None or len(df) == 0:
        raise LookupError("no flutter boundary in this study (no group 'flutter')")
    if x is None:
        cols = flutter_parameter_columns(df)
        x = cols[0] if cols else None
    xs = np.asarray(df[x], dtype=float) if x is not None else np.arange(len(df), dtype=float)
    order = np.argsort(xs, kind="stable")
    xs = xs[order]
    fig = Figure(figsize=(7.0, 6.0), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, base, ylabel in ((axes[0], "flutter_speed", "flutter speed u_F [m/s]"),
                             (axes[1], "flutter_frequency_hz", "flutter frequency f_F [Hz]")):
        if base in df.columns:
            y = np.asarray(df[base], dtype=float)[order]
            err = _uncertainty(df, base)
            ax.errorbar(xs, y, yerr=None if err is None else err[order], fmt="o-", ms=4,
                        capsize=3, label="nonlinear free wake (bracket)")
        lin = f"linear_{base}"
        if lin in df.columns:
            ax.plot(xs, np.asarray(df[lin], dtype=float)[order], "s--", ms=4, color="black",
                    label="linear theory (Theodorsen aerodynamics)")
        # Points whose onset is a static divergence (flutter_speed NaN there), and the linear
        # divergence speed, on the speed panel.
        if base == "flutter_speed" and "divergence_speed" in df.columns:
            div = np.asarray(df["divergence_speed"], dtype=float)[order]
            if np.isfinite(div).any():
                err = _uncertainty(df, "divergence_speed")
                ax.errorbar(xs, div, yerr=None if err is None else err[order], fmt="v",
                            ms=6, capsize=3, color="tab:red",
                            label="nonlinear free wake: divergence (bracket)")
                if "linear_divergence_speed" in df.columns:
                    ax.plot(xs, np.asarray(df["linear_divergence_speed"], dtype=float)[order],
                            ":", color="tab:red", label="linear divergence speed")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    axes[-1].set_xlabel(labels.axis_label(str(x)) if x is not None else "boundary point")
    fig.suptitle("Flutter boundary: nonlinear vs linear", fontsize="medium")
    return _finish(fig, out)


def _study_column(df, col, units=None):
    """(values, axis label) of a study column; angles stored in rad are shown in degrees."""
    units = units if units is not None else df.attrs.get("units", {})
    values = np.asarray(df[col], dtype=float)
    unit = units.get(col)
    if not unit:  # no units attribute (swept keys carry none): the key's own unit
        return values, labels.axis_label(str(col))
    if unit == "rad":
        return np.degrees(values), f"{labels.param_symbol_unit(str(col))[0]} [deg]"
    sym = labels.param_symbol_unit(str(col))[0]
    return values, (f"{sym} [{unit}]" if unit not in ("", "1") else sym)


def plot_scatter(study, x, y, color_by=None, out=None) -> Figure:
    """A parameter-metric scatter of any sweep: column(s) ``y`` against column ``x`` of the
    study index, one point per case (completed o, diverged x; failed and interrupted cases left
    out), or coloured by the column ``color_by``. ``y`` may be a list: one panel each.
    Units come from the index (angles in rad are drawn in degrees)."""
    from .study import load_study

    df = _study_frame(study, load_study)
    ys = [y] if isinstance(y, str) else list(y)
    for col in [x] + ys + ([color_by] if color_by else []):
        if col not in df.columns:
            raise KeyError(f"no column {col!r} in the study index; have: {list(df.columns)}")
    units = dict(df.attrs.get("units", {}))
    status = df["status"].astype(str) if "status" in df.columns else None
    ncols = 1 if len(ys) == 1 else (2 if len(ys) <= 4 else 3)
    nrows = -(-len(ys) // ncols)
    fig = Figure(figsize=(3.6 * ncols + 2.2 * (ncols == 1), 3.0 * nrows + 1.2 * (nrows == 1)),
                 layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    xs, xlabel = _study_column(df, x, units)
    for ax, col in zip(axes, ys):
        yv, ylabel = _study_column(df, col, units)
        if color_by is not None:
            keep = (status.isin(["completed", "diverged"]).to_numpy() if status is not None
                    else np.ones(len(df), bool))
            cv, clabel = _study_column(df, color_by, units)
            sc = ax.scatter(xs[keep], yv[keep], c=cv[keep], cmap="viridis", s=22)
            fig.colorbar(sc, ax=ax).set_label(clabel)
        elif status is not None:
            for st, marker in (("completed", "o"), ("diverged", "x")):
                sel = (status == st).to_numpy()
                if sel.any():
                    ax.scatter(xs[sel], yv[sel], marker=marker, s=22, label=f"{st} ({sel.sum()})")
            if ax is axes[0]:
                ax.legend(fontsize="small")
        else:
            ax.scatter(xs, yv, s=22)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    for ax in axes[len(ys):]:
        ax.set_visible(False)
    return _finish(fig, out)
