"""Large-deflection (von Karman) rectangular glass pane under uniform pressure, and its GFPM risk integral.

A pane of sides a >= b (either order is accepted), thickness h, Young's modulus E and Poisson's
ratio nu carries a uniform pressure q. Lengths are in m, pressures and stresses in Pa, the
risk integral in Pa^m m^2. Coordinates x along a and y along b (the finite differences take
the origin at the centre, Navier's series at a corner); z and w point along the load.

**The plate.** Von Karman's equations (Timoshenko & Woinowsky-Krieger [1]_ sections 96-97) for
the deflection w and the Airy stress function F of the membrane stresses (sigma_x = F_yy,
sigma_y = F_xx, tau_xy = -F_xy)::

    D lap^2 w = q + h L(w, F),      lap^2 F = -(E / 2) L(w, w),
    L(w, F) = w_xx F_yy + w_yy F_xx - 2 w_xy F_xy,    D = E h^3 / (12 (1 - nu^2)).

Boundary conditions, the glazing case of ASTM E1300 [3]_: simply supported with the corners held
down, w = 0 and M_n = 0 on every edge (so w_nn = 0 there), and the edges free in-plane, no normal
and no shear membrane force: F = 0 and dF/dn = 0 on the edge (F is fixed up to a linear function;
the double symmetry and the corners make both constants zero).

The stresses on the two faces z = -+h/2 (the loaded face first) are the membrane stresses -+
the bending stresses 6 M / h^2, with M_x = -D (w_xx + nu w_yy), M_y = -D (w_yy + nu w_xx),
M_xy = -D (1 - nu) w_xy, and sigma_1 >= sigma_2 are the principal stresses of each face's in-plane tensor. The risk
integral of the glass failure prediction model (GFPM, Beason & Morgan [2]_; ASTM E1300 [3]_) is ::

    I_m(q) = sum over both faces of the integral over the pane of (max(sigma_1, 0)^m + max(sigma_2, 0)^m) dA

and the GFPM risk B = k (t / 60 s)^(m/16) I_m, P_b = 1 - exp(-B) (k = 2.86e-53 N^-7 m^12 for
m = 7). This module computes I_m only; k and the load duration are the caller's.

In the small-deflection (linear) theory the stresses are proportional to q and
I_m,lin(q) = c_m q^m. :func:`linear_risk_coefficient` computes c_m from Navier's double sine
series ([1]_ section 30), converged to about 1e-11 relative (against 4 x the terms and 2 x the
quadrature panels). :func:`risk_table` gives the large-deflection
correction as the table ln(I_m(q) / I_m,lin(q)) with both integrals on the same finite-difference
grid, so that the discretisation errors of the two largely cancel; the package multiplies it by
Navier's c_m q^m.

The membrane stresses change I_m already at first order in w_c / h: they grow as w^2 while the
bending stresses grow as w, and with the edges free in-plane the central zone, where the bending
stress peaks, is in biaxial tension (the edge zone in compression). So ln(I_m / I_m,lin) first
rises, as about kappa_m w_c / h with kappa_5, kappa_7, kappa_9 = 0.09-0.13, 0.17-0.25, 0.28-0.40
for the three panes of the tests (a/b = 1.33-1.6; an independent Galerkin solution for F from
Navier's w agrees to 0.2%, tests/physics/test_plate.py), up to about +1.5% for m = 7 near w_c = 0.1 h, and falls below zero beyond w_c = 0.2-0.3 h, as the
stiffening membrane reduces the deflection. The table therefore starts at w_c = 0.001 h, where the
ratio is below 1e-3 for m <= 9.

**Numerics.** Finite differences on the quarter pane 0 <= x <= a/2, 0 <= y <= b/2 (w and F are
even in x and y), lengths scaled by b, w by h, F by E h^2 and q by D h / b^4. ``grid`` intervals on the half
short side b/2 and round(grid a/b) on the half long side, so the cells are nearly square;
the unknowns are w and F at the nodes off the edges (the edge values are zero).

* The bending operator is the square of the 5-point Laplacian with w = 0 and lap w = 0 on the
  edge (the ghost values are odd about the edge: w_nn = 0), i.e. the 13-point biharmonic
  stencil of the simply supported plate; its discrete solution at F = 0 is the linear plate.
* The membrane operator is the 13-point biharmonic stencil with F = 0 on the edge and the ghost
  values even about the edge (the central difference of dF/dn is zero).
* L(., .) uses central second differences at the nodes; the stresses at every node, the edge
  nodes included, use the same ghost values; the area integral is the trapezoidal rule.

The nonlinear system is solved by continuation in ln q with a Newton-chord corrector: the
predictor extrapolates the last three solutions (quadratic in ln q), the corrector iterates
with an LU factorisation (``scipy.sparse.linalg.splu``) of the Jacobian, refactorised whenever an
iteration reduces the change by less than a factor 4 (which makes it Newton's method far from the
solution). A load is solved when the relative change of both w and F (maximum norms) in one
iteration is below ``tolerance`` (default 1e-10), within ``max_iter`` iterations (default 40); a
step that fails is halved (up to 6 times). A solve that does not converge raises
:class:`PlateSolveError` with a one-line message naming the pane and the load, and so does a
solution whose centre deflection exceeds ``max_deflection`` thicknesses (default 20, well beyond
the 2.8-3.6 h at the E1300 load resistances and the 7-8 h at the top of the default table): there
the von Karman theory's moderate rotations and the grid's resolution of the compressed edge zone
are no longer assured (without the limit, the 0.9 x 0.6 x 2.92 mm pane needs ever more Jacobian
refreshes beyond 25 h and stops converging near 33 h, where the Jacobian becomes nearly singular).
At convergence the chord iterations contract the change by a factor 4 or more (a slower one
refreshes the Jacobian), so the error left is of the order of tolerance / 3 or less.

**Accuracy** (tests/physics/test_plate.py). The m = 7 large-deflection 3-s load resistance of the E1300
panes 0.9 x 0.6 x 2.92 mm, 1.2 x 0.9 x 3.78 mm and 2.4 x 1.5 x 5.56 mm changes by at most 0.25%,
0.09%, 0.04%, 0.02% from grid 16 to 24, 24 to 32, 32 to 40 and 40 to 48; the default grid 24 is
within 0.16% of grid 48 (0.2% of the Richardson extrapolation). The table step 0.05 in ln q interpolates ln(I_m / I_m,lin) linearly
to 3e-4, 4e-4, 6e-4 for m = 5, 7, 9 (against the halved step); c_7,grid is within 0.3% of
Navier's c_7. A table takes about 1 s.

References
----------
.. [1] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., McGraw-Hill,
   1959: section 30 (Navier's solution of the simply supported rectangular plate) and sections
   96-97 (large deflections of plates; von Karman's equations; the rectangular plate).
.. [2] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2),
   197-212, 1984.
.. [3] ASTM E1300, Standard practice for determining load resistance of glass in buildings
   (minimum thicknesses, load resistance at P_b = 8/1000 for a 3-s load).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import linalg as sparse_linalg

from boomrisk._validation import inside_range, range_message
from boomrisk.constants import GLASS_POISSON, GLASS_YOUNG_MODULUS

__all__ = [
    "PlateSolveError",
    "RiskTable",
    "DEFAULT_EXPONENTS",
    "DEFAULT_GRID",
    "DEFAULT_TOLERANCE",
    "DEFAULT_LOG_STEP",
    "MAX_DEFLECTION",
    "linear_risk_coefficient",
    "risk_integral",
    "risk_table",
    "modal_stress_factor",
]

#: Exponents m of the risk integral: 7 (the GFPM) and the range 5 and 9.
DEFAULT_EXPONENTS = (5.0, 7.0, 9.0)
#: Finite-difference intervals on the half short side b/2 (round(grid a/b) on a/2).
DEFAULT_GRID = 24
#: Relative change of w and F (maximum norms) in one iteration at which a load is solved.
DEFAULT_TOLERANCE = 1e-10
#: Iterations allowed per load (Newton-chord corrector).
DEFAULT_MAX_ITER = 40
#: Step of the table in ln q.
DEFAULT_LOG_STEP = 0.05
#: Largest continuation step in ln q between the pressures given to :func:`risk_integral`.
MAX_LOG_STEP = 0.1
#: The table starts where the linear centre deflection is this many thicknesses: there
#: ln(I_m / I_m,lin) is below 1e-3 (it grows as about 0.09-0.40 w_c / h for m = 5-9).
START_DEFLECTION = 0.001
#: Solutions whose centre deflection exceeds this many thicknesses raise PlateSolveError.
MAX_DEFLECTION = 20.0

# The default top of the table only: 10 x the linear-theory 3-s load resistance of the GFPM with
# m = 7, k = 2.86e-53 N^-7 m^12 (the load where k (3/60)^(7/16) c_7 q^7 = -ln(1 - 0.008)), raised
# to 4 x the large-deflection load resistance should that be higher.
_RANGE_K7 = 2.86e-53
_RANGE_RISK = -math.log1p(-0.008)
_RANGE_DURATION_FACTOR = (3.0 / 60.0) ** (7.0 / 16.0)
_RANGE_LINEAR_FACTOR = 10.0
_RANGE_LARGE_FACTOR = 4.0

_HALVINGS = 6
# Navier's series: odd terms per direction, and the composite Gauss-Legendre rule on the quarter
# pane (panels x points per side); c_7 changes by < 1e-8 relative with 4 times either.
_NAVIER_TERMS = 100
_GAUSS_PANELS = 16
_GAUSS_POINTS = 16


class PlateSolveError(ValueError):
    """The large-deflection plate solve did not converge, or left the range where it is valid."""


# --- input checks ---------------------------------------------------------------------------------


def _length(name, value):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a real number") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} = {value!r}: must be finite and > 0 (m)")
    return x


def _sides(width_m, height_m):
    """The sides a >= b of a pane given in either order."""
    a, b = _length("width_m", width_m), _length("height_m", height_m)
    return max(a, b), min(a, b)


def _pane(width_m, height_m, thickness_m):
    a, b = _sides(width_m, height_m)
    h = _length("thickness_m", thickness_m)
    if not h < b:
        raise ValueError(f"thickness_m = {thickness_m!r}: must be smaller than the shorter side {b!r} m")
    return a, b, h


def _material(young, poisson):
    e, nu = float(young), float(poisson)
    if not (math.isfinite(e) and e > 0.0):
        raise ValueError(range_message("young", e, 0.0, math.inf, True, note="Young's modulus, Pa"))
    if not (math.isfinite(nu) and -1.0 < nu < 0.5):
        raise ValueError(range_message("poisson", nu, -1.0, 0.5, True, True))
    return e, nu


def _exponents(exponents):
    try:
        ms = tuple(float(m) for m in np.atleast_1d(np.asarray(exponents, dtype=float)))
    except (TypeError, ValueError):
        raise ValueError(f"exponents = {exponents!r}: must be real numbers") from None
    if not ms:
        raise ValueError("exponents: at least one GFPM exponent m is needed")
    bad = [m for m in ms if not inside_range(m, 1.0, 50.0)]
    if bad:
        raise ValueError(range_message("exponents: m", bad[0], 1.0, 50.0))
    return ms


def _exponent(exponent):
    if np.ndim(exponent) != 0:
        raise ValueError(f"exponent = {exponent!r}: must be one real number")
    return _exponents(exponent)[0]


def _grid(grid):
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or not 4 <= int(grid) <= 200:
        raise ValueError(f"grid = {grid!r}: must be an integer in [4, 200] (intervals on the half short side)")
    return int(grid)


def _describe(a, b, h):
    return f"a = {a:g} m, b = {b:g} m, h = {h * 1e3:g} mm"


def _rigidity(h, young, poisson):
    """Flexural rigidity D = E h^3 / (12 (1 - nu^2)). [N m]"""
    return young * h**3 / (12.0 * (1.0 - poisson**2))


# --- principal stresses and the risk sums -----------------------------------------------------------


def _principal(sx, sy, txy):
    """Principal stresses sigma_1 >= sigma_2 of the in-plane tensor (sx, sy, txy)."""
    centre = 0.5 * (sx + sy)
    radius = np.hypot(0.5 * (sx - sy), txy)
    return centre + radius, centre - radius


def _face_sums(faces, weights, exponents):
    """sum of weights (max(s1, 0)^m + max(s2, 0)^m) over the faces, one value per exponent."""
    out = np.zeros(len(exponents))
    for s1, s2 in faces:
        p1, p2 = np.maximum(s1, 0.0), np.maximum(s2, 0.0)
        for i, m in enumerate(exponents):
            out[i] += np.sum(weights * (p1**m + p2**m))
    return out


# --- Navier's series (small deflection) -------------------------------------------------------------


def _gauss_rule(length, panels=_GAUSS_PANELS, points=_GAUSS_POINTS):
    """Composite Gauss-Legendre nodes and weights on [0, length]."""
    t, w = np.polynomial.legendre.leggauss(points)
    edges = np.linspace(0.0, length, panels + 1)
    width = np.diff(edges)
    nodes = (edges[:-1, None] + 0.5 * (t[None, :] + 1.0) * width[:, None]).ravel()
    return nodes, (0.5 * w[None, :] * width[:, None]).ravel()


def _navier_curvatures(a, b, x, y, terms=_NAVIER_TERMS):
    """Curvatures (w_xx, w_yy, w_xy) of Navier's solution per unit q / D on the tensor grid x by y.

    w = 16 q / (pi^6 D) sum_{m,n odd} sin(m pi x / a) sin(n pi y / b) / (m n (m^2/a^2 + n^2/b^2)^2),
    x in [0, a] and y in [0, b] measured from a corner (Timoshenko & Woinowsky-Krieger section 30).
    Arrays of shape (len(x), len(y)); times q / D they are the curvatures in 1/m. [m^2]
    """
    k = 2.0 * np.arange(terms) + 1.0
    m, n = np.meshgrid(k, k, indexing="ij")
    kx, ky = m * np.pi / a, n * np.pi / b
    amp = 16.0 / np.pi**6 / (m * n * ((m / a) ** 2 + (n / b) ** 2) ** 2)
    sx, cx = np.sin(np.outer(x, k) * np.pi / a), np.cos(np.outer(x, k) * np.pi / a)
    sy, cy = np.sin(np.outer(y, k) * np.pi / b), np.cos(np.outer(y, k) * np.pi / b)
    wxx = -sx @ (amp * kx**2) @ sy.T
    wyy = -sx @ (amp * ky**2) @ sy.T
    wxy = cx @ (amp * kx * ky) @ cy.T
    return wxx, wyy, wxy


def _navier_centre_deflection(a, b, terms=_NAVIER_TERMS):
    """Centre deflection of Navier's solution per unit q / D: alpha b^4 with w_c = alpha q b^4 / D. [m^4]"""
    k = 2.0 * np.arange(terms) + 1.0
    m, n = np.meshgrid(k, k, indexing="ij")
    sign = np.where(((m + n) / 2.0 - 1.0) % 2.0 == 0.0, 1.0, -1.0)
    return float(16.0 / np.pi**6 * np.sum(sign / (m * n * ((m / a) ** 2 + (n / b) ** 2) ** 2)))


