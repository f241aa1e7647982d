"""The two default hulls solved together: hydrodynamic interaction (`hydrodb --pair`).

The Sea Base and the T-Craft lie a ramp length apart, end to end: the Sea Base's centre at
the origin, the T-Craft's a ramp length astern of its stern, at
x = -(L_SB/2 + ramp length + L_TC/2), y = 0, both facing +x (the plant's rest pose,
`load_pose` in fmu-src/ship-ramp-ship/src/plant/forces.rs). At this distance (a 5-12 m gap
against a 40 m and a 200 m hull) each hull is in the other's near field: the Sea Base
shields the T-Craft from some waves, the two radiate onto each other, and the water in the
gap can resonate. Capytaine solves them as one body with 12 degrees of freedom (each hull's
six rigid-body modes about its own centre of gravity), per ramp length:

- added mass A(w) and radiation damping B(w), 12 x 12, and A at infinite frequency;
- the excitation (Froude-Krylov plus diffraction, the other hull in the water) of the 12
  modes per frequency and heading;
- the wave elevation at the centre of the gap, for the hulls held (incident plus diffracted
  wave) and per unit motion of each mode (radiated wave);

and each hull alone on the same mesh and frequencies, so the interaction is the difference.

Conventions are those of the single-hull databases (hydrodb.py): time factor e^{+iwt} (the
conjugate of Capytaine's), body axes x forward, y to port, z up, moments about each hull's
G, and each hull's excitation per unit wave amplitude with its phase referred to that
hull's own centre: the wave eta = a cos(w t - k (x cos b + y sin b)) loads hull h, centred
at (x_h, y_h), with Re(X_h(w, b) a e^{i(w t - k (x_h cos b + y_h sin b))}), as the plant
evaluates each hull's wave load at its own position. A coupled solve of the 12 modes needs
one phase reference: X_h e^{-ik (x_h cos b + y_h sin b)} refers it to the origin.
"""
import math
import time

import numpy as np

from .hydrodb import DOFS, G, HULLS, MODES, RHO, frequency_grid, free_body, half_cylinder, heading_grid, write

FORMAT = "rampcraft-hydrodb-pair"
VERSION = 1
NAMES = ("sea-base", "t-craft")
# Capytaine's names of the component bodies (it names a multibody's dofs "<body>__<dof>").
BODY = {"sea-base": "sea_base", "t-craft": "t_craft"}
RAMP_LENGTHS = (5.0, 8.0, 12.0)


def centres(ramp_length):
    """The hulls' centres on the waterline, {name: (x, y)}, as the plant's rest pose puts them."""
    l_sb, l_tc = HULLS["sea-base"]["length"], HULLS["t-craft"]["length"]
    return {"sea-base": (0.0, 0.0), "t-craft": (-(l_sb / 2 + ramp_length + l_tc / 2), 0.0)}


def gap_centre(ramp_length):
    """The middle of the water between the Sea Base's stern and the T-Craft's bow (x, y)."""
    return (-(HULLS["sea-base"]["length"] / 2 + ramp_length / 2), 0.0)


def hull_body(name, resolution, centre=(0.0, 0.0)):
    """One default hull as a Capytaine body, its six modes about its own G."""
    import capytaine as cpt

    spec = HULLS[name]
    mesh, lid, cog = half_cylinder(spec["length"], spec["radius"], resolution)
    shift = (centre[0], centre[1], 0.0)
    g = (centre[0] + cog[0], centre[1] + cog[1], cog[2])
    return cpt.FloatingBody(
        mesh=mesh.translated(shift), lid_mesh=lid.translated(shift), dofs=cpt.rigid_body_dofs(rotation_center=g), center_of_mass=g, name=BODY[name]
    )


