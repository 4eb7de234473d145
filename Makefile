# The two commands of the README's Quick start are `make demo` and `make test`; both
# install what is missing first. Everything else here is a convenience.
BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
MUTATE_BUILD ?= build-mutate
# make fuzz: seconds per target (one after another); FUZZ_TARGETS: a subset.
FUZZ_TIME    ?= 600
FUZZ_TARGETS ?= robot scenario comparison tuning track campaign csv set
JOBS       ?= $(shell nproc)
# ccache (when installed) shares compiled objects between checkouts at different paths.
export CCACHE_BASEDIR ?= $(CURDIR)

.PHONY: all deps build test test-release sanitize-build test-sanitize test-fuzz fuzz-build fuzz demo bench bench-tune format format-check format-changed tidy mutate clean

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DCDCR_BUILD_TESTS=ON -DCDCR_BUILD_BENCHMARKS=ON >/dev/null
	@cmake --build $(BUILD) -j$(JOBS)

# All tests: the format check of every C++ file, the optimised build (gcc) and its suite,
# clang-tidy on the library and the command line, then the sanitizer build (clang, ASan +
# UBSan, the loaders instrumented for libFuzzer too; -g1: line tables, so every report names
# file and line, at less compile time than -g) with the same suite and the fuzz targets: both
# builds replay every fuzz seed and stored finding, and the sanitizer build fuzzes every loader
# for CDCR_FUZZ_SMOKE_RUNS inputs (seed 1: the same run every time). docs/cli.md, "Fuzzing"; docs/testing.md.
test: format-check test-release tidy test-sanitize

test-release: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# One sanitizer build serves the test suite and the libFuzzer targets (fuzz/): clang 14, ASan
# + UBSan, the loaders (cdcr_io) compiled with libFuzzer's coverage instrumentation.
sanitize-build: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g1 -O1" -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCDCR_SANITIZE=ON -DCDCR_BUILD_FUZZERS=ON -DCDCR_BUILD_TESTS=ON -DCDCR_BUILD_BENCHMARKS=OFF >/dev/null
	@cmake --build $(ASAN_BUILD) -j$(JOBS)

# The suite under the sanitizers, the fuzz replays and the smoke run of every fuzz target.
# SANITIZE_EXCLUDE: the long simulations that cost 40-230 s each under the sanitizers (a
# 35-fold slowdown: -O1, Eigen's assertions, ASan, UBSan) and
# whose code every shorter test of the sanitizer suite runs as well (the pcc model's closed
# loops, its dynamics, tune): they run in the optimised suite (docs/testing.md). Empty it
# to run everything: make test-sanitize SANITIZE_EXCLUDE=
SANITIZE_EXCLUDE ?= ^(ClosedLoopPcc\.(PdWithFeedforwardSettlesExactlyOnTheSetpoint|ProportionalControlLeavesTheErrorTheModelsStaticsPredict|IntegralActionRemovesTheError|SampledLoopApproachesTheContinuousLoopAsTheSamplePeriodShrinks)|Plant\.PccUnderTensionWithoutGravityBendsIntoOneExactArc|PccModel\.EnergyIsConservedWithoutDampingOrInputs|CliTune\.(WritesResultsThatSimulateReproduces|PrintsTheStartingCostAndFlagsParametersAtABound))$$
test-sanitize: sanitize-build
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j$(JOBS) $(if $(SANITIZE_EXCLUDE),-E '$(SANITIZE_EXCLUDE)')

# The fuzz targets alone: every seed and stored finding once, then the smoke run.
test-fuzz: sanitize-build
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN_BUILD)/fuzz --output-on-failure -j$(JOBS)