def _curvature_faces(wxx, wyy, wxy, poisson):
    """Principal stresses (s1, s2) of both faces of a pure bending state, from the curvatures.

    The face z = +h/2 carries 6 M / h^2 = -(6 D / h^2) (w_xx + nu w_yy, w_yy + nu w_xx, (1 - nu) w_xy):
    returned without the factor 6 D / h^2, which the callers supply. The face z = -h/2 carries the
    opposite tensor, principal stresses (-s2, -s1).
    """
    sx = -(wxx + poisson * wyy)
    sy = -(wyy + poisson * wxx)
    txy = -(1.0 - poisson) * wxy
    s1, s2 = _principal(sx, sy, txy)
    return [(s1, s2), (-s2, -s1)]


def _linear_coefficients(a, b, h, exponents, poisson, terms=_NAVIER_TERMS, panels=_GAUSS_PANELS,
                         points=_GAUSS_POINTS):
    x, wx = _gauss_rule(0.5 * a, panels, points)
    y, wy = _gauss_rule(0.5 * b, panels, points)
    curv = _navier_curvatures(a, b, x, y, terms)
    # per unit q: 6 M / h^2 = (6 / h^2) (-(w_xx + nu w_yy) D) with w per unit q / D
    faces = [(6.0 / h**2 * s1, 6.0 / h**2 * s2) for s1, s2 in _curvature_faces(*curv, poisson)]
    return _face_sums(faces, 4.0 * np.outer(wx, wy), exponents)


def linear_risk_coefficient(width_m, height_m, thickness_m, exponent, *, young=GLASS_YOUNG_MODULUS, poisson=GLASS_POISSON) -> float:
    """c_m of the small-deflection risk integral I_m,lin(q) = c_m q^m, from Navier's double sine series.

    The bending moments M_x = -D (w_xx + nu w_yy), M_y = -D (w_yy + nu w_xx) and the twisting moment
    M_xy = -D (1 - nu) w_xy of Navier's solution (Timoshenko & Woinowsky-Krieger section 30, 100 x 100
    odd terms), the surface stresses +-6 M / h^2 of both faces and their principal stresses (the
    twisting moment matters at the corners), integrated over the pane with a composite
    Gauss-Legendre rule (16 panels of 16 points per half side): c_m = sum over the faces of the
    integral of (max(s_1, 0)^m + max(s_2, 0)^m) dA with s the stress per unit pressure, i.e. the
    integral of abs(s_1)^m + abs(s_2)^m over one face. Converged to better than 1e-6 relative.

    Parameters
    ----------
    width_m, height_m : float
        Sides a and b of the pane, either order. [m]
    thickness_m : float
        Thickness h. [m]
    exponent : float
        The exponent m of the risk integral (7 for the GFPM). [-]
    young : float
        Young's modulus E (the linear stresses do not depend on it; kept for symmetry). [Pa]
    poisson : float
        Poisson's ratio nu. [-]

    Returns
    -------
    float
        c_m, with I_m,lin in Pa^m m^2 for q in Pa. [m^2]

    References
    ----------
    .. [1] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959, section 30.
    .. [2] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2), 1984.
    """
    a, b, h = _pane(width_m, height_m, thickness_m)
    _, nu = _material(young, poisson)
    m = _exponent(exponent)
    return float(_linear_coefficients(a, b, h, (m,), nu)[0])


