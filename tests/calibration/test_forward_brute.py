"""Brute-force check of the calibration's forward model (boomrisk.calibration.forward).

The table (``region_table`` + ``break_share``) is compared with a direct simulation written from the model's
statement, not from the module: campaigns are simulated pane by pane and boom by boom. In each simulated
campaign every boom k gets one common normal Zc_k shared by all panes; every design pane j (the nested
design's J panes, the same panes the table uses) gets, per boom, its own normal Zl_jk and one of its B
sampled booms chosen uniformly (its DMF and positive-phase duration); its overpressure is

    ln p_jk = ln(median_psf * 47.88) + ln theta + spread * (sqrt(a) Zc_k + sqrt(1 - a) Zl_jk),

its sound risk B_jk = exp(log_risk(p_jk * DMF_jk, duration_jk, pane class)), and a weakened pane (share w,
strength factor c with ln c ~ N(ln c50, sigma_c^2) truncated to c <= 1, drawn here by rejection) has
c^-m B_jk, m = 7. The pane's flaw state E ~ Exp(1) is fixed over the campaign and it breaks at the first boom
with risk above E.

Two estimators of the share broken, both unbiased for the model's pi:

* ``indicator``: E, the weakened flag and c are drawn per pane; the pane counts as broken iff max_k risk > E.
* ``conditional``: c is drawn per pane, the flag and E are integrated exactly,
  (1 - w) (1 - exp(-M_j)) + w (1 - exp(-c^-m M_j)) with M_j = max_k B_jk. Needed where pi is ~1e-5.

Each simulated campaign gives one share (mean over its J panes); the campaigns are independent, so the
brute force's standard error is std / sqrt(R). The table's estimate is mean_s pi_s with standard error
std_s / sqrt(S). Agreement is required within 4 combined standard errors plus the table's stated
grid error (0.2% of pi, from reading F linearly in y). Seeds are fixed, so the tests are deterministic.

The checks were made to bite: the brute force with m = 6, without the truncation of c, without the common
sequence (a = 0), ignoring theta, or with one sampled boom per pane for the whole campaign each fails at
least one test. pi's mean does not depend on a (each pane's N overpressures are i.i.d. whatever a is), so
only the between-sequence variance (test_two_booms_common_sequence) sees the common sequence. Off the grid
of ln theta the table's standard error is ~1.8%, so an interpolation error below ~7% would pass.
"""

import math

import numpy as np
import pytest

from boomrisk.calibration.forward import break_share, region_table
from boomrisk.calibration.records import Phase, Region
from boomrisk.physics.breakage import log_risk
from boomrisk.study.campaign_design import nested_design
from boomrisk.study.scenario import load_scenario

PSF = 47.88          # Pa per psf, from the model's statement
M_GFPM = 7.0         # the GFPM exponent of the scenario's pane classes
COMMON = 0.5         # the common share of the variance of ln p (the campaigns' default)
PANES = 96           # J, the design's panes
SEQUENCES = 512      # S, the table's common sequences
Z_TOL = 4.0          # combined standard errors allowed
GRID_REL = 0.002     # the table's stated error from reading F linearly on the grid of y


@pytest.fixture(scope="module")
def scenario_design():
    sc = load_scenario("config/scenarios/okc-1964.yaml")
    d = nested_design(sc, panes=PANES)
    assert all(p.model == "gfpm" and p.law.exponent == M_GFPM for p in sc.panes)
    return sc, d


def _truncated_log_c(rng, n, c50, sigma_c, truncate=True):
    """ln c ~ N(ln c50, sigma_c^2) conditioned on ln c <= 0, by rejection."""
    if sigma_c == 0.0:
        return np.full(n, math.log(c50))
    out = math.log(c50) + sigma_c * rng.standard_normal(n)
    if truncate:
        bad = out > 0.0
        while bad.any():
            out[bad] = math.log(c50) + sigma_c * rng.standard_normal(bad.sum())
            bad = out > 0.0
    return out


def simulate_log_max(sc, d, phases, spread, log_theta, common, campaigns, seed, batch=4):
    """ln M_j = ln max_k B_jk of every design pane in each simulated campaign: shape (campaigns, J).

    ``phases`` is a list of (booms, median psf); each campaign draws its own common sequence Zc (one normal
    per boom, shared by every pane) and, per pane and boom, Zl and the sampled boom used (uniform over B)."""
    rng = np.random.default_rng(seed)
    dmf_all = np.asarray(d["dmf"], float)
    dur_all = np.asarray(d["positive_duration_s"], float)
    cls = np.asarray(d["pane_class"])
    n_panes, n_sampled = dmf_all.shape
    medians = np.concatenate([np.full(n, med, float) for n, med in phases])   # (N,) psf of each boom
    n_booms = medians.size
    base = np.log(medians * PSF) + log_theta
    rows = np.arange(n_panes)[:, None]
    out = np.empty((campaigns, n_panes))
    for lo in range(0, campaigns, batch):
        nb = min(batch, campaigns - lo)
        zc = rng.standard_normal((nb, 1, n_booms))
        zl = rng.standard_normal((nb, n_panes, n_booms))
        pick = rng.integers(0, n_sampled, size=(nb, n_panes, n_booms))
        dmf = dmf_all[rows, pick]
        dur = dur_all[rows, pick]
        load = np.exp(base + spread * (math.sqrt(common) * zc + math.sqrt(1.0 - common) * zl)) * dmf
        lr = np.full(load.shape, np.nan)
        for k, pane in enumerate(sc.panes):
            sel = cls == k
            if sel.any():
                lr[:, sel, :] = log_risk(load[:, sel, :], dur[:, sel, :], pane)
        assert not np.isnan(lr).any()
        out[lo:lo + nb] = lr.max(axis=2)
    return out


