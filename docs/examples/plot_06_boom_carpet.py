"""
A flight's boom carpet
======================

Carlson's simplified sonic-boom prediction (NASA TP-1122) in the US 1976 standard atmosphere: the nominal
ground boom of a fighter-class aircraft (illustrative inputs: 17.1 m, 15 t) in level flight at M 1.4,
at two altitudes, from the track to the lateral cutoff. The charts stop at an effective Mach number of 1.2
(dotted): between there and the cutoff (dash-dot) the boom is flagged as uncharted.
"""

import matplotlib.pyplot as plt
import numpy as np

from boomrisk.physics.flight import WEIGHT_KG_TO_N, carlson_boom, carpet_half_widths

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
for k, altitude in enumerate((9754.0, 15000.0)):
    valid, cutoff = carpet_half_widths(1.4, altitude)
    y = np.linspace(0.0, float(cutoff), 200)
    boom = carlson_boom(1.4, altitude, 17.1, 15000 * WEIGHT_KG_TO_N, "large-fighter", lateral_offset_m=y,
                        reflection_factor=1.9)
    heard = boom.heard
    left.plot(y[heard] / 1000, boom.overpressure_pa[heard] / 47.880, color=f"C{k}", label=f"{altitude / 1000:g} km")
    right.plot(y / 1000, 1000 * boom.positive_duration_s, color=f"C{k}")
    for ax in (left, right):
        ax.axvline(valid / 1000, color=f"C{k}", ls=":")
        ax.axvline(cutoff / 1000, color=f"C{k}", ls="-.")
left.set_ylabel("nominal peak overpressure [psf]")
right.set_ylabel("positive phase [ms]")
for ax in (left, right):
    ax.set_xlabel("lateral offset [km]")
    ax.grid(alpha=0.3)
left.legend()
plt.show()
