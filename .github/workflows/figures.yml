# CI on each push and pull request: what .ci/run runs on the project's own machines (lint, the
# test suite twice (the second time on numpy's baseline SIMD kernels), the fuzzers, the source
# archive's own tests, every figure, the documentation site), on the oldest and the newest
# Python the classifiers claim.  The figures (PNG + CSV) are kept as a build artifact.
# Locally: `make all-figures`, `make test`, or `bash .ci/run` for all of it.
name: figures

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  ci:
    name: .ci/run on Python ${{ matrix.python }}
    runs-on: ubuntu-latest
    timeout-minutes: 90
    strategy:
      fail-fast: false
      matrix:
        python: ["3.10", "3.13"]
    steps:
      - uses: actions/checkout@11bd71901bbe5b1630ceea73d27597364c9af683  # v4.2.2
        with:
          persist-credentials: false
      - uses: actions/setup-python@a26af69be951a213d495a4c3e4e4022e16d87065  # v5.6.0
        with:
          python-version: ${{ matrix.python }}
          cache: pip
          cache-dependency-path: pyproject.toml
      - name: .ci/run (installs Chromium for the report's browser tests when it is missing)
        run: bash .ci/run
      - name: Keep the figures
        if: always()
        uses: actions/upload-artifact@ea165f8d65b6e75b540449e92b4886f43607fa02  # v4.6.2
        with:
          name: figures-python-${{ matrix.python }}
          path: |
            out/
            !out/.gitkeep
          if-no-files-found: error
