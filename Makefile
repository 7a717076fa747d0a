# quatdyn — `make demo` and `make test` are the two commands a fresh machine needs.
SHELL := /bin/bash
CARGO ?= cargo
CORE := quatdyn-rot
NOSTD_TARGET := thumbv7em-none-eabihf
REF_VENV := .venv-ref
VENV := .venv
PY := $(VENV)/bin/python

.PHONY: demo test test-rust test-python test-c c-lib c-header c-size develop browser nostd soak bench bench-python \
	bench-montecarlo montecarlo lint fmt reference clean fuzz nesc docs

MC_DEMO := out/montecarlo/warhead
MC_LARGE := out/montecarlo/warhead-10k

# the worked rotation table, the kinematics-accuracy table, seed 001's re-entry cone study (three cases) with its
# plots, animations and out/reentry/report.html, then a small Monte Carlo study of the warhead case on Dask
demo: develop
	$(CARGO) run --quiet --release -p $(CORE) --example demo
	$(CARGO) run --quiet --release -p quatdyn-dyn --example kinematics_accuracy
	$(PY) -m quatdyn reentry --case all --out out/reentry --report --force
	$(PY) -m quatdyn navigate examples/navigation/ins_gnss.toml --out out/navigation --report --force
	rm -rf $(MC_DEMO)
	$(PY) -m quatdyn montecarlo examples/montecarlo_warhead.toml --runs 64 --out $(MC_DEMO) --report

# the example study at its full 10⁴ runs (about 5 min on 2 cores); run again to resume an interrupted one
montecarlo: develop
	$(PY) -m quatdyn montecarlo examples/montecarlo_warhead.toml --out $(MC_LARGE) --report \
		$$(test -f $(MC_LARGE)/manifest.json && echo --resume)

test: test-rust nostd test-c test-python

# NASA's NESC 6-DOF check cases (examples/nesc): the worst excursion per variable from the reference tools' band
# and a picture per case, our run over their curves, in out/nesc
nesc: develop
	$(PY) -m quatdyn._nesc --out out/nesc

# the pyo3 crate has no Rust tests of its own; pytest drives it through the built package
test-rust:
	$(CARGO) test --workspace --exclude quatdyn-py --all-features

$(VENV)/.installed: requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet -r requirements-dev.txt
	touch $@

# builds the extension into the venv (maturin sets the pyo3 extension-module flags itself)
develop: $(VENV)/.installed
	VIRTUAL_ENV=$(CURDIR)/$(VENV) $(VENV)/bin/maturin develop --release --quiet

# The documentation site in docs/_build/html, from scratch each time so no figure or API page is stale: Sphinx
# with warnings as errors (the gallery's examples and the notebooks run during the build), then the Rust crates'
# cargo doc (rustdoc warnings are errors too) under rust/. No network: intersphinx only with
# QUATDYN_DOCS_INTERSPHINX=1.
DOCS_HTML := docs/_build/html
docs: develop
	rm -rf docs/_build docs/api/generated docs/auto_examples docs/jupyter_execute
	$(VENV)/bin/sphinx-build -W --keep-going -q -b html docs $(DOCS_HTML)
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --quiet --workspace --no-deps --exclude quatdyn-py --exclude quatdyn-fuzz
	cp -r target/doc $(DOCS_HTML)/rust
	@echo "docs: $(DOCS_HTML)/index.html"

# our suite (with the built site: its pages in headless Chromium, the API reference against dir()), the examples
# in the package's docstrings and in the getting-started page as doctests, then scipy's own tests of
# scipy.spatial.transform against quatdyn (docs/scipy-compat.md)
test-python: develop browser docs
	QUATDYN_DOCS_HTML=$(DOCS_HTML) $(PY) -m pytest -rs python/tests
	$(PY) -m pytest -p no:cacheprovider --doctest-modules python/quatdyn
	$(PY) -m pytest -p no:cacheprovider --doctest-glob='*.md' docs/getting-started.md
	PYTHONPATH=python/tests/scipy_suite $(PY) -m pytest -p quatdyn_scipy_plugin -p no:cacheprovider -q -rs \
		--pyargs scipy.spatial.transform.tests

# Debian's Chromium for the report's browser test; installs it when it can, else the test skips and says why
browser:
	@tools/ensure_chromium.sh

