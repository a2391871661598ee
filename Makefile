# The project's two commands:  make book  (render the book)  and  make test  (run every test).
# Both create .venv and install the pinned dependencies (constraints.txt) on first use.
# The fast loop while developing:  make check  (unit tests, doctests and the ledger, under a minute)
# and  make lint.
PYTHON   ?= python3
VENV     ?= .venv
BIN      := $(VENV)/bin
STAMP    := $(VENV)/.installed
CHROMIUM ?= /usr/bin/chromium
PORT     ?= 8000
# The pins of constraints.txt are for Python 3.11 (CI's); `make check CONSTRAINTS=` installs the newest
# versions the other supported Pythons allow (the workflow does so for 3.10 and 3.13).
CONSTRAINTS ?= -c constraints.txt

.PHONY: help book test check lint verify browser serve lab bench clean

# A target whose recipe fails leaves no file behind (the verification results below).
.DELETE_ON_ERROR:

# The ledger and the mutant suite, run once for the sources they depend on: the book's ledger
# page reads the results (it checks their digest), and `make test` needs them to pass.
VERIFY   := _build/verification.json
# The IPython directory of the book's kernels (and nbval's): its startup file checks every figure as it is
# shown (book/_ext/figure_check.py): an empty panel, data cut off or a clipped title fails the cell.
IPYDIR   := $(CURDIR)/_build/ipython
SOURCES  := $(shell find curvelib -name '*.py') book/ledger.yml

help:
	@echo "make book   build the book into _build/html (executes every notebook)"
	@echo "make test   build the book, then run every test: unit and property tests, doctests, the ledger"
	@echo "            and its mutant suite, every notebook (nbval), the rendered pages in headless"
	@echo "            Chromium, live widgets in JupyterLab"
	@echo "make check  unit tests, doctests and the ledger (under a minute)"
	@echo "make lint   ruff"
	@echo "make verify the ledger and the mutant suite (python -m curvelib.verification --mutants)"
	@echo "make serve  serve _build/html on http://127.0.0.1:$(PORT)"
	@echo "make lab    open the notebooks in JupyterLab"
	@echo "make bench  print the benchmark table"
	@echo "make clean  remove the build and the virtual environment"

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check $(CONSTRAINTS) -e ".[book,test]"
	@touch $(STAMP)

$(VERIFY): $(STAMP) $(SOURCES)
	@mkdir -p _build
	MPLBACKEND=Agg $(BIN)/python -m curvelib.verification --mutants --json $@

verify: $(VERIFY)

# The reader's command: no mutant suite (the ledger page says when its kill matrix is not from
# these sources); `make test` runs the verification first, so its book shows the kill matrix.
book: $(STAMP)
	$(BIN)/python book/_ext/figure_check.py $(IPYDIR) >/dev/null
	IPYTHONDIR=$(IPYDIR) MPLBACKEND=Agg OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(BIN)/python book/_ext/execute_notebooks.py .
	MPLBACKEND=Agg $(BIN)/jupyter-book build . --all --warningiserror --keep-going
	@echo "The book is in $(CURDIR)/_build/html: open $(CURDIR)/_build/html/index.html, or run 'make serve'"

# Debian's Chromium for the browser tests, installed when missing and possible (root + apt-get);
# otherwise the browser tests skip and say why.  Set CHROMIUM=/path/to/chrome to use another one.
browser:
	@if [ -x "$(CHROMIUM)" ]; then echo "browser: $(CHROMIUM)"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing Debian's chromium for the browser tests"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	    || echo "could not install chromium: the browser tests will be skipped"; \
	else echo "no browser at $(CHROMIUM) and no way to install one: the browser tests will be skipped"; fi

# Two pytest workers (the machine's two cores), each notebook and each test module whole on one
# worker (--dist loadscope: nbval's cells run in order), one BLAS thread per worker (two workers
# with several BLAS threads each oversubscribe the cores on small matrix work).  PYTEST_WORKERS=0
# runs everything in this process.
PYTEST_WORKERS ?= 2
test: $(STAMP) $(VERIFY) book browser
	CHROMIUM=$(CHROMIUM) IPYTHONDIR=$(IPYDIR) MPLBACKEND=Agg OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
	  $(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadscope

check: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest tests --ignore=tests/browser -q
	MPLBACKEND=Agg $(BIN)/python -m curvelib.verification

lint: $(STAMP)
	$(BIN)/ruff check .

serve:
	@test -f _build/html/index.html || { echo "no book yet: run 'make book' first"; exit 1; }
	@echo "serving the book on http://127.0.0.1:$(PORT) (Ctrl-C stops)"
	$(BIN)/python -m http.server $(PORT) --bind 127.0.0.1 --directory _build/html

lab: $(STAMP)
	$(BIN)/jupyter lab book

$(VENV)/.bench: $(STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check $(CONSTRAINTS) -e ".[bench]"
	@touch $@

bench: $(VENV)/.bench
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf _build $(VENV)
