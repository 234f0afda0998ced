# Field records of sonic-boom damage, for calibrating the weakened panes (`boomrisk calibrate`, the calibrate
# rule). Every number names its original source and its label: [stated] read in the source, [derived]
# arithmetic on stated numbers, [uncertain] an assumption (docs/sources.md, Field records; docs/user-guide/
# calibration.md for the model). No record counts broken panes except White Sands' test buildings: the others
# count claims, which the observation model links to broken panes.
#
# Roles: `calibration` records enter the validation posterior and the production one; `validation` records are
# held out of the first (predicted, then compared) and enter the second; `check` records (the glass-level
# anchors) enter neither and are evaluated on both posteriors.
name: field-records
seed: 20261217
# The samplers' sizes (boomrisk.calibration.run.Settings; every key optional): four emcee ensembles, run until
# every chain is longer than 50 autocorrelation times with at least 1,000 effective draws; two nested-sampling
# runs per model form; 100 data sets of the simulation-based calibration.
sampler: {ensembles: 4, max_steps: 40000, live_points: 250, evidence_runs: 2, sbc_datasets: 100, workers: 2}

priors:
  # The pane condition: a share w of panes weakened, their strength factor c log-normal (median, sigma_c),
  # truncated to c <= 1, acting on the surface strength (B_weak = c^-m B). No reachable source gives the share of
  # house panes cracked, edge-damaged or bound in their frames [stated: Field records, Glass-level anchors].
  weak_share:        {dist: beta, a: 0.4, b: 40.0, label: uncertain,
                      reason: "no source gives the share; Beta(0.4, 40) has the former default's mean, 1%, and spans almost none to a few percent (5%-95%: 1.0e-5 to 4.1%)"}
  weak_median:       {dist: loguniform, low: 0.05, high: 1.0, label: uncertain,
                      reason: "a weakened pane keeps 5% to all of a sound pane's surface strength"}
  weak_spread:       {dist: halfnorm, scale: 0.5, label: uncertain,
                      reason: "sigma_c of ln c; 0 is the single-factor model, 0.5 spans a factor 2.7 either way"}
  # The observation model: broken panes to claims.
  reporting:         {dist: beta, a: 4.0, b: 2.0, label: uncertain,
                      reason: "the share of boom-broken panes claimed: most owners claim a free repair, not all"}
  spurious_rate:     {dist: lognorm, median: 5.0e-6, s: 1.0, label: uncertain,
                      reason: "spurious glass claims per exposed person per campaign (pre-existing damage blamed on the booms); informative, as the OKC engineering survey did not confirm most reported damage (NORC, 1965)"}
  genuine_paid:      {dist: beta, a: 8.0, b: 2.0, label: uncertain,
                      reason: "the share of genuine glass claims accepted and paid"}
  spurious_paid:     {dist: beta, a: 1.0, b: 9.0, label: uncertain,
                      reason: "the small share of spurious glass claims accepted (claims were denied for ageing and poor maintenance, Carl Albert Center archive)"}
  glass_share:       {dist: beta, a: 339.0, b: 451.0, label: derived,
                      reason: "glass claims over all claims, UK 1967: 338 of 788 (Hansard, HC Deb 17 Dec 1968), a Beta(1 + 338, 1 + 450)"}
  glass_paid_share:  {dist: beta, a: 247.0, b: 270.0, label: derived,
                      reason: "glass claims paid over all paid claims, UK 1967: 246 of 515 (Hansard, HC Deb 17 Dec 1968)"}
  panes_per_person:  {dist: lognorm, median: 8.0, s: 0.3, label: uncertain,
                      reason: "panes per inhabitant of a house or flat; no reachable census of panes"}

records:
  - name: uk-1967
    role: calibration
    description: UK Lightning sonic-boom tests, 6-21 July 1967, 11 booms over three regions
    physics: config/scenarios/uk-1967.yaml
    overpressure:
      median_psf:
        prior: {dist: lognorm, median: 1.2, s: 0.3}
        label: uncertain
        source: "not stated for the tests; a Lightning at 30,000 ft 'would not normally exceed 2 psf' (Hansard, HC Deb 30 Jun 1964)"
      spread_ln: {value: 0.3, label: uncertain, source: "boom-to-boom and site-to-site spread of ln p, as the scenario's"}
    exposure_share:
      prior: {dist: beta, a: 5.0, b: 5.0}
      label: uncertain
      source: "not every person of a region was under every boom (Hansard, HC Deb 17 Dec 1968, names regions only)"
    regions:
      - {name: dorset, booms: {value: 2, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"},
         people: {value: 250000, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}}
      - {name: bristol-channel, booms: {value: 5, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"},
         people: {value: 1500000, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}}
      - {name: london, booms: {value: 4, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"},
         people: {value: 11000000, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}}
    counts:
      claims: {value: 788, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}
      glass claims: {value: 338, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}
      paid glass claims: {value: 246, label: stated, source: "Hansard, HC Deb 17 Dec 1968 vol 775 cc370-3W"}

  - name: concorde-1970
    role: calibration
    description: Concorde's first supersonic flights on the UK west-coast route, to 11 December 1970
    physics: config/scenarios/residential-breakage.yaml  # an SST boom (median positive phase 0.15 s), the residential mix
    overpressure:
      median_psf:
        prior: {dist: lognorm, median: 1.5, s: 0.25}
        label: uncertain
        source: "'typical between 1 and 2 psf, the peak during the climb' (Flight International, 1969); 1.5 psf measured at St David's (Hansard, 1973)"
      spread_ln: {value: 0.3, label: uncertain, source: "as the other records"}
    regions:
      - name: scotland
        booms: {value: 9, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}
        people:
          prior: {dist: lognorm, median: 670000, s: 0.7}
          label: uncertain
          source: "'two million people' under the first flight (Reuters, 1970), a third to each region [uncertain]"
      - name: wales
        booms: {value: 9, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}
        people:
          prior: {dist: lognorm, median: 670000, s: 0.7}
          label: uncertain
          source: "'two million people' under the first flight (Reuters, 1970), a third to each region [uncertain]"
      - name: cornwall
        booms: {value: 6, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}
        people:
          prior: {dist: lognorm, median: 670000, s: 0.7}
          label: uncertain
          source: "'two million people' under the first flight (Reuters, 1970), a third to each region [uncertain]"
    region_counts:
      scotland: {claims: {value: 57, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}}
      wales: {claims: {value: 118, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}}
      cornwall: {claims: {value: 157, label: stated, source: "Hansard, HC Deb 16 Dec 1970"}}
    note: "settled claims (21, 10, 38) were interim by 11 Dec 1970 and are not used; no split by damage type (the UK 1967 glass share is used)"

  - name: okc-1964
    role: validation
    description: Oklahoma City sonic-boom tests, 3 Feb - 29 Jul 1964 (F-104, B-58), 1,253 booms
    physics: config/scenarios/okc-1964.yaml
    overpressure:
      spread_ln: {value: 0.3, label: uncertain, source: "as the scenario okc-1964.yaml"}
    exposure_share:
      prior: {dist: beta, a: 8.0, b: 2.0}
      label: uncertain
      source: "the booms were aimed at the city (Time, 1965); not every inhabitant under every boom"
    regions:
      - name: oklahoma-city
        people: {value: 750000, label: stated, source: "Time, 1965"}
        phases:
          - {booms: {value: 578, label: derived, source: "1,253 booms (Time, 1965) in proportion to 12 of 26 weeks"},
             median_psf: {value: 1.25, label: derived, source: "nominal 1.0-1.5 psf for 12 weeks (Time, 1965), the middle"}}
          - {booms: {value: 675, label: derived, source: "1,253 booms (Time, 1965) in proportion to 14 of 26 weeks"},
             median_psf: {value: 1.75, label: derived, source: "nominal 1.5-2.0 psf for 14 weeks (Time, 1965), the middle"}}
    counts:
      claims: {value: 4629, label: stated, source: "formal claims, final tally (Time, 1965)"}
      paid claims: {value: 229, label: stated, source: "paid, $12,845, 'mostly for broken glass and cracked plaster' (Time, 1965)"}

  - name: white-sands-1964
    role: validation
    description: White Sands test buildings, December 1964 (F-104), 15 booms at 4 to 10 psf
    physics: config/scenarios/okc-1964.yaml
    overpressure:
      spread_ln: {value: 0.2, label: uncertain, source: "test booms aimed at stated levels"}
    regions:
      - name: test-buildings
        buildings: {value: 18, label: stated, source: "Time, 'Boom & Bust', 11 Dec 1964"}
        panes_per_building:
          prior: {dist: lognorm, median: 20.0, s: 0.5}
          label: uncertain
          source: "not stated; a house's panes"
        phases:
          - {booms: {value: 5, label: derived, source: "15 booms in 3 hours (Time, 11 Dec 1964), a third at each level [uncertain]"},
             median_psf: {value: 4.0, label: stated, source: "Time, 11 Dec 1964"}}
          - {booms: {value: 5, label: derived, source: "15 booms in 3 hours (Time, 11 Dec 1964), a third at each level [uncertain]"},
             median_psf: {value: 6.0, label: stated, source: "Time, 11 Dec 1964"}}
          - {booms: {value: 5, label: derived, source: "15 booms in 3 hours (Time, 11 Dec 1964), a third at each level [uncertain]"},
             median_psf: {value: 10.0, label: stated, source: "'up to 10 psf' (Time, 11 Dec 1964)"}}
    counts:
      broken panes: {value: 0, label: stated, source: "'nothing broke' (Time, 'Boom & Bust', 11 Dec 1964)"}

  - name: in-service-1986
    role: check
    description: 47 fifteen-year-old in-service windows tested to failure (NRC Canada, 1986)
    windows: {value: 47, label: stated, source: "Dalgliesh, Can. J. Civ. Eng. 17(5), 1990"}
    below_prediction: {value: 0, label: stated, source: "none failed below the load predicted for P_f = 8/1000 (Dalgliesh, 1990)"}
    mean_ratio: {value: 2.51, label: stated, source: "failure load over the predicted load, mean (SD 0.62) (Dalgliesh, 1990)"}
