"""Hydrodynamic databases for the plant's `hydro.model = 2`, computed with Capytaine.

For one hull (a half cylinder from its length and radius, or a user's mesh file) this
computes, in deep water, for the six rigid-body modes about the centre of gravity:

- added mass A(w) and radiation damping B(w) on a frequency grid, and A at infinite
  frequency;
- the excitation force (Froude-Krylov plus diffraction) and its Froude-Krylov part per
  heading and frequency;
- a state-space fit of the radiation memory per mode pair: K(s) ~ C (sI - A)^-1 B with
  K(iw) = B(w) + iw (A(w) - A_inf), with its order and fit errors.

The file is JSON, documented in `FORMAT` below and in fmu-src/ship-ramp-ship/hydro/README.md.
Conventions are converted here, once: the project's time factor is e^{+iwt} (Capytaine's
is e^{-iwt}), so every complex excitation is the conjugate of Capytaine's. A force is then
F(t) = Re(X(w, beta) Z(t)), Z the complex elevation at the hull's centre
(eta = Re Z = a cos(w t - k (x cos beta + y sin beta))), in body axes (x forward, y to
port, z up; moments about G).
"""
import json
import math
import os

import numpy as np

FORMAT = "rampcraft-hydrodb"
VERSION = 1
MODES = ["surge", "sway", "heave", "roll", "pitch", "yaw"]
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
# The two default hulls (docs/model.md section 3) and the meshes their databases use.
HULLS = {
    "sea-base": dict(length=200.0, radius=16.0, resolution=(4, 48, 80)),
    "t-craft": dict(length=40.0, radius=6.0, resolution=(4, 48, 40)),
}
RHO, G = 1025.0, 9.81


def frequency_grid(lo=0.05, hi=3.0, step=0.05):
    n = int(round((hi - lo) / step)) + 1
    return [round(lo + i * step, 10) for i in range(n)]


def heading_grid(step_deg=15.0):
    n = int(round(360.0 / step_deg))
    return [math.radians(i * step_deg) for i in range(n)]


def half_cylinder(length, radius, resolution):
    """The immersed half of a horizontal cylinder (axis along x, deck at the waterline),
    with a lid just under the waterline that removes the irregular frequencies."""
    import capytaine as cpt

    full = cpt.mesh_horizontal_cylinder(length=length, radius=radius, center=(0, 0, 0), resolution=tuple(resolution))
    mesh = full.immersed_part()
    lid = mesh.generate_lid(z=-0.02 * radius)
    kb = 4.0 * radius / (3.0 * math.pi)
    return mesh, lid, (0.0, 0.0, -kb)


def solve(mesh, lid, cog, omegas, headings, progress=False):
    """Capytaine's dataset for the six modes about `cog`, the body, and the solved problems
    with their sources (for the Kochin functions of the mean drift)."""
    import capytaine as cpt
    import xarray as xr
    from capytaine.io.xarray import problems_from_dataset

    cpt.set_logging("ERROR")
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=cog), center_of_mass=cog, name="hull")
    solver = cpt.BEMSolver()
    coords = {"omega": list(omegas), "wave_direction": list(headings), "radiating_dof": DOFS, "water_depth": [np.inf], "rho": [RHO], "g": [G]}
    problems = problems_from_dataset(xr.Dataset(coords=coords), body)
    results = solver.solve_all(problems, keep_details=True, n_jobs=1, progress_bar=progress, _check_wavelength=False)
    ds = cpt.assemble_dataset(results)
    inf = solver.fill_dataset(xr.Dataset(coords={"omega": [np.inf], "radiating_dof": DOFS, "water_depth": [np.inf], "rho": [RHO], "g": [G]}), body, progress_bar=False)
    return ds, inf, body, results


def _matrix(da, **sel):
    return np.array(da.sel(**sel).transpose("influenced_dof", "radiating_dof").sel(influenced_dof=DOFS, radiating_dof=DOFS).values, dtype=float)