# --- the finite-difference plate ----------------------------------------------------------------------


def _operators_1d(n, d):
    """Second difference L, first difference C and the clamped-type fourth difference B on nodes 0..n-1.

    Node 0 is the symmetry line (even ghosts), node n the edge (value 0, not an unknown).
    B = L^2 except at node n-1, where the ghost beyond the edge is even (dF/dn = 0): + 2 / d^4.
    """
    lap = sparse.diags([np.ones(n - 1), -2.0 * np.ones(n), np.ones(n - 1)], [-1, 0, 1], format="lil")
    if n > 1:
        lap[0, 1] = 2.0
    lap = (lap.tocsr() / d**2).tocsr()
    first = sparse.diags([-np.ones(n - 1), np.ones(n - 1)], [-1, 1], format="lil")
    if n > 1:
        first[0, 1] = 0.0
    first = (first.tocsr() / (2.0 * d)).tocsr()
    fourth = (lap @ lap).tolil()
    fourth[n - 1, n - 1] += 2.0 / d**4
    return lap, first, fourth.tocsr()


def _row_scale(matrix, v):
    """diag(v) @ matrix for a CSR matrix, without forming diag(v)."""
    out = matrix.copy()
    out.data = out.data * np.repeat(v, np.diff(out.indptr))
    return out


def _trapezoid(n, d):
    w = np.full(n + 1, d)
    w[0] = w[-1] = 0.5 * d
    return w


class _Plate:
    """The discretised quarter pane: operators, the linear solution, residual, Jacobian and stresses.

    Nondimensional: x / b, w / h, F / (E h^2), Q = q b^4 / (D h); stresses in units of E h^2 / b^2.
    """

    def __init__(self, a, b, h, grid, young, poisson):
        self.a, self.b, self.h, self.grid = a, b, h, grid
        self.young, self.poisson = young, poisson
        self.rigidity = _rigidity(h, young, poisson)
        self.ny = grid
        self.nx = max(2, int(round(grid * a / b)))
        self.dx = (a / b) / (2.0 * self.nx)
        self.dy = 1.0 / (2.0 * self.ny)
        self.n = self.nx * self.ny
        lx, cx, bx = _operators_1d(self.nx, self.dx)
        ly, cy, by = _operators_1d(self.ny, self.dy)
        ix, iy = sparse.identity(self.nx, format="csr"), sparse.identity(self.ny, format="csr")
        self.dxx = sparse.kron(lx, iy, format="csr")
        self.dyy = sparse.kron(ix, ly, format="csr")
        self.dxy = sparse.kron(cx, cy, format="csr")
        lap = (self.dxx + self.dyy).tocsr()
        self.bending_op = (lap @ lap).tocsr()
        self.membrane_op = (sparse.kron(bx, iy) + 2.0 * sparse.kron(lx, ly) + sparse.kron(ix, by)).tocsr()
        self.coupling = 12.0 * (1.0 - poisson**2)  # E h^3 / D
        self.bending_stress = 1.0 / (2.0 * (1.0 - poisson**2))  # 6 D / (E h^3)
        self.stress_scale = young * h**2 / b**2  # Pa
        self.load_scale = b**4 / (self.rigidity * h)  # Q = q load_scale
        self.weights = 4.0 * np.outer(_trapezoid(self.nx, self.dx), _trapezoid(self.ny, self.dy)) * b**2  # m^2
        self.unit = sparse_linalg.splu(self.bending_op.tocsc()).solve(np.ones(self.n))  # linear w at Q = 1
        self.membrane_lu = sparse_linalg.splu(self.membrane_op.tocsc())

    # linear theory on the grid
    def linear_state(self, load):
        return np.concatenate([load * self.unit, np.zeros(self.n)])

    def log_linear_sums(self, exponents):
        """ln of the nondimensional risk sums of the linear grid solution at Q = 1."""
        return np.log(self.sums(self.linear_state(1.0), exponents))

    def cold_state(self, load):
        """The linear w at Q with the membrane F it induces: the predictor of the first load."""
        w = load * self.unit
        wxx, wyy, wxy = self.dxx @ w, self.dyy @ w, self.dxy @ w
        return np.concatenate([w, self.membrane_lu.solve(-(wxx * wyy - wxy**2))])

    def residual(self, z, load):
        n = self.n
        w, f = z[:n], z[n:]
        wxx, wyy, wxy = self.dxx @ w, self.dyy @ w, self.dxy @ w
        fxx, fyy, fxy = self.dxx @ f, self.dyy @ f, self.dxy @ f
        r1 = self.bending_op @ w - load - self.coupling * (wxx * fyy + wyy * fxx - 2.0 * wxy * fxy)
        r2 = self.membrane_op @ f + (wxx * wyy - wxy**2)
        return np.concatenate([r1, r2])

    def jacobian(self, z):
        n = self.n
        w, f = z[:n], z[n:]
        dxx, dyy, dxy = self.dxx, self.dyy, self.dxy
        wxx, wyy, wxy = dxx @ w, dyy @ w, dxy @ w
        fxx, fyy, fxy = dxx @ f, dyy @ f, dxy @ f
        c = self.coupling
        by_w_of_f = _row_scale(dxx, fyy) + _row_scale(dyy, fxx) - 2.0 * _row_scale(dxy, fxy)
        by_f_of_w = _row_scale(dyy, wxx) + _row_scale(dxx, wyy) - 2.0 * _row_scale(dxy, wxy)
        membrane_by_w = _row_scale(dxx, wyy) + _row_scale(dyy, wxx) - 2.0 * _row_scale(dxy, wxy)
        return sparse.bmat([[self.bending_op - c * by_w_of_f, -c * by_f_of_w],
                            [membrane_by_w, self.membrane_op]], format="csc")

    def _extended(self, u, odd):
        """u on the nodes with one ghost layer: even about the symmetry lines, odd/even about the edges."""
        nx, ny = self.nx, self.ny
        e = np.zeros((nx + 3, ny + 3))
        e[1:nx + 1, 1:ny + 1] = u.reshape(nx, ny)
        sign = -1.0 if odd else 1.0
        e[0, :] = e[2, :]
        e[nx + 2, :] = sign * e[nx, :]
        e[:, 0] = e[:, 2]
        e[:, ny + 2] = sign * e[:, ny]
        return e

    def _second_derivatives(self, e):
        dx, dy = self.dx, self.dy
        xx = (e[2:, 1:-1] - 2.0 * e[1:-1, 1:-1] + e[:-2, 1:-1]) / dx**2
        yy = (e[1:-1, 2:] - 2.0 * e[1:-1, 1:-1] + e[1:-1, :-2]) / dy**2
        xy = (e[2:, 2:] - e[2:, :-2] - e[:-2, 2:] + e[:-2, :-2]) / (4.0 * dx * dy)
        return xx, yy, xy

    def faces(self, z):
        """Principal stresses (s1, s2) of both faces at every node, edges included, in units of E h^2 / b^2."""
        n = self.n
        wxx, wyy, wxy = self._second_derivatives(self._extended(z[:n], odd=True))
        fxx, fyy, fxy = self._second_derivatives(self._extended(z[n:], odd=False))
        k, nu = self.bending_stress, self.poisson
        bx, by, bxy = k * (wxx + nu * wyy), k * (wyy + nu * wxx), k * (1.0 - nu) * wxy
        out = []
        for sign in (1.0, -1.0):  # z = +h/2 (bending 6 M / h^2 = -k w''), then the loaded face z = -h/2
            out.append(_principal(fyy - sign * bx, fxx - sign * by, -fxy - sign * bxy))
        return out

    def sums(self, z, exponents):
        """Nondimensional risk sums: I_m = (E h^2 / b^2)^m times these. [m^2]"""
        return _face_sums(self.faces(z), self.weights, exponents)


