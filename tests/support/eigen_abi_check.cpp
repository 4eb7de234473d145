// Compiled (not linked) by the ctest entries eigen_abi.*: a file that includes a cdcr header
// under a given Eigen configuration. With -mavx2 and nothing else it must fail to compile
// with include/cdcr/eigen_abi.hpp's message; with the CMake package's definitions it compiles.
#include "cdcr/model/robot.hpp"

int main() { return cdcr::Robot{}.modules.empty() ? 0 : 1; }
