# The release: each platform builds the FMUs, SSPs and wheel with the project's own scripts, then
# one job merges the platforms' FMUs into multi-platform FMUs and publishes them with the wheels.
# Only the Linux x86_64 steps run and are tested on the development machine (docs/install.md).
name: release
on:
  push:
    tags: ["v*"]
  workflow_dispatch:

jobs:
  build:
    strategy:
      matrix:
        os: [ubuntu-22.04, windows-2022, macos-14]
    runs-on: ${{ matrix.os }}
    defaults:
      run:
        shell: bash
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: bash 4 (macOS ships 3.2)
        if: runner.os == 'macOS'
        run: brew install bash
      - name: build the FMUs and SSPs
        run: scripts/build
      - name: build the wheel
        run: PYTHON=python scripts/wheel
      - uses: actions/upload-artifact@v4
        with:
          name: dist-${{ matrix.os }}
          path: |
            dist/*.fmu
            dist/*.ssp
            dist/wheels/*.whl

  publish:
    needs: build
    runs-on: ubuntu-22.04
    permissions:
      contents: write
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/download-artifact@v4
        with:
          path: platforms
      - name: merge the platforms' FMUs and SSPs
        run: scripts/release-merge release platforms/dist-ubuntu-22.04 platforms/dist-windows-2022 platforms/dist-macos-14
      - name: publish the FMUs, SSPs and wheels
        env:
          GH_TOKEN: ${{ github.token }}
        run: scripts/release-publish "${GITHUB_REF_NAME}" release
