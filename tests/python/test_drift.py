"""The mean drift loads of the hydrodynamic database (python/rampcraft/drift.py): the Kochin
normalisation against the solver's far field, energy conservation, a closed form for the
vertical cylinder, the yaw moment's reference point, and the hull's symmetries. Small
meshes, a few frequencies: each test runs in seconds."""
import math
import pathlib
import sys

import numpy as np
import pytest
from scipy.special import h1vp, jvp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python"))
from rampcraft import drift, hydrodb  # noqa: E402

cpt = pytest.importorskip("capytaine")
RHO, G = hydrodb.RHO, hydrodb.G


def cylinder_body(radius=1.0, draught=3.0, resolution=(6, 48, 30), dofs=False):
    """A truncated vertical circular cylinder, deep enough (k T >= 3 at the frequencies used)
    that waves under it carry e^{-2kT} < 0.25 % of the energy: the bottom-mounted cylinder's
    closed form holds for it."""
    cpt.set_logging("ERROR")
    # Twice as long and cut at the waterline: the cut leaves no deck panels at z = 0.
    nr, nt, nz = resolution
    mesh = cpt.mesh_vertical_cylinder(length=2 * draught, radius=radius, center=(0, 0, 0), resolution=(nr, nt, 2 * nz)).immersed_part()
    lid = mesh.generate_lid(z=-0.02 * radius)
    kw = dict(dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0))) if dofs else {}
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid, **kw)


def diffraction(body, omega, beta):
    return cpt.BEMSolver().solve(cpt.DiffractionProblem(body=body, omega=omega, wave_direction=beta, rho=RHO, g=G), keep_details=True)


def fixed_drift(result, beta, offset=(0.0, 0.0)):
    """[F_x, F_y, M_z] and the energy fluxes (scattered, interference) of a diffraction result."""
    k, w = result.wavenumber, result.omega
    mesh = result.body.mesh_including_lid
    theta = drift.angles(k, float(np.max(np.hypot(*mesh.faces_centers[:, :2].T))) + math.hypot(*offset))
    h, dh = drift.kochin(mesh, k, result.sources[:, None], np.append(theta, beta))
    n = len(theta)
    f = drift.mean_drift(h[:n, 0], dh[:n, 0], h[n, 0], dh[n, 0], w, k, beta, RHO)
    return f, drift.energy_flux(h[:n, 0], h[n, 0], w, k, RHO, G)


# The bottom-mounted vertical cylinder in deep water (MacCamy and Fuchs 1954): on r = R the
# total potential is phi = -i g/w e^{kz} sum_m eps_m i^m 2i/(pi kR H_m'(kR)) cos m theta, and
# far away the scattered elevation is eta_s ~ sqrt(2/(pi k r)) e^{i(kr - pi/4)}
# sum_m eps_m (-J_m'(kR)/H_m'(kR)) cos m theta (unit amplitude, waves along +x).
def cylinder_near_field(kr, radius=1.0, n=2048):
    """Mean force per unit amplitude squared, over rho g R, by pressure integration on the
    exact solution (Havelock 1940; Pinkster's near field): the waterline term
    -rho g/4 |eta|^2 n and the quadratic velocity term rho/4 |grad phi|^2 n over the hull."""
    k = kr / radius
    w = math.sqrt(G * k)
    theta = np.arange(n) * (2 * math.pi / n)
    m = np.arange(int(kr) + 30)
    c = (-1j * G / w) * np.where(m == 0, 1, 2) * 1j**m * 2j / (math.pi * kr * h1vp(m, kr))
    f = np.cos(np.outer(theta, m)) @ c
    df = (-m * np.sin(np.outer(theta, m))) @ c
    # |eta|^2 = (w/g)^2 |f|^2 = k/g |f|^2 at the waterline; int e^{2kz} dz = 1/(2k).
    density = -RHO * G / 4 * (k / G) * np.abs(f) ** 2 + RHO / 4 * (np.abs(df) ** 2 / radius**2 + k * k * np.abs(f) ** 2) / (2 * k)
    return np.sum(density * np.cos(theta)) * radius * 2 * math.pi / n / (RHO * G * radius)


