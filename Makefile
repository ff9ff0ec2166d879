# fednav set-up contract (see README.md and docs/design.md).
#   make demo   install what is missing, configure, build, run `fednav demo`
#   make test   install what is missing, configure, build, run every test
#   make deps   install the missing Debian packages, nothing else
#   make build  configure and build (Release) into build/: library, CLI, examples, tests
#   make asan   build and run the tests under AddressSanitizer + UBSan, in build-asan/
#   make fuzz   build the libFuzzer targets with clang and run each for FUZZ_SECONDS, JOBS at a time
#   make bench  build with the benchmarks and run them
#   make ros-test  replay a simulated bag into fednav_node under a private roscore (needs ROS 1)
#   make ros-federation-test  the same into the federation's three nodes, one killed and restarted
#   make package  install into a temporary prefix and build examples/external against the package
#   make format        rewrite the C++ files in the style of .clang-format
#   make format-check  fail, naming the files, when one differs from that style

JOBS ?= $(shell nproc)
FUZZ_SECONDS ?= 45
CMAKE_FLAGS ?=
# build/ is compiled with clang: it builds this tree in two thirds of GCC's CPU time, and runs it as
# fast with the same results (docs/design.md, "Set-up"). The sanitizer build uses GCC.
COMPILERS ?= -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++

.PHONY: demo test deps build asan fuzz bench clean format format-check package ros-test ros-federation-test

deps:
	@bash scripts/install_deps.sh

build: deps
	@cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release $(COMPILERS) -DFEDNAV_BUILD_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build build -j $(JOBS)

test: build
	@cd build && ctest --output-on-failure -j $(JOBS)

demo: build
	@./build/fednav demo --out fednav-demo

asan: deps
	@cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFEDNAV_SANITIZE=ON \
	  -DFEDNAV_BUILD_BENCH=OFF -DFEDNAV_BUILD_APPS=OFF >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS)

fuzz: deps
	@cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DFEDNAV_FUZZ=ON -DFEDNAV_PRECOMPILE_HEADERS=OFF -DFEDNAV_UNITY_BUILD=OFF -DFEDNAV_BUILD_TESTS=OFF -DFEDNAV_BUILD_BENCH=OFF \
	  -DFEDNAV_BUILD_APPS=OFF >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzzers
	@bash scripts/run_fuzzers.sh build-fuzz $(FUZZ_SECONDS) $(JOBS)

bench: deps
	@cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release $(COMPILERS) -DFEDNAV_BUILD_BENCH=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build build -j $(JOBS)
	@bash scripts/run_benchmarks.sh build

ros-test: build
	@bash tests/ros/run_node_test.sh build

ros-federation-test: build
	@bash tests/ros/run_federation_test.sh build

package: build
	@bash scripts/check_package.sh build

format: deps
	@bash scripts/check_format.sh --fix

format-check: deps
	@bash scripts/check_format.sh

clean:
	rm -rf build build-asan build-fuzz