# The radiation fit: a sum of passive terms, each a damped resonator along a direction d
# of the velocity space, K(s) ~ sum_n c_n d_n d_n^T s / (s^2 + 2 zeta_n w_n s + w_n^2)
# with c_n >= 0. Each term's Hermitian part is c_n d_n d_n^T times
# 2 zeta_n w_n w^2 / |w_n^2 - w^2 + 2i zeta_n w_n w|^2 >= 0, so the fitted radiation only
# dissipates, and K(0) = 0 as it must. The weights c_n come from non-negative least squares
# over a bank of resonators (frequencies, damping ratios) and directions.
BANK_OMEGA = np.geomspace(0.1, 5.0, 36)
BANK_ZETA = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5)
ANGLES = 36


def resonators(w, bank):
    s = 1j * np.asarray(w)[:, None]
    om = np.array([b[0] for b in bank])[None, :]
    zt = np.array([b[1] for b in bank])[None, :]
    return s / (s * s + 2 * zt * om * s + om * om)


def blocks_of(k, tol=1e-2):
    """Modes coupled by the radiation (|K_ij| above tol of sqrt(|K_ii| |K_jj|)), as groups."""
    pk = np.max(np.abs(np.einsum("wii->wi", k)), axis=0)
    groups = [{i} for i in range(6)]
    for i in range(6):
        for j in range(i + 1, 6):
            if pk[i] > 0 and pk[j] > 0 and np.max(np.abs(k[:, i, j])) > tol * math.sqrt(pk[i] * pk[j]):
                gi = next(g for g in groups if i in g)
                gj = next(g for g in groups if j in g)
                if gi is not gj:
                    gi |= gj
                    groups.remove(gj)
    return [sorted(g) for g in groups if max(pk[m] for m in g) > 0]


def directions(block, pk, k=None, w=None):
    """Directions of the block's modes, for each pair of them ANGLES directions between,
    and the principal directions of the block's damping at frequencies across the grid,
    each of unit length in units where every mode's peak is 1 (d_i = e_i sqrt(peak_i))."""
    out = []
    if k is not None and len(block) > 1:
        sc = np.array([1.0 / math.sqrt(pk[m]) for m in block])
        for wi in range(0, len(w), 2):
            b = k[wi][np.ix_(block, block)].real
            b = (b + b.T) / 2 * np.outer(sc, sc)
            _, v = np.linalg.eigh(b)
            for col in v.T:
                d = np.zeros(6)
                d[block] = col / sc
                out.append(d)
    for m in block:
        d = np.zeros(6)
        d[m] = math.sqrt(pk[m])
        out.append(d)
    for x, i in enumerate(block):
        for j in block[x + 1 :]:
            for q in range(1, ANGLES):
                th = math.pi * q / ANGLES
                if abs(th - math.pi / 2) < 1e-9:
                    continue
                d = np.zeros(6)
                d[i], d[j] = math.cos(th) * math.sqrt(pk[i]), math.sin(th) * math.sqrt(pk[j])
                out.append(d)
    return out


def fit_radiation(w, k, fit_max=2.5, band=(0.3, 1.5)):
    """Passive terms fitted to K(iw) on w <= fit_max (the mesh's limit), the band
    weighted four times. Returns (terms, errors per entry: B over the band
    and K over the fitted range, relative to sqrt(peak_i peak_j) of B)."""
    w = np.asarray(w)
    use = w <= fit_max + 1e-12
    wu, ku = w[use], k[use]
    weight = np.where((wu >= band[0]) & (wu <= band[1]), 4.0, 1.0)
    pk = np.max(np.abs(np.einsum("wii->wi", ku)), axis=0)
    bank = [(om, zt) for om in BANK_OMEGA for zt in BANK_ZETA]
    g = resonators(wu, bank)
    terms = []
    for block in blocks_of(ku):
        dirs = directions(block, pk, ku, wu)
        entries = [(i, j) for x, i in enumerate(block) for j in block[x:]]
        rows = []
        rhs = []
        for i, j in entries:
            sc = math.sqrt(pk[i] * pk[j])
            col = np.array([[d[i] * d[j] for d in dirs]])  # (1, ndirs)
            m = (g[:, :, None] * col[None, :, :]).reshape(len(wu), -1) / sc * weight[:, None]
            kij = (ku[:, i, j] + ku[:, j, i]) / 2 / sc * weight
            rows += [m.real, m.imag]
            rhs += [kij.real, kij.imag]
        from scipy.optimize import nnls

        c, _ = nnls(np.vstack(rows), np.concatenate(rhs), maxiter=20000)
        c = c.reshape(len(bank), len(dirs))
        keep = c > 1e-6 * c.max()
        for b, d in zip(*np.nonzero(keep)):
            terms.append({"omega": float(bank[b][0]), "zeta": float(bank[b][1]), "direction": (dirs[d] * math.sqrt(c[b, d])).tolist()})
    return terms, radiation_errors(w, k, terms, fit_max, band)


