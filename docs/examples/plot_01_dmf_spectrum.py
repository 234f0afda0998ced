"""
The paper's three DMF curves
============================

The dynamic magnification factor of an undamped window under an N wave of asymmetry s = 2.2 with a rise
time r = 0.1 (Crocker & Hudson 1969, Figures 3-19 style): the greatest maximum and the greatest minimum of
the displacement while the load acts, and the amplitude of the free motion after it, against
nu = f_d tau'. Every value is exact: the solver propagates the state in closed form and finds every extremum.
"""

import matplotlib.pyplot as plt
import numpy as np

import boomrisk as br

nu = np.linspace(0.02, 3.0, 600)
res = br.dmf(nu, s=2.2, r=0.1, damping=0.0, extremes=True)

fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(nu, res.forced_max, label="greatest maximum, forced")
ax.plot(nu, np.abs(res.forced_min), "--", label="greatest minimum (magnitude), forced")
ax.plot(nu, res.free, "-.", label="free motion")
ax.set_xlabel(r"$\nu = f_d\,\tau'$")
ax.set_ylabel("DMF")
ax.set_title("N wave, s = 2.2, r = 0.1, undamped")
ax.grid(alpha=0.3)
ax.legend()
plt.show()

# %%
# The total DMF is the largest of the three: ``res.total``; at nu = 0.5:
print(float(br.dmf(0.5, s=2.2, r=0.1).total))
