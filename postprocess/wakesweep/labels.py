"""Readable axis and legend labels for case parameters, histories and study columns."""

from __future__ import annotations

import math

# dotted YAML key -> (symbol, unit) for the keys the paper's figures vary.
PARAM_LABELS = {
    "flow.u_inf": ("u∞", "m/s"),
    "flow.rho": ("ρ", "kg/m³"),
    "flow.beta_deg": ("β", "deg"),
    "section.chord": ("l", "m"),
    "section.sigma": ("σ", ""),
    "section.mu": ("μ", ""),
    "section.f_x_hz": ("f_x", "Hz"),
    "section.f_z_hz": ("f_z", "Hz"),
    "section.f_alpha_hz": ("f_α", "Hz"),
    "section.damping.x": ("ζ_x", ""),
    "section.damping.z": ("ζ_z", ""),
    "section.damping.alpha": ("ζ_α", ""),
    "section.equilibrium.Hx": ("H_xe", "m"),
    "section.equilibrium.Hz": ("H_ze", "m"),
    "section.equilibrium.alpha_deg": ("α_e", "deg"),
    "motion.type": ("motion", ""),
    "motion.free": ("free", ""),
    "motion.initial.Hx": ("H_x0", "m"),
    "motion.initial.Hz": ("H_z0", "m"),
    "motion.initial.alpha_deg": ("α0", "deg"),
    "motion.initial.Hx_dot": ("Ḣ_x0", "m/s"),
    "motion.initial.Hz_dot": ("Ḣ_z0", "m/s"),
    "motion.initial.alpha_dot_deg": ("α̇0", "deg/s"),
    "motion.initial.Gamma_b": ("Γ_b0", "m²/s"),
    "solver.dt": ("dt", "s"),
    "solver.t_end": ("t_end", "s"),
    "solver.wake": ("wake", ""),
    "solver.shedding": ("shedding", ""),
    "solver.shed_offset": ("δ", ""),
    "solver.vortex_core": ("core", "m"),
    "gust.type": ("gust", ""),
    "gust.amplitude": ("w0", "m/s"),
    "gust.length": ("L_g", "m"),
    "gust.front": ("gust front", "m"),
}

# history variable -> (symbol, unit shown, factor from the stored SI unit)
HISTORY_LABELS = {
    "Hx": ("H_x", "m", 1.0),
    "Hz": ("H_z", "m", 1.0),
    "alpha": ("α", "deg", 180.0 / math.pi),
    "Hx_dot": ("Ḣ_x", "m/s", 1.0),
    "Hz_dot": ("Ḣ_z", "m/s", 1.0),
    "alpha_dot": ("α̇", "deg/s", 180.0 / math.pi),
    "Gamma_b": ("Γ_b", "m²/s", 1.0),
    "Fn": ("F_n", "N/m", 1.0),
    "Ft": ("F_t", "N/m", 1.0),
    "Fn_rk": ("F_n (RK mean)", "N/m", 1.0),
    "M": ("M", "N·m/m", 1.0),
    "M_rk": ("M (RK mean)", "N·m/m", 1.0),
    "lift": ("lift", "N/m", 1.0),
    "drag": ("drag", "N/m", 1.0),
    "leading_edge_suction": ("LE suction", "N/m", 1.0),
    "n_vortices": ("wake vortices", "", 1.0),
}

# Keys that never make a useful legend (output and scheduling settings).
IGNORED_KEYS_PREFIXES = ("output.", "solver.threads", "solver.kernel", "solver.fmm_tolerance")


# Study-index metric suffixes (study/metrics.hpp) -> words.
_METRIC_WORDS = {"steady": "steady", "peak": "peak", "final": "final",
                 "frequency_hz": "frequency", "damping_ratio": "damping ratio"}


def column_symbol(key: str) -> str:
    """A readable name of a study column: 'α steady' for alpha_steady, 'u∞' for flow.u_inf,
    'linear flutter speed (p-k)' for linear_flutter_speed_pk (the suffix _p or _pk names the
    linear method)."""
    for suffix, method in (("_pk", "p-k"), ("_p", "p")):
        if key.startswith("linear_") and key.endswith(suffix):
            return f"{column_symbol(key[:-len(suffix)])} ({method})"
    if key in PARAM_LABELS or key.replace("__", ".") in PARAM_LABELS:
        return param_symbol_unit(key)[0]
    for var in sorted(HISTORY_LABELS, key=len, reverse=True):
        if key.startswith(var + "_"):
            rest = key[len(var) + 1:]
            return f"{HISTORY_LABELS[var][0]} {_METRIC_WORDS.get(rest, rest.replace('_', ' '))}"
    if "." in key:
        return key
    return key.replace("_hz", "").replace("_", " ")


def _guess_unit(key: str) -> str:
    last = key.rsplit(".", 1)[-1]
    if key.startswith(("linear_", "linear.")):  # the suffix names the linear method
        last = last.removesuffix("_pk").removesuffix("_p")
    if last.endswith("_deg"):
        return "deg"
    if last.endswith("_hz"):
        return "Hz"
    if "speed" in last or last.endswith("_dot") or last == "u_inf":
        return "m/s"
    if last in ("Hx", "Hz", "chord", "max_H"):
        return "m"
    if last in ("dt", "t_end", "wall_time", "wall_time_s"):
        return "s"
    return ""


def param_symbol_unit(key: str) -> tuple[str, str]:
    """(symbol, unit) of a dotted parameter key or study column."""
    if key in PARAM_LABELS:
        return PARAM_LABELS[key]
    dotted = key.replace("__", ".")
    if dotted in PARAM_LABELS:
        return PARAM_LABELS[dotted]
    return key, _guess_unit(key)


def axis_label(key: str) -> str:
    """'u∞ [m/s]' for flow.u_inf; 'name [unit]' or just the name."""
    sym, unit = param_symbol_unit(key)
    return f"{sym} [{unit}]" if unit else sym


def format_value(value: object) -> str:
    if isinstance(value, float):
        if value == 0 or 1e-3 <= abs(value) < 1e5:
            return f"{value:.6g}"
        return f"{value:.3g}"
    return str(value)


def param_text(key: str, value: object) -> str:
    """'u∞ = 10 m/s', 'α0 = 5°', 'free = [z]'."""
    sym, unit = param_symbol_unit(key)
    text = format_value(value)
    if unit == "deg":
        return f"{sym} = {text}°"
    return f"{sym} = {text} {unit}".rstrip()


def history_label(name: str, relative: bool = False) -> str:
    sym, unit, _ = HISTORY_LABELS.get(name, (name, "", 1.0))
    if relative:
        sym = f"{sym} − {sym}(0)"
    return f"{sym} [{unit}]" if unit else sym


def history_factor(name: str) -> float:
    return HISTORY_LABELS.get(name, (name, "", 1.0))[2]