def fitted_k(w, terms):
    g = resonators(w, [(t["omega"], t["zeta"]) for t in terms])
    d = np.array([t["direction"] for t in terms])
    return np.einsum("wn,ni,nj->wij", g, d, d)


def radiation_errors(w, k, terms, fit_max, band):
    w = np.asarray(w)
    kf = fitted_k(w, terms)
    inb = (w >= band[0]) & (w <= band[1])
    use = w <= fit_max + 1e-12
    pb = np.max(np.abs(np.einsum("wii->wi", k.real)), axis=0)
    errors = []
    for i in range(6):
        for j in range(i, 6):
            sc = math.sqrt(pb[i] * pb[j])
            if sc == 0 or np.max(np.abs(k[:, i, j])) <= 1e-3 * sc:
                continue
            errors.append(
                {
                    "i": i,
                    "j": j,
                    "damping_band": float(np.max(np.abs(kf[inb, i, j].real - k[inb, i, j].real)) / sc),
                    "transfer": float(np.max(np.abs(kf[use, i, j] - k[use, i, j])) / sc),
                }
            )
    return errors


def build(name, length=None, radius=None, resolution=None, mesh_file=None, cog=None, omegas=None, headings=None, progress=False):
    import capytaine as cpt

    omegas = frequency_grid() if omegas is None else list(omegas)
    headings = heading_grid() if headings is None else list(headings)
    if mesh_file:
        if cog is None:
            raise ValueError("a mesh file needs its centre of gravity (--cog X Y Z)")
        mesh = cpt.load_mesh(mesh_file).immersed_part()
        # The lid as low as still removes the irregular frequencies up to the grid's top.
        lid = mesh.generate_lid(z=mesh.lowest_lid_position(omega_max=max(omegas)))
        hull = {"mesh_file": os.path.basename(mesh_file)}
    else:
        mesh, lid, cog = half_cylinder(length, radius, resolution)
        hull = {"shape": "half cylinder, axis along x, deck at the waterline", "length": length, "radius": radius, "mesh_resolution": list(resolution)}
    hull.update({"panels": int(mesh.nb_faces), "lid_panels": int(lid.nb_faces), "mesh_volume": float(mesh.volume), "centre_of_gravity": list(map(float, cog))})
    ds, inf, body, results = solve(mesh, lid, cog, omegas, headings, progress)
    a_inf = _matrix(inf.added_mass, omega=np.inf)
    # Reciprocity makes A symmetric; the solver's is to a few per cent in the couplings.
    asym = float(np.max(np.abs(a_inf - a_inf.T)) / np.max(np.abs(np.diag(a_inf))))
    a_inf = (a_inf + a_inf.T) / 2
    added = np.array([_matrix(ds.added_mass, omega=w) for w in omegas])
    damping = np.array([_matrix(ds.radiation_damping, omega=w) for w in omegas])

    def forces(da):
        v = da.transpose("omega", "wave_direction", "influenced_dof").sel(influenced_dof=DOFS).values
        return np.conj(np.asarray(v, dtype=complex))

    exc, fk = forces(ds.excitation_force), forces(ds.Froude_Krylov_force)
    w = np.array(omegas)
    # Panels must be below an eighth of the wavelength (Capytaine's rule): beyond this
    # frequency the coefficients are not fitted.
    r_max = max(float(np.max(mesh.faces_radiuses)), float(np.max(lid.faces_radiuses)))
    valid = math.sqrt(2 * math.pi * G / (8 * r_max))
    hull["omega_valid_max"] = valid
    hull["added_mass_inf_asymmetry"] = asym
    k = damping + 1j * w[:, None, None] * (added - a_inf[None])
    terms, fit_err = fit_radiation(w, k, fit_max=min(2.5, valid))
    out = {
        "format": FORMAT,
        "version": VERSION,
        "name": name,
        "generator": {"tool": "python -m rampcraft hydrodb", "capytaine": cpt.__version__, "numpy": np.__version__},
        "conventions": (
            "SI units. Body axes x forward, y to port, z up; modes surge, sway, heave, roll, pitch, yaw about the "
            "centre of gravity. Time factor e^{+iwt}: a wave eta = a cos(w t - k (x cos b + y sin b)) at heading b "
            "(direction of travel from +x) loads the hull at (x, y) with Re(X(w, b) a e^{i(w t - k (x cos b + y sin b))}). "
            "Radiation: F = -A_inf a - integral K(t - s) v(s) ds, K(iw) = B(w) + iw (A(w) - A_inf), "
            "each fitted pair K_ij(s) = c (sI - a)^-1 b acting on velocity j, giving force i."
        ),
        "rho": RHO,
        "g": G,
        "water_depth": "infinite",
        "hull": hull,
        "modes": MODES,
        "omega": omegas,
        "heading": headings,
        "added_mass_inf": a_inf.tolist(),
        "added_mass": added.tolist(),
        "radiation_damping": damping.tolist(),
        "excitation_re": exc.real.tolist(),
        "excitation_im": exc.imag.tolist(),
        "froude_krylov_re": fk.real.tolist(),
        "froude_krylov_im": fk.imag.tolist(),
        "radiation_terms": terms,
        "radiation_fit_max": min(2.5, valid),
        "radiation_fit_errors": fit_err,
        "mean_drift": mean_drift_tables(body, results, omegas, headings, added, damping, np.conj(exc), a_inf, length, radius),
    }
    return out


# The hull free in the waves, for the mean drift of its motion response: the plant's rigid
# body (docs/model.md section 3: uniform density, box radii of gyration, the half cylinder's
# hydrostatics; Capytaine's for a mesh file) and its default viscous roll damping ratio.
ZETA_ROLL = 0.1


def free_body(body, a_inf, length=None, radius=None):
    """Mass, hydrostatic stiffness and the damping added to radiation, 6 x 6 about G."""
    if length is not None:
        vol = math.pi * radius**2 * length / 2
        m = RHO * vol
        mass = np.diag([m, m, m, m * (2 * radius) ** 2 / 12, m * length**2 / 12, m * (length**2 + 4 * radius**2) / 12])
        c = np.diag([0.0, 0.0, RHO * G * 2 * radius * length, RHO * G * vol * 4 * radius / (3 * math.pi), RHO * G * vol * length**2 / (3 * math.pi * radius), 0.0])
    else:
        pick = lambda da: np.array(da.sel(influenced_dof=DOFS, radiating_dof=DOFS).values, dtype=float)
        mass = pick(body.compute_rigid_body_inertia(rho=RHO))
        c = pick(body.compute_hydrostatic_stiffness(rho=RHO, g=G))
    d = np.zeros((6, 6))
    d[3, 3] = 2 * ZETA_ROLL * math.sqrt(max(c[3, 3], 0.0) * (mass[3, 3] + a_inf[3, 3]))
    return mass, c, d