def cylinder_far_field(kr, radius=1.0, n=2048):
    """The same force from the far field's momentum flux (Maruo), written in the scattered
    elevation: F = rho g/4 int |eta_s|^2 r (1 - cos theta) dtheta, over rho g R."""
    k = kr / radius
    theta = np.arange(n) * (2 * math.pi / n)
    m = np.arange(int(kr) + 30)
    s = np.cos(np.outer(theta, m)) @ (np.where(m == 0, 1, 2) * (-jvp(m, kr) / h1vp(m, kr)))
    return RHO * G / 4 * 2 / (math.pi * k) * np.sum(np.abs(s) ** 2 * (1 - np.cos(theta))) * 2 * math.pi / n / (RHO * G * radius)


def test_the_closed_form_near_and_far_field_agree_and_reach_the_short_wave_limit():
    # Two independent routes on the exact cylinder solution agree to round-off, and the force
    # tends to the geometric-optics limit (2/3) rho g a^2 R as kR grows: each surface element
    # reflects like a wall (rho g a^2 cos^2 / 2), so int cos^3 over the lit half gives 4/3.
    for kr in (0.5, 1.0, 2.0, 5.0):
        near, far = cylinder_near_field(kr), cylinder_far_field(kr)
        assert abs(near / far - 1) < 1e-9, (kr, near, far)
    assert abs(cylinder_near_field(80.0) / (2 / 3) - 1) < 0.005, cylinder_near_field(80.0)
    # Long waves pass: the force vanishes as (kR)^3.
    assert cylinder_near_field(0.1) < 0.01


def test_the_kochin_function_is_capytaines_and_gives_the_solvers_far_field():
    body = cylinder_body(resolution=(4, 32, 20))
    w, beta = math.sqrt(G * 1.0), 0.3
    res = diffraction(body, w, beta)
    k = res.wavenumber
    theta = np.array([0.3, 1.5, 3.0])
    h, dh = drift.kochin(body.mesh_including_lid, k, res.sources[:, None], theta)
    assert np.allclose(h[:, 0], cpt.post_pro.compute_kochin(res, theta), rtol=1e-12, atol=0)
    e = 1e-6
    hp, _ = drift.kochin(body.mesh_including_lid, k, res.sources[:, None], theta + e)
    hm, _ = drift.kochin(body.mesh_including_lid, k, res.sources[:, None], theta - e)
    assert np.allclose(dh[:, 0], (hp - hm)[:, 0] / (2 * e), rtol=1e-6)
    # phi_s ~ C H e^{kz} e^{ikR}/sqrt(R): the solver's potential at kR = 120 against it. The
    # next term of the expansion is O(1/kR), half a per cent here (1 %, 2 % at 60 and 30).
    r, z = 120.0, -0.5
    points = np.stack([r * np.cos(theta), r * np.sin(theta), np.full(3, z)], axis=1)
    phi = cpt.BEMSolver().compute_potential(points, res)
    want = drift.far_field_constant(k) * h[:, 0] * math.exp(k * z) * np.exp(1j * k * r) / math.sqrt(r)
    assert np.max(np.abs(phi / want - 1)) < 0.01, phi / want


def test_the_drift_on_a_vertical_cylinder_matches_the_closed_form_and_conserves_energy():
    body = cylinder_body()
    for kr, tol in ((1.0, 0.04), (2.0, 0.04)):
        w = math.sqrt(G * kr)
        f0, (scattered, interference) = fixed_drift(diffraction(body, w, 0.0), 0.0)
        exact = cylinder_near_field(kr) * RHO * G
        # 2.5 % and 1.5 % above it on this mesh (1728 panels); 3.5 % and 1.7 % on 768 and
        # 1.7 % and 1.4 % on 3816 panels: the panel error, converging as the panels shrink.
        assert abs(f0[0] / exact - 1) < tol, (kr, f0[0], exact)
        assert abs(f0[1]) < 1e-9 * exact and abs(f0[2]) < 1e-6 * exact
        # Energy: what is scattered is taken from the incident wave (the optical theorem),
        # to 0.5 % and 0.8 % here.
        assert abs(scattered + interference) < 0.02 * scattered, (kr, scattered, interference)
        if kr == 2.0:
            # Axisymmetry: the same force along any heading, to the 48-sided polygon's
            # difference from a circle (0.2 %).
            beta = 0.7
            f1, _ = fixed_drift(diffraction(body, w, beta), beta)
            assert abs(math.hypot(f1[0], f1[1]) / f0[0] - 1) < 0.01
            assert abs(math.atan2(f1[1], f1[0]) - beta) < 0.01
            assert abs(f1[2]) < 1e-3 * f0[0] * 1.0  # [N m] against [N] times R = 1 m


