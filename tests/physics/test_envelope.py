"""The Figure 20 envelope file, the envelope loader and the computed envelope (boomrisk.physics.envelope)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import boomrisk as br
from boomrisk.physics.envelope import (
    FIG20,
    EnvelopeError,
    computed_envelope,
    fig20_header,
    fig20_path,
    fig20_single_effect_curves,
    load_envelope,
    reconstruct_fig20,
    write_envelope,
)

FIG20_FILE = "config/envelopes/crocker_hudson_1969_fig20.csv"


@pytest.fixture(scope="module")
def envelope():
    return load_envelope(FIG20_FILE)


def test_fig20_states_its_provenance():
    text = open(FIG20_FILE).read()
    assert "RECONSTRUCTION, not a digitisation" in text
    assert "Crocker & Hudson (1969)" in text


def test_fig20_peak_and_plateau(envelope):
    # Section 8: maximum 2.5 at f tau = 0.5, 2.0 at high f tau (exactly, as tabulated).
    assert envelope.dmf.max() == 2.5
    assert envelope.nu[envelope.dmf.argmax()] == 0.5
    high = envelope.nu >= 0.9
    assert np.all(envelope.dmf[high] == 2.0)
    assert envelope(np.array([3.0, 10.0, 1e3])).tolist() == [2.0, 2.0, 2.0]


def test_fig20_rises_monotonically_to_the_peak(envelope):
    rising = envelope.dmf[envelope.nu <= 0.5]
    assert np.all(np.diff(rising) >= 0)
    assert envelope(0.0) == 0.0


def test_fig20_encloses_the_single_effect_curves(envelope):
    nu = np.linspace(1e-4, FIG20["nu_max"], 6001)
    curves = fig20_single_effect_curves(nu)
    for column in curves.columns[1:]:
        assert np.all(envelope(nu) >= curves[column] - 1e-12), column


def test_fig20_file_is_what_the_generator_writes(tmp_path):
    knots, values, info = reconstruct_fig20()
    out = tmp_path / "fig20.csv"
    write_envelope(knots, values, out, fig20_header(info))
    assert out.read_text() == open(FIG20_FILE).read()
    # The copy shipped in the package (what `boomrisk paper` reads, from any folder) is the same file.
    assert fig20_path().read_text() == open(FIG20_FILE).read()


def test_envelope_interpolates_linearly_and_holds_beyond(tmp_path):
    path = tmp_path / "env.csv"
    path.write_text("# mine\nnu,dmf\n0.1,1.0\n0.3,2.0\n1.0,1.5\n")
    env = load_envelope(path)
    assert_allclose(env([0.0, 0.1, 0.2, 0.65, 1.0, 5.0]), [1.0, 1.0, 1.5, 1.75, 1.5, 1.5])


@pytest.mark.parametrize(
    "content,message",
    [
        ("nu,dmf\n0.5,1\n0.2,2\n", "strictly increasing"),
        ("nu,dmf\n0.1,1\n0.1,2\n", "strictly increasing"),
        ("nu,dmf\n0.1,1\n0.2,-2\n", "non-negative"),
        ("nu,dmf\n0.1,1\n0.2,nan\n", "finite"),
        ("nu,value\n0.1,1\n0.2,2\n", "lacks column"),
        ("nu,dmf\n0.1,1\n", "at least two points"),
        ("nu,dmf\n-0.1,1\n0.2,2\n", ">= 0"),
    ],
)
def test_loader_rejects_malformed_files(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(EnvelopeError, match=message):
        load_envelope(path)


def test_loader_rejects_missing_file(tmp_path):
    with pytest.raises(EnvelopeError, match="not found"):
        load_envelope(tmp_path / "nope.csv")


def test_computed_envelope_bounds_every_case_in_the_box():
    nu = np.array([0.3, 0.5, 1.0])
    table = computed_envelope(nu, levels=(3, 5), polish_starts=1)
    assert np.all(table["dmf"] >= table["grid_5"]) and np.all(table["grid_5"] >= table["grid_3"] - 1e-12)
    # The corners and single effects are in the box, so the bound is at least their DMF.
    corner = br.dmf(nu, s=2.2, r=0.5, damping=0.02).total
    assert np.all(table["dmf"] >= corner - 1e-12)
    # The paper's combined limits exceed its own stated peak (literature.md 1.3: 2.566 near 0.48).
    assert table["dmf"][1] > 2.5