class _NoConvergence(Exception):
    def __init__(self, iterations, change):
        super().__init__(iterations, change)
        self.iterations, self.change = iterations, change


class _Continuation:
    """Continuation in ln Q with a quadratic predictor and a Newton-chord corrector."""

    def __init__(self, plate, tolerance, max_iter, max_step, max_deflection):
        self.plate = plate
        self.tolerance, self.max_iter = float(tolerance), int(max_iter)
        self.max_step, self.max_deflection = float(max_step), float(max_deflection)
        self.history = []  # the last three (ln Q, z)
        self.lu = None
        self.iterations = 0
        self.factorisations = 0

    def _label(self, log_load):
        p = self.plate
        return f"{_describe(p.a, p.b, p.h)}, q = {math.exp(log_load) / p.load_scale:.6g} Pa"

    def _factorise(self, z):
        self.lu = sparse_linalg.splu(self.plate.jacobian(z))
        self.factorisations += 1

    def _predict(self, log_load):
        if not self.history:
            return self.plate.cold_state(math.exp(log_load))
        xs = [x for x, _ in self.history]
        z = np.zeros_like(self.history[-1][1])
        for i, (xi, zi) in enumerate(self.history):  # Lagrange extrapolation through the last points
            li = 1.0
            for j, xj in enumerate(xs):
                if j != i:
                    li *= (log_load - xj) / (xi - xj)
            z += li * zi
        return z

    def _correct(self, log_load, z):
        load = math.exp(log_load)
        n = self.plate.n
        if self.lu is None:
            self._factorise(z)
        previous = math.inf
        for it in range(1, self.max_iter + 1):
            dz = -self.lu.solve(self.plate.residual(z, load))
            if not np.all(np.isfinite(dz)):
                raise _NoConvergence(it, math.inf)
            z = z + dz
            scale_w, scale_f = np.max(np.abs(z[:n])), np.max(np.abs(z[n:]))
            change = max(np.max(np.abs(dz[:n])) / scale_w if scale_w > 0 else math.inf,
                         np.max(np.abs(dz[n:])) / scale_f if scale_f > 0 else 0.0)
            self.iterations += 1
            if change < self.tolerance:
                return z
            if not change < 1e6:
                raise _NoConvergence(it, change)
            if change > 0.25 * previous and it < self.max_iter:  # slow: refresh the Jacobian (Newton)
                self._factorise(z)
            previous = change
        raise _NoConvergence(self.max_iter, change)

    def _accept(self, log_load, z):
        self.history = (self.history + [(log_load, z)])[-3:]
        deflection = float(z[0])
        if not deflection <= self.max_deflection:
            raise PlateSolveError(f"plate solution out of range for the pane {self._label(log_load)}: the centre "
                                  f"deflection {deflection:.3g} h exceeds max_deflection = {self.max_deflection:g} h")

    def advance(self, log_load):
        """Solve at ln Q = log_load (>= the last one), stepping by at most max_step, halving failed steps."""
        if not self.history:
            start = min(log_load, math.log(START_DEFLECTION / self.plate.unit[0]))
            try:
                z = self._correct(start, self._predict(start))
            except _NoConvergence as exc:
                raise PlateSolveError(self._failure(start, exc)) from None
            self._accept(start, z)
        while self.history[-1][0] < log_load - 1e-12:
            last = self.history[-1][0]
            step = min(self.max_step, log_load - last)
            for _ in range(_HALVINGS + 1):
                target = log_load if step == log_load - last else last + step
                saved = self.lu
                try:
                    z = self._correct(target, self._predict(target))
                    break
                except _NoConvergence as exc:
                    failure = self._failure(target, exc)
                    self.lu = saved
                    step *= 0.5
            else:
                raise PlateSolveError(failure)
            self._accept(target, z)
        return self.history[-1][1]

    def _failure(self, log_load, exc):
        return (f"plate solve did not converge for the pane {self._label(log_load)}: relative change "
                f"{exc.change:.3g} after {exc.iterations} iterations (tolerance {self.tolerance:g}, "
                f"max_iter {self.max_iter})")


