"""``python3 -m wakesweep plot KIND PATHS... -o OUT.png``, ``... animate CASE.h5 -o wake.gif``,
``... xdmf CASE.h5...`` and ``... report DIR`` (also installed as the console script
``wakesweep-py``, which does not clash with the C++ ``wakesweep``).

Exit codes: 0 success; 1 the inputs could not be read or plotted (missing file, not a case
file, no wake snapshot, unknown column; a one-line message on stderr); 2 a bad command line.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2

KINDS = {
    "histories": "time histories of cases (Figs. 4, 5, 7); PATHS: case files or study dirs",
    "wake": "a wake snapshot coloured by circulation, with the plate (Figs. 6, 8, 9); one case",
    "wagner": "sudden-start normal force against Wagner's function (Fig. 3); case files",
    "flutter": "flutter boundary, nonlinear vs linear, against a parameter; one study dir",
    "bifurcation": "bifurcation map: LCO amplitude against the continuation parameter, up and "
                   "down branches, describing function; one study dir",
    "scatter": "a study column against another (--x, --y); one study dir",
}


def _parser() -> argparse.ArgumentParser:
    prog = "wakesweep-py" if Path(sys.argv[0]).name == "wakesweep-py" else "python3 -m wakesweep"
    p = argparse.ArgumentParser(prog=prog,
                                description="Plots of wakesweep case files and studies.",
                                epilog="Exit codes: 0 success; 1 the inputs could not be read or "
                                       "plotted; 2 a bad command line.")
    sub = p.add_subparsers(dest="command", required=True,
                           metavar="{plot,animate,xdmf,report}")
    plot = sub.add_parser("plot", help="draw one figure",
                          description="Draw one figure. KIND: " + "; ".join(
                              f"{k}: {v}" for k, v in KINDS.items()))
    plot.add_argument("kind", choices=sorted(KINDS), metavar="KIND")
    plot.add_argument("paths", nargs="+", metavar="PATHS")
    plot.add_argument("-o", "--output", required=True, metavar="OUT.png")
    plot.add_argument("--vars", default="Hz,alpha",
                      help="histories: comma-separated variables (default Hz,alpha)")
    plot.add_argument("--label-by", action="append", metavar="KEY",
                      help="histories/wagner: legend by this dotted key (repeatable)")
    plot.add_argument("--max-cases", type=int, default=12,
                      help="histories/wagner: cases taken from a study directory (default 12)")
    plot.add_argument("--relative", action="store_true",
                      help="histories: plot the change from t = 0 (Fig. 7)")
    plot.add_argument("--loads", default="Fn,Fn_rk",
                      help="wagner: load histories to draw (default Fn,Fn_rk)")
    plot.add_argument("--time", type=float, default=None,
                      help="wake: time [s] of the snapshot (nearest stored; default last)")
    plot.add_argument("--clip", type=float, default=98.0,
                      help="wake: colour limit as a percentile of |Γ| (default 98)")
    plot.add_argument("--x", dest="x", default=None, help="flutter/scatter: x column")
    plot.add_argument("--y", dest="y", default=None,
                      help="scatter: y column, or comma-separated columns (one panel each)")
    plot.add_argument("--color-by", default=None,
                      help="colour by this numeric parameter/column (histories, wagner, "
                           "scatter, flutter: series per value), or wake: gamma|age")
    plot.add_argument("--group-by", default=None,
                      help="scatter: comma-separated columns, one series per combination "
                           "(default: the study's other factors; 'none' pools them)")
    anim = sub.add_parser("animate", help="a wake animation of one case (GIF, or MP4 with ffmpeg)",
                          description="Animate the wake snapshots of a case file: fixed axis "
                                      "limits and colour scale, the plate, a time stamp.")
    anim.add_argument("case", metavar="CASE.h5")
    anim.add_argument("-o", "--output", required=True, metavar="OUT.gif|OUT.mp4")
    anim.add_argument("--fps", type=int, default=10)
    anim.add_argument("--every", type=int, default=1, help="every n-th snapshot (default 1)")
    anim.add_argument("--max-frames", type=int, default=200,
                      help="at most this many frames, evenly picked (default 200; 0: all)")
    anim.add_argument("--clip", type=float, default=98.0,
                      help="colour limit as a percentile of |Γ| over the run (default 98)")
    xd = sub.add_parser("xdmf", help="XDMF sidecars so ParaView/VisIt open the wake snapshots",
                        description="Write CASE.xmf beside each CASE.h5 (or into --output-dir): "
                                    "the wake snapshots as points with gamma, over time.")
    xd.add_argument("cases", nargs="+", metavar="CASE.h5")
    xd.add_argument("-o", "--output-dir", default=None)
    rep = sub.add_parser("report", help="write the standard figures of a study",
                         description="Write the standard figures of a study as PNG into "
                                     "DIR/figures/ (or --output-dir).")
    rep.add_argument("directory", metavar="DIR")
    rep.add_argument("-o", "--output-dir", default=None)
    rep.add_argument("-q", "--quiet", action="store_true")
    rep.add_argument("--no-xdmf", action="store_true", help="no ParaView sidecars")
    rep.add_argument("--no-animation", action="store_true", help="no wake animation")
    return p


def _expand_cases(paths: Sequence[str], max_cases: int = 12) -> list[str]:
    """Case files of PATHS; a study directory stands for its cases, at most ``max_cases`` of
    them evenly picked (a figure of thousands of lines reads as nothing)."""
    from .report import _subsample
    from .study import case_files

    out = []
    for p in paths:
        path = Path(p)
        if path.is_dir():
            files = case_files(path)
            if max_cases and len(files) > max_cases:
                print(f"{path}: {len(files)} cases, plotting {max_cases} of them "
                      "(--max-cases)", file=sys.stderr)
                files = _subsample(files, max_cases)
            out.extend(files)
        else:
            out.append(str(path))
    return out


def _plot(args: argparse.Namespace) -> int:
    from . import plots

    if args.kind == "histories":
        plots.plot_histories(_expand_cases(args.paths, args.max_cases), variables=args.vars,
                             label_by=args.label_by, relative=args.relative,
                             color_by=args.color_by, out=args.output)
    elif args.kind == "wagner":
        plots.plot_wagner(_expand_cases(args.paths, args.max_cases), label_by=args.label_by,
                          loads=args.loads, color_by=args.color_by, out=args.output)
    elif args.kind == "wake":
        if len(args.paths) != 1:
            raise _Usage("plot wake takes one case file")
        plots.plot_wake(args.paths[0], t=args.time, clip_percentile=args.clip,
                        color_by=args.color_by or "gamma", out=args.output)
    elif args.kind == "bifurcation":
        if len(args.paths) != 1:
            raise _Usage("plot bifurcation takes one study directory")
        plots.plot_bifurcation(args.paths[0], out=args.output)
    elif args.kind == "flutter":
        if len(args.paths) != 1:
            raise _Usage("plot flutter takes one study directory")
        plots.plot_flutter_map(args.paths[0], x=args.x, color_by=args.color_by, out=args.output)
    elif args.kind == "scatter":
        if len(args.paths) != 1 or not args.x or not args.y:
            raise _Usage("plot scatter takes one study directory and --x COL --y COL")
        ys = [c for c in args.y.split(",") if c]
        groups: Any = None
        if args.group_by is not None:
            groups = [] if args.group_by == "none" else [g for g in args.group_by.split(",") if g]
        plots.plot_scatter(args.paths[0], args.x, ys if len(ys) > 1 else ys[0],
                           color_by=args.color_by, group_by=groups, out=args.output)
    print(f"wrote {args.output}")
    return EXIT_OK


class _Usage(Exception):
    """A bad combination of arguments (exit 2)."""


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)  # exits with 2 on a bad command line
    try:
        if args.command == "plot":
            return _plot(args)
        if args.command == "animate":
            from .animate import animate_wake

            out = animate_wake(args.case, args.output, fps=args.fps, every=args.every,
                               max_frames=args.max_frames or None, clip_percentile=args.clip)
            print(f"wrote {out}")
            return EXIT_OK
        if args.command == "xdmf":
            from .paraview import write_xdmf

            for case in args.cases:
                target = (None if args.output_dir is None else
                          Path(args.output_dir) / (Path(case).stem + ".xmf"))
                print(f"wrote {write_xdmf(case, target)}")
            return EXIT_OK
        from .report import write_report

        written = write_report(args.directory, args.output_dir,
                               log=(lambda *_: None) if args.quiet else print,
                               xdmf=not args.no_xdmf, animation=not args.no_animation)
        if not written:
            print(f"wakesweep: error: no figure applies to {args.directory}", file=sys.stderr)
            return EXIT_ERROR
        return EXIT_OK
    except _Usage as err:
        parser.print_usage(sys.stderr)
        print(f"wakesweep: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except (OSError, ValueError, LookupError) as err:
        print(f"wakesweep: error: {err}", file=sys.stderr)
        return EXIT_ERROR


def console_main() -> None:
    """Entry point of the ``wakesweep-py`` console script."""
    sys.exit(main())


