"""Linear hydrodynamic database at the mean position, computed once by Capytaine.

What the time-domain engine needs from linear potential flow:

* ``added_mass`` A(w) and ``damping`` B(w), (n_omega, 6, 6), at zero speed;
* ``added_mass_inf`` A_inf, (6, 6), the infinite-frequency limit (Cummins);
* ``diffraction`` X_D(w, beta), (n_omega, n_beta, 6) complex, force per unit
  wave amplitude of the *diffraction* potential only (N/m, N m/m): the
  Froude-Krylov part is integrated non-linearly on the instantaneous hull.

Conventions: degrees of freedom (surge, sway, heave, roll, pitch, yaw) about
``rotation_center_m`` in the water frame (x forward, y port, z up from the
still-water plane). Wave heading beta is the direction of propagation of the
waves measured from the ship's x axis: 0 following seas (waves travel along
+x, the ship's heading), 90 beam seas from starboard, 180 head seas. This is
Capytaine's ``wave_direction``. Complex amplitudes follow Capytaine: a
quantity is Re(X e^{-i w t}) for a wave elevation Re(a e^{-i w t}) at the
origin (Capytaine's default convention).

Forward speed: the database is computed at zero speed. The engine evaluates
A, B and X_D at the encounter frequency w_e = w - k U cos(beta) (the
"encounter-frequency approximation": speed effects on the potentials and
the m-terms are neglected; acceptable at the low Froude numbers of a fishing
vessel at 6 kn, F_n about 0.2).

The database is cached on disk, keyed by a hash of the mesh, every
parameter and :func:`~solvers.seakeeping.version.model_cache_version` (this
module's and the radiation fit's code, Capytaine's version), so a campaign
solves it once and a database of another version is solved again. Reproducibility: the file is
written atomically and the first writer wins (:func:`publish_npz`); every
process, the one that solved it included, then uses the file's contents, so
workers that solve the same key at once end up with the same bits.

Capytaine's log: ``capytaine.set_logging`` replaces the root logger's
handlers with a Rich handler printing to *stdout* (and importing capytaine
installs one when the root logger has none), which broke ``--json`` output.
:func:`import_capytaine` removes the handler the import adds and only sets
the ``capytaine`` logger's level: its warnings reach the application's own
handlers, or stderr when there are none (Python's last-resort handler).
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError, LimitError
from ..hull.mesh import Mesh
from .version import model_cache_version

DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
MAX_BEM_PANELS = 6000  # dense BEM: memory and time grow as N^2 and N^3
MAX_FREQUENCIES = 200
CACHE_VERSION = 3


@dataclass(frozen=True)
class HydroDatabase:
    """Frequency-domain coefficients at the mean position (see module docstring)."""

    omega_rad_s: np.ndarray  # (nw,)
    added_mass: np.ndarray  # (nw, 6, 6) kg, kg m, kg m^2
    damping: np.ndarray  # (nw, 6, 6) kg/s, ...
    added_mass_inf: np.ndarray  # (6, 6)
    headings_rad: np.ndarray  # (nb,)
    diffraction: np.ndarray  # (nw, nb, 6) complex, per unit wave amplitude
    rotation_center_m: np.ndarray  # (3,)
    rho_kg_m3: float
    water_depth_m: float
    key: str = ""

    def arrays(self) -> dict:
        """The contents of the cache file."""
        return dict(
            omega_rad_s=self.omega_rad_s,
            added_mass=self.added_mass,
            damping=self.damping,
            added_mass_inf=self.added_mass_inf,
            headings_rad=self.headings_rad,
            diffraction=self.diffraction,
            rotation_center_m=self.rotation_center_m,
            scalars=np.array([self.rho_kg_m3, self.water_depth_m]),
            key=np.array(self.key),
            version=np.array(CACHE_VERSION),
        )

    def save(self, path: str | os.PathLike) -> None:
        """Write (replacing) ``path`` atomically: a crashed worker never leaves half a file."""
        path = Path(path)
        tmp = _write_tmp(path, self.arrays())
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: str | os.PathLike) -> HydroDatabase:
        with np.load(path, allow_pickle=False) as d:
            if int(d["version"]) != CACHE_VERSION:
                raise ValueError(f"{path}: hydrodynamic cache version {int(d['version'])}, expected {CACHE_VERSION}")
            rho, depth = d["scalars"]
            return cls(
                omega_rad_s=d["omega_rad_s"],
                added_mass=d["added_mass"],
                damping=d["damping"],
                added_mass_inf=d["added_mass_inf"],
                headings_rad=d["headings_rad"],
                diffraction=d["diffraction"],
                rotation_center_m=d["rotation_center_m"],
                rho_kg_m3=float(rho),
                water_depth_m=float(depth),
                key=str(d["key"]),
            )

    def at_frequency(self, omega_rad_s: float) -> tuple[np.ndarray, np.ndarray]:
        """A(w) and B(w) linearly interpolated; B = 0 and A = A_inf beyond the table's end."""
        w = self.omega_rad_s
        if omega_rad_s >= w[-1]:
            return self.added_mass_inf.copy(), np.zeros((6, 6))
        a = np.empty((6, 6))
        b = np.empty((6, 6))
        for i in range(6):
            for j in range(6):
                a[i, j] = np.interp(omega_rad_s, w, self.added_mass[:, i, j])
                b[i, j] = np.interp(omega_rad_s, w, self.damping[:, i, j])
        return a, b

    def diffraction_at(self, omega_rad_s: np.ndarray, heading_rad: float) -> np.ndarray:
        """Diffraction force transfer function, (n, 6) complex, interpolated in
        frequency (linear, real and imaginary parts) at the nearest tabulated
        heading; zero outside the frequency table (short waves diffract little
        force on a small vessel and long ones are Froude-Krylov dominated)."""
        w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
        ib = int(np.argmin(np.abs(np.angle(np.exp(1j * (self.headings_rad - heading_rad))))))
        x = self.diffraction[:, ib, :]
        out = np.empty((len(w), 6), dtype=complex)
        for k in range(6):
            out[:, k] = np.interp(w, self.omega_rad_s, x[:, k].real, left=0.0, right=0.0) + 1j * np.interp(
                w, self.omega_rad_s, x[:, k].imag, left=0.0, right=0.0
            )
        return out


