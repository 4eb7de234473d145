cmake_minimum_required(VERSION 3.20)
project(cdcr VERSION 0.1.0 DESCRIPTION "Cable-driven continuum robots: models, simulation, control" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CDCR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CDCR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CDCR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDCR_BUILD_PYTHON "Build the Python module cdcr (pybind11) into build/python/cdcr" ON)
option(CDCR_UNITY_BUILD "Compile the library, CLI, Python bindings and tests as a few unity translation units" ON)
option(CDCR_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (needs clang; make fuzz)" OFF)

# ccache, when installed (scripts/install-deps.sh installs it), makes rebuilds and fresh
# clones cheap; CCACHE_BASEDIR lets checkouts at different paths share the cache.
find_program(CDCR_CCACHE ccache)
if(CDCR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CDCR_CCACHE})
endif()
# Fresh builds: the library, the command line, the Python bindings and the tests each
# compile as a few unity translation units (their files include the same heavy headers:
# Eigen, fmt, CLI11, pybind11, GoogleTest, which are then parsed and instantiated once per
# batch instead of once per file). A file whose internal names collide with another's opts
# out with the source property SKIP_UNITY_BUILD_INCLUSION; -DCDCR_UNITY_BUILD=OFF compiles
# every file on its own.
set(CDCR_UNITY_BATCH 8)
# No link-time optimisation unless asked for (-DCMAKE_INTERPROCEDURAL_OPTIMIZATION=ON): the
# Python module's LTO link runs serially at the end of the build.
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

# No -march=native: results must be bit-identical across machines of this kind.
add_compile_options(-Wall -Wextra -Wpedantic)
if(CDCR_SANITIZE)
  # Eigen assumes glibc's malloc is not 16-byte aligned under ASan and switches to its own
  # aligned allocator, while libpagmo (built without ASan) frees its Eigen members with
  # plain free(): a false heap-buffer-overflow in pagmo::cmaes. ASan's malloc is 16-byte
  # aligned on x86-64, so keep Eigen's usual (matching) choice.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only parts: Odeint and its uBLAS
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Pagmo REQUIRED)   # PSO, CMA-ES, DE, NSGA-II (controller tuning)
find_package(TBB REQUIRED)     # pagmo's thread_bfe runs on TBB; we cap its thread count

# The version is project()'s above and nowhere else: cdcr/version.hpp (the library, the
# CLI's --version, the Python module's __version__) and the CMake package take it from here.
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/cdcr/version.hpp @ONLY)

# --- the library: three components and an umbrella ---------------------------------------
# cdcr::core: the robot, kinematics, dynamics, models and plants, integration, simulation,
# control, statics, verification, trajectories and calibration, on Eigen, Boost (Odeint)
# and fmt only.
add_library(cdcr_core
  src/model/robot.cpp
  src/model/cable_route.cpp
  src/model/data.cpp
  src/model/presets.cpp
  src/kinematics/kinematics.cpp
  src/kinematics/inverse_kinematics.cpp
  src/dynamics/dynamics.cpp
  src/models/pcc.cpp
  src/models/cosserat.cpp
  src/models/strain_rod.cpp
  src/plant/plant.cpp
  src/dynamics/modes.cpp
  src/integration/integrator.cpp
  src/simulation/inputs.cpp
  src/simulation/simulate.cpp
  src/simulation/closed_loop.cpp
  src/simulation/metrics.cpp
  src/statics/equilibrium.cpp
  src/verification/verification.cpp
  src/calibration/calibration.cpp
  src/control/allocation.cpp
  src/control/controller.cpp
  src/control/fractional.cpp
  src/control/sampled_controller.cpp
  src/control/continuous_controller.cpp
  src/simulation/comparison.cpp
  src/trajectory/trajectory.cpp
  src/trajectory/tracking.cpp
  src/model/limits.cpp
  src/kinematics/model_range.cpp
)
target_link_libraries(cdcr_core PUBLIC Eigen3::Eigen fmt::fmt PRIVATE Boost::headers)
# Eigen's ABI for the installed package's consumers (include/cdcr/eigen_abi.hpp checks it):
# 16-byte alignment and plain malloc, as the library and libpagmo are built, whatever the
# consumer's -march; so Eigen's own SIMD is off in the consumer's files. A target compiled
# with the library's flags may keep it: set_target_properties(app PROPERTIES CDCR_EIGEN_VECTORIZE ON).
target_compile_definitions(cdcr_core INTERFACE $<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=16>
                                               $<INSTALL_INTERFACE:EIGEN_MAX_STATIC_ALIGN_BYTES=16>
                                               $<INSTALL_INTERFACE:$<$<NOT:$<BOOL:$<TARGET_PROPERTY:CDCR_EIGEN_VECTORIZE>>>:EIGEN_DONT_VECTORIZE>>)
# Boost 1.74's uBLAS (used by odeint's Rosenbrock stepper) does not compile as C++20
# (std::allocator::construct was removed); this one file is C++17, its interface is plain.
set_source_files_properties(src/integration/integrator.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17" SKIP_UNITY_BUILD_INCLUSION ON)

# cdcr::io: robot, scenario, comparison and track files in, result files out; yaml-cpp and
# nlohmann-json stay inside (no public header includes them).
add_library(cdcr_io
  src/io/robot_yaml.cpp
  src/io/scenario_yaml.cpp
  src/io/files.cpp
  src/io/results.cpp
  src/io/comparison.cpp
  src/io/track_file.cpp
  src/io/status.cpp
  src/io/geometry_json.cpp
  src/io/input_file.cpp
  src/io/number.cpp
  src/io/output_dir.cpp
  src/io/provenance.cpp
  src/io/rerun.cpp
  src/io/campaign.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp
)
target_link_libraries(cdcr_io PUBLIC cdcr_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::headers)
# provenance.json's build facts: the source revision (and whether the tree had changes) at
# every build, into one generated file compiled alone, so that a new commit rebuilds only it.
if(NOT CMAKE_BUILD_TYPE)
  set(cdcr_build_type "none")
else()
  set(cdcr_build_type "${CMAKE_BUILD_TYPE}")
endif()
add_custom_target(cdcr_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp
          -DVERSION=${PROJECT_VERSION} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -DBUILD_TYPE=${cdcr_build_type} -DYAML_CPP_VERSION=${yaml-cpp_VERSION} -DPAGMO_VERSION=${Pagmo_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp
  COMMENT "cdcr: source revision for provenance.json" VERBATIM)
add_dependencies(cdcr_io cdcr_build_info)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp PROPERTIES GENERATED ON SKIP_UNITY_BUILD_INCLUSION ON)

# cdcr::tuning: controller tuning on pagmo2 and TBB, with its files.
add_library(cdcr_tuning
  src/tuning/optimizer.cpp
  src/tuning/tuning.cpp
  src/io/tuning_yaml.cpp
)
target_link_libraries(cdcr_tuning PUBLIC cdcr_io PRIVATE yaml-cpp nlohmann_json::nlohmann_json Pagmo::pagmo TBB::tbb)

# cdcr::cdcr: everything.
add_library(cdcr INTERFACE)
target_link_libraries(cdcr INTERFACE cdcr_core cdcr_io cdcr_tuning)
add_library(cdcr::cdcr ALIAS cdcr)

foreach(component core io tuning)
  add_library(cdcr::${component} ALIAS cdcr_${component})
  target_include_directories(cdcr_${component} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Static by default (-DBUILD_SHARED_LIBS=ON for shared ones); position independent, as
  # the Python extension links them into a shared object.
  set_target_properties(cdcr_${component} PROPERTIES EXPORT_NAME ${component} POSITION_INDEPENDENT_CODE ON)
  if(CDCR_UNITY_BUILD)
    set_target_properties(cdcr_${component} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CDCR_UNITY_BATCH})
  endif()
endforeach()

# The Python module is not built under the sanitizers (an ASan-instrumented extension
# cannot be loaded into an uninstrumented interpreter).
if(CDCR_BUILD_PYTHON AND CDCR_SANITIZE)
  message(STATUS "cdcr: CDCR_SANITIZE=ON, the Python module is not built")
  set(CDCR_WITH_PYTHON OFF)
elseif(CDCR_BUILD_PYTHON)
  set(CDCR_WITH_PYTHON ON)
else()
  set(CDCR_WITH_PYTHON OFF)
endif()

# --- the command line (thin: parsing and printing only) --------------------------------
add_executable(cdcr_cli
  apps/cdcr/main.cpp
  apps/cdcr/app.cpp
  apps/cdcr/cli_util.cpp
  apps/cdcr/cmd_eval.cpp
  apps/cdcr/cmd_info.cpp
  apps/cdcr/cmd_simulate.cpp
  apps/cdcr/cmd_static.cpp
  apps/cdcr/cmd_calibrate.cpp
  apps/cdcr/cmd_compare.cpp
  apps/cdcr/cmd_tune_launch.cpp
  apps/cdcr/cmd_plot.cpp
  apps/cdcr/cmd_track.cpp
  apps/cdcr/signals.cpp
  apps/cdcr/cmd_verify.cpp
  apps/cdcr/cmd_view.cpp
  apps/cdcr/cmd_rerun.cpp
  apps/cdcr/cmd_campaign.cpp
)
set_target_properties(cdcr_cli PROPERTIES OUTPUT_NAME cdcr)
if(CDCR_UNITY_BUILD)
  set_target_properties(cdcr_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CDCR_UNITY_BATCH})
endif()
target_link_libraries(cdcr_cli PRIVATE cdcr_core cdcr_io CLI11::CLI11 nlohmann_json::nlohmann_json)
# `cdcr tune` runs cdcr-tune next to it: only that executable loads pagmo2 and TBB (whose
# start-up costs every other command tens of milliseconds and tens of MiB).
add_executable(cdcr_tune_cli apps/cdcr/tune_main.cpp apps/cdcr/app.cpp apps/cdcr/cli_util.cpp apps/cdcr/signals.cpp
  apps/cdcr/cmd_tune.cpp apps/cdcr/cmd_campaign.cpp)
set_target_properties(cdcr_tune_cli PROPERTIES OUTPUT_NAME cdcr-tune)
if(CDCR_UNITY_BUILD)  # its six sources as one translation unit: the heavy headers parsed once
  set_target_properties(cdcr_tune_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CDCR_UNITY_BATCH})
endif()
target_link_libraries(cdcr_tune_cli PRIVATE cdcr_tuning CLI11::CLI11)
add_dependencies(cdcr_cli cdcr_tune_cli)

if(CDCR_WITH_PYTHON)
  add_subdirectory(python)
  add_subdirectory(viewer)   # `cdcr view`: the page script (needs node and viewer/node_modules)
  # `cdcr plot` and `cdcr view` run `python -m cdcr.<module>`, from a build tree with the
  # build's package.
  file(RELATIVE_PATH python_dir_from_exe ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CDCR_PYTHON_DIR})
  target_compile_definitions(cdcr_cli PRIVATE CDCR_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
                                              CDCR_PYTHON_DIR_FROM_EXE="${python_dir_from_exe}")
endif()

if(CDCR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDCR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# --- install and export --------------------------------------------------------------------
# `cmake --install build [--prefix P]`: headers, the component libraries with one export
# set each (cdcr-<component>-targets.cmake), cdcrConfig.cmake and its version file, the
# `cdcr` executable, the Python package (python/CMakeLists.txt) and the license.
include(CMakePackageConfigHelpers)
set(CDCR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cdcr)
install(DIRECTORY include/cdcr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/cdcr/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cdcr)
foreach(component core io tuning)
  install(TARGETS cdcr_${component} EXPORT cdcr-${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT cdcr-${component} FILE cdcr-${component}-targets.cmake NAMESPACE cdcr:: DESTINATION ${CDCR_CMAKE_DIR})
endforeach()
install(TARGETS cdcr EXPORT cdcr-all)
install(EXPORT cdcr-all FILE cdcr-targets.cmake NAMESPACE cdcr:: DESTINATION ${CDCR_CMAKE_DIR})
configure_package_config_file(cmake/cdcrConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cdcrConfig.cmake
                              INSTALL_DESTINATION ${CDCR_CMAKE_DIR})
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cdcrConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cdcrConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cdcrConfigVersion.cmake
        DESTINATION ${CDCR_CMAKE_DIR})
install(TARGETS cdcr_cli cdcr_tune_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(CDCR_BUILD_FUZZERS OR CDCR_BUILD_TESTS)
  # libFuzzer targets, or (in a build with tests) the same harnesses replaying stored inputs.
  enable_testing()
  add_subdirectory(fuzz)
endif()