def solve(body, names, where, omegas, headings, gap=None, progress=False):
    """A (w, n, n), B, A_inf (n, n), X (w, headings, n) in the project's convention with each
    hull's phase referred to its centre `where[name]`, and, with a gap point, the total
    elevation there for the hulls held (w, headings; per unit incident amplitude, referred
    to the incident wave at that point) and the radiated elevation per unit motion (w, n)."""
    import capytaine as cpt
    import xarray as xr
    from capytaine.bem.airy_waves import airy_waves_free_surface_elevation
    from capytaine.io.xarray import problems_from_dataset

    cpt.set_logging("ERROR")
    labels = list(DOFS) if len(names) == 1 else [f"{BODY[n]}__{d}" for n in names for d in DOFS]
    solver = cpt.BEMSolver()
    nw, nb, n = len(omegas), len(headings), len(labels)
    added, damping = np.zeros((nw, n, n)), np.zeros((nw, n, n))
    exc = np.zeros((nw, nb, n), dtype=complex)
    gap_d, gap_r = np.zeros((nw, nb), dtype=complex), np.zeros((nw, n), dtype=complex)
    point = None if gap is None else np.array([[gap[0], gap[1], 0.0]])
    for wi, w in enumerate(omegas):
        t0 = time.time()
        coords = {"omega": [w], "wave_direction": list(headings), "radiating_dof": labels, "water_depth": [np.inf], "rho": [RHO], "g": [G]}
        problems = problems_from_dataset(xr.Dataset(coords=coords), body)
        results = solver.solve_all(problems, keep_details=gap is not None, n_jobs=1, progress_bar=False, _check_wavelength=False)
        ds = cpt.assemble_dataset(results, hydrostatics=False)
        pick = lambda da: np.array(da.sel(omega=w).transpose("influenced_dof", "radiating_dof").sel(influenced_dof=labels, radiating_dof=labels).values, dtype=float)
        added[wi], damping[wi] = pick(ds.added_mass), pick(ds.radiation_damping)
        x = np.asarray(ds.excitation_force.sel(omega=w).transpose("wave_direction", "influenced_dof").sel(influenced_dof=labels).values, dtype=complex)
        exc[wi] = np.conj(x) * rephase(w, headings, names, where)
        if gap is not None:
            # The elevation of a solved problem at the point, eta = (i w / g) phi in Capytaine's
            # e^{-iwt}, phi = S sigma from the panels' sources (one row of S per frequency).
            s_row = solver.engine.build_S_matrix(point, body.mesh_including_lid, free_surface=0.0, water_depth=np.inf, wavenumber=w * w / G)
            eta = lambda r: complex((1j * w / G) * (s_row @ r.sources)[0])
            for r in results:
                if type(r).__name__ == "DiffractionResult":
                    inc = complex(airy_waves_free_surface_elevation(point[:, :2], r).ravel()[0])
                    gap_d[wi, list(headings).index(r.wave_direction)] = np.conj((inc + eta(r)) / inc)
                else:
                    gap_r[wi, labels.index(r.radiating_dof)] = np.conj(eta(r))
        if progress:
            print(f"  omega {w:.3f} rad/s: {len(problems)} problems, {time.time() - t0:.1f} s", flush=True)
    inf = solver.fill_dataset(
        xr.Dataset(coords={"omega": [np.inf], "radiating_dof": labels, "water_depth": [np.inf], "rho": [RHO], "g": [G]}), body, progress_bar=False
    )
    a_inf = np.array(inf.added_mass.sel(omega=np.inf).transpose("influenced_dof", "radiating_dof").sel(influenced_dof=labels, radiating_dof=labels).values, dtype=float)
    return added, damping, a_inf, exc, gap_d, gap_r


def rephase(w, headings, names, where):
    """Per heading and mode, the factor that turns Capytaine's excitation (conjugated: phase
    referred to the origin) into one referred to each hull's centre: e^{+ik (x_h cos b + y_h sin b)}."""
    k = w * w / G
    out = []
    for b in headings:
        row = []
        for name in names:
            x, y = where[name]
            row += [np.exp(1j * k * (x * math.cos(b) + y * math.sin(b)))] * 6
        out.append(row)
    return np.array(out)


def to_origin(w, headings, x, where):
    """The excitation (headings, 12) of a pair with each hull's phase referred to the origin."""
    return x * np.conj(rephase(w, headings, NAMES, where))


def _complex(db, key):
    return np.array(db[key + "_re"]) + 1j * np.array(db[key + "_im"])


