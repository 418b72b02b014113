# quadsmc: the two commands a newcomer needs are `make paper` and `make test`.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
CARGO ?= cargo
TARGET_MCU := thumbv7em-none-eabihf

.PHONY: paper test setup-rust lint unit nostd doc

## Build, fly the paper's scenario and print the result.
paper:
	$(CARGO) run --release -p quadsmc-sim --bin quadsmc -- compare paper --out out/paper

## Everything CI checks, set-up included.
test: setup-rust lint unit nostd doc

setup-rust:
	rustup component add rustfmt clippy
	rustup target add $(TARGET_MCU)

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

unit:
	$(CARGO) test --workspace --release

nostd:
	$(CARGO) build -p quadsmc-core --no-default-features --features libm --target $(TARGET_MCU) --release

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps
