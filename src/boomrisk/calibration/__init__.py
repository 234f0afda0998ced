"""The breakage model's weakened panes calibrated on the field records (issue 17): the records file
(:mod:`~boomrisk.calibration.records`), the forward model's tables (:mod:`~boomrisk.calibration.forward`), the
generative model and likelihood (:mod:`~boomrisk.calibration.model`), the samplers and their diagnostics
(:mod:`~boomrisk.calibration.inference`), the predictions (:mod:`~boomrisk.calibration.predict`), the
simulation-based calibration (:mod:`~boomrisk.calibration.sbc`), and the run and its files
(:mod:`~boomrisk.calibration.run`, :mod:`~boomrisk.calibration.summary`, :mod:`~boomrisk.calibration.output`).
docs/user-guide/calibration.md describes the model."""