def shares_conditional(log_max, share, c50, sigma_c, seed, draws=256, exponent=M_GFPM, truncate=True):
    """Per campaign, mean_j of P(pane j broken | its booms): E integrated exactly (1 - exp(-max risk)), the
    weakened flag exactly (weights 1 - w, w), c by ``draws`` Monte Carlo draws per pane."""
    rng = np.random.default_rng(seed)
    sound = -np.expm1(-np.exp(log_max))
    if share == 0.0:
        return sound.mean(axis=1)
    weak = np.empty_like(log_max)
    for r in range(log_max.shape[0]):
        log_c = _truncated_log_c(rng, log_max.shape[1] * draws, c50, sigma_c, truncate).reshape(-1, draws)
        weak[r] = (-np.expm1(-np.exp(log_max[r][:, None] - exponent * log_c))).mean(axis=1)
    return ((1.0 - share) * sound + share * weak).mean(axis=1)


def shares_indicator(log_max, share, c50, sigma_c, seed, exponent=M_GFPM, truncate=True):
    """Per campaign, the share of panes broken, everything drawn: the weakened flag, c and E ~ Exp(1) per pane;
    broken iff some boom's risk exceeds E, i.e. max_k risk > E."""
    rng = np.random.default_rng(seed)
    weak = rng.random(log_max.shape) < share
    log_c = _truncated_log_c(rng, log_max.size, c50, sigma_c, truncate).reshape(log_max.shape)
    log_risk_max = np.where(weak, log_max - exponent * log_c, log_max)
    flaw = rng.exponential(size=log_max.shape)
    return (log_risk_max > np.log(flaw)).mean(axis=1)


def make_table(sc, d, phases, spread, log_theta_grid, common, seed, sequences=SEQUENCES):
    region = Region("r", phases=tuple(Phase(n, None) for n, _ in phases), people=None, buildings=None,
                    panes_per_building=None)
    table = region_table(sc, d, region, [m for _, m in phases], spread, np.asarray(log_theta_grid, float),
                         sequences, np.random.default_rng(seed), common)
    assert table.exponent == M_GFPM
    return table


def table_shares(table, log_theta, sets):
    """pi_s per parameter set (w, c50, sigma_c) of ``sets``: shape (len(sets), S)."""
    w, c50, sig = (np.array(v, float) for v in zip(*sets))
    pi = np.asarray(break_share(table, np.full(len(sets), float(log_theta)), w, c50, sig))
    assert pi.shape == (len(sets), table.f.shape[0])
    return pi


def check(label, brute, table):
    """Assert mean(brute) = mean(table) within Z_TOL combined standard errors (+ the grid's 0.2%)."""
    b, t = brute.mean(), table.mean()
    sb, st = brute.std(ddof=1) / math.sqrt(brute.size), table.std(ddof=1) / math.sqrt(table.size)
    err = math.hypot(sb, st)
    z = (t - b) / err
    print(f"{label}: brute {b:.6g} +- {sb:.3g}  table {t:.6g} +- {st:.3g}  z {z:+.2f}  rel {t / b - 1:+.2%}")
    assert abs(t - b) <= Z_TOL * err + GRID_REL * abs(b), (label, b, sb, t, st, z)
    assert err < 0.05 * b, f"{label}: the comparison is too noisy to mean anything ({err / b:.1%})"


# --------------------------------------------------------------------------------------------- OKC-like
OKC = [(1253, 1.5)]
OKC_SETS = {
    "default w=0.01 c50=0.3": (0.01, 0.3, 0.0),
    "all sound w=0": (0.0, 1.0, 0.0),
    "all weak w=1 c50=0.3": (1.0, 0.3, 0.0),
    "all weak c50=0.05 sigma=1": (1.0, 0.05, 1.0),
    "all weak c50=0.6 sigma=0": (1.0, 0.6, 0.0),
    "half weak c50=0.6 sigma=0.5 (truncation)": (0.5, 0.6, 0.5),
}


@pytest.fixture(scope="module")
def okc(scenario_design):
    sc, d = scenario_design
    table = make_table(sc, d, OKC, 0.3, [0.0], COMMON, seed=11)
    log_max = simulate_log_max(sc, d, OKC, 0.3, 0.0, COMMON, campaigns=256, seed=12)
    return table, log_max