def test_the_radiated_power_of_a_unit_motion_is_its_damping():
    # A radiation problem is per unit displacement: the far field's energy flux is w^2 B/2.
    body = cylinder_body(draught=1.0, resolution=(6, 48, 12), dofs=True)
    w = math.sqrt(G * 1.0)
    solver = cpt.BEMSolver()
    for dof in ("Surge", "Heave", "Pitch"):
        res = solver.solve(cpt.RadiationProblem(body=body, omega=w, radiating_dof=dof, rho=RHO, g=G), keep_details=True)
        k = res.wavenumber
        theta = drift.angles(k, 1.0)
        h, _ = drift.kochin(body.mesh_including_lid, k, res.sources[:, None], theta)
        flux, _ = drift.energy_flux(h[:, 0], h[0, 0], w, k, RHO, G)
        b = res.radiation_damping[dof]
        # +2.1 %, -5.7 %, +4.9 % on these 864 panels; +3.1, -6.8, +6.4 % on 384 and +1.4,
        # -4.2, +3.4 % on 2016: the panel error of B from the pressure, converging. A wrong
        # normalisation (per velocity, not displacement) would be a factor w^2 = 9.8 off.
        assert abs(flux / (0.5 * w * w * b) - 1) < 0.08, (dof, flux, 0.5 * w * w * b)


def test_the_yaw_moment_moves_with_the_reference_point():
    # The hull moved to p: its drift force is the same and the moment about the origin is the
    # moment about the hull plus p x F. This fixes the yaw formula's interference term against
    # the force's (a wrong constant or sign in either breaks it).
    mesh, lid, _ = hydrodb.half_cylinder(40.0, 6.0, (2, 24, 16))
    p = np.array([7.0, -4.0, 0.0])
    w, beta = 0.8, math.radians(45)
    out = []
    for shift in (np.zeros(3), p):
        body = cpt.FloatingBody(mesh=mesh.translated(shift), lid_mesh=lid.translated(shift))
        out.append(fixed_drift(diffraction(body, w, beta), beta, offset=shift[:2])[0])
    (fx, fy, mz), (gx, gy, gz) = out
    assert abs(gx - fx) < 1e-3 * abs(fx) and abs(gy - fy) < 1e-3 * abs(fy), (out)
    want = mz + p[0] * fy - p[1] * fx
    assert abs(mz) > 0.1 * abs(p[0] * fy - p[1] * fx)
    assert abs(gz - want) < 1e-3 * abs(want), (gz, want, mz)


@pytest.fixture(scope="module")
def hull_db():
    """The database of a coarse T-Craft (its dimensions), in process, on a few frequencies."""
    return hydrodb.build("coarse", length=40.0, radius=6.0, resolution=(2, 24, 16), omegas=[0.4, 0.7, 1.0, 1.3], headings=hydrodb.heading_grid(45.0))


def test_the_hulls_drift_keeps_its_symmetries(hull_db):
    md = hull_db["mean_drift"]
    assert md["modes"] == ["surge", "sway", "yaw"]
    deg = [round(math.degrees(b)) for b in hull_db["heading"]]
    at = {d: i for i, d in enumerate(deg)}
    for case in ("fixed", "free"):
        t = np.array(md[case])
        assert t.shape == (4, 8, 3)
        # Per frequency and load, over the headings, of the fixed hull: the free hull's drift
        # is a near cancellation in long waves, its residual measured against the terms
        # that cancel.
        scale = np.max(np.abs(np.array(md["fixed"])), axis=1)
        rel = lambda x, j: np.abs(x) / scale[:, j]
        # Waves along the axis of a hull symmetric port to starboard: no sway, no yaw.
        for d in (0, 180):
            assert np.all(rel(t[:, at[d], 1], 1) < 1e-6) and np.all(rel(t[:, at[d], 2], 2) < 1e-6), (case, d)
        # Fore and aft symmetric: surge changes sign between 0 and 180 degrees.
        assert np.all(rel(t[:, at[0], 0] + t[:, at[180], 0], 0) < 1e-3), case
        for d in (45, 90, 135):
            # Mirror in the centreplane: beta -> -beta flips sway and yaw.
            m = at[(360 - d) % 360]
            assert np.all(rel(t[:, at[d], 0] - t[:, m, 0], 0) < 1e-3), (case, d)
            assert np.all(rel(t[:, at[d], 1] + t[:, m, 1], 1) < 1e-3), (case, d)
            assert np.all(rel(t[:, at[d], 2] + t[:, m, 2], 2) < 1e-3), (case, d)
            # Mirror in the midship plane: beta -> 180 - beta flips surge and yaw.
            m = at[(180 - d) % 360]
            assert np.all(rel(t[:, at[d], 0] + t[:, m, 0], 0) < 1e-3), (case, d)
            assert np.all(rel(t[:, at[d], 1] - t[:, m, 1], 1) < 1e-3), (case, d)
            assert np.all(rel(t[:, at[d], 2] + t[:, m, 2], 2) < 1e-3), (case, d)


