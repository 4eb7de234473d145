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

# ccache, when installed (scripts/install-deps.sh installs it), makes rebuilds and fresh
# clones cheap; CCACHE_BASEDIR lets checkouts at different paths share the cache.
find_program(CDCR_CCACHE ccache)
if(CDCR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CDCR_CCACHE})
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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Pagmo REQUIRED)   # PSO, CMA-ES, DE, NSGA-II (controller tuning)
find_package(TBB REQUIRED)     # pagmo's thread_bfe runs on TBB; we cap its thread count

# --- the library -----------------------------------------------------------------------
add_library(cdcr
  src/model/robot.cpp
  src/model/data.cpp
  src/model/presets.cpp
  src/kinematics/kinematics.cpp
  src/kinematics/inverse_kinematics.cpp
  src/dynamics/dynamics.cpp
  src/models/pcc.cpp
  src/plant/plant.cpp
  src/dynamics/modes.cpp
  src/integration/integrator.cpp
  src/simulation/inputs.cpp
  src/simulation/simulate.cpp
  src/statics/equilibrium.cpp
  src/verification/verification.cpp
  src/calibration/calibration.cpp
  src/control/allocation.cpp
  src/control/controller.cpp
  src/control/fractional.cpp
  src/control/sampled_controller.cpp
  src/control/continuous_controller.cpp
  src/simulation/closed_loop.cpp
  src/simulation/metrics.cpp
  src/simulation/comparison.cpp
  src/trajectory/trajectory.cpp
  src/trajectory/tracking.cpp
  src/io/robot_yaml.cpp
  src/io/scenario_yaml.cpp
  src/io/files.cpp
  src/io/results.cpp
  src/io/comparison.cpp
  src/io/status.cpp
  src/tuning/optimizer.cpp
  src/tuning/tuning.cpp
  src/io/tuning_yaml.cpp
  src/io/track_file.cpp
  src/io/geometry_json.cpp
)
# Boost 1.74's uBLAS (used by odeint's Rosenbrock stepper) does not compile as C++20
# (std::allocator::construct was removed); this one file is C++17, its interface is plain.
set_source_files_properties(src/integration/integrator.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_include_directories(cdcr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cdcr PUBLIC Eigen3::Eigen fmt::fmt PRIVATE yaml-cpp nlohmann_json::nlohmann_json Pagmo::pagmo TBB::tbb)
# The Python extension links the static library into a shared object.
set_target_properties(cdcr PROPERTIES POSITION_INDEPENDENT_CODE ON)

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
  apps/cdcr/cli_util.cpp
  apps/cdcr/cmd_eval.cpp
  apps/cdcr/cmd_info.cpp
  apps/cdcr/cmd_simulate.cpp
  apps/cdcr/cmd_static.cpp
  apps/cdcr/cmd_calibrate.cpp
  apps/cdcr/cmd_compare.cpp
  apps/cdcr/cmd_tune.cpp
  apps/cdcr/cmd_plot.cpp
  apps/cdcr/cmd_track.cpp
  apps/cdcr/cmd_verify.cpp
  apps/cdcr/cmd_view.cpp
)
set_target_properties(cdcr_cli PROPERTIES OUTPUT_NAME cdcr)
target_link_libraries(cdcr_cli PRIVATE cdcr CLI11::CLI11 nlohmann_json::nlohmann_json)

if(CDCR_WITH_PYTHON)
  add_subdirectory(python)
  add_subdirectory(viewer)   # `cdcr view`: the page script (needs node and viewer/node_modules)
  # `cdcr plot` runs `python -m cdcr.plot` from this build's python folder.
  target_compile_definitions(cdcr_cli PRIVATE CDCR_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
                                              CDCR_PYTHON_DIR="${CDCR_PYTHON_DIR}")
endif()

if(CDCR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDCR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
