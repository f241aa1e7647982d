"""Mean (time-averaged, second-order) wave drift loads from potential flow, by the far-field
momentum flux: Maruo's formula for the horizontal force (Maruo 1960, "The drift of a body
floating on waves", J. Ship Res. 4) and Newman's for the yaw moment (Newman 1967, "The drift
force and moment on ships in waves", J. Ship Res. 11); see also Faltinsen, "Sea Loads on
Ships and Offshore Structures" (1990), section 5.2, and Mei, "The Applied Dynamics of Ocean
Surface Waves" (1989), section 7.

Both need first-order quantities only: the far field of the body's disturbance (diffraction
plus the radiation of its motion response) and the incident wave. Everything here is in
Capytaine's conventions (time factor e^{-iwt}, a unit-amplitude incident wave
phi_0 = -i g/w e^{kz} e^{ik(x cos b + y sin b)} travelling toward the heading b from +x),
in deep water. The drift loads are real, so they need no conversion to the project's e^{+iwt}.

The Kochin function of a solved problem with sources sigma on the panels (and the lid),

    H(theta) = 1/(4 pi) sum_j sigma_j A_j e^{k z_j} e^{-ik (x_j cos theta + y_j sin theta)},

is Capytaine's (capytaine.post_pro.compute_kochin). Far from the body (R = horizontal
distance, theta its direction) the disturbance potential is then

    phi_s ~ C H(theta) e^{kz} e^{ikR} / sqrt(R),   C = -2 pi i e^{-i pi/4} sqrt(2k/pi),

from the far field of the deep-water Green function, -(1/4pi) 2 pi i k e^{k(z+zeta)} H0(kR);
`tests/python/test_drift.py` checks C against the solver's potential at kR = 120.
A radiation problem in Capytaine is per unit displacement (its body condition is
dphi/dn = -i w n.dof), so the disturbance of the body moving with the complex motions xi is

    H = H_diffraction + sum_j xi_j H_radiation_j.

The momentum flux of the scattered waves through a far vertical cylinder, with the
interference between them and the incident wave evaluated by stationary phase (it collects
at theta = b), gives per unit wave amplitude squared, with |H|^2 and H* dH/dtheta integrated
over theta in [0, 2 pi):

    F_x = -2 pi rho w cos b Re H(b) - 2 pi rho k^2 int |H|^2 cos theta dtheta
    F_y = -2 pi rho w sin b Re H(b) - 2 pi rho k^2 int |H|^2 sin theta dtheta
    M_z = -(2 pi rho w / k) Im H'(b) - 2 pi rho k int Im(H* H') dtheta

(the same as capytaine.post_pro.far_field_mean_drift_force, which writes them for i H). The
energy flux of the same far field gives the balance the tests use as the check of the
normalisation (the optical theorem when nothing absorbs energy):

    2 pi rho w k int |H|^2 dtheta + 2 pi rho g Re H(b) = -P_absorbed,

and for a radiation problem alone (unit displacement) B_jj = 4 pi rho k int |H_j|^2 dtheta / w.
"""
import math

import numpy as np


def far_field_constant(k):
    """C in phi_s ~ C H(theta) e^{kz} e^{ikR}/sqrt(R) (Capytaine's Kochin normalisation)."""
    return -2j * math.pi * np.exp(-1j * math.pi / 4) * math.sqrt(2 * k / math.pi)


def angles(k, r_max, minimum=360):
    """A uniform grid over [0, 2 pi) fine enough for the trapezoidal rule to integrate |H|^2
    exactly: H(theta) holds harmonics up to about k r_max, |H|^2 up to twice that."""
    n = max(minimum, 8 * math.ceil((2 * k * r_max + 40) / 8))
    return np.arange(n) * (2 * math.pi / n)


def kochin(mesh, k, sources, theta):
    """H(theta) and dH/dtheta, shape (len(theta), n) for sources of shape (faces, n), on a
    mesh that includes the lid (Capytaine's `body.mesh_including_lid`), in deep water."""
    c = np.asarray(mesh.faces_centers)
    a = np.asarray(mesh.faces_areas)
    theta = np.asarray(theta, dtype=float)
    along = np.outer(np.cos(theta), c[:, 0]) + np.outer(np.sin(theta), c[:, 1])
    across = -np.outer(np.sin(theta), c[:, 0]) + np.outer(np.cos(theta), c[:, 1])
    z = np.exp(-1j * k * along) * (np.exp(k * c[:, 2]) * a)[None, :] / (4 * math.pi)
    sources = np.asarray(sources)
    return z @ sources, (z * (-1j * k * across)) @ sources


