# parloco_gen — the two commands a newcomer needs are `make demo` and `make test`.
# Both create .venv, install what they need and build the compiled core first.
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
CC ?= cc
STRICT_CFLAGS := -std=c99 -Wall -Wextra -Werror -pedantic -O2
SANITIZE := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
GENERATED_FILES := $(wildcard generated/*)
INSTALLED := $(VENV)/.installed
BUILT := $(VENV)/.built

.PHONY: demo test derive check-generated build bench check-generated-clean c-check fuzz-check fuzz soak cross lint clean

demo: $(BUILT)
	$(VENV)/bin/parloco demo

test: $(BUILT) c-check fuzz-check
	$(VPY) -m pytest -q -n auto --dist loadfile

# Virtual environment with the runtime, test and (pinned) derive dependencies.
$(INSTALLED): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip "setuptools>=64" wheel cffi==2.0.0
	$(VPY) -m pip install -q --no-build-isolation -e '.[test]'
	touch $@

# The compiled core: rebuilt whenever generated/ or the cffi build script changes.
$(BUILT): $(INSTALLED) $(GENERATED_FILES) src/parloco_gen/_build_ffi.py src/parloco_gen/_python_calls.c \
  src/parloco_gen/_python_calls.h
	$(VPY) -m pip install -q --no-build-isolation --no-deps -e .
	touch $@

build: $(BUILT)

# Regenerate generated/ from derive/, templates/ and runtime/ (SymPy + jinja2, pinned versions).
derive: $(INSTALLED)
	$(VPY) -m derive
	$(MAKE) build

# Regenerate into a temporary folder and compare byte for byte with the committed files.
check-generated: $(INSTALLED)
	@tmp=$$(mktemp -d) && $(VPY) -m derive --quiet --out $$tmp/generated --docs-out $$tmp/docs \
	  && diff -r generated $$tmp/generated && diff docs/c_api.md $$tmp/docs/c_api.md \
	  && echo "generated/ and docs/c_api.md are up to date" ; \
	  status=$$?; rm -rf $$tmp; exit $$status

# The same from a fresh virtual environment holding only the pinned derive extras of
# pyproject.toml (nothing of .venv), run twice: both runs must equal the committed files.
check-generated-clean:
	@tmp=$$(mktemp -d) && $(PYTHON) -m venv $$tmp/venv \
	  && pins=$$($(PYTHON) -c "import tomllib; print(' '.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['derive']))") \
	  && echo "check-generated-clean: fresh venv with $$pins" \
	  && $$tmp/venv/bin/python -m pip install -q $$pins \
	  && $$tmp/venv/bin/python -m derive --quiet --out $$tmp/first --docs-out $$tmp/first-docs \
	  && $$tmp/venv/bin/python -m derive --quiet --out $$tmp/second --docs-out $$tmp/second-docs \
	  && diff -r $$tmp/first $$tmp/second && diff -r $$tmp/first-docs $$tmp/second-docs \
	  && diff -r generated $$tmp/first && diff docs/c_api.md $$tmp/first-docs/c_api.md \
	  && echo "check-generated-clean: two runs in a clean venv reproduce generated/ and docs/c_api.md byte for byte" ; \
	  status=$$?; rm -rf $$tmp; exit $$status

# generated/ copied alone (as onto a robot computer), built with its own Makefile under
# strict flags with gcc and clang (when installed), docs/example_embed.c linked against its
# libparloco.a and run, then the C test programs under ASan/UBSan and valgrind (generated/
# compiled once per instrumentation, each test linked against those objects).
c-check:
	@tmp=$$(mktemp -d) && cp generated/* $$tmp/ && \
	  $(MAKE) -s -C $$tmp CC=$(CC) CFLAGS="$(STRICT_CFLAGS)" && \
	  if command -v clang >/dev/null 2>&1; then \
	    $(MAKE) -s -C $$tmp clean && $(MAKE) -s -C $$tmp CC=clang CFLAGS="$(STRICT_CFLAGS)"; \
	  else echo "c-check: clang not installed, gcc only"; fi && \
	  $(CC) $(STRICT_CFLAGS) -I$$tmp docs/example_embed.c $$tmp/libparloco.a -lm -o $$tmp/example_embed && \
	  $$tmp/example_embed >/dev/null && echo "c-check: docs/example_embed.c built against libparloco.a and ran" && \
	  if command -v $(CXX) >/dev/null 2>&1; then \
	    for header in $$tmp/parloco_*.h; do \
	      [ "$$(basename $$header)" = parloco_cdef.h ] && continue; \
	      printf '#include "%s"\nint main() { return 0; }\n' "$$(basename $$header)" > $$tmp/header_check.cpp && \
	      $(CXX) -std=c++17 -Wall -Wextra -Werror -pedantic -fsyntax-only -I$$tmp $$tmp/header_check.cpp \
	        || { rm -rf $$tmp; exit 1; }; \
	    done && echo "c-check: every public header compiles as C++17 ($(CXX))"; \
	  else echo "c-check: no C++ compiler, header check skipped"; fi && \
	  mkdir $$tmp/asan $$tmp/plain && \
	  for source in $$tmp/*.c; do \
	    $(CC) $(STRICT_CFLAGS) -g $(SANITIZE) -I$$tmp -c $$source -o $$tmp/asan/$$(basename $$source .c).o \
	      || { rm -rf $$tmp; exit 1; }; \
	  done && \
	  for test in tests/c/test_c_*.c; do \
	    name=$$(basename $$test .c); \
	    $(CC) $(STRICT_CFLAGS) -g $(SANITIZE) -I$$tmp -Itests/c $$test $$tmp/asan/*.o -lm -o $$tmp/$$name && \
	    $$tmp/$$name || { rm -rf $$tmp; exit 1; }; \
	  done && \
	  if command -v valgrind >/dev/null 2>&1; then \
	    for source in $$tmp/*.c; do \
	      $(CC) $(STRICT_CFLAGS) -g -I$$tmp -c $$source -o $$tmp/plain/$$(basename $$source .c).o \
	        || { rm -rf $$tmp; exit 1; }; \
	    done && \
	    for test in tests/c/test_c_*.c; do \
	      name=$$(basename $$test .c); \
	      $(CC) $(STRICT_CFLAGS) -g -I$$tmp -Itests/c $$test $$tmp/plain/*.o -lm -o $$tmp/$${name}_plain && \
	      valgrind -q --error-exitcode=1 --leak-check=full $$tmp/$${name}_plain >/dev/null || { rm -rf $$tmp; exit 1; }; \
	    done && echo "c-check: valgrind memcheck clean"; \
	  else echo "c-check: valgrind not installed, skipped"; fi; \
	  status=$$?; rm -rf $$tmp; exit $$status

# C fuzzing of every public entry point (tests/fuzz/run.sh): FUZZ_RUNS seeded random inputs
# under ASan/UBSan and a tenth of them under valgrind, then libFuzzer for FUZZ_SECONDS when
# clang has it (skipped with a message otherwise). `make fuzz` is the long run.
FUZZ_SECONDS ?= 20
FUZZ_RUNS ?= 20000
fuzz-check:
	CC=$(CC) sh tests/fuzz/run.sh $(FUZZ_SECONDS) $(FUZZ_RUNS)

fuzz:
	CC=$(CC) sh tests/fuzz/run.sh $(or $(FUZZ_LONG_SECONDS),600) 200000

# 10^5 random IK -> FK round trips over all 127 sensing masks, and 10^5 IMPASS FK -> IK -> FK
# round trips in both "1-1" contact cases (batched APIs): misses and the worst residual
# (tests/soak_strider.py, tests/soak_impass.py; summaries in build/reliability/).
SOAK_POSES ?= 100000
soak: $(BUILT)
	$(VPY) tests/soak_strider.py $(SOAK_POSES)
	$(VPY) tests/soak_impass.py $(SOAK_POSES)

# generated/ on the embedded targets (tests/cross/run.sh): built unchanged with the strict
# flags by arm-linux-gnueabihf-gcc and aarch64-linux-gnu-gcc, .text, worst stack per entry
# point and forbidden calls reported, the test suite's x86-64 vectors matched to 1e-12 under
# qemu-user. Targets whose tools are missing are skipped with a message.
cross: $(BUILT)
	PYTHON=$(VPY) sh tests/cross/run.sh

# Tool hygiene. Python: ruff (rule set in pyproject.toml) on src/ derive/ tests/ bench/, mypy
# on src/ and derive/. C: generated/ with gcc and clang (when installed) at -O0 -O1 -O2 -O3 -Os
# under LINT_CFLAGS, and cppcheck (warning, style, performance, portability; not the
# variableScope style note: the C89-style block-top declarations are deliberate).
LINT_CFLAGS := -std=c99 -Wall -Wextra -Werror -pedantic -Wshadow -Wdouble-promotion -Wconversion
lint: $(INSTALLED)
	@$(VPY) -c "import ruff, mypy" 2>/dev/null || $(VPY) -m pip install -q ruff==0.17.7 mypy==2.4.1
	$(VPY) -m ruff check src derive tests bench
	$(VPY) -m mypy src/parloco_gen derive
	@tmp=$$(mktemp -d) && for cc in gcc clang; do \
	  if ! command -v $$cc >/dev/null 2>&1; then echo "lint: $$cc not installed, skipped"; continue; fi; \
	  for opt in -O0 -O1 -O2 -O3 -Os; do for src in generated/*.c src/parloco_gen/_python_calls.c; do \
	    $$cc $(LINT_CFLAGS) $$opt -Igenerated -c $$src -o $$tmp/x.o || { rm -rf $$tmp; exit 1; }; \
	  done; done; echo "lint: generated/ and _python_calls.c warning-free with $$cc at -O0 -O1 -O2 -O3 -Os: $(LINT_CFLAGS)"; \
	done; rm -rf $$tmp
	@if command -v cppcheck >/dev/null 2>&1; then \
	  cppcheck --std=c99 --enable=warning,style,performance,portability --suppress=variableScope \
	    --error-exitcode=1 -q generated/ && echo "lint: cppcheck clean on generated/" && \
	  cppcheck --std=c99 --enable=warning,style,performance,portability --suppress=variableScope \
	    --error-exitcode=1 -q -Igenerated src/parloco_gen/_python_calls.c \
	    && echo "lint: cppcheck clean on src/parloco_gen/_python_calls.c"; \
	else echo "lint: cppcheck not installed, skipped"; fi

# Benchmarks print ratios against the baselines a user would otherwise write (scipy for fsolve).
bench: $(BUILT)
	$(VPY) -c "import scipy" 2>/dev/null || $(VPY) -m pip install -q --no-build-isolation --no-deps -e '.[bench]' scipy
	$(VPY) bench/bench_strider.py
	$(VPY) bench/bench_strider_fk.py
	$(VPY) bench/bench_strider_jacobian.py
	$(VPY) bench/bench_impass.py
	$(VPY) bench/bench_python_overhead.py
	$(VPY) bench/bench_robot.py
	$(VPY) bench/bench_leg_general_3r.py
	$(VPY) bench/bench_stance_fit.py
	$(VPY) bench/bench_stance_fk.py
	$(VPY) bench/bench_tracker.py

clean:
	rm -rf $(VENV) build src/*.egg-info src/parloco_gen/_core*.so
