#!/usr/bin/python3
"""Compare far-wake case files against a full-wake reference (issue 11, docs/numerics.md,
"Far wake": the long-record table was made with it, from `wakesweep case` files).
usage: compare.py REF.h5[+CONT.h5] FAR.h5 [FAR.h5 ...]
REF.h5+CONT.h5: a reference run in two parts, an interrupted case file and the file of its
`wakesweep case ... --restart REF.h5` continuation (which holds the steps after the
checkpoint only), joined in time."""
import sys, re, os
import numpy as np, h5py

def load_one(p, n=None):
    with h5py.File(p, "r", locking=False) as f:
        d = {k: f[k][()][:n] for k in ("time", "Fn", "M", "alpha", "n_vortices")}
        s = f.attrs.get("status", b"partial")
        d["status"] = s.decode() if isinstance(s, bytes) else str(s)
    return d

def load(p, n=None):
    parts = [load_one(q) for q in p.split("+")]
    d = {k: np.concatenate([q[k] for q in parts])[:n] for k in parts[0] if k != "status"}
    d["status"] = parts[-1]["status"]
    return d

def rate(t, a):
    """Least-squares slope of log|alpha| at its peaks after the first third."""
    aa = np.abs(a)
    k = np.arange(1, len(a) - 1)
    pk = k[(aa[k] >= aa[k - 1]) & (aa[k] >= aa[k + 1]) & (t[k] >= t[-1] / 3)]
    return np.polyfit(t[pk], np.log(aa[pk]), 1)[0]

def amplitude(t, a, last=2.0):
    """Half the mean peak-to-trough of alpha over the last `last` seconds [deg]."""
    k = np.arange(1, len(a) - 1)
    sel = t[k] >= t[-1] - last
    mx = k[sel & (a[k] > a[k - 1]) & (a[k] >= a[k + 1])]
    mn = k[sel & (a[k] < a[k - 1]) & (a[k] <= a[k + 1])]
    return 0.5 * (a[mx].mean() - a[mn].mean()) * 180 / np.pi

def cpu(p):
    if "+" in p: return sum(cpu(q) for q in p.split("+"))
    log = re.sub(r"\.h5$", ".log", p)
    if not os.path.exists(log): return float("nan")
    s = open(log).read()
    u = re.search(r"User time \(seconds\): ([\d.]+)", s)
    y = re.search(r"System time \(seconds\): ([\d.]+)", s)
    return float(u.group(1)) + float(y.group(1)) if u else float("nan")

ref = load(sys.argv[1])
print(f"reference record: {ref['time'][-1]:.3f} s")
def row(name, d):
    n = min(len(ref["time"]), len(d["time"]))
    eF = np.sqrt(np.mean((d["Fn"][:n] - ref["Fn"][:n]) ** 2) / np.mean(ref["Fn"][:n] ** 2))
    eM = np.sqrt(np.mean((d["M"][:n] - ref["M"][:n]) ** 2) / np.mean(ref["M"][:n] ** 2))
    return eF, eM, rate(d["time"], d["alpha"]), amplitude(d["time"], d["alpha"]), \
        int(d["n_vortices"][-1]), int(d["n_vortices"][int(3.0 / (d["time"][1] - d["time"][0]))]), d["status"]
r = row("ref", ref)
print(f"ref {sys.argv[1]}: rate {r[2]:+.5f} 1/s, amp(last 2 s) {r[3]:.4f} deg, N {r[4]} (3 s: {r[5]}), cpu {cpu(sys.argv[1]):.1f} s, {r[6]}")
for p in sys.argv[2:]:
    d = load(p, len(ref["time"]))
    eF, eM, ra, am, N, N3, st = row(p, d)
    print(f"{os.path.basename(p)}: rms Fn {eF:.2e} M {eM:.2e}, rate {ra:+.5f} (d {ra - r[2]:+.5f}), "
          f"amp {am:.4f} deg (rel {am / r[3] - 1:+.2e}), N {N} (3 s: {N3}), cpu {cpu(p):.1f} s, {st}")
