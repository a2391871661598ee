# `make check` and `make lint` on the oldest and newest supported Python; the full `make test`
# (as .ci/run: book build + every test) on 3.11; publishes _build/html to GitHub Pages from main.
# Least privilege: read-only by default; only the deploy job may write Pages.
name: book

on:
  push:
    branches: [main]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: pages-${{ github.ref }}
  cancel-in-progress: true

jobs:
  # The fast loop (unit tests, doctests, the ledger) and the lint, on the oldest and newest
  # supported Python, with the newest dependencies each allows.
  check:
    runs-on: ubuntu-latest
    timeout-minutes: 20
    strategy:
      fail-fast: false
      matrix:
        python-version: ["3.10", "3.13"]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python-version }}
      - name: Unit tests, doctests and the ledger
        run: make check CONSTRAINTS=
      - name: Lint
        run: make lint CONSTRAINTS=

  test:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    env:
      # GitHub's runners ship Google Chrome; the Makefile would otherwise install Debian's chromium.
      CHROMIUM: /usr/bin/google-chrome
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Build the book and run every test (same command as .ci/run)
        run: make test CHROMIUM=$CHROMIUM
      - name: Screenshots of the rendered pages
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: screenshots
          path: _build/screenshots
      - name: Upload the book for Pages
        if: github.ref == 'refs/heads/main'
        uses: actions/upload-pages-artifact@v3
        with:
          path: _build/html

  deploy:
    if: github.ref == 'refs/heads/main'
    needs: test
    runs-on: ubuntu-latest
    permissions:
      pages: write
      id-token: write
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
