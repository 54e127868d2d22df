"""The standard figures of a study directory (``python3 -m wakesweep report DIR``)."""

from __future__ import annotations

import html
import os
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from . import plots
from .case import case_params, load_case, wake_times
from .study import case_files, load_bifurcation, load_flutter, load_study

MAX_HISTORY_FIGURES = 8
MAX_LINES = 6
MAX_WAKE_FIGURES = 4
MAX_SCATTER_FIGURES = 4
MAX_SCATTER_PANELS = 9
# Keys that define a scenario of the paper (one figure each); the other varying keys become
# the lines of that figure (Fig. 4: no pitch, lines by u∞ and α0; Fig. 5: with pitch;
# Fig. 7: an impulse in Ḣ_x or Ḣ_z).
SCENARIO_KEYS = ("motion.type", "motion.free", "motion.initial.Hx_dot", "motion.initial.Hz_dot",
                 "motion.initial.alpha_dot_deg", "solver.wake")
# Study-index columns that are bookkeeping, never a metric or a swept parameter.
_BOOKKEEPING = {"index", "case", "id", "case_id", "hash", "case_hash", "status", "message",
                "wall_time", "wall_time_s", "steps", "rank", "worker"}


Log = Callable[..., Any]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_")[:60] or "case"


def is_sudden_start(params: Mapping[str, Any]) -> bool:
    """A prescribed motion at a constant, non-zero angle: the Wagner problem (Fig. 3)."""
    return (params.get("motion.type") == "prescribed"
            and not params.get("motion.pitch.amplitude_deg")
            and not params.get("motion.plunge.amplitude")
            and bool(params.get("motion.initial.alpha_deg")))


def _free_dofs(params: Mapping[str, Any]) -> str:
    return str(params.get("motion.free") or "")


def _scenario_name(params: Mapping[str, Any]) -> str:
    parts = ["pitch" if "alpha" in _free_dofs(params) else "no_pitch"]
    for key, name in (("motion.initial.Hx_dot", "Hx_dot"), ("motion.initial.Hz_dot", "Hz_dot"),
                      ("motion.initial.alpha_dot_deg", "alpha_dot")):
        if params.get(key):
            parts.append(f"{name}_{params[key]:g}")
    if params.get("solver.wake") not in (None, "free"):
        parts.append(f"{params['solver.wake']}_wake")
    return "_".join(parts)


def _wake_preference(params: Mapping[str, Any]) -> tuple[float, float, float]:
    """Sort key of the case whose wake a scenario shows: the largest α0 (the strongest starting
    vortex, paper Fig. 6 at α0 = 10°), then the lowest u∞, then the shortest run (a case
    written for its wake figure ends at the figure's time)."""
    def num(key, default):
        v = params.get(key)
        return float(v) if isinstance(v, (int, float)) else default

    return (-num("motion.initial.alpha_deg", 0.0), num("flow.u_inf", 0.0),
            num("solver.t_end", 0.0))


def _subsample(items: Sequence[Any], n: int) -> list[Any]:
    if len(items) <= n:
        return list(items)
    idx = np.unique(np.round(np.linspace(0, len(items) - 1, n)).astype(int))
    return [items[i] for i in idx]


_PARAM_PREFIXES = ("section.", "flow.", "motion.", "solver.", "output.")


def _metric_columns(df: Any, swept: Sequence[str]) -> list[str]:
    """Numeric per-case results of the index (not bookkeeping, not parameters), that vary."""
    metrics = []
    for col in df.columns:
        name = str(col)
        if name in _BOOKKEEPING or name in swept or name.startswith(_PARAM_PREFIXES):
            continue
        if df[col].dtype.kind not in "fiu":
            continue
        vals = np.asarray(df[col], dtype=float)
        vals = vals[np.isfinite(vals)]
        if len(vals) < 2 or np.max(vals) == np.min(vals):
            continue
        metrics.append(name)
    return metrics


def swept_columns(df: Any) -> list[str]:
    """Numeric index columns that are case parameters swept over the study: the index's
    `swept_keys` attribute when it has one, else the dotted parameter columns; an axis has 3 or
    more distinct values, or 2 taken equally often (as a grid or zip makes them): a key that a
    `list` of explicit cases sets in one of them, such as an initial velocity, is no axis."""
    declared = df.attrs.get("swept_keys")
    if isinstance(declared, str) and declared.strip():
        candidates = [k.strip() for k in declared.split(",") if k.strip() in df.columns]
    else:
        candidates = [str(c) for c in df.columns
                      if str(c) not in _BOOKKEEPING and str(c).startswith(_PARAM_PREFIXES)]
    def is_axis(col):
        if df[col].dtype.kind not in "fiu":
            return False
        counts = df[col].value_counts(dropna=True)
        return len(counts) >= 3 or (len(counts) == 2 and counts.iloc[0] == counts.iloc[1])

    return [k for k in candidates if is_axis(k)]


