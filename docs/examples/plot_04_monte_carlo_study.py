"""
A small Monte Carlo study from Python
=====================================

:class:`boomrisk.Study` runs one scenario end to end in this process, by the workflow's own steps: the same
tables and summary as ``make run``. Here a 4,096-sample version of the default SST study, and its
exceedance curve P(DMF > x) with 95% intervals (16 independent scrambled-Sobol replicates).
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import yaml

import boomrisk as br

# The repository, from this file's folder (docs/examples/; sphinx-gallery runs the example there, without __file__).
ROOT = (Path(__file__).parent if "__file__" in globals() else Path.cwd()).resolve().parents[1]

config = yaml.safe_load(open(ROOT / "config/scenarios/sst-residential.yaml"))
config.update(name="gallery-sst", samples=4096)
config["envelope"] = str(ROOT / "config/envelopes/crocker_hudson_1969_fig20.csv")
folder = tempfile.mkdtemp()
result = br.Study.from_dict(config, source="gallery").run(folder=folder, progress=False)
print(result)

curve = result.tables["exceedance_curve"]
dmf = curve[(curve["quantity"] == "dmf") & (curve["p"] > 0)]
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(dmf["x"], dmf["p"], "k")
ax.fill_between(dmf["x"], dmf["ci_low"].clip(lower=1e-6), dmf["ci_high"], alpha=0.25, lw=0)
ax.set_yscale("log")
ax.set_xlabel("DMF x")
ax.set_ylabel("P(DMF > x)")
p = result.summary["p_exceed_rqmc"]
ax.set_title(f"P(DMF > Figure 20) = {p['p']:.3g} [{p['ci_low']:.3g}, {p['ci_high']:.3g}]\n({p['method']})",
             fontsize=8)
ax.grid(alpha=0.3, which="both")
plt.show()
