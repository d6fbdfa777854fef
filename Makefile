# The README's two commands: `make demo` (install + run the whole pipeline on a built-in default) and `make test`.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out/demo

.PHONY: demo test llvm bench clean

# torch==2.13.0 first: a CPU wheel of it lies on disk; asking for a plain torch range first pulls a multi-GB CUDA build.
$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check torch==2.13.0
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev]'
	touch $(STAMP)

llvm:
	@bash scripts/ensure_llvm.sh

demo: $(STAMP) llvm
	$(PY) -m rtdenoise.app.demo --out $(OUT)

# pytest exit code 5 means "no tests collected": an error here unless the suite is really empty.
test: $(STAMP) llvm
	@$(PY) -m pytest -q tests; rc=$$?; \
	if [ $$rc -eq 5 ]; then \
	  if ls tests/test_*.py >/dev/null 2>&1; then echo "pytest collected no tests although tests/ has test files"; exit 1; fi; \
	  echo "no tests yet"; exit 0; \
	fi; exit $$rc

clean:
	rm -rf out .pytest_cache