def mean_drift_tables(body, results, omegas, headings, added, damping, excitation, a_inf, length=None, radius=None):
    """The mean drift loads (surge, sway, yaw; per unit wave amplitude squared) per
    frequency and heading, by the far-field momentum flux (python/rampcraft/drift.py), for
    the hull fixed (diffraction alone) and free (diffraction plus the radiation of its
    motion response). `excitation` is in Capytaine's convention (e^{-iwt})."""
    from . import drift

    mesh = body.mesh_including_lid
    r_max = float(np.max(np.hypot(mesh.faces_centers[:, 0], mesh.faces_centers[:, 1])))
    mass, c, d = free_body(body, a_inf, length, radius)
    by = {}
    for r in results:
        key = ("diffraction", r.wave_direction) if type(r).__name__ == "DiffractionResult" else ("radiation", r.radiating_dof)
        by[(float(r.omega), key)] = r.sources
    nb = len(headings)
    fixed, free, balance, balance_free, n_angles = [], [], [], [], []
    dd, dr, rr = [], [], []
    for wi, w in enumerate(omegas):
        k = w * w / G
        theta = drift.angles(k, r_max)
        n = len(theta)
        sources = [by[(float(w), ("diffraction", b))] for b in headings] + [by[(float(w), ("radiation", m))] for m in DOFS]
        h, dh = drift.kochin(mesh, k, np.stack(sources, axis=1), np.concatenate([theta, headings]))
        xi = drift.responses(mass, c, d, added[wi], damping[wi], excitation[wi], w)
        beta, on = np.array(headings), np.arange(nb)
        hd, dhd = h[:, :nb], dh[:, :nb]
        ht, dht = hd + h[:, nb:] @ xi.T, dhd + dh[:, nb:] @ xi.T
        rows = []
        power = lambda x: 0.5 * w * w * np.real(np.einsum("bi,ij,bj->b", np.conj(xi), x, xi))
        # The energy balance's residual, relative to the scattered flux; for the free hull,
        # whose far field is a near cancellation of diffraction and radiation, relative to
        # it plus the power its motions radiate (from B).
        for total, dtotal, absorbed, scale, errors in ((hd, dhd, 0.0, None, balance), (ht, dht, power(d), power(damping[wi]), balance_free)):
            rows.append(drift.mean_drift(total[:n].T, dtotal[:n].T, total[n + on, on], dtotal[n + on, on], w, k, beta, RHO))
            scattered, interference = drift.energy_flux(total[:n].T, total[n + on, on], w, k, RHO, G)
            errors.append(float(np.max(np.abs(scattered + interference + absorbed) / (scattered if scale is None else scattered + scale))))
        fixed.append(rows[0].tolist())
        free.append(rows[1].tolist())
        n_angles.append(n)
        forms = drift.quadratic_forms(h[:, :nb], dh[:, :nb], h[:, nb:], dh[:, nb:], n, w, k, beta, RHO)
        # The project's time factor: its motions are the conjugates of Capytaine's.
        dd.append(forms["dd"].tolist())
        dr.append(np.conj(forms["dr"]))
        rr.append(np.conj(forms["rr"]))
    return {
        "method": (
            "far-field momentum flux from Capytaine's Kochin functions: Maruo (1960) for surge and sway, "
            "Newman (1967) for yaw; first-order quantities only"
        ),
        "modes": ["surge", "sway", "yaw"],
        "units": "N/m^2 and N m/m^2 per wave amplitude squared",
        "fixed": fixed,
        "free": free,
        "free_body": {"mass": mass.tolist(), "stiffness": c.tolist(), "damping": d.tolist(), "zeta_roll": ZETA_ROLL},
        "energy_balance_error": {"fixed": balance, "free": balance_free},
        "kochin_angles": n_angles,
        "quadratic": {
            "description": (
                "the mean drift of any motions: for motions xi (6 complex amplitudes per metre of wave amplitude, "
                "the project's time factor e^{+iwt}, relative to the elevation at the hull's centre, about G in body axes), "
                "D = dd + 2 Re(sum_j dr_j xi_j) + sum_ij conj(xi_i) rr_ij xi_j per unit wave amplitude squared, "
                "per frequency, heading and load (surge, sway, yaw); rr does not depend on the heading. "
                "The plant evaluates them for its coupled linear motions (hydro.secondOrder = 1)"
            ),
            "layout": "dd[w][b][load]; dr[w][3 b + load][j]; rr[w][6 load + i][j]",
            "dd": dd,
            "dr_re": np.real(np.reshape(dr, (len(omegas), 3 * nb, 6))).tolist(),
            "dr_im": np.imag(np.reshape(dr, (len(omegas), 3 * nb, 6))).tolist(),
            "rr_re": np.real(np.reshape(rr, (len(omegas), 18, 6))).tolist(),
            "rr_im": np.imag(np.reshape(rr, (len(omegas), 18, 6))).tolist(),
        },
    }


