# A GitHub Actions job that gates a folder of lincoulomb designs on their requirements
# (stability, margins, decay, settling, charge bounds). Copy it to .github/workflows/ in your project.
# The job fails when any design fails its requirements (exit 1) or is malformed (exit 2), and the
# JUnit XML shows every requirement as a test in the job summary.
name: design gate

on:
  push:
  pull_request:

jobs:
  gate:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install lincoulomb
        run: pip install "lincoulomb @ git+https://github.com/lincoulomb/lincoulomb"
      - name: Check every design
        run: lincoulomb check designs/ --junit lincoulomb-results.xml --quiet
      - name: Publish the verdicts
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: lincoulomb-results.xml
