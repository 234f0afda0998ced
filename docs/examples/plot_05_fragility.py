"""
A fragility curve
=================

With a ``glass:`` section each sample is one boom on one pane, and the probability that it breaks comes
from the pane's strength distribution (conditional Monte Carlo, strength integrated out). Fragility curves
need no extra solver call: at a fixed overpressure x, P(break | p = x) = E[F_R(x DMF)]; at a median
overpressure x with the scenario's scatter integrated out by quadrature, which makes probabilities of
1e-10 as precise as the DMF sample allows.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import yaml

import boomrisk as br

# The repository, from this file's folder (docs/examples/; sphinx-gallery runs the example there, without __file__).
ROOT = (Path(__file__).parent if "__file__" in globals() else Path.cwd()).resolve().parents[1]

config = yaml.safe_load(open(ROOT / "config/scenarios/residential-breakage.yaml"))
config.update(name="gallery-breakage", samples=8192)
config.pop("campaigns")
config["analysis"] = {}
config["envelope"] = str(ROOT / "config/envelopes/crocker_hudson_1969_fig20.csv")
result = br.Study.from_dict(config, source="gallery").run(folder=tempfile.mkdtemp(), progress=False, figures=False)

table = result.tables["fragility"]
fig, ax = plt.subplots(figsize=(7, 4.2))
for curve, style in (("fixed", "--"), ("nominal", "-")):
    rows = table[(table["curve"] == curve) & (table["pane_class"] == "all")]
    ax.plot(rows["overpressure_psf"], rows["p"], style, color="k", label=curve)
    ax.fill_between(rows["overpressure_psf"], rows["ci_low"], rows["ci_high"], color="k", alpha=0.2, lw=0)
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_ylim(1e-14, 1)
ax.set_xlabel("overpressure x [psf]")
ax.set_ylabel("P(pane breaks | one boom)")
b = result.summary["p_break"]
ax.set_title(f"residential mix, 8,192 samples: P_b at the median 1.5 psf = {b['p']:.3g} "
             f"[{b['ci_low']:.3g}, {b['ci_high']:.3g}]", fontsize=8)
ax.legend()
ax.grid(alpha=0.3, which="both")
plt.show()
