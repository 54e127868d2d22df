"""A wake animation of one case (``python3 -m wakesweep animate CASE.h5 -o wake.gif``).

Every stored snapshot becomes a frame with the same axis limits (the box around every snapshot
and plate position) and the same colour scale (±the ``clip_percentile`` of |Γ| over the whole
run), the plate drawn at that time's angle and position, and the time stamped. GIF through
Pillow (python3-pil); ``.mp4`` through ffmpeg, when it is installed.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import h5py
import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from .case import CaseFileError, case_params
from .plots import headline, _wake_axes


def _frames(path: Path, every: int, max_frames: int | None):
    with h5py.File(path, "r") as f:
        if "wake" not in f or "count" not in f["wake"]:
            raise CaseFileError(f"{path}: no group 'wake' (no wake snapshots)")
        g = f["wake"]
        times = np.asarray(g["time"][()], dtype=float)
        count = np.asarray(g["count"][()], dtype=np.int64)
        x, z, gamma = (np.asarray(g[v][()], dtype=float) for v in ("x", "z", "gamma"))
        hist = {k: np.asarray(f[k][()], dtype=float) for k in ("time", "Hx", "Hz", "alpha")}
        chord = float(f["parameters"].attrs.get("section.chord", 1.0)) if "parameters" in f \
            else 1.0
    if len(count) == 0:
        raise LookupError(f"{path}: the wake group holds no snapshot")
    offsets = np.cumsum(count) - count
    picks = np.arange(0, len(count), max(1, every))
    if max_frames and len(picks) > max_frames:
        picks = np.unique(np.round(np.linspace(0, len(count) - 1, max_frames)).astype(int))
    frames = []
    for j in picks:
        run = slice(int(offsets[j]), int(offsets[j] + count[j]))
        i = int(np.argmin(np.abs(hist["time"] - times[j])))
        hx, hz, a = hist["Hx"][i], hist["Hz"][i], hist["alpha"][i]
        dx, dz = 0.5 * chord * np.cos(a), -0.5 * chord * np.sin(a)
        frames.append({"t": float(times[j]), "x": x[run], "z": z[run], "gamma": gamma[run],
                       "plate": ((hx - dx, hx + dx), (hz - dz, hz + dz)), "alpha": float(a)})
    return frames


def animate_wake(case_path: str | os.PathLike[str], out: str | os.PathLike[str],
                 fps: int = 10, every: int = 1, max_frames: int | None = 200,
                 clip_percentile: float = 98.0, dpi: int = 100) -> Path:
    """Write the wake animation of a case file to ``out`` (``.gif``: Pillow; ``.mp4``:
    ffmpeg, which must be on PATH). ``every``: every n-th snapshot; ``max_frames``: at most
    this many, evenly picked. Returns the path written."""
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    case_path, out = Path(case_path), Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"{out}: the animation must be a .gif or an .mp4")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ValueError("an .mp4 needs ffmpeg on PATH (apt-get install ffmpeg); "
                         "write a .gif instead")
    frames = _frames(case_path, every, max_frames)
    xs = np.concatenate([fr["x"] for fr in frames] + [np.ravel(fr["plate"][0]) for fr in frames])
    zs = np.concatenate([fr["z"] for fr in frames] + [np.ravel(fr["plate"][1]) for fr in frames])
    pad = 0.05 * max(float(np.ptp(xs)), float(np.ptp(zs)), 1e-3)
    xlim = (float(xs.min()) - pad, float(xs.max()) + pad)
    zlim = (float(zs.min()) - pad, float(zs.max()) + pad)
    gam = np.concatenate([fr["gamma"] for fr in frames])
    vmax = float(np.percentile(np.abs(gam), clip_percentile)) if len(gam) else 1.0
    if not vmax > 0:
        vmax = 1.0
    norm = Normalize(-vmax, vmax)

    ratio = (zlim[1] - zlim[0]) / max(xlim[1] - xlim[0], 1e-12)
    wide = ratio < 0.4
    fig = Figure(figsize=(8.0, float(np.clip(7.0 * ratio + (2.0 if wide else 1.8), 2.4, 7.0))),
                 layout="constrained")
    ax = fig.add_subplot()
    sc = ax.scatter([], [], c=[], cmap="RdBu_r", norm=norm, s=9, edgecolors="none")
    fig.colorbar(sc, ax=ax, extend="both", orientation="horizontal" if wide else "vertical",
                 shrink=0.6 if wide else 0.9, aspect=40 if wide else 20).set_label(
        "vortex circulation Γ [m²/s] (counter-clockwise +)")
    (plate,) = ax.plot([], [], color="black", lw=2.5, solid_capstyle="butt")
    stamp = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", fontsize="small",
                    family="monospace")
    _wake_axes(ax, xlim, zlim)
    try:
        ax.set_title(headline(case_params(case_path)) or case_path.stem, fontsize="medium")
    except (OSError, ValueError):
        ax.set_title(case_path.stem, fontsize="medium")

    def draw(k: int):
        fr = frames[k]
        sc.set_offsets(np.column_stack([fr["x"], fr["z"]]) if len(fr["x"]) else
                       np.zeros((0, 2)))
        sc.set_array(fr["gamma"])
        plate.set_data(*fr["plate"])
        stamp.set_text(f"t = {fr['t']:7.3f} s   {len(fr['x']):5d} vortices   "
                       f"α = {np.degrees(fr['alpha']):6.2f}°")
        return sc, plate, stamp

    anim = FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer = PillowWriter(fps=fps) if suffix == ".gif" else FFMpegWriter(fps=fps)
    out.parent.mkdir(parents=True, exist_ok=True)
    part = out.with_name(out.stem + ".part" + out.suffix)
    anim.save(str(part), writer=writer, dpi=dpi)
    part.replace(out)
    return out
