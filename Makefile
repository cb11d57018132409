# Quick start on a fresh Debian 12 machine (as root): `make demo`, then `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
DEBIAN_PACKAGES := cmake g++ make pkg-config libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev \
  nlohmann-json3-dev libssl-dev libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev python3 python3-matplotlib \
  python3-vtk9

PREFIX ?= /usr/local

.PHONY: deps configure build build-demo demo study study-quick test test-all test-sanitize test-tsan fuzz install clean

# $(call install_missing,PACKAGES): apt-get install those of PACKAGES that are not installed.
define install_missing
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi
endef

deps:
	$(call install_missing,$(DEBIAN_PACKAGES))

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

build-demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target dembreak

# The quick breakout and its control run (no crushing, no bond failure), whose largest compaction
# sets the band threshold (docs/model.md §9 step 2).
demo: build-demo
	$(BUILD)/dembreak run examples/quick-breakout.toml --out $(BUILD)/demo-control --overwrite --quiet \
	  --set stages.crushing-on.enabled=false --set stages.crushing-drill.enabled=false \
	  --set stages.bond-failure.failure=false
	$(BUILD)/dembreak run examples/quick-breakout.toml --out $(BUILD)/demo-out --overwrite \
	  --set stages.breakout.control=$(BUILD)/demo-control

# The whole study (tools/study.py; README, "The whole study"): every figure of the study regenerated
# and OUT/study-report.md, each figure beside the study's numbers and ours. Resumable: the same command
# continues an interrupted study. SCALE=quick (or `make study-quick`) runs the quick scenarios into
# out/study-quick, 7–9 minutes on 2 cores; the full scale takes hours.
SCALE ?= full
STUDY_THREADS ?= $(JOBS)
study: build-demo
	python3 tools/study.py --scale $(SCALE) --dembreak $(BUILD)/dembreak --threads $(STUDY_THREADS) $(if $(OUT),--out $(OUT))

study-quick:
	$(MAKE) study SCALE=quick

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE 'study|open'

test-all: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The CI's sanitizer and fuzz jobs (docs/verification.md, "Sanitizers and fuzzing").
# AddressSanitizer + UndefinedBehaviorSanitizer (GCC) on the unit, verification and CLI tests;
# warnings are not errors there (GCC 12 reports -Wmaybe-uninitialized inside std::regex and
# std::function under the sanitizers).
SAN_BUILD ?= build-asan
test-sanitize: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g -DDEMBREAK_SANITIZE=address,undefined \
	  -DDEMBREAK_WERROR=OFF -DDEMBREAK_BUILD_BENCHMARKS=OFF
	cmake --build $(SAN_BUILD) -j $(JOBS) --target dembreak unit_tests verification_tests
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -R '^(unit|verification|cli)'

# libFuzzer (clang) on the scenario parser and the checkpoint reader from the seed corpora in
# fuzz/corpus (copied, so the findings of a run stay in $(FUZZ_BUILD)). CI runs a fixed sequence
# (FUZZ_SEED, FUZZ_RUNS_* inputs, at most FUZZ_SECONDS each), so that it tests what was run here;
# `make fuzz FUZZ_SEED=0 FUZZ_SECONDS=600` explores afresh.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 120
FUZZ_SEED ?= 1
FUZZ_RUNS_scenario ?= 150000
FUZZ_RUNS_checkpoint ?= 30000
FUZZ_PACKAGES := clang libclang-rt-14-dev libomp-14-dev
fuzz: deps
	$(call install_missing,$(FUZZ_PACKAGES))
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g \
	  -DDEMBREAK_FUZZ=ON -DDEMBREAK_SANITIZE=address,undefined -DDEMBREAK_WERROR=OFF \
	  -DDEMBREAK_BUILD_TESTS=OFF -DDEMBREAK_BUILD_BENCHMARKS=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_scenario fuzz_checkpoint
	for t in scenario checkpoint; do \
	  rm -rf $(FUZZ_BUILD)/corpus-$$t && mkdir -p $(FUZZ_BUILD)/corpus-$$t && cp fuzz/corpus/$$t/* $(FUZZ_BUILD)/corpus-$$t/ && \
	  runs=$(FUZZ_RUNS_scenario); [ $$t = checkpoint ] && runs=$(FUZZ_RUNS_checkpoint); \
	  (cd $(FUZZ_BUILD) && ./fuzz/fuzz_$$t -seed=$(FUZZ_SEED) -runs=$$runs -max_total_time=$(FUZZ_SECONDS) \
	     -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 corpus-$$t) || exit 1; \
	done

# ThreadSanitizer on every parallel loop (neighbour search, ball and wall forces, bonds, crushing,
# law of motion): the production bench on 20,000 balls, whose packing build also runs the unbonded
# kernel. clang with LLVM's OpenMP runtime and its Archer tool, which tells TSan about OpenMP's
# barriers (libgomp cannot be instrumented); the runtime itself is not instrumented, hence
# ignore_noninstrumented_modules. Any report fails the job (halt_on_error).
TSAN_BUILD ?= build-tsan
TSAN_PACKAGES := clang libclang-rt-14-dev libomp-14-dev
ARCHER ?= /usr/lib/llvm-14/lib/libarcher.so
test-tsan: deps
	$(call install_missing,$(TSAN_PACKAGES))
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-g -O1" \
	  -DDEMBREAK_SANITIZE=thread -DDEMBREAK_WERROR=OFF -DDEMBREAK_BUILD_TESTS=OFF -DDEMBREAK_BUILD_BENCHMARKS=OFF
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target dembreak
	OMP_TOOL_LIBRARIES=$(ARCHER) TSAN_OPTIONS="halt_on_error=1 ignore_noninstrumented_modules=1" OMP_WAIT_POLICY=passive \
	  $(TSAN_BUILD)/dembreak bench --production --particles 20000 --steps 100 --warmup 20 --threads 2

install: build-demo
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD)
