# One-command set-up: every target builds the virtual environment on first use.
# `python3` resolves to 3.12 through pyenv and the .python-version file.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test validate bench euler euler-table euler-tail clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/aerotsd run examples/tail/steady_M090.yaml -o out/tail_M090

test: $(STAMP)
	$(PY) -m pytest -q

validate: $(STAMP)
	$(PY) -m pytest -q -m slow

# Euler references of the 2-D sections with OpenFOAM (not part of `make test`; about 1.5 h on one
# core): runs in the background, serial and niced, and continues from the last written iteration
# when started again; `make euler-table` prints the TSD-vs-Euler tables from the committed CSVs.
euler: $(STAMP)
	NUMBA_NUM_THREADS=1 $(PY) validation/euler/euler2d.py all --background

# Euler reference of the horizontal + vertical tail (3-D, snappyHexMesh; validation/euler/README.md):
# M = 0.90 and 0.95 one after the other, in the background, one core, niced, restartable.
# EULER_TAIL_MESH=coarse|medium|fine, or coarse_half|medium_half|fine_half (the half model y >= 0; default coarse); EULER_TAIL_PROCS=2 runs on both cores (mpirun).
EULER_TAIL_MESH ?= coarse
EULER_TAIL_PROCS ?= 1
euler-tail: $(STAMP)
	NUMBA_NUM_THREADS=1 $(PY) validation/euler/tail3d.py run --mesh $(EULER_TAIL_MESH) --procs $(EULER_TAIL_PROCS) --background

euler-table: $(STAMP)
	NUMBA_NUM_THREADS=1 $(PY) validation/euler/table.py --json validation/euler/reference/tsd_vs_euler.json

bench: $(STAMP)
	$(VENV)/bin/aerotsd bench --json

clean:
	rm -rf $(VENV) out
