# Fuzz targets, one per loader: robot, scenario, comparison, tuning, tracking and campaign files, the
# CSV reader and --set assignments. Each is one LLVMFuzzerTestOneInput (fuzz_<target>.cpp).
#
# Two ways of building them:
# - CDCR_BUILD_FUZZERS=ON (clang, with CDCR_SANITIZE=ON): libFuzzer executables fuzz_<target>,
#   in the sanitizer build of `make test` (build-asan, which also builds the tests) and of
#   `make fuzz` (long runs):
#     cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++-14 -DCDCR_SANITIZE=ON -DCDCR_BUILD_FUZZERS=ON
#   ctest there: fuzz.smoke.<target> fuzzes each target for CDCR_FUZZ_SMOKE_RUNS inputs (seed 1).
# - otherwise, in every build with tests (any compiler): the same harnesses linked with
#   replay_main.cpp as fuzz_replay_<target>.
# In both, fuzz.replay.<target> gives every seed and every stored finding
# (tests/fuzz_regressions/<target>/) to the harness once. Seeds: the examples, copied at
# configure time into <build>/fuzz/seeds/<target>; dictionary: yaml.dict.
set(CDCR_FUZZ_TARGETS robot scenario comparison tuning track campaign csv set)
set(seeds_robot ${PROJECT_SOURCE_DIR}/examples/robots/*.yaml ${PROJECT_SOURCE_DIR}/examples/calibration/*.yaml
                ${CMAKE_CURRENT_SOURCE_DIR}/seeds/robot/*.yaml)
set(seeds_scenario ${PROJECT_SOURCE_DIR}/examples/paper/fig*.yaml ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scenario/*.yaml)
set(seeds_comparison ${PROJECT_SOURCE_DIR}/examples/paper/*compare*.yaml)
set(seeds_tuning ${PROJECT_SOURCE_DIR}/examples/paper/tune_*.yaml)
set(seeds_track ${PROJECT_SOURCE_DIR}/examples/paper/track_*.yaml)
set(seeds_campaign ${PROJECT_SOURCE_DIR}/examples/campaigns/*.yaml)
set(seeds_csv ${PROJECT_SOURCE_DIR}/examples/calibration/*.csv)
set(seeds_set ${CMAKE_CURRENT_SOURCE_DIR}/seeds/set/*.txt)

if(CDCR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CDCR_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage feedback from the library itself, not only from the harnesses: from the
  # loaders (cdcr_io) always; from cdcr_core too with CDCR_FUZZ_COVERAGE=all, the build of
  # `make fuzz` (build-fuzz). The sanitizer build of `make test` keeps cdcr_core without it:
  # its instrumentation of every branch and comparison makes the physics of the test suite
  # 1.5 times slower (measured on three of its longest tests), for a smoke run that mostly
  # explores the parsers.
  set(CDCR_FUZZ_COVERAGE loaders CACHE STRING "Library code with libFuzzer's coverage feedback: loaders (cdcr_io) or all (cdcr_core too)")
  set_property(CACHE CDCR_FUZZ_COVERAGE PROPERTY STRINGS loaders all)
  if(NOT CDCR_FUZZ_COVERAGE MATCHES "^(loaders|all)$")
    message(FATAL_ERROR "CDCR_FUZZ_COVERAGE is '${CDCR_FUZZ_COVERAGE}': expected loaders or all")
  endif()
  target_compile_options(cdcr_io PRIVATE -fsanitize=fuzzer-no-link)
  if(CDCR_FUZZ_COVERAGE STREQUAL "all")
    target_compile_options(cdcr_core PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  # The smoke run of make test is deterministic: a fixed seed and a fixed number of inputs
  # per target (from the seeds; the corpus folder starts empty in a fresh build), so that a
  # run passes or fails the same way every time; `make fuzz` runs are the open-ended ones.
  set(CDCR_FUZZ_SMOKE_RUNS 4000 CACHE STRING "Inputs per fuzz target in the smoke test (seed 1)")
  set(prefix fuzz_)
else()
  set(prefix fuzz_replay_)
endif()

set(fuzz_env "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
add_custom_target(cdcr_fuzzers)
if(NOT CDCR_BUILD_FUZZERS)
  add_library(cdcr_fuzz_replay_main OBJECT replay_main.cpp)  # compiled once for every replay target
endif()
foreach(t IN LISTS CDCR_FUZZ_TARGETS)
  set(exe ${prefix}${t})
  if(CDCR_BUILD_FUZZERS)
    add_executable(${exe} fuzz_${t}.cpp)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} fuzz_${t}.cpp $<TARGET_OBJECTS:cdcr_fuzz_replay_main>)
  endif()
  target_link_libraries(${exe} PRIVATE cdcr)
  target_compile_definitions(${exe} PRIVATE CDCR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cdcr_fuzzers ${exe})
  file(GLOB seed_files ${seeds_${t}})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/seeds/${t} ${CMAKE_CURRENT_BINARY_DIR}/corpus/${t})
  foreach(f IN LISTS seed_files)
    get_filename_component(n ${f} NAME)
    configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/seeds/${t}/${n} COPYONLY)
  endforeach()
  set(stored ${CMAKE_CURRENT_BINARY_DIR}/seeds/${t} ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/${t})
  if(CDCR_BUILD_FUZZERS)
    # -runs=0: every input of the folders once, no mutation.
    add_test(NAME fuzz.replay.${t} COMMAND ${exe} -runs=0 -timeout=20 -rss_limit_mb=2048 ${stored})
    # From the seeds and the stored findings alone, into an emptied smoke/<t> (so that it is the
    # same run every time); crashes go to artifacts/ (once fixed, the input becomes a stored
    # finding: tests/fuzz_regressions/<t>/). make fuzz grows corpus/<t> instead.
    set(smoke ${CMAKE_CURRENT_BINARY_DIR}/smoke/${t})
    add_test(NAME fuzz.smoke.${t}
             COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" sh ${smoke}
                     $<TARGET_FILE:${exe}> -seed=1 -runs=${CDCR_FUZZ_SMOKE_RUNS} -max_total_time=120 -timeout=20 -rss_limit_mb=2048 -max_len=8192
                     -dict=${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/
                     ${smoke} ${stored})
    set_tests_properties(fuzz.smoke.${t} PROPERTIES TIMEOUT 120 ENVIRONMENT "${fuzz_env}")
  else()
    add_test(NAME fuzz.replay.${t} COMMAND ${exe} ${stored})
  endif()
  set_tests_properties(fuzz.replay.${t} PROPERTIES TIMEOUT 300 ENVIRONMENT "${fuzz_env}")
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
