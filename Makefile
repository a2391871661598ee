# The project's two commands:  make book  (render the book)  and  make test  (run every test).
# Both create .venv and install the pinned dependencies (constraints.txt) on first use.
PYTHON   ?= python3
VENV     ?= .venv
BIN      := $(VENV)/bin
STAMP    := $(VENV)/.installed
CHROMIUM ?= /usr/bin/chromium
PORT     ?= 8000

.PHONY: help book test browser serve lab bench clean

help:
	@echo "make book   build the book into _build/html (executes every notebook)"
	@echo "make test   build the book, then run every test: unit and property tests, every notebook"
	@echo "            (nbval), the rendered pages in headless Chromium, live widgets in JupyterLab"
	@echo "make serve  serve _build/html on http://127.0.0.1:$(PORT)"
	@echo "make lab    open the notebooks in JupyterLab"
	@echo "make bench  print the benchmark table"
	@echo "make clean  remove the build and the virtual environment"

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e ".[book,test]"
	@touch $(STAMP)

book: $(STAMP)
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

test: $(STAMP) book browser
	CHROMIUM=$(CHROMIUM) MPLBACKEND=Agg $(BIN)/python -m pytest

serve:
	@test -f _build/html/index.html || { echo "no book yet: run 'make book' first"; exit 1; }
	@echo "serving the book on http://127.0.0.1:$(PORT) (Ctrl-C stops)"
	$(BIN)/python -m http.server $(PORT) --bind 127.0.0.1 --directory _build/html

lab: $(STAMP)
	$(BIN)/jupyter lab book

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

clean:
	rm -rf _build $(VENV)
