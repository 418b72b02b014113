# quadsmc: the two commands a newcomer needs are `make paper` and `make test`.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
CARGO ?= cargo
TARGET_MCU := thumbv7em-none-eabihf

VENV := .venv
PY := $(VENV)/bin/python

.PHONY: tune benchmark robustness paper test setup-rust python lint unit nostd doc pytest bench bench-report firmware ffi

## Build, fly the paper's scenario with all four controllers, print the
## measured Table 4, write CSV traces and PNG figures to out/paper/.
## PX4's cascade with PX4's default gains diverges on the paper's vehicle
## (docs/controllers.md): compare exits 1 naming it, having written every
## file; any other failure stops here.
paper: python
	$(CARGO) run --release -q -p quadsmc-cli -- compare paper --out out/paper --force || [ $$? -eq 1 ]
	MPLBACKEND=Agg $(PY) -m quadsmc.paper out/paper

## Everything CI checks, set-up included.
test: setup-rust lint unit nostd firmware ffi doc pytest fuzz-short

setup-rust:
	rustup component add rustfmt clippy
	rustup target add $(TARGET_MCU)

## A venv with the Python package built by maturin (release, editable).
## uv installs the packages (about 4 s against pip's 1 to 4 min here).
PY_PACKAGES := maturin numpy matplotlib pytest nbclient nbformat ipykernel mpmath rotorpy "dask[distributed]" pyarrow pandas polars tqdm mypy optuna cmaes
python:
	test -x $(PY) || python3 -m venv $(VENV)
	test -x $(VENV)/bin/uv || $(PY) -m pip install -q uv
	$(VENV)/bin/uv pip install -q --python $(PY) $(PY_PACKAGES)
	cd crates/quadsmc-py && ../../$(VENV)/bin/maturin develop --release -q

pytest: python
	$(CARGO) build --release -p quadsmc-cli
	$(PY) -m mypy.stubtest quadsmc._quadsmc
	MPLBACKEND=Agg $(PY) -m pytest tests/python -q

## Formatting, clippy, and no circle between the modules of any crate
## (nor a control module naming a model one: scripts/module_cycles.py).
lint:
	$(CARGO) fmt --all -- --check
	python3 scripts/module_cycles.py
	$(CARGO) clippy --workspace --all-targets -- -D warnings

## The benches are compiled by `lint`'s clippy --all-targets (their
## release build is `make bench`'s); quadsmc-py has no Rust test (pytest
## tests it, through the build maturin makes for it).
unit:
	$(CARGO) test --workspace --release --exclude quadsmc-py

## Criterion benches (medians in target/criterion).
bench:
	$(CARGO) bench -p quadsmc-benches

## Regenerate BENCHMARKS.md (criterion, Python overhead, Monte Carlo scaling).
bench-report: python
	$(PY) benches/scripts/report.py

