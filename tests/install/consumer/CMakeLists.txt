# A project outside the tree that uses the installed package's dynamics alone: it must find
# cdcr::core with nothing of the files or tuning components (tests/install/CMakeLists.txt
# configures, builds and runs it against a fresh `cmake --install`).
cmake_minimum_required(VERSION 3.20)
project(cdcr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cdcr 0.1 REQUIRED COMPONENTS core)

# Asking for the core defines the core and finds its dependencies only.
foreach(t cdcr::io cdcr::tuning cdcr::cdcr yaml-cpp nlohmann_json::nlohmann_json Pagmo::pagmo TBB::tbb)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(cdcr COMPONENTS core) defined ${t}")
  endif()
endforeach()
# No installed public header includes a header of the files' or the tuning's dependencies.
get_target_property(include_dirs cdcr::core INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir ${include_dirs})
  file(GLOB_RECURSE headers ${dir}/cdcr/*.hpp)
  foreach(h ${headers})
    file(STRINGS ${h} hits REGEX "^#include *[<\"](yaml-cpp|nlohmann|pagmo|tbb|oneapi)/")
    if(hits)
      message(FATAL_ERROR "${h} exposes a dependency: ${hits}")
    endif()
  endforeach()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cdcr::core)
target_compile_definitions(consumer PRIVATE CDCR_PACKAGE_VERSION="${cdcr_VERSION}")
