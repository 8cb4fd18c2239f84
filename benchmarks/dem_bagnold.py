"""Validation: a monodisperse chute at 24 degrees reaches a Bagnold profile.

Silbert et al. 2001 (PRE 64, 051302), with this contact model (k_n = 2e5, e = 0.88,
friction 0.5), find for steady flow on a rough base a velocity profile
``v(y) = A [h^1.5 - (h - y)^1.5]`` in the bulk and a flat bulk solids fraction. This script
builds the deck of such a chute with ``lammps_inputs``, runs it with LAMMPS, averages the
last frames and prints the fitted exponent, the bulk phi and how steady the flow is.

    python benchmarks/dem_bagnold.py [--quick] [--ranks 2] [-o benchmarks/out/bagnold]

Default: 10 x 10 base, 16 deep, t_end = 200, profile averaged over the last 60 (about 8 min
on two cores); --quick: 12 deep, t_end = 80, last 30 (about 3 min). The result is written to
``benchmarks/results/<date>-dem_bagnold.json`` (``benchmarks/record.py``; ``--no-record``: not).
"""

from __future__ import annotations

import argparse
import io
import math
import sys
import time
from pathlib import Path

import numpy as np

import record

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import scene  # noqa: E402
import lammps_inputs as li  # noqa: E402
from scene.dump import dump_files, read_frame  # noqa: E402


def slab_volume(yc, r, a, b):
    """Volume of spheres (centres ``yc``, radii ``r``) inside the slab a < y < b."""
    lo = np.clip(a - yc, -r, r)
    hi = np.clip(b - yc, -r, r)
    f = lambda u: math.pi * (r ** 2 * u - u ** 3 / 3.0)  # noqa: E731
    return f(hi) - f(lo)


def profiles(frames, meta, width=1.0):
    """Time-averaged phi(y) and mass-weighted v_x(y), y from the base surface."""
    area = meta["box"][0] * meta["box"][2]
    y_top = max(float(np.max(f["y"])) for f in frames) - meta["base_surface_y"] + 2
    edges = np.arange(0.0, y_top + width, width)
    phi = np.zeros(len(edges) - 1)
    mom = np.zeros_like(phi)
    for fr in frames:
        flow = fr["type"] != meta["base_type"]
        y = fr["y"][flow] - meta["base_surface_y"]
        r, vx = fr["radius"][flow], fr["vx"][flow]
        for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
            vol = slab_volume(y, r, a, b)
            phi[k] += vol.sum()
            mom[k] += (vol * vx).sum()
    v = np.divide(mom, phi, out=np.zeros_like(mom), where=phi > 0)
    phi /= len(frames) * area * width
    return 0.5 * (edges[:-1] + edges[1:]), phi, v


def surface_height(y, phi, bulk):
    """Where phi drops below half its bulk value (the topmost crossing)."""
    above = np.flatnonzero(phi > 0.5 * bulk)
    k = above[-1]
    # linear interpolation between the last bin above and the first below half
    y0, y1, p0, p1 = y[k], y[k + 1], phi[k], phi[k + 1]
    return float(y0 + (p0 - 0.5 * bulk) / (p0 - p1) * (y1 - y0))


def fit_exponent(y, v, h):
    """Best p of v = c + A (h^p - (h - y)^p) (least squares in c and A for each p)."""
    best = None
    for p in np.arange(1.0, 2.5001, 0.005):
        basis = np.column_stack([np.ones_like(y), h ** p - (h - y) ** p])
        coef, *_ = np.linalg.lstsq(basis, v, rcond=None)
        res = float(np.sum((basis @ coef - v) ** 2))
        if best is None or res < best[0]:
            best = (res, p, coef)
    res, p, coef = best
    rel = math.sqrt(res / len(y)) / float(np.mean(v))
    return float(p), coef, rel


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("-o", "--out", default=str(Path(__file__).parent / "out" / "bagnold"))
    record.add_arguments(ap)
    args = ap.parse_args(argv)
    with record.Recorder("dem_bagnold", args) as rec:
        return measure(args, rec)