def test_the_hulls_far_field_conserves_energy_and_the_free_hull_rides_long_waves(hull_db):
    md = hull_db["mean_drift"]
    # Fixed: the optical theorem (2-3 % on these 384 panels); free: what the wave loses is
    # what the viscous roll damping absorbs (relative to the radiated power).
    assert max(md["energy_balance_error"]["fixed"]) < 0.05, md["energy_balance_error"]
    assert max(md["energy_balance_error"]["free"]) < 0.05, md["energy_balance_error"]
    fixed, free = np.array(md["fixed"]), np.array(md["free"])
    # In long waves the free hull moves with the water and hardly disturbs it: at 0.4 rad/s
    # (a 385 m wave on a 40 m hull) its drift is a small part of the fixed hull's.
    assert np.all(np.abs(free[0, :, :2]) <= 0.05 * np.max(np.abs(fixed[0, :, :2]))), (free[0], fixed[0])
    # A fixed hull is pushed along the waves (the reflected momentum): F . e_beta > 0.
    beta = np.array(hull_db["heading"])
    along = fixed[:, :, 0] * np.cos(beta) + fixed[:, :, 1] * np.sin(beta)
    assert np.all(along > 0), along


def test_the_quadratic_forms_give_the_fixed_and_free_hulls_drift(hull_db):
    # The stored forms (the project's time factor) evaluated for no motion give the fixed
    # hull's table, and for the free hull's motions (the conjugates of Capytaine's, solved
    # here from the database's own coefficients) the free hull's table: the forms are what
    # the plant evaluates for its coupled motions.
    md = hull_db["mean_drift"]
    q = md["quadratic"]
    dd = np.array(q["dd"])
    dr = np.reshape(np.array(q["dr_re"]) + 1j * np.array(q["dr_im"]), (4, 8, 3, 6))
    rr = np.reshape(np.array(q["rr_re"]) + 1j * np.array(q["rr_im"]), (4, 3, 6, 6))
    assert dd.shape == (4, 8, 3) and dr.shape == (4, 8, 3, 6) and rr.shape == (4, 3, 6, 6)
    # Each load is a Hermitian form (its value is real for every motion).
    assert np.max(np.abs(rr - np.conj(np.swapaxes(rr, -1, -2)))) <= 1e-9 * np.max(np.abs(rr))
    fixed, free = np.array(md["fixed"]), np.array(md["free"])
    body = md["free_body"]
    m, c, d = (np.array(body[key]) for key in ("mass", "stiffness", "damping"))
    exc = np.array(hull_db["excitation_re"]) + 1j * np.array(hull_db["excitation_im"])
    scale = np.max(np.abs(fixed), axis=(0, 1))
    for wi, w in enumerate(hull_db["omega"]):
        forms = {"dd": dd[wi], "dr": dr[wi], "rr": rr[wi]}
        still = drift.evaluate(forms, np.zeros((8, 6), dtype=complex))
        assert np.max(np.abs(still - fixed[wi]) / scale) < 1e-9, (w, still, fixed[wi])
        added, damping = (np.array(hull_db[key][wi]) for key in ("added_mass", "radiation_damping"))
        xi = np.conj(drift.responses(m, c, d, added, damping, np.conj(exc[wi]), w))
        moving = drift.evaluate(forms, xi)
        assert np.max(np.abs(moving - free[wi]) / scale) < 1e-9, (w, moving, free[wi])
        # The motions matter: the forms are not their constant part alone.
        assert np.max(np.abs(moving - still) / scale) > 1e-3
