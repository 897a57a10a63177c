# The two set-up commands of the README, plus benchmarks. Each installs what is missing,
# configures and builds first, so they work on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= 2
REPORT_DIR ?= out/report
CMAKE_FLAGS ?=
SANITIZE_BUILD_DIR ?= build-sanitize

.PHONY: all deps deps-test deps-bench deps-fuzz configure build report test test-slurm test-anchor test-sanitize bench bench-compare fuzz format clean

all: build

deps:
	scripts/install-deps.sh build

deps-test:
	scripts/install-deps.sh test

deps-bench:
	scripts/install-deps.sh bench

deps-fuzz:
	scripts/install-deps.sh fuzz

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The default nightly report on the built-in scenes, into out/report/.
report: deps
	$(MAKE) build
	$(BUILD_DIR)/bin/ccm-suite run --out $(REPORT_DIR) --force

# Every test, with the output of failures.
test: deps-test
	$(MAKE) build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# Only the single-node Slurm cluster test (tests/slurm/local_cluster_test.sh; part of `make
# test` as well): a nightly of 3 shards through scripts/slurm/ccm-nightly, merged.
test-slurm: deps-test
	$(MAKE) build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -L slurm

# Only the FEniCSx anchor of the elastic reference (tests/anchor, docs/validators.md; part of
# `make test` as well): the default cylinder's reference against a P2 solve, a few minutes.
test-anchor: deps-test
	$(MAKE) build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -L anchor

# Every test again on an ASan + UBSan build of the whole project (cmake/CcmSanitizers.cmake):
# any sanitizer finding fails its test. Its own folder: the flags differ from build/'s.
$(SANITIZE_BUILD_DIR)/build.ninja:
	cmake -S . -B $(SANITIZE_BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DCCM_SANITIZE=ON $(CMAKE_FLAGS)

test-sanitize: deps-test
	$(MAKE) $(SANITIZE_BUILD_DIR)/build.ninja
	cmake --build $(SANITIZE_BUILD_DIR) -j $(JOBS)
	ctest --test-dir $(SANITIZE_BUILD_DIR) --output-on-failure -j $(JOBS)

bench: deps-bench
	$(MAKE) build
	scripts/run-bench.sh $(BUILD_DIR)

# The last `make bench` against the one before it (scripts/run-bench.sh keeps it as
# bench.previous.json): every deformer's frame time and ratios, old and new, and the targets
# whose verdict changed. BENCH_BASE picks another old JSON; BENCH_FAIL_ABOVE=P exits 1 when a
# frame got more than P percent slower.
BENCH_OUT ?= $(or $(CCM_BENCH_OUT),out/bench)
BENCH_BASE ?= $(BENCH_OUT)/bench.previous.json
bench-compare:
	python3 bench/tools/bench_summary_compare.py $(BENCH_BASE) $(BENCH_OUT)/bench.json \
	  $(if $(BENCH_FAIL_ABOVE),--fail-above $(BENCH_FAIL_ABOVE))

# libFuzzer targets (clang, ASan + UBSan) in build-fuzz/, FUZZ_SECONDS each (default 200,
# 10 minutes for the three); corpora and findings in out/fuzz/. Not part of `make test`.
fuzz: deps-fuzz
	scripts/run-fuzz.sh

format:
	find kernel validators renderers reports bench tests -name '*.[ch]pp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)