def write_report(directory: str | os.PathLike[str], out_dir: str | os.PathLike[str] | None = None,
                 log: Log = print, xdmf: bool = True, animation: bool = True) -> list[Path]:
    """Write the standard figures of a study into DIR/figures/ (or ``out_dir``); returns the
    list of files written. What applies is drawn:

    - ``wagner.png``: sudden-start cases against Wagner's function (Fig. 3);
    - ``histories_<n>_<scenario>.png``: aeroelastic cases grouped by scenario (no pitch, with
      pitch, impulse; Figs. 4, 5, 7), lines by the parameters that vary inside the group;
    - ``wake_<case>.png``: the last wake snapshot of one case per scenario, the one with the
      largest α0, then lowest u∞, then shortest run (Figs. 6, 8, 9);
    - ``flutter_map.png``: the flutter boundary, nonlinear vs linear, when the study has one;
    - ``bifurcation.png``: the bifurcation map (up and down branches, describing function),
      when the study has one;
    - ``scatter_<parameter>.png``: the per-case metrics of the index (steady and peak values,
      damping, frequencies, ...) against each sweep axis (see swept_columns), one series per
      combination of the study's other factors;
    - ``wake_<case>.gif``: the wake animation of the first of those cases (``animation``);
    - ``xdmf/<id>.xmf``: a ParaView/VisIt sidecar of every case file with wake snapshots
      (``xdmf``; they read ``DIR/cases/<id>.h5`` by relative path);
    - ``index.html``: one self-contained page: the case statuses, the summary table, every
      figure (relative links), the flutter table, the sidecars; and ``index.md``.

    Returns the figures written (PNG and GIF).
    """
    directory = Path(directory)
    out_dir = Path(out_dir) if out_dir is not None else directory / "figures"
    out_dir.mkdir(parents=True, exist_ok=True)
    df = load_study(directory)
    written = []

    def save(fig_fn, name, *args, **kwargs):
        path = out_dir / name
        try:
            fig_fn(*args, out=path, **kwargs)
        except (LookupError, ValueError, KeyError) as err:
            log(f"skipped {name}: {err}")
            return
        written.append(path)
        log(f"wrote {path}")

    files = case_files(directory, df)
    skipped = _missing_cases(Path(directory), df)  # (case, why) for every case left out
    cases = {}
    for path in files:
        try:
            cases[path] = case_params(path)
        except (OSError, ValueError) as err:
            skipped.append((Path(path).stem, f"unreadable case file ({err})"))

    def why_not(path):
        """None when the case can be drawn, else why not."""
        try:
            with h5py.File(path, "r") as f:
                status = f.attrs.get("status", b"")
                status = status.decode() if isinstance(status, bytes) else str(status)
                status = status.rstrip("\x00")
                if status not in ("completed", "diverged"):
                    message = f.attrs.get("message", b"")
                    message = message.decode() if isinstance(message, bytes) else str(message)
                    return f"status {status or '(none)'}" + (f": {message}" if message else "")
                if len(f["time"]) <= 1:
                    return "fewer than two time samples"
                return None
        except (OSError, KeyError) as err:
            return f"truncated or not a case file ({err})"

    good = []
    for p in cases:
        reason = why_not(p)
        if reason is None:
            good.append(p)
        else:
            skipped.append((Path(p).stem, reason))
    for case, reason in skipped:
        log(f"skipped case {case}: {reason}")

    # Fig. 3: the Wagner problem.
    sudden = [p for p in good if is_sudden_start(cases[p])]
    if sudden:
        save(plots.plot_wagner, "wagner.png", [load_case(p) for p in _subsample(sudden, MAX_LINES)],
             loads=("Fn",) if len(sudden) > 1 else ("Fn", "Fn_rk"))

    # Figs. 4, 5, 7: histories by scenario.
    groups = {}
    for p in good:
        if cases[p].get("motion.type") != "aeroelastic":
            continue
        key = tuple(str(cases[p].get(k)) for k in SCENARIO_KEYS)
        groups.setdefault(key, []).append(p)
    wake_cases = []
    for n, members in enumerate(list(groups.values())[:MAX_HISTORY_FIGURES], start=1):
        params = cases[members[0]]
        variables = ["Hz", "alpha"] if "alpha" in _free_dofs(params) else ["Hz"]
        impulse = any(params.get(k) for k in SCENARIO_KEYS[2:5])
        chosen = _subsample(members, MAX_LINES)
        save(plots.plot_histories, f"histories_{n}_{_slug(_scenario_name(params))}.png",
             [load_case(p) for p in chosen], variables=variables, relative=impulse)
        wake_cases.append(min(members, key=lambda p: _wake_preference(cases[p])))

    # Figs. 6, 8, 9: wake snapshots (one case per scenario; a sudden start when nothing else).
    if not wake_cases and sudden:
        wake_cases = [sudden[0]]
    for p in wake_cases[:MAX_WAKE_FIGURES]:
        if len(wake_times(p)):
            save(plots.plot_wake, f"wake_{_slug(Path(p).stem)}.png", p)
    animated = [p for p in wake_cases if len(wake_times(p)) > 1][:1]
    if animation and animated:
        from .animate import animate_wake

        name = f"wake_{_slug(Path(animated[0]).stem)}.gif"
        try:
            animate_wake(animated[0], out_dir / name, max_frames=60)
            written.append(out_dir / name)
            log(f"wrote {out_dir / name}")
        except (LookupError, ValueError, OSError) as err:
            log(f"skipped {name}: {err}")

    # Gust envelope: peaks against gust length, the linear reference beside.
    gusts = [p for p in good if cases[p].get("gust.type") not in (None, "none")]
    if gusts:
        save(plots.plot_gust_envelope, "gust_envelope.png", [load_case(p) for p in gusts])

    # The flutter boundary.
    flutter = load_flutter(directory)
    if flutter is not None and len(flutter):
        save(plots.plot_flutter_map, "flutter_map.png", flutter)
    # The bifurcation map.
    bifurcation = load_bifurcation(directory)
    if bifurcation is not None and len(bifurcation):
        save(plots.plot_bifurcation, "bifurcation.png", bifurcation)

    # Metrics against each swept parameter: one figure per parameter, a panel per metric.
    swept = swept_columns(df)
    metrics = _pick_metrics(_metric_columns(df, swept))[:MAX_SCATTER_PANELS]
    if metrics:
        for param in swept[:MAX_SCATTER_FIGURES]:
            save(plots.plot_scatter, f"scatter_{_slug(param)}.png", df, param, metrics)
    sidecars: list[Path] = []
    if xdmf:
        from .paraview import write_xdmf

        for p in good:
            try:
                sidecars.append(write_xdmf(p, out_dir / "xdmf" / f"{Path(p).stem}.xmf"))
            except (LookupError, ValueError, OSError):
                continue  # no snapshot with vortices
        if sidecars:
            log(f"wrote {len(sidecars)} XDMF sidecars in {out_dir / 'xdmf'}")
    # Figures put into the folder by other commands (e.g. `plot flutter` of another study)
    # are shown too, after this report's own.
    own = {p.name for p in written}
    extra = sorted(p for p in out_dir.iterdir()
                   if p.suffix in (".png", ".gif", ".svg") and p.name not in own
                   and ".part" not in p.name)
    _write_index(out_dir, list(written) + extra)
    _write_html(out_dir, directory, df, flutter, list(written) + extra, sidecars)
    log(f"wrote {out_dir / 'index.html'}")
    return written


def _missing_cases(directory: Path, df: Any) -> list[tuple[str, str]]:
    """(id, why) for the index rows without a case file: pending, or failed before writing."""
    if df is None or "id" not in df.columns:
        return []
    out = []
    status = df["status"].astype(str) if "status" in df.columns else None
    message = df["message"].astype(str) if "message" in df.columns else None
    for i, cid in enumerate(df["id"].astype(str)):
        if (directory / "cases" / f"{cid}.h5").exists():
            continue
        why = "no case file"
        if status is not None:
            why += f" (status {status.iloc[i]}"
            if message is not None and message.iloc[i] not in ("", "nan"):
                why += f": {message.iloc[i]}"
            why += ")"
        out.append((cid, why))
    return out


def _pick_metrics(metrics: Sequence[str]) -> list[str]:
    """The index metrics in the order they are worth a panel: steady values, peaks, damping,
    frequencies, linear theory, then the rest; lag (Hx) metrics after plunge and pitch ones,
    since lag barely moves unless excited (paper Sec. V.C)."""
    rank = ("steady", "peak", "damping", "frequency", "linear", "final")

    def score(name):
        lag = name.startswith("Hx")
        for i, word in enumerate(rank):
            if word in name:
                return (lag, i)
        return (lag, len(rank))

    return sorted(metrics, key=score)


