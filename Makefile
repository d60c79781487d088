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

.PHONY: demo test derive check-generated build bench c-check clean

demo: $(BUILT)
	$(VENV)/bin/parloco demo

test: $(BUILT) c-check
	$(VPY) -m pytest -q

# Virtual environment with the runtime, test and (pinned) derive dependencies.
$(INSTALLED): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip "setuptools>=64" wheel cffi==2.0.0
	$(VPY) -m pip install -q --no-build-isolation -e '.[test]'
	touch $@

# The compiled core: rebuilt whenever generated/ or the cffi build script changes.
$(BUILT): $(INSTALLED) $(GENERATED_FILES) src/parloco_gen/_build_ffi.py
	$(VPY) -m pip install -q --no-build-isolation --no-deps -e .
	touch $@

build: $(BUILT)

# Regenerate generated/ from derive/ and templates/ (SymPy + jinja2, pinned versions).
derive: $(INSTALLED)
	$(VPY) -m derive
	$(MAKE) build

# Regenerate into a temporary folder and compare byte for byte with the committed files.
check-generated: $(INSTALLED)
	@tmp=$$(mktemp -d) && $(VPY) -m derive --quiet --out $$tmp/generated --docs-out $$tmp/docs \
	  && diff -r generated $$tmp/generated && diff docs/c_api.md $$tmp/docs/c_api.md \
	  && echo "generated/ and docs/c_api.md are up to date" ; \
	  status=$$?; rm -rf $$tmp; exit $$status

# generated/ copied alone (as onto a robot computer), built with its own Makefile under
# strict flags with gcc and clang (when installed), docs/example_embed.c linked against its
# libparloco.a and run, then the C test programs under ASan/UBSan.
c-check:
	@tmp=$$(mktemp -d) && cp generated/* $$tmp/ && \
	  $(MAKE) -s -C $$tmp CC=$(CC) CFLAGS="$(STRICT_CFLAGS)" && \
	  if command -v clang >/dev/null 2>&1; then \
	    $(MAKE) -s -C $$tmp clean && $(MAKE) -s -C $$tmp CC=clang CFLAGS="$(STRICT_CFLAGS)"; \
	  else echo "c-check: clang not installed, gcc only"; fi && \
	  $(CC) $(STRICT_CFLAGS) -I$$tmp docs/example_embed.c $$tmp/libparloco.a -lm -o $$tmp/example_embed && \
	  $$tmp/example_embed >/dev/null && echo "c-check: docs/example_embed.c built against libparloco.a and ran" && \
	  for test in tests/c/test_c_*.c; do \
	    name=$$(basename $$test .c); \
	    $(CC) $(STRICT_CFLAGS) -g $(SANITIZE) -I$$tmp -Itests/c $$test $$tmp/*.c -lm -o $$tmp/$$name && \
	    $$tmp/$$name || { rm -rf $$tmp; exit 1; }; \
	  done && \
	  if command -v valgrind >/dev/null 2>&1; then \
	    for test in tests/c/test_c_*.c; do \
	      name=$$(basename $$test .c); \
	      $(CC) $(STRICT_CFLAGS) -g -I$$tmp -Itests/c $$test $$tmp/*.c -lm -o $$tmp/$${name}_plain && \
	      valgrind -q --error-exitcode=1 --leak-check=full $$tmp/$${name}_plain >/dev/null || { rm -rf $$tmp; exit 1; }; \
	    done && echo "c-check: valgrind memcheck clean"; \
	  else echo "c-check: valgrind not installed, skipped"; fi; \
	  status=$$?; rm -rf $$tmp; exit $$status

# Benchmarks print ratios against the baselines a user would otherwise write (scipy for fsolve).
bench: $(BUILT)
	$(VPY) -c "import scipy" 2>/dev/null || $(VPY) -m pip install -q --no-build-isolation --no-deps -e '.[bench]' scipy
	$(VPY) bench/bench_strider.py
	$(VPY) bench/bench_strider_fk.py
	$(VPY) bench/bench_strider_jacobian.py
	$(VPY) bench/bench_impass.py

clean:
	rm -rf $(VENV) build src/*.egg-info src/parloco_gen/_core*.so