# Long runs, one target after another (FUZZ_TIME seconds each), in a build of their own:
# the fuzz targets only, with libFuzzer's coverage feedback from cdcr_core as well as from the
# loaders (CDCR_FUZZ_COVERAGE=all; the sanitizer build of the tests has it from the loaders
# only). The corpus grows in $(FUZZ_BUILD)/fuzz/corpus/<target>, crashes go to
# $(FUZZ_BUILD)/fuzz/artifacts/.
fuzz-build: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g1 -O1" -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCDCR_SANITIZE=ON -DCDCR_BUILD_FUZZERS=ON -DCDCR_FUZZ_COVERAGE=all -DCDCR_BUILD_TESTS=OFF -DCDCR_BUILD_BENCHMARKS=OFF \
	  -DCDCR_BUILD_PYTHON=OFF >/dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target cdcr_fuzzers

fuzz: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  echo "== fuzz_$$t: $(FUZZ_TIME) s"; \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  $(FUZZ_BUILD)/bin/fuzz_$$t -max_total_time=$(FUZZ_TIME) -timeout=20 -rss_limit_mb=2048 -max_len=8192 \
	    -dict=fuzz/yaml.dict -artifact_prefix=$(FUZZ_BUILD)/fuzz/artifacts/ -print_final_stats=1 \
	    $(FUZZ_BUILD)/fuzz/corpus/$$t $(FUZZ_BUILD)/fuzz/seeds/$$t || exit 1; \
	done

# The main job: the paper's robot, reproduced as far as the library goes today.
demo: build
	@bash scripts/demo.sh $(BUILD)/bin/cdcr

bench: build
	$(BUILD)/bin/cdcr_bench
	$(BUILD)/bin/cdcr_bench_simulation
	$(BUILD)/bin/cdcr_bench_fractional
	$(BUILD)/bin/cdcr_bench_controller
	$(BUILD)/bin/cdcr_bench_tuning

# The paper-sized FOPID tuning (30 particles x 50 generations x 3 tasks): wall time and
# evaluations per second in out/bench/tune_fopid/run.json.
bench-tune: build
	$(BUILD)/bin/cdcr tune examples/paper/tune_fopid.yaml --out out/bench/tune_fopid
	@cat out/bench/tune_fopid/run.json
	$(BUILD)/bin/cdcr_bench_tracking

# C++ formatting (.clang-format): `format` rewrites the tree, `format-check` fails on any
# file that `format` would change; `format-changed` checks only the lines changed since
# BASE (default main), which is what new code is held to.
format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check: deps
	@clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp') && echo "format-check: clean"

BASE ?= main
format-changed: deps
	@out=$$(git clang-format --diff --extensions cpp,hpp $$(git merge-base HEAD $(BASE)) -- $$(git ls-files '*.cpp' '*.hpp')); \
	  case "$$out" in *"no modified files"*|*"did not modify"*|"") echo "format-changed: clean";; *) echo "$$out"; exit 1;; esac

# clang-tidy (.clang-tidy) on the library and the command line, two files at a time.
tidy: build
	@bash scripts/tidy.sh $(BUILD) $(JOBS)

# Mutation testing (scripts/mutate.py, tests/mutants.txt, docs/testing.md): every mutant of the
# list planted in turn, rebuilt and the C++ suite run; a table of killed and surviving mutants.
# Its own build folder (no unity batches, shared libraries: a mutant recompiles one file and
# relinks one library). It edits the sources while it runs and restores them: run it in a
# checkout you are not editing. MUTANTS='pcc.*,cosserat.*' runs a subset.
MUTANTS ?= *
mutate: deps
	@cmake -S . -B $(MUTATE_BUILD) -DCMAKE_BUILD_TYPE=Release -DCDCR_UNITY_BUILD=OFF -DBUILD_SHARED_LIBS=ON \
	  -DCDCR_BUILD_TESTS=ON -DCDCR_BUILD_BENCHMARKS=OFF -DCDCR_BUILD_PYTHON=OFF >/dev/null
	@/usr/bin/python3 scripts/mutate.py --build $(MUTATE_BUILD) --jobs $(JOBS) --only '$(MUTANTS)'

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) $(MUTATE_BUILD)
