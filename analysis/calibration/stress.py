"""Depth profiles of the DEM stress: contact (per-atom virial) plus kinetic parts, per bin.

A deck written with ``dem.sampling.stress: true`` dumps, besides the particle columns, the
per-atom contact stress x volume of LAMMPS's ``compute stress/atom NULL virial`` (columns
``c_satom[1..4]`` = xx, yy, zz, xy; LAMMPS's sign: minus the pressure tensor times volume;
units m_s g d_s). Each sphere's stress x volume is shared among the depth bins by the
fraction of its volume in each bin (the exact sphere-slab volumes of
:mod:`analysis.dem.binning`) and divided by the bin volume. The kinetic part is the mass-weighted
velocity fluctuation about each bin's mean velocity, from the dumped velocities, shared the
same way (so the streaming motion does not count as pressure).

Signs and units of the results (the model's, docs/model.md): stresses in rho_p g d_s;
``Pxx, Pyy, Pzz`` are the pressure-tensor diagonal (compressive positive), so the normal
stress is ``sigma_yy = Pyy`` and the mean pressure ``P = (Pxx + Pyy + Pzz)/3``; ``tau`` is the
shear stress of the momentum balance, ``rho_b dv/dt = rho_b g sin(theta) + d tau/dy``, i.e.
the Cauchy stress sigma_xy = +c_satom[4]/V - kinetic xy: positive in a chute flowing to +x.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from scene.dump import STRESS_COLUMNS, dump_step, iter_run_frames
from scene.solids import sphere_volume

from analysis.dem.binning import Bins, slab_pieces
from analysis.dem.runs import FRAME_CHECK_COLUMNS, FrameChecker, RunError, RunInfo, check_complete, checked_dump_files
#: components of a stress profile, in this order
COMPONENTS = ("Pxx", "Pyy", "Pzz", "tau")


@dataclasses.dataclass(frozen=True)
class StressFrame:
    """One frame binned: per bin solid fraction, mean velocity and stress (model units).

    ``stress[c]`` for ``c`` in :data:`COMPONENTS`; ``contact`` the contact part alone.
    """

    t: float
    phi: np.ndarray          # (bins,)
    phi_species: np.ndarray  # (species, bins)
    v: np.ndarray            # (bins,) mass-weighted mean vx
    stress: np.ndarray       # (4, bins)
    contact: np.ndarray      # (4, bins)


def bin_stress(y: np.ndarray, radius: np.ndarray, species: np.ndarray, n_species: int, velocity: np.ndarray,
               stress_volume: np.ndarray, bins: Bins, area: float, density: float) -> tuple[np.ndarray, ...]:
    """Bin one configuration's solid fraction, velocity and stress.

    Parameters
    ----------
    y, radius : ndarray, shape (n,)
        Sphere heights above the base surface and radii (d_s).
    species : ndarray of int, shape (n,)
        Species index ``0 .. n_species - 1`` of the flowing spheres, which count for solid
        fraction, velocity and the kinetic stress; negative for the frozen base (whose share
        of the contact stress is binned like any other).
    n_species : int
    velocity : ndarray, shape (n, 3)
        vx, vy, vz (sqrt(g d_s)).
    stress_volume : ndarray, shape (n, 4)
        LAMMPS per-atom stress x volume xx, yy, zz, xy (m_s g d_s).
    bins : Bins
    area : float
        Base area Lx Lz (d_s^2).
    density : float
        Particle density in m_s / d_s^3 (6/pi for m_s = 1 at d_s = 1): stresses are
        divided by it to give rho_p g d_s.

    Returns
    -------
    phi_species : ndarray, shape (n_species, bins.n)
        Solid fraction of each species.
    v : ndarray, shape (bins.n,)
        Mass-weighted mean streamwise velocity.
    stress, contact : ndarray, shape (4, bins.n)
        Pressure-tensor diagonal Pxx, Pyy, Pzz and the shear stress tau (see module doc),
        total and contact part, in rho_p g d_s.
    """
    nb = bins.n + 2
    atom, col, piece = slab_pieces(y, radius, bins)
    frac = piece / (sphere_volume(2.0 * radius[atom]))        # share of the sphere in the bin
    bin_volume = area * bins.width

    def per_bin(weight):
        return np.bincount(col, weights=frac * weight, minlength=nb)[1:-1]

    # contact: minus LAMMPS's stress x volume is the pressure tensor x volume; xy keeps its sign
    sign = np.array([-1.0, -1.0, -1.0, 1.0])
    contact = np.array([sign[k] * per_bin(stress_volume[atom, k]) for k in range(4)]) / bin_volume
    fl = (species[atom] >= 0).astype(float)
    mass = density * sphere_volume(2.0 * radius[atom]) * fl
    m_bin = per_bin(mass)
    vx, vy, vz = (velocity[atom, k] for k in range(3))
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = [np.where(m_bin > 0, per_bin(mass * v) / m_bin, 0.0) for v in (vx, vy, vz)]
    # fluctuation about the bin's mean: sum m v_a v_b - M V_a V_b
    pairs = ((0, 0), (1, 1), (2, 2), (0, 1))
    comps = (vx, vy, vz)
    kinetic = np.array([per_bin(mass * comps[a] * comps[b]) - m_bin * mean[a] * mean[b] for a, b in pairs])
    kinetic /= bin_volume
    kinetic *= np.array([1.0, 1.0, 1.0, -1.0])[:, None]   # tau is the Cauchy shear stress: minus P_xy
    sp = np.where(species[atom] >= 0, species[atom], 0)
    phi = np.bincount(sp * nb + col, weights=piece * fl, minlength=n_species * nb).reshape(n_species, nb)
    phi = phi[:, 1:-1] / bin_volume
    return phi, mean[0], (contact + kinetic) / density, contact / density


def stress_frames(run_dir: str | Path, bin_width: float, t_min: float = 0.0) -> tuple[Bins, list[StressFrame]]:
    """Bin every frame at or after ``t_min`` of a run written with ``dem.sampling.stress``.

    Returns the bins (from the base surface, ``y = 0``) and one :class:`StressFrame` per frame.

    Raises
    ------
    RunError
        Dumps without the stress columns (the deck lacked ``dem.sampling.stress``), or a run
        the checks of :mod:`analysis.dem.runs` refuse (unfinished, gaps, a lost atom).
    """
    info = RunInfo.read(run_dir)
    check_complete(info)
    if not info.raw.get("dump", {}).get("stress"):
        raise RunError(info.meta_path, "dump.stress",
                       "the run has no per-atom stress (build its deck with dem.sampling.stress: true)")
    density = float(info.raw["density"])
    lut = info.type_map(info.species)
    files = checked_dump_files(info)
    # every file is checked by name; only those from t_min on are read
    files = [p for p in files if info.time(dump_step(p)) >= t_min - 0.5 * info.dt]
    check_frame = FrameChecker(info, files)
    columns = (*FRAME_CHECK_COLUMNS, *STRESS_COLUMNS)      # the frame checks' and the stress
    bins, out = None, []
    for frame in iter_run_frames(files, columns):
        check_frame(frame)
        t = float(info.time(frame.timestep))
        typ = frame["type"].astype(np.int64)
        y = frame["y"] - info.base_surface_y
        if bins is None:
            bins = Bins.covering(frame.box[1, 1] - info.base_surface_y, bin_width)
            area = float(frame.lengths[0] * frame.lengths[2])
        vel = np.column_stack([frame["vx"], frame["vy"], frame["vz"]])
        sv = np.column_stack([frame[c] for c in STRESS_COLUMNS])
        phi, v, stress, contact = bin_stress(y, frame["radius"], lut[typ], len(info.species), vel, sv, bins, area,
                                             density)
        out.append(StressFrame(t, phi.sum(axis=0), phi, v, stress, contact))
    check_frame.finish()
    if not out:
        raise RunError(info.meta_path, "end_step", f"no frame at or after t = {t_min:g}")
    return bins, out