def _write_index(out_dir: Path, written: Sequence[Path]) -> None:
    lines = ["# wakesweep report", "", "The same page as HTML: [index.html](index.html).", ""]
    lines += [f"![{p.stem}]({p.name})" for p in written]
    (out_dir / "index.md").write_text("\n".join(lines) + "\n")


MAX_TABLE_ROWS = 2000


def _cell(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        return "" if not np.isfinite(value) else f"{float(value):.6g}"
    return html.escape(str(value))


def _table(df: Any, units: Mapping[str, str], caption: str, max_rows: int) -> str:
    head = "".join(f"<th>{html.escape(str(c))}"
                   + (f"<br><small>[{html.escape(units[c])}]</small>"
                      if units.get(c) not in (None, "", "1") else "")
                   + "</th>" for c in df.columns)
    rows = []
    for _, row in df.head(max_rows).iterrows():
        cls = f' class="{html.escape(str(row["status"]))}"' if "status" in df.columns else ""
        rows.append(f"<tr{cls}>" + "".join(f"<td>{_cell(v)}</td>" for v in row) + "</tr>")
    more = (f"<p>{len(df) - max_rows} more rows in summary.csv.</p>"
            if len(df) > max_rows else "")
    return (f"<table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(rows)}</tbody></table>{more}")


def _write_html(out_dir: Path, directory: Path, df: Any, flutter: Any,
                written: Sequence[Path], sidecars: Sequence[Path]) -> Path:
    """DIR/figures/index.html: self-contained (inline style, figures by relative links)."""
    title = str(df.attrs.get("study") or directory.name)
    parts = [f"<h1>wakesweep study {html.escape(title)}</h1>"]
    meta = [(k, df.attrs.get(k)) for k in ("description", "study_file", "wakesweep_build",
                                           "history", "source") if df.attrs.get(k)]
    if meta:
        parts.append("<dl>" + "".join(f"<dt>{html.escape(k)}</dt><dd>{html.escape(str(v))}</dd>"
                                      for k, v in meta) + "</dl>")
    if "status" in df.columns:
        counts = df["status"].astype(str).value_counts()
        parts.append("<h2>Statuses</h2><table id=\"statuses\"><tr><th>status</th><th>cases"
                     "</th></tr>" + "".join(f"<tr class=\"{html.escape(k)}\"><td>{html.escape(k)}"
                                             f"</td><td>{int(v)}</td></tr>"
                                             for k, v in counts.items())
                     + f"<tr><td>total</td><td>{len(df)}</td></tr></table>")
    parts.append("<h2>Figures</h2>")
    for p in written:
        rel = os.path.relpath(p, out_dir)
        parts.append(f"<figure><a href=\"{html.escape(rel)}\"><img src=\"{html.escape(rel)}\" "
                     f"alt=\"{html.escape(p.stem)}\"></a><figcaption>{html.escape(p.name)}"
                     "</figcaption></figure>")
    if flutter is not None and len(flutter):
        parts.append("<h2>Flutter boundary</h2>")
        parts.append(_table(flutter, flutter.attrs.get("units", {}),
                            "group flutter of study.h5 (one row per point)", MAX_TABLE_ROWS))
    parts.append("<h2>Summary</h2>")
    parts.append(_table(df, df.attrs.get("units", {}), "the study index (summary.csv), one "
                        "row per case", MAX_TABLE_ROWS))
    if sidecars:
        parts.append("<h2>ParaView</h2><p>XDMF sidecars of the case files (File &gt; Open, "
                     "<em>Xdmf3 Reader</em>): the wake snapshots as points with "
                     "<code>gamma</code>, and the plate.</p><ul>"
                     + "".join(f"<li><a href=\"{html.escape(os.path.relpath(p, out_dir))}\">"
                               f"{html.escape(p.name)}</a></li>" for p in sidecars) + "</ul>")
    style = ("body{font-family:sans-serif;margin:1.5em;max-width:110em}"
             "table{border-collapse:collapse;font-size:small;margin:0.5em 0}"
             "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
             "caption{text-align:left;font-style:italic}"
             "tr.failed td{background:#fdd}tr.diverged td{background:#ffe9c6}"
             "tr.interrupted td{background:#eee}"
             "figure{display:inline-block;margin:0.5em}img{max-width:48em;border:1px solid #ddd}")
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>wakesweep: {html.escape(title)}</title><style>{style}</style></head>"
            "<body>\n" + "\n".join(parts) + "\n</body></html>\n")
    out = out_dir / "index.html"
    part = out.with_name("index.html.part")
    part.write_text(page, encoding="utf-8")
    part.replace(out)
    return out