def test_okc_many_booms(scenario_design, okc):
    """1,253 booms at 1.5 psf, spread 0.3: many more booms than each pane's B sampled booms."""
    sc, d = scenario_design
    assert d["dmf"].shape[1] < OKC[0][0]
    table, log_max = okc
    sets = [OKC_SETS["default w=0.01 c50=0.3"], OKC_SETS["all sound w=0"]]
    pis = table_shares(table, 0.0, sets)
    for i, (w, c50, sig) in enumerate(sets):
        check(f"okc w={w} c50={c50} sigma={sig}", shares_conditional(log_max, w, c50, sig, seed=100 + i), pis[i])


@pytest.mark.parametrize("name", list(OKC_SETS)[2:])
def test_okc_weak_panes(okc, name):
    """Weakened panes far from the default, on the OKC-like region (each set its own c draws)."""
    table, log_max = okc
    w, c50, sig = OKC_SETS[name]
    pi = table_shares(table, 0.0, [(w, c50, sig)])[0]
    check(name, shares_conditional(log_max, w, c50, sig, seed=200 + list(OKC_SETS).index(name)), pi)


# --------------------------------------------------------------------------------------------- two booms
TWO = [(2, 10.0)]
TWO_SET = (0.5, 0.3, 0.0)


@pytest.fixture(scope="module")
def two(scenario_design):
    sc, d = scenario_design
    table = make_table(sc, d, TWO, 0.3, [0.0], COMMON, seed=21, sequences=8192)
    log_max = simulate_log_max(sc, d, TWO, 0.3, 0.0, COMMON, campaigns=8192, seed=22, batch=512)
    return table, log_max


def test_two_booms_mean(two):
    """Two booms at 10 psf, half the panes weakened (c = 0.3): the indicator brute force (E, flag drawn) and
    the conditional one against the table."""
    table, log_max = two
    pi = table_shares(table, 0.0, [TWO_SET])[0]
    check("two booms, indicator", shares_indicator(log_max, *TWO_SET, seed=23), pi)
    check("two booms, conditional", shares_conditional(log_max, *TWO_SET, seed=24, draws=1), pi)
    sound = table_shares(table, 0.0, [(0.0, 1.0, 0.0)])[0]
    check("two booms, sound", shares_conditional(log_max, 0.0, 1.0, 0.0, seed=25), sound)


def test_two_booms_common_sequence(two):
    """With two booms the common sequence dominates the region's share: pi_s given the sequence (E, flag and
    c = c50 integrated, the J design panes each with one local draw) must vary between sequences as the
    brute force's campaign shares do. Compared as a variance ratio, error from the fourth moments."""
    table, log_max = two
    pi = table_shares(table, 0.0, [TWO_SET])[0]
    brute = shares_conditional(log_max, *TWO_SET, seed=26, draws=1)   # sigma_c = 0: exact in c

    def var_and_se(x):
        c = x - x.mean()
        v = (c ** 2).mean()
        return v, math.sqrt(max((c ** 4).mean() - v ** 2, 0.0) / x.size)

    vb, sb = var_and_se(brute)
    vt, st = var_and_se(pi)
    z = (vt - vb) / math.hypot(sb, st)
    print(f"two booms, variance between sequences: brute {vb:.4g} +- {sb:.2g}  table {vt:.4g} +- {st:.2g}  "
          f"z {z:+.2f}")
    assert abs(z) <= Z_TOL
    # the part the common sequence carries: without it the spread would be far smaller
    assert vb > 4 * Z_TOL * sb


# --------------------------------------------------------------------------------------------- theta
THETA_PHASES = [(10, 1.25), (10, 1.75)]
THETA_GRID = np.linspace(-1.0, 1.0, 33)


@pytest.fixture(scope="module")
def theta_table(scenario_design):
    sc, d = scenario_design
    return make_table(sc, d, THETA_PHASES, 0.3, THETA_GRID, COMMON, seed=31, sequences=1024)


@pytest.mark.parametrize("log_theta", [0.37, 0.34375])
def test_theta_off_grid(scenario_design, theta_table, log_theta):
    """ln theta between grid points (0.37; 0.34375 the middle of a cell of 0.0625), two phases, against the
    brute force simulated at that theta."""
    sc, d = scenario_design
    assert np.min(np.abs(THETA_GRID - log_theta)) > 1e-3
    log_max = simulate_log_max(sc, d, THETA_PHASES, 0.3, log_theta, COMMON, campaigns=4096, seed=32, batch=64)
    sets = [(0.01, 0.3, 0.0), (0.0, 1.0, 0.0)]
    pis = table_shares(theta_table, log_theta, sets)
    for i, (w, c50, sig) in enumerate(sets):
        check(f"ln theta={log_theta} w={w}", shares_conditional(log_max, w, c50, sig, seed=33 + i), pis[i])