def _write_tmp(path: Path, arrays: dict) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez_compressed(f, **arrays)
        os.chmod(tmp, 0o644)  # mkstemp's 0600 would hide the cache from other users' workers
    except BaseException:
        os.unlink(tmp)
        raise
    return tmp


def publish_npz(path: str | os.PathLike, arrays: dict, is_valid=lambda path: True) -> None:
    """Write ``arrays`` to ``path`` (npz) unless a valid file is already there.

    Atomic (a unique temporary file, then a hard link or rename) and first
    writer wins: of several processes publishing the same key at once, all
    but the first keep the first one's file, so each of them, reading
    ``path`` afterwards, uses the same bits. A file that exists but is not
    valid (``is_valid(path)`` false: unreadable, another version or key) is
    replaced.
    """
    path = Path(path)
    tmp = _write_tmp(path, arrays)
    try:
        try:
            os.link(tmp, path)  # fails if path exists: the first writer wins
        except FileExistsError:
            if not is_valid(path):
                os.replace(tmp, path)
        except OSError:  # a file system without hard links
            if not (path.exists() and is_valid(path)):
                os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def import_capytaine():
    """``capytaine``, imported without leaving its stdout log handler on the
    root logger, its logger at WARNING (see the module docstring)."""
    root = logging.getLogger()
    before, level = list(root.handlers), root.level
    import capytaine as cpt  # noqa: PLC0415 heavy (seconds) and only for a new hydro database; its logging set-up is undone here

    for h in root.handlers[:]:
        if h not in before:
            root.removeHandler(h)
    root.setLevel(level)
    logging.getLogger("capytaine").setLevel(logging.WARNING)
    return cpt


def database_key(mesh: Mesh, omega_rad_s, headings_rad, rotation_center_m, rho_kg_m3, water_depth_m) -> str:
    """Hash of everything the database depends on."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    params = {
        "omega": [float(x) for x in omega_rad_s],
        "headings": [float(x) for x in headings_rad],
        "center": [float(x) for x in rotation_center_m],
        "rho": float(rho_kg_m3),
        "depth": float(water_depth_m),
        "version": CACHE_VERSION,
        "engine": model_cache_version(),  # another solver code or Capytaine: solved again, never reused
    }
    h.update(json.dumps(params, sort_keys=True).encode())
    return h.hexdigest()


def to_capytaine_mesh(mesh: Mesh):
    """Our panels as a Capytaine mesh (same orientation: normals into the fluid)."""
    cpt = import_capytaine()
    return cpt.Mesh(vertices=mesh.vertices, faces=mesh.faces, name=mesh.name)


def _validate(mesh, omega, headings, depth):
    if mesh.n_panels == 0:
        raise InputError("mesh", "has no panels")
    if mesh.n_panels > MAX_BEM_PANELS:
        raise LimitError("mesh", f"{mesh.n_panels} panels exceed the BEM limit of {MAX_BEM_PANELS}")
    if np.max(mesh.centers[:, 2]) > 1e-6 * max(1.0, float(np.ptp(mesh.vertices[:, 0]))):
        raise InputError("mesh", "must be the wetted part only (water frame, z <= 0)")
    if omega.ndim != 1 or len(omega) < 2:
        raise InputError("omega_rad_s", "needs at least two frequencies")
    if len(omega) > MAX_FREQUENCIES:
        raise LimitError("omega_rad_s", f"{len(omega)} frequencies exceed the limit of {MAX_FREQUENCIES}")
    if not np.all(np.isfinite(omega)) or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
        raise InputError("omega_rad_s", "must be finite, positive and strictly increasing")
    if len(headings) == 0 or not np.all(np.isfinite(headings)):
        raise InputError("headings_rad", "must be a non-empty list of finite angles")
    if not (depth > 0):
        raise InputError("water_depth_m", "must be positive or inf")


def compute_hydrodb(
    mesh: Mesh,
    omega_rad_s,
    headings_rad,
    rotation_center_m=(0.0, 0.0, 0.0),
    rho_kg_m3: float = RHO_SEA_WATER_KG_M3,
    water_depth_m: float = np.inf,
    cache_dir: str | os.PathLike | None = None,
    n_threads: int | None = None,
) -> HydroDatabase:
    """Solve (or read from the cache) the linear database for a wetted mesh.

    ``mesh`` is the wetted hull in the water frame (z <= 0), normals into the
    fluid; ``omega_rad_s`` wave frequencies (rad/s, increasing); ``headings_rad``
    wave headings (0 following, pi head); ``rotation_center_m`` the point the
    rotational modes turn about (the centre of gravity), water frame.
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    headings = np.atleast_1d(np.asarray(headings_rad, dtype=float))
    center = np.asarray(rotation_center_m, dtype=float)
    depth = float(water_depth_m)
    _validate(mesh, omega, headings, depth)
    key = database_key(mesh, omega, headings, center, rho_kg_m3, depth)
    if cache_dir is None:
        return _solve(mesh, omega, headings, center, rho_kg_m3, depth, key, n_threads)
    path = Path(cache_dir) / f"hydrodb-{key[:32]}.npz"
    db = _load_valid(path, key)
    if db is None:
        db = _solve(mesh, omega, headings, center, rho_kg_m3, depth, key, n_threads)
        publish_npz(path, db.arrays(), lambda p: _load_valid(p, key) is not None)
        # everyone, the writer included, uses the file: the same bits in every process
        db = _load_valid(path, key) or db
    return db