## The core and the C ABI for the Cortex-M4F; the ABI's own objects and
## the core's must reference no double-precision soft-float routine.
LLVM_NM = $(shell rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin/llvm-nm
nostd:
	$(CARGO) build -p quadsmc-core --no-default-features --features libm --target $(TARGET_MCU) --release
	$(CARGO) build -p quadsmc-ffi --target $(TARGET_MCU) --release
	rustup component add llvm-tools
	$(LLVM_NM) -A target/$(TARGET_MCU)/release/libquadsmc_ffi.a > target/$(TARGET_MCU)/release/libquadsmc_ffi.nm 2>/dev/null
	! grep -E ':quadsmc_(ffi|core)[^:]*\.o:.*(__aeabi_d|__(add|sub|mul|div)df3|__extendsfdf2|__truncdfsf2)' \
	  target/$(TARGET_MCU)/release/libquadsmc_ffi.nm

## The C ABI (crates/quadsmc-ffi, include/quadsmc.h): the host staticlib,
## the Rust f32 reference runs, the C tests of tests/c (the paper scenario
## through the ABI against those runs, every error path) built with
## -std=c11 -Wall -Wextra -Werror -pedantic and run as they are and under
## ASan and UBSan, and the header compiled, linked and run as C++17.
FFI_OUT := target/ffi
FFI_LIB := target/release/libquadsmc_ffi.a
FFI_LIBS := -lm -lpthread -ldl
FFI_CFLAGS := -std=c11 -Wall -Wextra -Werror -pedantic -O2 -Iinclude
FFI_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
ffi:
	$(CARGO) build --release -p quadsmc-ffi
	mkdir -p $(FFI_OUT)
	$(CARGO) run --release -q -p quadsmc-ffi --example paper_reference > $(FFI_OUT)/reference.txt
	for san in "" "$(FFI_SAN)"; do \
	  suffix=$${san:+_san}; \
	  $(CC) $(FFI_CFLAGS) $$san tests/c/fly_paper.c tests/c/paper_plant.c $(FFI_LIB) $(FFI_LIBS) -o $(FFI_OUT)/fly_paper$$suffix; \
	  $(CC) $(FFI_CFLAGS) $$san tests/c/error_paths.c $(FFI_LIB) $(FFI_LIBS) -o $(FFI_OUT)/error_paths$$suffix; \
	  $(FFI_OUT)/fly_paper$$suffix $(FFI_OUT)/reference.txt; \
	  $(FFI_OUT)/error_paths$$suffix; \
	done
	$(CXX) -std=c++17 -Wall -Wextra -Werror -pedantic -Iinclude tests/c/header.cpp $(FFI_LIB) $(FFI_LIBS) -o $(FFI_OUT)/header_cpp
	$(FFI_OUT)/header_cpp

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

## The core on an emulated Cortex-M4F (QEMU mps2-an386): fly the paper
## scenario in f32, check the budgets (no __aeabi_d* symbols, PC step
## <= 2500 instructions mean, controller flash < 32 KiB), print flash, RAM
## per controller, instructions per step, stack high-water mark, and compare
## the printed errors with the host's f32 run.
## Then the C firmware (examples/firmware-c-cortex-m4): the same paper
## flight through the C ABI, built with arm-none-eabi-gcc, its errors and
## instructions per PC step compared with the Rust firmware's of this run.
firmware:
	command -v qemu-system-arm >/dev/null || (apt-get update && apt-get install -y qemu-system-arm)
	rustup target add $(TARGET_MCU)
	rustup component add llvm-tools
	examples/firmware-cortex-m4/check.sh
	command -v arm-none-eabi-gcc >/dev/null || (apt-get update && apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi)
	examples/firmware-c-cortex-m4/check.sh

## Tune every controller on both presets with the same optimizer and
## budget (quadsmc.tune, docs/tuning.md): gains/<vehicle>/<controller>.toml
## from fresh studies (their Optuna SQLite files beside them, not in git).
TUNE_CONTROLLERS := pc sbc bsmc asmc se3 px4
tune: python
	for v in crazyflie x500; do for c in $(TUNE_CONTROLLERS); do \
	  rm -f gains/$$v/$$c.db; \
	  $(PY) -m quadsmc.tune $$c $$v --seed 1 --out gains/$$v/$$c.toml --force || exit 1; \
	done; done

## The held-out benchmark (quadsmc.benchmark, docs/benchmark.md): every
## controller with the rule's and its tuned gains (gains/, make tune) on
## flights none was tuned on, 32 seeds each; table and figures in out/benchmark/.
benchmark: python
	mkdir -p out/benchmark
	$(PY) -m quadsmc.benchmark --markdown --figures out/benchmark | tee out/benchmark/benchmark.md

## The four controllers on the robustness scenarios (wind, motor fault,
## model mismatch, sensor noise and delay, gust): the markdown table of
## docs/robustness.md, also written to out/robustness.md.
robustness:
	$(CARGO) build --release -p quadsmc-cli
	mkdir -p out
	target/release/quadsmc robustness --markdown | tee out/robustness.md

.PHONY: fuzz fuzz-short

## cargo-fuzz (fuzz/, its own package): each target for FUZZ_SECONDS.
## Needs the nightly toolchain; installs cargo-fuzz when missing.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := controller_update scenario_parse

fuzz:
	cargo +nightly --version >/dev/null
	cargo +nightly fuzz --version >/dev/null 2>&1 || cargo install cargo-fuzz --locked
	mkdir -p $(addprefix fuzz/corpus/,$(FUZZ_TARGETS))
	cp scenarios/*.toml fuzz/corpus/scenario_parse/
	for t in $(FUZZ_TARGETS); do \
	  cargo +nightly fuzz run $$t -O fuzz/corpus/$$t -- -max_total_time=$(FUZZ_SECONDS) || exit 1; \
	done

## The short run of `make test`: 30 s each, only when nightly works.
fuzz-short:
	@if cargo +nightly --version >/dev/null 2>&1; then \
	  $(MAKE) fuzz FUZZ_SECONDS=30; \
	else \
	  echo "fuzz-short: no nightly toolchain, skipped"; \
	fi