def _check_solver(tolerance, max_iter, max_deflection):
    tol = float(tolerance)
    if not (math.isfinite(tol) and 1e-14 <= tol <= 1e-2):
        raise ValueError(range_message("tolerance", tol, 1e-14, 1e-2))
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise ValueError(f"max_iter = {max_iter!r}: must be an integer >= 1")
    limit = float(max_deflection)
    if not (limit > 0.0 and math.isfinite(limit)):
        raise ValueError(f"max_deflection = {max_deflection!r}: must be finite and > 0 (thicknesses)")
    return tol, int(max_iter), limit


def risk_integral(width_m, height_m, thickness_m, pressure_pa, *, exponents=DEFAULT_EXPONENTS, grid=DEFAULT_GRID,
                  tolerance=DEFAULT_TOLERANCE, max_iter=DEFAULT_MAX_ITER, max_deflection=MAX_DEFLECTION,
                  young=GLASS_YOUNG_MODULUS, poisson=GLASS_POISSON, full_output=False):
    """The large-deflection risk integral I_m(q) on the finite-difference grid, for increasing pressures.

    I_m(q) = sum over both faces of the integral of (max(sigma_1, 0)^m + max(sigma_2, 0)^m) dA, from
    von Karman's equations for the simply supported pane with the corners held down and the edges
    free in-plane (module docstring). The loads are solved in turn by continuation in ln q, each
    from the previous solutions; it starts at the first pressure, or where the linear centre
    deflection is 0.001 h if that is lower, and steps of more than 0.1 in ln q are subdivided.
    The values are the grid's own: Navier's c_m over the grid's linear coefficient corrects the
    discretisation error (a factor within 0.3% of 1 for m = 7 on the default grid), as
    :func:`risk_table` does.

    Parameters
    ----------
    width_m, height_m : float
        Sides a and b, either order. [m]
    thickness_m : float
        Thickness h. [m]
    pressure_pa : array_like
        Strictly increasing uniform pressures q > 0. [Pa]
    exponents : sequence of float
        The exponents m. [-]
    grid : int
        Intervals on the half short side b/2 (round(grid a/b) on a/2).
    tolerance : float
        Relative change of w and F in one iteration at which a load is solved. [-]
    max_iter : int
        Iterations allowed per load.
    max_deflection : float
        Largest centre deflection accepted, in thicknesses. [-]
    young, poisson : float
        E [Pa] and nu [-].
    full_output : bool
        Also return the centre deflections w_c (m), one per pressure.

    Returns
    -------
    ndarray
        I_m(q), shape (len(exponents), len(pressure_pa)). [Pa^m m^2]
        With ``full_output``, the tuple (I_m, w_c).

    Raises
    ------
    PlateSolveError
        A load that does not converge in ``max_iter`` iterations (after 6 halvings of the step), or a
        centre deflection above ``max_deflection`` thicknesses.
    ValueError
        Invalid pane, pressures or options.

    References
    ----------
    .. [1] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959, sections 96-97.
    .. [2] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2), 1984.
    .. [3] ASTM E1300.
    """
    a, b, h = _pane(width_m, height_m, thickness_m)
    young, poisson = _material(young, poisson)
    ms = _exponents(exponents)
    tol, iters, limit = _check_solver(tolerance, max_iter, max_deflection)
    q = np.atleast_1d(np.asarray(pressure_pa, dtype=float))
    if q.ndim != 1 or q.size == 0 or not np.all(np.isfinite(q)) or not np.all(q > 0):
        raise ValueError("pressure_pa: give a 1-d array of finite pressures > 0 Pa")
    if np.any(np.diff(q) <= 0):
        raise ValueError("pressure_pa: the pressures must be strictly increasing (the solve continues along them)")
    plate = _Plate(a, b, h, _grid(grid), young, poisson)
    march = _Continuation(plate, tol, iters, MAX_LOG_STEP, limit)
    out = np.empty((len(ms), q.size))
    centre = np.empty(q.size)
    log_scale = np.log(plate.stress_scale) * np.asarray(ms)
    for j, load in enumerate(q):
        z = march.advance(math.log(load * plate.load_scale))
        out[:, j] = np.exp(np.log(plate.sums(z, ms)) + log_scale)
        centre[j] = z[0] * h
    return (out, centre) if full_output else out