def mean_drift(h, dh, h_b, dh_b, omega, k, beta, rho):
    """[F_x, F_y, M_z] per unit wave amplitude squared from the Kochin function `h` (and its
    derivative `dh`) on a uniform grid over [0, 2 pi) (last axis) and at the heading
    (`h_b`, `dh_b`); `beta` may be an array matching the leading axes."""
    n = h.shape[-1]
    theta = np.arange(n) * (2 * math.pi / n)
    d = 2 * math.pi / n
    h2 = np.abs(h) ** 2
    cb, sb = np.cos(beta), np.sin(beta)
    fx = -2 * math.pi * rho * omega * cb * h_b.real - 2 * math.pi * rho * k * k * d * (h2 @ np.cos(theta))
    fy = -2 * math.pi * rho * omega * sb * h_b.real - 2 * math.pi * rho * k * k * d * (h2 @ np.sin(theta))
    mz = -2 * math.pi * rho * omega / k * dh_b.imag - 2 * math.pi * rho * k * d * np.sum((np.conj(h) * dh).imag, axis=-1)
    return np.stack([fx, fy, mz], axis=-1)


def quadratic_forms(hd, dhd, hr, dhr, n, omega, k, beta, rho):
    """The mean drift as a quadratic form in the motions, per heading: for the disturbance
    H = H_d + sum_j xi_j H_j (Capytaine's conventions), [F_x, F_y, M_z] = v^H Q v with
    v = (1, xi_1, ..., xi_6). `hd`, `dhd` are the diffraction Kochin functions (and their
    derivatives) of shape (n + headings, headings): rows the n angles of a uniform grid over
    [0, 2 pi) then the headings themselves; `hr`, `dhr` the radiation ones, (n + headings, 6).
    Returns dd (headings, 3) = Q_00, dr (headings, 3, 6) = Q_0j and rr (3, 6, 6) = Q_ij
    (i, j >= 1), which does not depend on the heading. With xi = 0 this is `mean_drift` of
    the fixed hull; the linear terms of Maruo's and Newman's formulas (Re H(b), Im H'(b))
    enter Q_00 and Q_0j, the flux terms every entry."""
    theta = np.arange(n) * (2 * math.pi / n)
    d = 2 * math.pi / n
    nb = len(beta)
    cx, cy = -2 * math.pi * rho * k * k * d * np.cos(theta), -2 * math.pi * rho * k * k * d * np.sin(theta)
    cm = -2 * math.pi * rho * k * d
    dd = np.zeros((nb, 3))
    dr = np.zeros((nb, 3, 6), dtype=complex)
    rr = None
    for b in range(nb):
        g = np.concatenate([hd[:, b : b + 1], hr], axis=1)
        dg = np.concatenate([dhd[:, b : b + 1], dhr], axis=1)
        gt, dgt = g[:n], dg[:n]
        q = np.empty((3, 7, 7), dtype=complex)
        q[0] = np.einsum("t,tp,tq->pq", cx, np.conj(gt), gt)
        q[1] = np.einsum("t,tp,tq->pq", cy, np.conj(gt), gt)
        q[2] = cm * (np.conj(gt).T @ dgt - np.conj(dgt).T @ gt) / 2j
        # The interference terms, linear in H(b) and H'(b): Re(g v) and Im(g' v) as forms.
        gb, dgb = g[n + b], dg[n + b]
        for load, coef, vec, part in ((0, -2 * math.pi * rho * omega * math.cos(beta[b]), gb, "re"), (1, -2 * math.pi * rho * omega * math.sin(beta[b]), gb, "re"), (2, -2 * math.pi * rho * omega / k, dgb, "im")):
            lin = np.zeros((7, 7), dtype=complex)
            if part == "re":
                lin[0, 0] = vec[0].real
                lin[0, 1:] = vec[1:] / 2
            else:
                lin[0, 0] = vec[0].imag
                lin[0, 1:] = vec[1:] / 2j
            lin[1:, 0] = np.conj(lin[0, 1:])
            q[load] += coef * lin
        dd[b] = q[:, 0, 0].real
        dr[b] = q[:, 0, 1:]
        if rr is None:
            rr = q[:, 1:, 1:]
    return {"dd": dd, "dr": dr, "rr": rr}


def evaluate(forms, xi):
    """D per heading and load from `quadratic_forms` (or their stored, project-convention
    counterparts) for motions xi of shape (headings, 6) in the forms' own convention."""
    dd, dr, rr = forms["dd"], forms["dr"], forms["rr"]
    lin = 2 * np.real(np.einsum("blj,bj->bl", dr, xi))
    quad = np.real(np.einsum("bi,lij,bj->bl", np.conj(xi), rr, xi))
    return dd + lin + quad


def energy_flux(h, h_b, omega, k, rho, g):
    """The mean energy flux out through a far cylinder: scattered part and its interference
    with the incident wave, per unit amplitude squared (minus the power the body absorbs)."""
    n = h.shape[-1]
    scattered = 2 * math.pi * rho * omega * k * (2 * math.pi / n) * np.sum(np.abs(h) ** 2, axis=-1)
    return scattered, 2 * math.pi * rho * g * h_b.real


def responses(m, c, d, added, damping, excitation, omega):
    """Motions xi (Capytaine's e^{-iwt}) per unit wave amplitude, shape (headings, 6):
    (C - w^2 (M + A) - i w (B + D)) xi = X for each heading's excitation X (headings, 6)."""
    z = c - omega**2 * (m + added) - 1j * omega * (damping + d)
    return np.linalg.solve(z, np.asarray(excitation).T).T