def refit(db):
    """The radiation fit of a database computed again from its coefficients."""
    w = np.array(db["omega"])
    added, damping, a_inf = (np.array(db[key]) for key in ("added_mass", "radiation_damping", "added_mass_inf"))
    db["hull"].setdefault("added_mass_inf_asymmetry", float(np.max(np.abs(a_inf - a_inf.T)) / np.max(np.abs(np.diag(a_inf)))))
    a_inf = (a_inf + a_inf.T) / 2
    k = damping + 1j * w[:, None, None] * (added - a_inf[None])
    fit_max = min(2.5, db["hull"]["omega_valid_max"])
    db["radiation_terms"], db["radiation_fit_errors"] = fit_radiation(w, k, fit_max=fit_max)
    db["added_mass_inf"] = ((a_inf + a_inf.T) / 2).tolist()
    db["radiation_fit_max"] = fit_max
    return db


def write(db, path):
    """Writes through a temporary file beside `path`, renamed at the end: a failed write
    leaves no partial database. Shortest round-trip floats and no time stamps, so the same
    inputs give the same bytes."""
    tmp = f"{path}.part"
    try:
        with open(tmp, "w") as f:
            json.dump(db, f, separators=(",", ":"), sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def check_output(path):
    """Fails before the computation, not after it, when `path` cannot be written."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise OSError(f"{folder}: no such folder for --output")
    if not os.access(folder, os.W_OK):
        raise OSError(f"{folder}: not writable (--output)")


def summary(db):
    lines = [f"{db['name']}: {db['hull'].get('panels')} panels, {len(db['omega'])} frequencies, {len(db['heading'])} headings"]
    lines.append(f"  radiation memory: {len(db['radiation_terms'])} passive terms ({2 * len(db['radiation_terms'])} states)")
    for e in db["radiation_fit_errors"]:
        lines.append(
            f"  K[{MODES[e['i']]},{MODES[e['j']]}]: B error {100 * e['damping_band']:.2f} % over 0.3-1.5 rad/s, K error {100 * e['transfer']:.2f} % up to {db['radiation_fit_max']:.2f} rad/s (of the B peak)"
        )
    return "\n".join(lines)


def main(a):
    # The pair's grid is coarser: it solves a body with both hulls' panels at each frequency.
    for key, single, pair in (("omega_min", 0.05, 0.1), ("omega_max", 3.0, 2.0), ("omega_step", 0.05, 0.1)):
        if getattr(a, key) is None:
            setattr(a, key, pair if a.pair else single)
    if a.pair:
        from . import pair

        return pair.main(a)
    check_output(a.output)
    for name, path in (("--mesh", a.mesh), ("--refit", a.refit), ("--update-drift", a.update_drift)):
        if path and not os.path.isfile(path):
            raise OSError(f"{name} {path}: no such file")
    if a.refit:
        db = refit(read_database(a.refit, "--refit"))
        write(db, a.output)
        if not a.quiet:
            print(summary(db))
        return 0
    if a.update_drift:
        return update_drift(a)
    if a.hull:
        spec = HULLS[a.hull]
        res = tuple(a.resolution) if a.resolution else spec["resolution"]
        kw = dict(length=spec["length"], radius=spec["radius"], resolution=res)
    elif a.mesh:
        kw = dict(mesh_file=a.mesh, cog=a.cog)
    else:
        kw = dict(length=a.length, radius=a.radius, resolution=tuple(a.resolution or (4, 48, 40)))
    omegas = frequency_grid(a.omega_min, a.omega_max, a.omega_step)
    headings = heading_grid(a.heading_step)
    db = build(a.name or a.hull or "hull", omegas=omegas, headings=headings, progress=not a.quiet, **kw)
    write(db, a.output)
    if not a.quiet:
        print(summary(db))
    return 0


def read_database(path, option):
    """A database file given with `option`, read and checked to be one."""
    with open(path) as f:
        try:
            db = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{option} {path}: not JSON ({e})") from None
    if db.get("format") != FORMAT:
        raise ValueError(f"{option} {path}: not a {FORMAT} database")
    return db


def update_drift(a):
    """The `mean_drift` field of a default hull's database computed again on its own grids;
    every other field is kept as it is (the radiation fit, a least-squares problem that
    round-off steers, would otherwise change with the machine)."""
    db = read_database(a.update_drift, "--update-drift")
    spec = next((dict(HULLS[h], name=h) for h in HULLS if HULLS[h]["length"] == db["hull"].get("length") and HULLS[h]["radius"] == db["hull"].get("radius")), None)
    if spec is None:
        raise ValueError(f"--update-drift {a.update_drift}: not one of the default hulls ({', '.join(sorted(HULLS))})")
    res = tuple(db["hull"].get("mesh_resolution", spec["resolution"]))
    new = build(db["name"], length=spec["length"], radius=spec["radius"], resolution=res, omegas=db["omega"], headings=db["heading"], progress=not a.quiet)
    for key in ("omega", "heading", "excitation_re", "added_mass"):
        ref, got = np.array(db[key]), np.array(new[key])
        if ref.shape != got.shape or np.max(np.abs(got - ref)) > 1e-9 * np.max(np.abs(ref)):
            raise ValueError(f"--update-drift {a.update_drift}: its {key} differs from the solver's now; compute the database anew")
    db["mean_drift"] = new["mean_drift"]
    write(db, a.output)
    if not a.quiet:
        print(summary(db))
    return 0


def add_parser(sub):
    h = sub.add_parser("hydrodb", help="compute a hydrodynamic database with Capytaine (hydro.model = 2)")
    g = h.add_mutually_exclusive_group()
    g.add_argument("--hull", choices=sorted(HULLS), help="one of the default hulls")
    g.add_argument("--mesh", help="a mesh file Capytaine reads (any hull; needs --cog)")
    g.add_argument("--refit", metavar="DATABASE", help="fit the radiation memory of an existing database again")
    g.add_argument("--update-drift", metavar="DATABASE", help="compute the mean drift tables of a default hull's database again, keeping the rest")
    g.add_argument("--pair", action="store_true", help="the two default hulls solved together, a ramp length apart (hydrodynamic interaction)")
    h.add_argument("--length", type=float, help="half cylinder length [m] (without --hull or --mesh)")
    h.add_argument("--radius", type=float, help="half cylinder radius [m]")
    h.add_argument("--resolution", type=int, nargs=3, metavar=("NR", "NTHETA", "NX"), help="cylinder mesh resolution (full circle)")
    h.add_argument("--cog", type=float, nargs=3, metavar=("X", "Y", "Z"), help="centre of gravity of a mesh file's hull [m]")
    h.add_argument("--ramp-length", type=float, nargs="+", metavar="L", help="--pair: the ramp lengths [m] (default 5 8 12)")
    h.add_argument("--resolution-sb", type=int, nargs=3, metavar=("NR", "NTHETA", "NX"), help="--pair: the Sea Base's mesh resolution")
    h.add_argument("--resolution-tc", type=int, nargs=3, metavar=("NR", "NTHETA", "NX"), help="--pair: the T-Craft's mesh resolution")
    h.add_argument("--omega-min", type=float, help="[rad/s] (default 0.05; 0.1 with --pair)")
    h.add_argument("--omega-max", type=float, help="[rad/s] (default 3.0; 2.0 with --pair)")
    h.add_argument("--omega-step", type=float, help="[rad/s] (default 0.05; 0.1 with --pair)")
    h.add_argument("--heading-step", type=float, default=15.0, help="[deg], over the full circle")
    h.add_argument("--name")
    h.add_argument("--quiet", action="store_true")
    h.add_argument("--output", required=True)
    return h