def build(ramp_lengths=RAMP_LENGTHS, omegas=None, headings=None, resolution=None, progress=False):
    """The pair database (a dict) for these ramp lengths; `resolution` {name: (nr, ntheta, nx)}."""
    import capytaine as cpt

    omegas = frequency_grid(0.1, 2.0, 0.1) if omegas is None else [float(w) for w in omegas]
    headings = heading_grid() if headings is None else [float(b) for b in headings]
    resolution = {n: tuple((resolution or {}).get(n) or HULLS[n]["resolution"]) for n in NAMES}
    hulls, alone = {}, {}
    for name in NAMES:
        spec = HULLS[name]
        body = hull_body(name, resolution[name])
        r_max = max(float(np.max(body.mesh.faces_radiuses)), float(np.max(body.lid_mesh.faces_radiuses)))
        hulls[name] = {
            "shape": "half cylinder, axis along x, deck at the waterline",
            "length": spec["length"],
            "radius": spec["radius"],
            "mesh_resolution": list(resolution[name]),
            "panels": int(body.mesh.nb_faces),
            "lid_panels": int(body.lid_mesh.nb_faces),
            "centre_of_gravity": [0.0, 0.0, float(body.center_of_mass[2])],
            # Panels below an eighth of the wavelength (Capytaine's rule).
            "omega_valid_max": math.sqrt(2 * math.pi * G / (8 * r_max)),
        }
        if progress:
            print(f"{name} alone ({hulls[name]['panels']} + {hulls[name]['lid_panels']} panels)", flush=True)
        a, b, a_inf, x, _, _ = solve(body, [name], {name: (0.0, 0.0)}, omegas, headings, progress=progress)
        alone[name] = {"added_mass_inf": a_inf.tolist(), "added_mass": a.tolist(), "radiation_damping": b.tolist(), "excitation_re": x.real.tolist(), "excitation_im": x.imag.tolist()}
    pairs = []
    for length in ramp_lengths:
        where = centres(length)
        body = hull_body("sea-base", resolution["sea-base"], where["sea-base"]) + hull_body("t-craft", resolution["t-craft"], where["t-craft"])
        if progress:
            print(f"pair, ramp length {length:g} m ({body.mesh.nb_faces} + {body.lid_mesh.nb_faces} panels)", flush=True)
        a, b, a_inf, x, gd, gr = solve(body, list(NAMES), where, omegas, headings, gap=gap_centre(length), progress=progress)
        pairs.append(
            {
                "ramp_length": float(length),
                "centres": [list(where[n]) for n in NAMES],
                "gap_centre": list(gap_centre(length)),
                "added_mass_inf": a_inf.tolist(),
                "added_mass": a.tolist(),
                "radiation_damping": b.tolist(),
                "excitation_re": x.real.tolist(),
                "excitation_im": x.imag.tolist(),
                "gap_elevation_re": gd.real.tolist(),
                "gap_elevation_im": gd.imag.tolist(),
                "gap_radiation_re": gr.real.tolist(),
                "gap_radiation_im": gr.imag.tolist(),
            }
        )
    return {
        "format": FORMAT,
        "version": VERSION,
        "name": "sea-base+t-craft",
        "generator": {"tool": "python -m rampcraft hydrodb --pair", "capytaine": cpt.__version__, "numpy": np.__version__},
        "conventions": (
            "SI units, deep water. Each hull's body axes x forward, y to port, z up; per hull the modes surge, sway, heave, "
            "roll, pitch, yaw about its own centre of gravity; the 12 dofs are the Sea Base's six then the T-Craft's. "
            "Time factor e^{+iwt}: a wave eta = a cos(w t - k (x cos b + y sin b)) at heading b (direction of travel from +x) "
            "loads hull h, centred at (x_h, y_h), with Re(X_h(w, b) a e^{i(w t - k (x_h cos b + y_h sin b))}). "
            "Radiation force on dof i from the velocity v_j e^{iwt} of dof j: -(iw A_ij + B_ij) v_j."
        ),
        "rho": RHO,
        "g": G,
        "water_depth": "infinite",
        "bodies": list(NAMES),
        "modes": MODES,
        "hulls": hulls,
        "omega": omegas,
        "heading": headings,
        "alone": alone,
        "pairs": pairs,
    }


