# The project's two commands:  make book  (render the book)  and  make test  (run every test).
# Both create .venv and install the pinned dependencies (constraints.txt) on first use.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: all book test bench clean help

help:
	@echo "make book   build the book into _build/html (executes every notebook)"
	@echo "make test   run the unit tests and every notebook (nbval)"
	@echo "make bench  print the benchmark table"
	@echo "make clean  remove the build and the virtual environment"

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e ".[book,test]"
	@touch $(STAMP)

book: $(STAMP)
	MPLBACKEND=Agg $(BIN)/jupyter-book build . --all --warningiserror --keep-going
	@echo "The book is in $(CURDIR)/_build/html; open $(CURDIR)/_build/html/index.html"

test: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf _build $(VENV)
