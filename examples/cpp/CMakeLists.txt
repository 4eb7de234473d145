# A C++ program on the installed cdcr: load a robot file and a closed-loop scenario file,
# change the robot, simulate, and print the metrics of both runs.
#   cmake --install build --prefix PREFIX
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-example
#   build-example/cdcr_example examples/paper/fig15a_module1.yaml
# cdcr::io (robot and scenario files) brings cdcr::core; it needs yaml-cpp and nlohmann-json
# only as the package finds them (no header of theirs is included here). Tuning would be
# cdcr::tuning (pagmo2, TBB). The package also sets the Eigen definitions this program must
# be compiled with (docs/install.md), whatever -march it is given.
cmake_minimum_required(VERSION 3.20)
project(cdcr_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cdcr 0.1 REQUIRED COMPONENTS io)

add_executable(cdcr_example main.cpp)
target_link_libraries(cdcr_example PRIVATE cdcr::io)
