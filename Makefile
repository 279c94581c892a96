# Two entry points for a fresh clone: `make demo` and `make test`.
# Both create ./.venv (Python 3.10+) with the CPU build of torch installed first.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.nl2ltl-installed

.PHONY: setup demo test bench clean

setup: $(STAMP)

$(STAMP): setup.py setup.cfg
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[ros,test]'
	-$(BIN)/rerun analytics disable >/dev/null 2>&1
	touch $@

demo: setup
	$(BIN)/nl2ltl-ros demo

test: setup
	@# pytest's exit code 5 means it collected no tests: say so, and fail like any other failure
	$(BIN)/python -m pytest || { rc=$$?; [ $$rc -ne 5 ] || echo "make test: pytest collected no tests; that is a failure" >&2; exit $$rc; }

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis
