"""
The computed envelope against Figure 20
=======================================

Figure 20 of the paper is a design envelope drawn over single-effect DMF curves. The true upper bound of
the DMF over the paper's box of effects (s in [1.6, 2.2], r in [0, 0.5], u in [0, 0.2], combined, at
damping 0.02) is computed by a grid search and a polish at each nu. A full reproduction writes it to
``results/paper/computed_envelope.csv`` (``make run``); this example reads that file when it exists and
otherwise computes a coarse version (ten nu, a 5-point grid per axis).
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from boomrisk.physics.envelope import FIG20, computed_envelope, fig20_path, fig20_single_effect_curves, load_envelope

# The repository, from this file's folder (docs/examples/; sphinx-gallery runs the example there, without __file__).
ROOT = (Path(__file__).parent if "__file__" in globals() else Path.cwd()).resolve().parents[1]

precomputed = ROOT / "results/paper/computed_envelope.csv"
if precomputed.is_file():
    computed = pd.read_csv(precomputed)
    source = "results/paper/computed_envelope.csv"
else:
    computed = computed_envelope(np.linspace(0.02, FIG20["nu_max"], 10), levels=(3, 5), polish_starts=1)
    source = "a coarse computation"

nu = np.linspace(0.005, FIG20["nu_max"], 400)
envelope = load_envelope(fig20_path())
single = fig20_single_effect_curves(nu)

fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(nu, envelope(nu), "k", lw=2, label="Figure 20 (reconstruction)")
for column in single.columns[1:]:
    ax.plot(nu, single[column], lw=0.8, label=column)
ax.plot(computed["nu"], computed["dmf"], "o-", color="C3", ms=3, label=f"computed bound ({source})")
ax.set_xlabel(r"$\nu = f_d\,\tau'$")
ax.set_ylabel("DMF")
ax.grid(alpha=0.3)
ax.legend(fontsize=7)
plt.show()