def measure(args, rec) -> int:
    depth, t_end = (12, 80) if args.quick else (16, 200)
    window = 30 if args.quick else 60
    sc = scene.load_scene({
        "name": "bagnold-24", "theta": 24, "depth": depth, "t_end": t_end,
        "species": [{"name": "S", "d": 1.0, "fraction": 1.0}],
        "dem": {"small": {"base": [10, 10], "depth": depth, "t_end": t_end},
                "sampling": {"dump_interval": 5.0, "restart_interval": 50.0, "thermo_interval": 5.0}},
    }).at_variant("small")
    out = Path(args.out)
    info = li.build_deck(sc, 1, out)
    print(f"deck: {info.n_flowing} spheres on a 10 x 10 base, depth {depth}, theta 24, t_end {t_end}, "
          f"dt {info.dt:.6g}; running on {args.ranks} rank(s) ...", flush=True)
    start = time.time()
    log = open(out / "run.out", "w")
    li.run_deck(out, ranks=args.ranks, out=log)
    log.close()
    meta = li.read_meta(out)
    print(f"run: {time.time() - start:.0f} s wall; base surface y = {meta['base_surface_y']:.3f}, "
          f"{meta['n_atoms']['base']} base particles, settled: {meta['settle']}")

    frames_all = dump_files(out)
    dt = meta["dt"]
    t = np.array([s * dt for s, _ in frames_all])
    vmean = []
    for _, p in frames_all:
        fr = read_frame(p)
        vmean.append(fr["vx"][fr["type"] != meta["base_type"]].mean())
    vmean = np.array(vmean)
    print("mean velocity v_avg(t):", ", ".join(f"t={ti:.0f}: {vi:.3f}" for ti, vi in zip(t[::4], vmean[::4])))
    last = [read_frame(p) for (s, p), ti in zip(frames_all, t) if ti >= t_end - window - 1e-9]
    half = len(last) // 2
    drift = (np.mean(vmean[-half:]) - np.mean(vmean[-2 * half:-half])) / np.mean(vmean[-2 * half:])
    print(f"steadiness: mean velocity changes by {100 * drift:+.1f} % between the two halves "
          f"of the last {window} time units")

    y, phi, v = profiles(last, meta)
    bulk_phi0 = float(np.median(phi[(y > 3) & (phi > 0.3)]))
    h = surface_height(y, phi, bulk_phi0)
    bulk = (y > 3.0) & (y < h - 3.0)
    p, coef, rel = fit_exponent(y[bulk], v[bulk], h)
    slope = np.polyfit(y[bulk], phi[bulk], 1)[0]
    print(f"surface h = {h:.2f} d (phi half its bulk value); bulk = 3 < y < h - 3 ({bulk.sum()} bins)")
    print(f"bulk phi = {phi[bulk].mean():.4f} +- {phi[bulk].std():.4f}, slope d phi/dy = {slope:+.5f} per d "
          f"(Silbert et al. 2001: flat, ~0.55-0.58 at 24 deg)")
    print(f"Bagnold fit v = c + A (h^p - (h-y)^p): p = {p:.3f} (Bagnold 1.5), A = {coef[1]:.4f}, "
          f"slip c = {coef[0]:.4f}, rms misfit {100 * rel:.2f} % of the mean")
    rec.figures.update({"quick": args.quick, "ranks": args.ranks, "flowing_spheres": info.n_flowing,
                        "run_wall_s": round(time.time() - start, 1), "steadiness_change": drift, "surface_h": h,
                        "bulk_phi": float(phi[bulk].mean()), "bagnold_exponent": p, "slip": float(coef[0]),
                        "rms_misfit": rel})
    print(" y     phi     v_x")
    for yi, pi, vi in zip(y, phi, v):
        if pi > 0.01:
            print(f"{yi:5.1f}  {pi:.4f}  {vi:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