# The core and the fixed-capacity filter must build without std: built alone with -p, since at the workspace root
# the py crate turns std back on. Then the core, the filter and the C library for a Cortex-M4F, when rustup has
# (or can add) the target; elsewhere the bare-metal build is skipped with a message.
nostd:
	$(CARGO) build -p $(CORE) --no-default-features
	$(CARGO) build -p quatdyn-est --no-default-features
	$(CARGO) build -p quatdyn-nav --no-default-features
	@if rustup target list --installed 2>/dev/null | grep -qx $(NOSTD_TARGET) || \
		timeout 300 rustup target add $(NOSTD_TARGET) >/dev/null 2>&1; then \
		$(CARGO) build -p $(CORE) --no-default-features --target $(NOSTD_TARGET) && \
		$(CARGO) build -p quatdyn-est --no-default-features --target $(NOSTD_TARGET) && \
		$(CARGO) build -p quatdyn-nav --no-default-features --target $(NOSTD_TARGET) && \
		$(CARGO) rustc --quiet --profile ffi $(C_MANIFEST) -p quatdyn-c --crate-type staticlib --target $(NOSTD_TARGET) && \
		python3 tools/c_abi_size.py $(C_DIR)/target/$(NOSTD_TARGET)/ffi/libquatdyn_c.a; \
	else echo "nostd: $(NOSTD_TARGET) not installed and rustup cannot add it; bare-metal build skipped (host no_std builds passed)"; fi

# The C ABI (crates/quatdyn-c, its own workspace so the library is built with panic = "abort"): the static and
# shared libraries with link-time optimization, header crates/quatdyn-c/include/quatdyn.h.
C_DIR := crates/quatdyn-c
C_MANIFEST := --manifest-path $(C_DIR)/Cargo.toml
C_OUT := $(C_DIR)/target/ffi
C_STRICT := -std=c11 -Wall -Wextra -Werror -pedantic -Wredundant-decls
# the C test again under AddressSanitizer and UndefinedBehaviorSanitizer where the compiler has them
C_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
c-lib:
	$(CARGO) rustc --quiet --profile ffi $(C_MANIFEST) -p quatdyn-c --crate-type staticlib,cdylib

# rewrites the generated single-precision twins (src/single.rs, from lib.rs's _d functions) and then the committed
# header from both (the twins and header tests fail when either is stale)
c-header:
	QUATDYN_BLESS=1 $(CARGO) test --quiet --release $(C_MANIFEST) -p quatdyn-c-check --test twins
	QUATDYN_BLESS=1 $(CARGO) test --quiet --release $(C_MANIFEST) -p quatdyn-c-check --test header

# Rust side: header and _f-twin staleness, bit identity with the wrapped core functions. C side: the golden-value test
# against the static and the shared library, the header as C++, and the f32 example over an hour at 100 Hz,
# then docs/embedded.md's f32 tables against the example at 1 h and 10⁷ steps, and the example built by CMake
# (examples/c/CMakeLists.txt, the way docs/embedded.md shows).
test-c:
	$(CARGO) test --quiet --release $(C_MANIFEST) -p quatdyn-c-check
	$(MAKE) --no-print-directory c-lib
	$(CARGO) run --quiet --release $(C_MANIFEST) -p quatdyn-c-check -- $(C_OUT)/golden.h
	$(CC) $(C_STRICT) -I $(C_DIR)/include -I $(C_OUT) $(C_DIR)/tests/c/test_quatdyn.c $(C_OUT)/libquatdyn_c.a -lm \
		-o $(C_OUT)/test_quatdyn
	$(C_OUT)/test_quatdyn
	$(CC) $(C_STRICT) -I $(C_DIR)/include -I $(C_OUT) $(C_DIR)/tests/c/test_quatdyn.c -L $(C_OUT) -lquatdyn_c -lm \
		-Wl,-rpath,$(abspath $(C_OUT)) -o $(C_OUT)/test_quatdyn_shared
	$(C_OUT)/test_quatdyn_shared
	@if echo 'int main(void){return 0;}' | $(CC) $(C_SAN) -x c - -o $(C_OUT)/san_probe >/dev/null 2>&1; then \
		$(CC) $(C_STRICT) $(C_SAN) -I $(C_DIR)/include -I $(C_OUT) $(C_DIR)/tests/c/test_quatdyn.c \
			$(C_OUT)/libquatdyn_c.a -lm -o $(C_OUT)/test_quatdyn_san && \
		ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 $(C_OUT)/test_quatdyn_san && \
		echo "test-c: the C test passed under ASan and UBSan"; \
	else echo "test-c: $(CC) has no ASan/UBSan; the sanitized C test skipped"; fi
	$(CXX) -std=c++11 -Wall -Wextra -Werror -pedantic -I $(C_DIR)/include $(C_DIR)/tests/c/header.cpp \
		$(C_OUT)/libquatdyn_c.a -o $(C_OUT)/header_cpp
	$(C_OUT)/header_cpp
	$(CC) $(C_STRICT) -O2 -I $(C_DIR)/include examples/c/attitude.c $(C_OUT)/libquatdyn_c.a -lm -o $(C_OUT)/attitude
	$(C_OUT)/attitude
	python3 tools/check_embedded_figures.py $(C_OUT)/attitude docs/embedded.md
	@if command -v cmake >/dev/null 2>&1; then \
		cmake -S examples/c -B $(C_OUT)/cmake -DCMAKE_BUILD_TYPE=Release >/dev/null && \
		cmake --build $(C_OUT)/cmake >/dev/null && $(C_OUT)/cmake/attitude 36000 0.01 >/dev/null && \
		echo "test-c: examples/c/CMakeLists.txt built and ran"; \
	else echo "test-c: cmake not installed; the CMake build of the example skipped"; fi

