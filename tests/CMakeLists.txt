find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(cdcr_tests
  model/robot_test.cpp
  model/data_test.cpp
  kinematics/arc_functions_test.cpp
  kinematics/kinematics_test.cpp
  dynamics/dynamics_test.cpp
  dynamics/paper_closed_forms_test.cpp
  models/pcc_test.cpp
  models/cosserat_test.cpp
  models/cable_route_test.cpp
  models/strain_rod_test.cpp
  verification/verification_test.cpp
  plant/plant_test.cpp
  cli/cli_models_test.cpp
  dynamics/modes_test.cpp
  io/robot_yaml_test.cpp
  io/scenario_yaml_test.cpp
  io/comparison_test.cpp
  io/files_test.cpp
  io/status_test.cpp
  integration/integrator_test.cpp
  integration/generalized_alpha_test.cpp
  integration/divergence_bounds_test.cpp
  simulation/simulate_test.cpp
  statics/equilibrium_test.cpp
  cli/cli_simulate_test.cpp
  calibration/calibration_test.cpp
  control/allocation_test.cpp
  control/fractional_test.cpp
  control/controller_test.cpp
  control/continuous_controller_test.cpp
  control/sampled_controller_test.cpp
  control/features_both_modes_test.cpp
  simulation/closed_loop_test.cpp
  simulation/closed_loop_models_test.cpp
  simulation/metrics_test.cpp
  simulation/inputs_test.cpp
  simulation/metrics_cases_test.cpp
  cli/cli_eval_test.cpp
  kinematics/inverse_kinematics_test.cpp
  trajectory/trajectory_test.cpp
  trajectory/tracking_test.cpp
  io/track_file_test.cpp
  cli/cli_track_test.cpp
  cli/cli_hardening_test.cpp
  cli/cli_model_hardening_test.cpp
  io/geometry_json_test.cpp
  control/sampled_fopid_test.cpp
  cli/cli_provenance_test.cpp
  io/provenance_test.cpp
  cli/cli_campaign_test.cpp
  cli/cli_campaign_bases_test.cpp
)
# The tests that need cdcr::tuning (pagmo2, TBB: tuning itself, and the tests that load
# tuning files among others) are an executable of their own, so that every other test
# process starts without libpagmo: its static initialisers cost each process that loads it
# about 60 ms (about 100 ms under the sanitizers), and ctest starts one process per test.
add_executable(cdcr_tuning_tests
  tuning/optimizer_test.cpp
  tuning/tuning_test.cpp
  tuning/seed_test.cpp
  cli/cli_inputs_defaults_test.cpp
  io/hardening_test.cpp
  io/unknown_keys_test.cpp
  io/campaign_test.cpp
)
target_link_libraries(cdcr_tests PRIVATE cdcr_core cdcr_io)
target_link_libraries(cdcr_tuning_tests PRIVATE cdcr)
foreach(t cdcr_tests cdcr_tuning_tests)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(CDCR_UNITY_BUILD)
    set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CDCR_UNITY_BATCH})
  endif()
  # The tests read and write YAML and JSON themselves: linked directly, as a shared cdcr_io keeps them private.
  target_link_libraries(${t} PRIVATE GTest::gtest_main yaml-cpp nlohmann_json::nlohmann_json)
  target_compile_definitions(${t} PRIVATE CDCR_CLI_PATH="$<TARGET_FILE:cdcr_cli>"
                                          CDCR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${t} cdcr_cli)
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
endforeach()

# Allocation counting interposes malloc, which the sanitizers own: only in plain builds.
if(NOT CDCR_SANITIZE)
  add_executable(cdcr_alloc_tests dynamics/no_allocation_test.cpp)
  target_link_libraries(cdcr_alloc_tests PRIVATE cdcr GTest::gtest_main)
  target_include_directories(cdcr_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(cdcr_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

# The Python module's tests (pytest from Debian, tests/python), against this build's
# module and CLI. Not in sanitizer builds (the module is not built there).
# One ctest per test file (python.<file>), so that ctest -j runs them side by side.
if(CDCR_WITH_PYTHON)
  file(GLOB cdcr_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(f IN LISTS cdcr_python_tests)
    get_filename_component(n ${f} NAME_WE)
    string(REGEX REPLACE "^test_" "" n ${n})
    add_test(NAME python.${n}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${n} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CDCR_PYTHON_DIR};CDCR_CLI=$<TARGET_FILE:cdcr_cli>;CDCR_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg"
      TIMEOUT 300)
  endforeach()
endif()

# The mutation list (tests/mutants.txt) stays honest as the code moves: every mutant's original
# text is in its file exactly once (scripts/mutate.py --check; no build, a second).
if(CDCR_WITH_PYTHON)
  add_test(NAME mutants.list_matches_the_sources COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mutate.py --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The 3D viewer in headless Chromium (node's test runner, playwright-core from
# viewer/node_modules, Debian's chromium): pages made by `cdcr view` from runs of every kind.
if(CDCR_WITH_PYTHON AND CDCR_WITH_VIEWER)
  find_program(CDCR_CHROMIUM chromium)
  if(NOT CDCR_CHROMIUM)
    set(CDCR_CHROMIUM /usr/bin/chromium)  # the test then fails and says so: scripts/install-deps.sh installs it
  endif()
  add_test(NAME viewer.browser COMMAND ${CDCR_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.test.mjs)
  set_tests_properties(viewer.browser PROPERTIES
    ENVIRONMENT "CDCR_CLI=$<TARGET_FILE:cdcr_cli>;CDCR_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDCR_CHROMIUM=${CDCR_CHROMIUM}"
    TIMEOUT 180)
endif()

# The installed tree: a C++ consumer of cdcr::core and the installed Python package.
if(NOT CDCR_SANITIZE)
  add_subdirectory(install)
endif()

# Eigen's configuration in files that include cdcr (include/cdcr/eigen_abi.hpp): compiled for
# AVX2 without the package's definitions is a compile error naming the fix, with them it compiles.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  get_target_property(eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(eigen_abi_compile ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -mavx2 -I${PROJECT_SOURCE_DIR}/include
                        -I${PROJECT_BINARY_DIR}/include -I${eigen_include})
  add_test(NAME eigen_abi.mismatch_is_a_compile_error COMMAND ${eigen_abi_compile} ${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_abi_check.cpp)
  set_tests_properties(eigen_abi.mismatch_is_a_compile_error PROPERTIES
                       PASS_REGULAR_EXPRESSION "cdcr: this file's Eigen configuration differs from the library's")
  add_test(NAME eigen_abi.package_definitions_compile
           COMMAND ${eigen_abi_compile} -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16
                   ${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_abi_check.cpp)
endif()