def main(a):
    """`python -m rampcraft hydrodb --pair`."""
    from .hydrodb import check_output

    check_output(a.output)
    lengths = a.ramp_length or list(RAMP_LENGTHS)
    if any(not (length > 0 and math.isfinite(length)) for length in lengths):
        raise ValueError("--ramp-length: each length must be positive")
    omegas = frequency_grid(a.omega_min, a.omega_max, a.omega_step)
    resolution = {"sea-base": a.resolution_sb, "t-craft": a.resolution_tc}
    t0 = time.time()
    db = build(lengths, omegas, heading_grid(a.heading_step), resolution, progress=not a.quiet)
    elapsed = time.time() - t0
    write(db, a.output)
    if not a.quiet:
        print(summary(db))
        print(f"  {elapsed:.0f} s")
    return 0


def summary(db):
    h = db["hulls"]
    lines = [
        f"{db['name']}: ramp lengths {', '.join(format(p['ramp_length'], 'g') for p in db['pairs'])} m, {len(db['omega'])} frequencies, {len(db['heading'])} headings",
        "  " + ", ".join(f"{n} {h[n]['panels']} + {h[n]['lid_panels']} lid panels (valid to {h[n]['omega_valid_max']:.2f} rad/s)" for n in NAMES),
    ]
    return "\n".join(lines)


# --- What the interaction does -------------------------------------------------------------


def tables(db, pair):
    """(A, B, X) of the pair `pair` (an entry of db["pairs"]) and the same with the hulls
    alone (block diagonal), as arrays over the frequency grid."""
    a, b = np.array(pair["added_mass"]), np.array(pair["radiation_damping"])
    x = _complex(pair, "excitation")
    nw, n = a.shape[0], a.shape[1]
    a0, b0 = np.zeros_like(a), np.zeros_like(b)
    x0 = np.zeros_like(x)
    for h, name in enumerate(NAMES):
        s = slice(6 * h, 6 * h + 6)
        al = db["alone"][name]
        a0[:, s, s], b0[:, s, s] = np.array(al["added_mass"]), np.array(al["radiation_damping"])
        x0[:, :, s] = _complex(al, "excitation")
    return (a, b, x), (a0, b0, x0)


def rigid(db):
    """The 12 x 12 mass, hydrostatic stiffness and added damping of the two free hulls
    (`free_body`: the plant's rigid bodies, viscous roll damping ratio 0.1)."""
    m, c, d = np.zeros((12, 12)), np.zeros((12, 12)), np.zeros((12, 12))
    for h, name in enumerate(NAMES):
        s = slice(6 * h, 6 * h + 6)
        a_inf = np.array(db["alone"][name]["added_mass_inf"])
        m[s, s], c[s, s], d[s, s] = free_body(None, a_inf, HULLS[name]["length"], HULLS[name]["radius"])
    return m, c, d


def responses(db, pair, which="pair"):
    """Motions per unit wave amplitude (frequencies, headings, 12), each hull's phase referred
    to the origin: (C - w^2 (M + A) + iw (B + D)) xi = X, e^{+iwt}, with the interaction
    (`which` = "pair") or without it ("alone": the block-diagonal single-hull coefficients)."""
    (a, b, x), (a0, b0, x0) = tables(db, pair)
    if which == "alone":
        a, b, x = a0, b0, x0
    m, c, d = rigid(db)
    where = dict(zip(NAMES, map(tuple, pair["centres"])))
    out = np.zeros_like(x)
    for wi, w in enumerate(db["omega"]):
        z = c - w * w * (m + a[wi]) + 1j * w * (b[wi] + d)
        out[wi] = np.linalg.solve(z, to_origin(w, db["heading"], x[wi], where).T).T
    return out


def ends_relative_heave(xi):
    """The vertical motion of the T-Craft's bow less that of the Sea Base's stern, both at
    deck level on the centreline (the ramp's attachment points): z = heave + y roll - x pitch."""
    l_sb, l_tc = HULLS["sea-base"]["length"], HULLS["t-craft"]["length"]
    stern = xi[..., 2] + (l_sb / 2) * xi[..., 4]
    bow = xi[..., 8] - (l_tc / 2) * xi[..., 10]
    return bow - stern


def heading_index(db, deg):
    h = np.degrees(db["heading"])
    i = int(np.argmin(np.abs((h - deg + 180) % 360 - 180)))
    if abs((h[i] - deg + 180) % 360 - 180) > 1e-6:
        raise ValueError(f"no heading {deg} deg in the database")
    return i


