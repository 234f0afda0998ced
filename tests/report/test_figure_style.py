"""The figures' colours and PNG encoding (boomrisk.report.plots): told apart under deuteranopia, and an indexed PNG
that keeps what was drawn (issue 21.4, 21.6)."""

import itertools

import matplotlib
import numpy as np
from matplotlib.colors import to_rgb

from boomrisk.report.plots import COLOUR_CYCLE, PNG_COLOURS, PNG_DPI, save_figure, styled

#: Machado, Oliveira and Fernandes (2009), "A physiologically-based model for simulation of color vision
#: deficiency", IEEE TVCG 15(6): the deuteranopia matrix (severity 1.0), on linear RGB.
DEUTERANOPIA = np.array([[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413],
                         [-0.011820, 0.042940, 0.968881]])


def _linear(rgb):
    rgb = np.asarray(rgb, dtype=float)
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def _lab(linear_rgb):
    """CIE L*a*b* (D65) of a linear sRGB colour."""
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ linear_rgb
    t = xyz / np.array([0.95047, 1.0, 1.08883])
    f = np.where(t > (6 / 29) ** 3, np.cbrt(t), t / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _closest_pair_under_deuteranopia(colours):
    """The least CIE76 colour difference between two of ``colours`` as a deuteranope sees them."""
    seen = [_lab(np.clip(DEUTERANOPIA @ _linear(to_rgb(c)), 0, 1)) for c in colours]
    return min(float(np.linalg.norm(a - b)) for a, b in itertools.combinations(seen, 2))


def test_the_first_six_colours_stay_apart_under_deuteranopia():
    # A colour difference of 15 is plainly visible; matplotlib's default cycle fails this (its green and red, C2 and
    # C3, come within 7.3), which is what the figures used before.
    assert _closest_pair_under_deuteranopia(COLOUR_CYCLE[:6]) > 15
    default = matplotlib.rcParamsDefault["axes.prop_cycle"].by_key()["color"]
    assert _closest_pair_under_deuteranopia(default[:6]) < 8


def test_a_figure_is_drawn_with_the_cycle_and_leaves_the_callers_style_alone():
    import matplotlib.pyplot as plt

    @styled
    def draw():
        fig, ax = plt.subplots()
        return fig, [ax.plot([0, 1], [k, k])[0].get_color() for k in range(3)]

    before = matplotlib.rcParams["axes.prop_cycle"]
    fig, colours = draw()
    plt.close(fig)
    assert [c.lower() for c in colours] == [c.lower() for c in COLOUR_CYCLE[:3]]
    assert matplotlib.rcParams["axes.prop_cycle"] == before


def test_the_png_is_indexed_at_its_resolution_and_keeps_the_drawn_colours(tmp_path):
    import matplotlib.pyplot as plt
    from PIL import Image

    fig, ax = plt.subplots(figsize=(4, 2))
    ax.fill_between([0, 1], [0, 0], [1, 1], color=COLOUR_CYCLE[0])
    ax.set_axis_off()
    save_figure(fig, tmp_path / "f.png", formats=("svg",))
    image = Image.open(tmp_path / "f.png")
    assert image.mode == "P" and len(image.getcolors(PNG_COLOURS)) <= PNG_COLOURS
    assert 0.7 * 4 * PNG_DPI < image.width <= 4 * PNG_DPI  # (the tight bounding box trims the margins)
    centre = np.array(image.convert("RGB").getpixel((image.width // 2, image.height // 2)))
    assert np.abs(centre - 255 * np.array(to_rgb(COLOUR_CYCLE[0]))).max() <= 3  # the fill as drawn
    assert (tmp_path / "f.svg").read_text().lstrip().startswith("<?xml")