# --- the table ------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RiskTable:
    """ln(I_m / I_m,lin) of a pane against ln q, for the GFPM risk of the large-deflection plate.

    I_m(q) = c_m q^m exp(log_ratio_m(ln q)), linear interpolation in ln q between the points; below
    the first point the plate is linear (log_ratio = 0 there, to 1e-3).

    Attributes
    ----------
    width_m, height_m, thickness_m : float
        Sides a >= b and thickness h. [m]
    exponents : tuple of float
        The exponents m, one row each. [-]
    log_pressure : ndarray
        ln q (q in Pa), uniform in ln q and increasing.
    log_ratio : ndarray
        ln(I_m(q) / I_m,lin(q)), both on the same finite-difference grid, shape
        (len(exponents), len(log_pressure)). [-]
    linear_coefficient : ndarray
        c_m from Navier's series, I_m,lin = c_m q^m, one per exponent. [m^2]
    centre_deflection_m : ndarray
        The centre deflection of the nonlinear solution at each load. [m]
    grid : int
        Finite-difference intervals on the half short side b/2 (round(grid a/b) on a/2).
    tolerance : float
        The solver's relative-change tolerance. [-]
    grid_linear_coefficient : ndarray
        c_m of the linear solution on the finite-difference grid (its ratio to ``linear_coefficient``
        is the grid's discretisation error, which the ratio table cancels). [m^2]
    """

    width_m: float
    height_m: float
    thickness_m: float
    exponents: tuple
    log_pressure: np.ndarray
    log_ratio: np.ndarray
    linear_coefficient: np.ndarray
    centre_deflection_m: np.ndarray
    grid: int
    tolerance: float
    grid_linear_coefficient: np.ndarray = None

    def digest(self) -> str:
        """SHA-256 (hex) of the table: its scalars, exponents and arrays (float64, little-endian)."""
        sha = hashlib.sha256(b"boomrisk.physics.plate.RiskTable/1\n")
        scalars = (self.width_m, self.height_m, self.thickness_m, float(self.grid), self.tolerance) + tuple(
            self.exponents)
        sha.update(np.asarray(scalars, dtype="<f8").tobytes())
        for array in (self.log_pressure, self.log_ratio, self.linear_coefficient, self.centre_deflection_m,
                      self.grid_linear_coefficient):
            if array is not None:
                arr = np.ascontiguousarray(array, dtype="<f8")
                sha.update(np.asarray(arr.shape, dtype="<i8").tobytes())
                sha.update(arr.tobytes())
        return sha.hexdigest()


def _readonly(x):
    arr = np.array(x, dtype=float)
    arr.setflags(write=False)
    return arr


def risk_table(width_m, height_m, thickness_m, *, exponents=DEFAULT_EXPONENTS, top_pa=None, grid=DEFAULT_GRID,
               tolerance=DEFAULT_TOLERANCE, log_step=DEFAULT_LOG_STEP, max_iter=DEFAULT_MAX_ITER,
               young=GLASS_YOUNG_MODULUS, poisson=GLASS_POISSON) -> RiskTable:
    """The table of ln(I_m(q) / I_m,lin(q)) of a pane, uniform in ln q, for the GFPM risk integral.

    The loads run from q_0, where the linear centre deflection w_c,lin = alpha q b^4 / D (alpha
    from Navier's series) is 0.001 h, in steps ``log_step`` of ln q up to the first point at or
    above ``top_pa``. At q_0, ln(I_m / I_m,lin) is below 1e-3 (about 0.09-0.40 w_c / h for
    m = 5-9). The default ``top_pa`` is 10 x the linear-theory GFPM load resistance (m = 7,
    k = 2.86e-53 N^-7 m^12, 3 s, P_b = 0.008, with Navier's c_7), raised to 4 x the table's own
    large-deflection load resistance should that be higher (for the three E1300 panes of the tests
    it is 5.4-6.1 x that load resistance, at centre deflections of 6.9-8.2 h; 208-214 points). The
    nonlinear and the linear integrals are on the same finite-difference grid (module docstring), so
    that the discretisation errors largely cancel in the ratio; the package multiplies it by
    Navier's c_m q^m. With the default step 0.05, linear interpolation is within 3e-4, 4e-4, 6e-4 of
    the table with step 0.025 (m = 5, 7, 9).

    Parameters
    ----------
    width_m, height_m : float
        Sides a and b, either order (stored a >= b). [m]
    thickness_m : float
        Thickness h. [m]
    exponents : sequence of float
        The exponents m. [-]
    top_pa : float, optional
        The table reaches at least this load. [Pa]
    grid : int
        Intervals on the half short side b/2 (round(grid a/b) on a/2).
    tolerance : float
        Relative change of w and F in one iteration at which a load is solved. [-]
    log_step : float
        Step in ln q (at most 0.1). [-]
    max_iter : int
        Iterations allowed per load.
    young, poisson : float
        E [Pa] and nu [-].

    Returns
    -------
    RiskTable

    Raises
    ------
    PlateSolveError
        A load that does not converge, or a centre deflection above 20 thicknesses.
    ValueError
        Invalid pane or options.

    References
    ----------
    .. [1] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959, sections
       30 and 96-97.
    .. [2] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2), 1984.
    .. [3] ASTM E1300.
    """
    a, b, h = _pane(width_m, height_m, thickness_m)
    young, poisson = _material(young, poisson)
    ms = _exponents(exponents)
    tol, iters, _ = _check_solver(tolerance, max_iter, MAX_DEFLECTION)
    step = float(log_step)
    if not (math.isfinite(step) and 1e-3 <= step <= MAX_LOG_STEP):
        raise ValueError(range_message("log_step", step, 1e-3, MAX_LOG_STEP))
    if top_pa is not None and not (math.isfinite(float(top_pa)) and float(top_pa) > 0):
        raise ValueError(range_message("top_pa", float(top_pa), 0.0, math.inf, True, note="Pa"))
    all_ms = ms if 7.0 in ms else ms + (7.0,)
    row7 = all_ms.index(7.0)
    navier = _linear_coefficients(a, b, h, all_ms, poisson)
    rigidity = _rigidity(h, young, poisson)
    q0 = START_DEFLECTION * h * rigidity / _navier_centre_deflection(a, b)  # w_c,lin = 0.001 h
    linear_lr = (_RANGE_RISK / (_RANGE_K7 * _RANGE_DURATION_FACTOR * navier[row7])) ** (1.0 / 7.0)
    top = float(top_pa) if top_pa is not None else _RANGE_LINEAR_FACTOR * linear_lr
    top = max(top, q0 * math.exp(step))

    plate = _Plate(a, b, h, _grid(grid), young, poisson)
    march = _Continuation(plate, tol, iters, MAX_LOG_STEP, MAX_DEFLECTION)
    log_linear = plate.log_linear_sums(all_ms)
    m_arr = np.asarray(all_ms)
    log_q0, log_scale = math.log(q0), math.log(plate.load_scale)
    ratios, centre, log_q = [], [], []
    k = 0
    # log of the m = 7 risk threshold in I_7 terms, for the extension of the default range
    log_threshold = math.log(_RANGE_RISK / (_RANGE_K7 * _RANGE_DURATION_FACTOR))
    while True:
        x = log_q0 + k * step
        z = march.advance(x + log_scale)
        ratios.append(np.log(plate.sums(z, all_ms)) - log_linear - m_arr * (x + log_scale))
        centre.append(z[0] * h)
        log_q.append(x)
        k += 1
        if x >= math.log(top) - 1e-12:
            if top_pa is not None:
                break
            log_i7 = math.log(navier[row7]) + 7.0 * x + ratios[-1][row7]
            if log_i7 >= log_threshold:  # the large-deflection load resistance is inside: find it
                lr = _crossing(np.asarray(log_q), np.array([r[row7] for r in ratios]), navier[row7], log_threshold)
                if x >= math.log(_RANGE_LARGE_FACTOR * lr) - 1e-12:
                    break
    ratio = np.asarray(ratios).T
    keep = [all_ms.index(m) for m in ms]
    grid_coefficient = np.exp(log_linear + m_arr * (math.log(plate.stress_scale) + log_scale))
    return RiskTable(width_m=a, height_m=b, thickness_m=h, exponents=ms, log_pressure=_readonly(log_q),
                     log_ratio=_readonly(ratio[keep]), linear_coefficient=_readonly(navier[keep]),
                     centre_deflection_m=_readonly(centre), grid=int(grid), tolerance=tol,
                     grid_linear_coefficient=_readonly(grid_coefficient[keep]))


