# The two commands of the README: `make run` and `make test`.
BUILD ?= build
CMAKE_FLAGS ?=
ifeq ($(CI),true)
CMAKE_FLAGS += -DDM_WERROR=ON
endif
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

# `make install PREFIX=DIR`: the CLI, libdamperlab.so, the headers, the
# pkg-config file and the CMake package under DIR (docs/api.md).
PREFIX ?= /usr/local

.PHONY: all deps build run test install bench sanitize valgrind fuzz format clean

all: build

deps:
	@sh scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/damper run models/monotube.yaml -o $(BUILD)/monotube.csv
	./$(BUILD)/damper sweep models/monotube.yaml -o $(BUILD)/monotube-sweep

test: build
	@sh scripts/install-deps.sh test
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE 'bench|slow'

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

bench: build
	cd $(BUILD) && ctest --output-on-failure -L bench -V

# Whole suite under AddressSanitizer + UBSan, in its own build tree.
sanitize: deps
	@sh scripts/install-deps.sh test
	cmake -S . -B build-asan -DDM_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug \
	  $(CMAKE_FLAGS)
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) \
	  -LE 'bench|slow|diagnose_dyno|diagnose_indep'

# The CLI end to end under valgrind memcheck (tests/valgrind), in its own
# build tree (a plain optimized build with debug info).
valgrind: deps
	@sh scripts/install-deps.sh valgrind
	cmake -S . -B build-valgrind -DDM_VALGRIND=ON $(CMAKE_FLAGS)
	cmake --build build-valgrind -j $(JOBS)
	cd build-valgrind && ctest --output-on-failure -L valgrind

# libFuzzer targets (tests/fuzz), each run for FUZZ_SECONDS from its seed
# corpus, in their own clang build tree. New inputs go to
# build-fuzz/corpus/<target>, crashes to build-fuzz/artifacts/<target>/.
# Prints the executions and the coverage (cov: edges, ft: features) reached.
# fuzz_args runs with its output closed (the option parser prints usage).
FUZZ_SECONDS ?= 60
FUZZ_BUILD ?= build-fuzz
# The targets that write their input to a file run there (a memory file
# system: fuzz_data is 40 times faster on /dev/shm than on a disk's /tmp).
FUZZ_TMPDIR ?= $(shell [ -d /dev/shm ] && echo /dev/shm || echo /tmp)
FUZZ_TARGETS ?= model:4096 units:128 csv:2048 expr:512 set:512 eqtype:4096 \
  args:2048 plugin:1024 svg:4096 data:4096
fuzz: deps
	@sh scripts/install-deps.sh fuzz
	CC=clang cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang \
	  -DDM_FUZZ=ON $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_model fuzz_units fuzz_csv fuzz_expr \
	  fuzz_set fuzz_eqtype fuzz_args fuzz_plugin fuzz_svg fuzz_data
	@status=0; for t in $(FUZZ_TARGETS); do \
	  name=$${t%%:*}; len=$${t#*:}; \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$name $(FUZZ_BUILD)/artifacts/$$name; \
	  dict=; [ -f tests/fuzz/$$name.dict ] && \
	    dict=-dict=tests/fuzz/$$name.dict; \
	  quiet=; [ $$name = args ] && quiet=-close_fd_mask=3; \
	  echo "== fuzz_$$name: $(FUZZ_SECONDS) s, -max_len=$$len"; \
	  TMPDIR=$(FUZZ_TMPDIR) ./$(FUZZ_BUILD)/fuzz/fuzz_$$name \
	    -max_total_time=$(FUZZ_SECONDS) \
	    -max_len=$$len $$dict $$quiet -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$name/ \
	    $(FUZZ_BUILD)/corpus/$$name tests/fuzz/corpus/$$name \
	    tests/fuzz/regress/$$name >$(FUZZ_BUILD)/fuzz_$$name.log 2>&1 \
	    || status=1; \
	  grep -E 'DONE|ERROR|SUMMARY|Test unit written' \
	    $(FUZZ_BUILD)/fuzz_$$name.log; \
	  grep -E 'number_of_executed_units' $(FUZZ_BUILD)/fuzz_$$name.log; \
	done; \
	if [ $$status -ne 0 ]; then \
	  echo "fuzz: a target failed; see $(FUZZ_BUILD)/fuzz_*.log and" \
	    "$(FUZZ_BUILD)/artifacts/"; \
	fi; exit $$status

format:
	clang-format -i core/*.[ch] components/*.[ch] analysis/*.[ch] cli/*.[ch] fmu/*.[ch] examples/*/*.c \
	  tests/*/*.[ch]

clean:
	rm -rf $(BUILD) build-asan build-valgrind $(FUZZ_BUILD)
