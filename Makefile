# quadsmc: the two commands a newcomer needs are `make paper` and `make test`.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
CARGO ?= cargo
TARGET_MCU := thumbv7em-none-eabihf

VENV := .venv
PY := $(VENV)/bin/python

.PHONY: robustness paper test setup-rust python lint unit nostd doc pytest bench bench-report firmware

## Build, fly the paper's scenario with all four controllers, print the
## measured Table 4, write CSV traces and PNG figures to out/paper/.
paper: python
	$(CARGO) run --release -p quadsmc-sim --bin quadsmc -- compare paper --out out/paper --force
	MPLBACKEND=Agg $(PY) -m quadsmc.paper out/paper

## Everything CI checks, set-up included.
test: setup-rust lint unit nostd firmware doc pytest fuzz-short

setup-rust:
	rustup component add rustfmt clippy
	rustup target add $(TARGET_MCU)

## A venv with the Python package built by maturin (release, editable).
python:
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q maturin numpy matplotlib pytest nbclient nbformat ipykernel mpmath rotorpy "dask[distributed]" pyarrow pandas polars tqdm mypy
	cd crates/quadsmc-py && ../../$(VENV)/bin/maturin develop --release -q

pytest: python
	$(CARGO) build --release -p quadsmc-sim --bin quadsmc
	$(PY) -m mypy.stubtest quadsmc._quadsmc
	MPLBACKEND=Agg $(PY) -m pytest tests/python -q

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

unit:
	$(CARGO) test --workspace --release
	$(CARGO) bench -p quadsmc-benches --no-run

## Criterion benches (medians in target/criterion).
bench:
	$(CARGO) bench -p quadsmc-benches

## Regenerate BENCHMARKS.md (criterion, Python overhead, Monte Carlo scaling).
bench-report: python
	$(PY) benches/scripts/report.py

nostd:
	$(CARGO) build -p quadsmc-core --no-default-features --features libm --target $(TARGET_MCU) --release

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

## The core on an emulated Cortex-M4F (QEMU mps2-an386): fly the paper
## scenario in f32, check the budgets (no __aeabi_d* symbols, PC step
## <= 2500 instructions mean, controller flash < 32 KiB), print flash, RAM
## per controller, instructions per step, stack high-water mark, and compare
## the printed errors with the host's f32 run.
firmware:
	command -v qemu-system-arm >/dev/null || (apt-get update && apt-get install -y qemu-system-arm)
	rustup target add $(TARGET_MCU)
	rustup component add llvm-tools
	examples/firmware-cortex-m4/check.sh

## The four controllers on the robustness scenarios (wind, motor fault,
## model mismatch, sensor noise and delay, gust): the markdown table of
## docs/robustness.md, also written to out/robustness.md.
robustness:
	$(CARGO) build --release -p quadsmc-sim --bin quadsmc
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
