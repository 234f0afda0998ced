"""
A measured-like load
====================

Any piecewise-linear load can be given by its breakpoints, for instance one read off a recorded boom:
here a rounded, asymmetric N wave with a small reflection. The DMF spectrum is exact for it as for the
paper's idealised waves, and so is the displacement history.
"""

import matplotlib.pyplot as plt
import numpy as np

import boomrisk as br

# times in units of the positive-phase duration, pressures relative to the peak
times = [0.0, 0.05, 0.15, 0.9, 1.0, 1.25, 1.9, 2.05, 2.2]
pressures = [0.0, 0.9, 1.0, 0.1, 0.0, -0.35, -0.8, -0.2, 0.0]
load = br.from_breakpoints(times, pressures)

nu = np.linspace(0.05, 3.0, 400)
curve = br.dmf_signature(load, nu, damping=0.02).total

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8))
left.plot(load.times, load.pressures, "k")
left.set_xlabel("t / tau'")
left.set_ylabel("p / p0")
left.set_title("the load")
t = np.linspace(0, 6, 1200)
x = br.response_history(load, 1.2, 0.02, t)
left.plot(t, x, color="C0", lw=0.8, label="X(t) at nu = 1.2")
left.legend(fontsize=7)
right.plot(nu, curve)
right.set_xlabel(r"$\nu$")
right.set_ylabel("DMF")
right.set_title("its exact DMF spectrum (damping 0.02)")
for ax in (left, right):
    ax.grid(alpha=0.3)
plt.show()