# code size of the C library for the Cortex-M4F at opt-level 3 (what `make nostd` builds) and at "s"
c-size:
	$(CARGO) rustc --quiet --profile ffi $(C_MANIFEST) -p quatdyn-c --crate-type staticlib --target $(NOSTD_TARGET)
	python3 tools/c_abi_size.py $(C_DIR)/target/$(NOSTD_TARGET)/ffi/libquatdyn_c.a
	CARGO_PROFILE_RELEASE_OPT_LEVEL=s $(CARGO) rustc --quiet --profile ffi $(C_MANIFEST) -p quatdyn-c \
		--crate-type staticlib --target $(NOSTD_TARGET) --target-dir $(C_DIR)/target/opt-s
	python3 tools/c_abi_size.py $(C_DIR)/target/opt-s/$(NOSTD_TARGET)/ffi/libquatdyn_c.a

# libFuzzer on each harness of crates/quatdyn-fuzz (nightly toolchain; cargo-fuzz installed from the registry when
# missing), FUZZ_RUNS executions each, then the result readers under mutation. A crash stops the run: its input
# is under fuzz/artifacts/<target>/; copy it to fuzz/regressions/<target>/ with the fix (cargo test replays them).
FUZZ_RUNS ?= 1000000
FUZZ_TARGETS := scenario conversions filters
fuzz: develop
	@command -v cargo-fuzz >/dev/null 2>&1 || $(CARGO) install cargo-fuzz --locked
	cd fuzz && for t in $(FUZZ_TARGETS); do mkdir -p corpus/$$t && \
		$(CARGO) +nightly fuzz run -O $$t corpus/$$t seeds/$$t -- -runs=$(FUZZ_RUNS) -print_final_stats=1 \
		2>&1 | grep -E 'stat::number_of_executed_units|Done|SUMMARY|panicked' ; test $${PIPESTATUS[0]} -eq 0 || exit 1; done
	$(PY) tools/fuzz_readers.py --runs $(FUZZ_RUNS)

# long runs kept out of `make test`: seed 001's norm-stabilization claim over 10⁷ and 10⁸ steps (docs/dynamics.md)
soak:
	$(CARGO) test --release -p quatdyn-dyn --test ode -- --ignored --nocapture

bench:
	$(CARGO) bench -p $(CORE) --bench rotations
	$(CARGO) bench -p quatdyn-dyn --bench dynamics
	$(CARGO) bench -p quatdyn-sim --bench reentry
	$(CARGO) bench -p quatdyn-est --bench attitude
	$(CARGO) bench $(C_MANIFEST) -p quatdyn-c-check --bench c_abi

bench-python: develop
	$(PY) bench/python_peers.py
	$(PY) bench/python_rigid.py
	$(PY) bench/python_dynamics.py
	$(PY) bench/python_frames.py
	OPENBLAS_NUM_THREADS=1 $(PY) bench/python_tracking.py
	$(PY) bench/python_attitude.py
	$(PY) bench/python_reentry.py
	$(PY) bench/python_views.py
	$(PY) -m pip install --quiet "jsbsim==1.3.*"
	$(PY) bench/python_nesc.py

bench-montecarlo: develop
	$(PY) bench/python_montecarlo.py --large

lint: develop
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-features --all-targets -- -D warnings
	$(CARGO) fmt $(C_MANIFEST) --all -- --check
	$(CARGO) clippy $(C_MANIFEST) -p quatdyn-c -- -D warnings
	$(CARGO) clippy $(C_MANIFEST) --workspace --all-targets -- -D warnings
	$(PY) -m mypy.stubtest quatdyn._quatdyn
	$(PY) -m mypy -p quatdyn

fmt:
	$(CARGO) fmt --all
	$(CARGO) fmt $(C_MANIFEST) --all

# Regenerates the committed reference data and the generated ODE tableau (needs PyPI; not part of `make test`).
reference:
	python3 -m venv $(REF_VENV)
	$(REF_VENV)/bin/pip install --quiet "numpy==2.4.*" "scipy==1.17.*" "sympy==1.14.*" "ussa1976==0.3.*" \
		"pymap3d==3.2.*" "pyerfa==2.0.*" "filterpy==1.4.5" "mpmath==1.3.*"
	$(REF_VENV)/bin/python tools/gen_reference.py
	$(REF_VENV)/bin/python tools/gen_dyn_reference.py
	$(REF_VENV)/bin/python tools/gen_frames_reference.py
	$(REF_VENV)/bin/python tools/gen_est_reference.py
	$(REF_VENV)/bin/python tools/gen_tableau.py
	$(REF_VENV)/bin/python tools/gen_sim_reference.py
	$(REF_VENV)/bin/python tools/gen_ussa76_reference.py

clean:
	$(CARGO) clean
	$(CARGO) clean $(C_MANIFEST)
