usage:
  mandatory-flags:
    desc: >-
      Run from a checkout with the boomrisk package installed in the active environment
      (`make install` makes .venv; `make run` runs the configured scenarios). The rules call the
      `boomrisk` command line of that environment rather than per-rule conda environments.
    flags: "--cores 2"
  software-stack-deployment:
    conda: false
    apptainer: false
    apptainer+conda: false
  report: true