def _crossing(log_q, log_ratio7, c7, log_threshold):
    """The q (Pa) where ln(c_7 q^7) + log_ratio reaches log_threshold, linear in ln q between points."""
    values = math.log(c7) + 7.0 * log_q + log_ratio7
    return float(np.exp(np.interp(log_threshold, values, log_q)))


# --- the first mode against the static shape ---------------------------------------------------------------


def modal_stress_factor(width_m, height_m, exponent=7.0, *, poisson=GLASS_POISSON) -> tuple[float, float, float]:
    """Small-deflection stress of the first mode shape against the static (Navier) shape.

    The first mode w = W sin(pi x / a) sin(pi y / b) and the static shape under uniform pressure
    (Navier's series) are compared in the linear theory, where the stresses are the bending stresses
    +-6 M / h^2 of both faces (thickness and E cancel in the ratios). Returned:

    1. I_m(mode) / I_m(static) at the same centre deflection, I_m the risk integral over both faces
       of max(sigma_1, 0)^m + max(sigma_2, 0)^m (about 1.07-1.08 for m = 7 and a/b = 1.33-1.6);
    2. the ratio of the peak principal stresses at the same centre deflection (both at the centre;
       1.058-1.066 for a/b = 1.33-1.6);
    3. I_m(mode) / I_m(static) at the same first-mode amplitude, the static shape's amplitude being
       its projection onto sin(pi x / a) sin(pi y / b), i.e. its (1, 1) Navier coefficient
       16 q / (pi^6 D (1/a^2 + 1/b^2)^2), which exceeds its centre deflection w_c by 2.4% (square)
       to 3.6% (a/b = 1.6): item 1 times (A_11 / w_c)^m (about 1.3-1.4 for m = 7).

    Integrals by a composite Gauss-Legendre rule on the quarter pane (16 panels of 16 points per
    half side), Navier's series with 100 x 100 odd terms; the peaks are taken over the Gauss points
    and at the centre and the corner.

    Parameters
    ----------
    width_m, height_m : float
        Sides a and b, either order. [m]
    exponent : float
        The exponent m of the risk integral (7 for the GFPM). [-]
    poisson : float
        Poisson's ratio nu. [-]

    Returns
    -------
    tuple of float
        (I ratio at equal centre deflection, peak-stress ratio at equal centre deflection,
        I ratio at equal first-mode amplitude). [-]

    References
    ----------
    .. [1] S. Timoshenko and S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., 1959, section 30.
    .. [2] W. L. Beason and J. R. Morgan, "Glass failure prediction model", J. Struct. Eng. 110(2), 1984.
    """
    a, b = _sides(width_m, height_m)
    _, nu = _material(GLASS_YOUNG_MODULUS, poisson)
    m = _exponent(exponent)
    x, wx = _gauss_rule(0.5 * a)
    y, wy = _gauss_rule(0.5 * b)
    weights = 4.0 * np.outer(wx, wy)
    # with the centre (a/2, b/2) and the corner (0, 0) appended for the peaks
    xp, yp = np.append(x, [0.0, 0.5 * a]), np.append(y, [0.0, 0.5 * b])
    centre_static = _navier_centre_deflection(a, b)
    static = [c / centre_static for c in _navier_curvatures(a, b, xp, yp)]
    sx, cx = np.sin(np.pi * xp / a), np.cos(np.pi * xp / a)
    sy, cy = np.sin(np.pi * yp / b), np.cos(np.pi * yp / b)
    mode = [-(np.pi / a) ** 2 * np.outer(sx, sy), -(np.pi / b) ** 2 * np.outer(sx, sy),
            np.pi**2 / (a * b) * np.outer(cx, cy)]
    i_static = _face_sums([(s1[:-2, :-2], s2[:-2, :-2]) for s1, s2 in _curvature_faces(*static, nu)], weights, (m,))
    i_mode = _face_sums([(s1[:-2, :-2], s2[:-2, :-2]) for s1, s2 in _curvature_faces(*mode, nu)], weights, (m,))
    peak_static = max(float(np.max(np.abs(s))) for pair in _curvature_faces(*static, nu) for s in pair)
    peak_mode = max(float(np.max(np.abs(s))) for pair in _curvature_faces(*mode, nu) for s in pair)
    ratio = float(i_mode[0] / i_static[0])
    amplitude = 16.0 / np.pi**6 / ((1.0 / a) ** 2 + (1.0 / b) ** 2) ** 2 / centre_static  # A_11 / w_c
    return ratio, peak_mode / peak_static, ratio * amplitude**m
