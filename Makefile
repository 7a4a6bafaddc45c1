# One-command set-up: every target builds the virtual environment on first use.
# `python3` resolves to 3.12 through pyenv and the .python-version file.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test validate bench clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/aerotsd run examples/agard445/steady.yaml -o out/agard445_steady

test: $(STAMP)
	$(PY) -m pytest -q

validate: $(STAMP)
	$(PY) -m pytest -q -m slow

bench: $(STAMP)
	$(VENV)/bin/aerotsd bench --json

clean:
	rm -rf $(VENV) out