def report(db, headings_deg=(0.0, 45.0, 90.0, 180.0), rao_headings=(0.0, 45.0, 90.0)):
    """The interaction's measures as text: shielding of the T-Craft's excitation, the change of
    its added mass and damping, the gap's elevation and the RAOs with and without interaction."""
    w = np.array(db["omega"])
    valid = min(db["hulls"][n]["omega_valid_max"] for n in NAMES)
    lines = [f"frequencies {w[0]:g}-{w[-1]:g} rad/s (mesh valid to {valid:.2f} rad/s); T-Craft modes 6-11"]
    for pair in db["pairs"]:
        (a, b, x), (a0, b0, x0) = tables(db, pair)
        lines.append(f"\n== ramp length {pair['ramp_length']:g} m ==")
        lines.append("T-Craft excitation |X_pair| / |X_alone| (heave, roll, pitch, sway, surge) per frequency:")
        for deg in headings_deg:
            bi = heading_index(db, deg)
            lines.append(f" heading {deg:g} deg")
            for mode in (2, 3, 4, 1, 0):
                ratio = np.abs(x[:, bi, 6 + mode]) / np.maximum(np.abs(x0[:, bi, 6 + mode]), 1e-30)
                big = np.abs(x0[:, bi, 6 + mode]) > 1e-3 * np.max(np.abs(x0[:, :, 6 + mode]))
                lines.append(f"  {MODES[mode]:5s} " + " ".join(f"{r:5.2f}" if ok else "   - " for r, ok in zip(ratio, big)))
        lines.append("T-Craft A_pair/A_alone and B_pair/B_alone (diagonal):")
        for mode in (2, 3, 4, 1):
            i = 6 + mode
            lines.append(f"  A {MODES[mode]:5s} " + " ".join(f"{r:5.2f}" for r in a[:, i, i] / a0[:, i, i]))
            lines.append(f"  B {MODES[mode]:5s} " + " ".join(f"{r:5.2f}" if b0[k, i, i] > 1e-3 * b0[:, i, i].max() else "   - " for k, r in enumerate(b[:, i, i] / np.where(b0[:, i, i] > 0, b0[:, i, i], 1))))
        gap = _complex(pair, "gap_elevation")
        lines.append("gap centre elevation |eta| / a, hulls held (peak within the mesh's range):")
        for deg in headings_deg:
            bi = heading_index(db, deg)
            k = int(np.argmax(np.where(w <= valid, np.abs(gap[:, bi]), -1)))
            lines.append(f"  {deg:5g} deg " + " ".join(f"{v:5.2f}" for v in np.abs(gap[:, bi])) + f"   peak {np.abs(gap[k, bi]):.2f} at {w[k]:g} rad/s")
        xi, xi0 = responses(db, pair), responses(db, pair, "alone")
        lines.append("RAOs with (pair) and without (alone) interaction: T-Craft heave [m/m], roll, pitch [deg/m], ends' relative heave [m/m] (peaks within the mesh's range):")
        for deg in rao_headings:
            bi = heading_index(db, deg)
            lines.append(f" heading {deg:g} deg")
            for label, f in (("heave", lambda v: np.abs(v[..., 8])), ("roll", lambda v: np.degrees(np.abs(v[..., 9]))), ("pitch", lambda v: np.degrees(np.abs(v[..., 10]))), ("rel.heave", lambda v: np.abs(ends_relative_heave(v)))):
                for tag, v in (("pair", xi), ("alone", xi0)):
                    r = f(v[:, bi])
                    k = int(np.argmax(np.where(w <= valid, r, -1)))
                    lines.append(f"  {label:9s} {tag:5s} " + " ".join(f"{x:5.2f}" for x in r) + f"   peak {r[k]:.2f} at {w[k]:g} rad/s")
    lines.append("\nomega [rad/s]: " + " ".join(f"{v:5.2f}" for v in w))
    return "\n".join(lines)


def add_report_parser(sub):
    r = sub.add_parser("pair-report", help="what the hydrodynamic interaction of a pair database does (tables)")
    r.add_argument("database")
    r.add_argument("--headings", type=float, nargs="+", default=[0.0, 45.0, 90.0, 180.0], help="[deg] for the shielding and the gap")
    return r


def main_report(a):
    import json

    with open(a.database) as f:
        db = json.load(f)
    if db.get("format") != FORMAT:
        raise ValueError(f"{a.database}: not a {FORMAT} database")
    print(report(db, headings_deg=a.headings))
    return 0