def _load_valid(path: Path, key: str) -> HydroDatabase | None:
    """The cached database at ``path`` if it is there, readable and of ``key``."""
    try:
        db = HydroDatabase.load(path)
    except FileNotFoundError:
        return None
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile):
        return None  # unreadable (half-written by an old version) or another version: solve again
    return db if db.key == key else None


def _solve(mesh, omega, headings, center, rho, depth, key, n_threads) -> HydroDatabase:
    import xarray as xr  # noqa: PLC0415 heavy (pandas); only a capytaine solve needs it

    cpt = import_capytaine()
    hull = to_capytaine_mesh(mesh)
    # A lid on the interior waterplane removes the irregular frequencies, whose
    # spikes in A and B would break the Kramers-Kronig consistency the
    # radiation fit relies on. It sits halfway between z = 0 and Capytaine's
    # lowest admissible position for the top frequency (at that limit the
    # lid's own resonance showed up as a spike in A near w_max).
    lid = hull.generate_lid(z=0.5 * hull.lowest_lid_position(omega_max=float(np.max(omega))))
    body = cpt.FloatingBody(
        mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=tuple(center)), center_of_mass=tuple(center)
    )
    solver = cpt.BEMSolver()
    threads = {} if n_threads is None else {"n_threads": n_threads}
    common = {"water_depth": [depth], "rho": [rho], "g": [G_M_S2]}
    rad = solver.fill_dataset(
        xr.Dataset(coords={"omega": np.append(omega, np.inf), "radiating_dof": list(DOFS), **common}),
        body,
        progress_bar=False,
        **threads,
    )
    dif = solver.fill_dataset(
        xr.Dataset(coords={"omega": omega, "wave_direction": headings, **common}),
        body,
        progress_bar=False,
        **threads,
    )
    sel = {k: v[0] for k, v in common.items() if k in rad.added_mass.dims}
    am = rad.added_mass.sel(**sel).transpose("omega", "influenced_dof", "radiating_dof")
    bd = rad.radiation_damping.sel(**sel).transpose("omega", "influenced_dof", "radiating_dof")
    am = am.sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values
    bd = bd.sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values
    sel = {k: v[0] for k, v in common.items() if k in dif.diffraction_force.dims}
    fd = dif.diffraction_force.sel(**sel).transpose("omega", "wave_direction", "influenced_dof")
    fd = fd.sel(influenced_dof=list(DOFS)).values
    # Capytaine skips a problem it cannot solve with a warning and leaves NaN:
    # never let that through as a database.
    if not (np.all(np.isfinite(am)) and np.all(np.isfinite(bd)) and np.all(np.isfinite(fd))):
        raise RuntimeError("Capytaine left unsolved problems (NaN in the database); see its log")
    # A(w)/B(w) index [i, j] = force in dof i due to motion in dof j
    return HydroDatabase(
        omega_rad_s=omega,
        added_mass=np.ascontiguousarray(am[:-1]),
        damping=np.ascontiguousarray(bd[:-1]),
        added_mass_inf=np.ascontiguousarray(am[-1]),
        headings_rad=headings,
        diffraction=np.ascontiguousarray(fd),
        rotation_center_m=center,
        rho_kg_m3=float(rho),
        water_depth_m=depth,
        key=key,
    )
