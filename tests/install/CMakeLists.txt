# The installed package as a user gets it: `cmake --install` of this build into a fresh
# prefix that is a virtual environment of the module's interpreter (so that the package
# lands in that interpreter's own site directory), then
#   install.consumer  a C++ project outside the tree: find_package(cdcr COMPONENTS core),
#                     configured, built and run against the prefix (consumer/);
#   install.consumer_native  the same project compiled with -march=native (AVX, AVX-512 on
#                     most machines): the package's Eigen settings keep it compatible;
#   install.python    `import cdcr` there with no PYTHONPATH; the package, the installed
#                     `cdcr --version` and this project agree on the version.
# Not in sanitizer builds: an instrumented static library needs the sanitizer runtime in
# every consumer.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer/baseline)
set(consumer_native_build ${CMAKE_CURRENT_BINARY_DIR}/consumer/native)
set(python_for_venv "")
if(CDCR_WITH_PYTHON)
  set(python_for_venv ${Python_EXECUTABLE})
endif()
add_test(NAME install.tree
         COMMAND ${CMAKE_COMMAND} -DPREFIX=${prefix} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DCLEAN=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DPYTHON=${python_for_venv} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.cmake)
set_tests_properties(install.tree PROPERTIES FIXTURES_SETUP cdcr_installed TIMEOUT 300)

add_test(NAME install.consumer
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${consumer_build}
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command ${consumer_build}/consumer)
set_tests_properties(install.consumer PROPERTIES FIXTURES_REQUIRED cdcr_installed TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "consumer: cdcr ${PROJECT_VERSION}, .*: ok")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME install.consumer_native
           COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${consumer_native_build}
                   --build-generator ${CMAKE_GENERATOR}
                   --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                                   -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_CXX_FLAGS=-march=native
                   --test-command ${consumer_native_build}/consumer)
  set_tests_properties(install.consumer_native PROPERTIES FIXTURES_REQUIRED cdcr_installed TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "consumer: cdcr ${PROJECT_VERSION}, .*: ok")
endif()

# examples/cpp, the README's C++ entry, built against the same prefix and run on Fig. 15a.
set(example_build ${CMAKE_CURRENT_BINARY_DIR}/consumer/example_cpp)
add_test(NAME install.example_cpp
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples/cpp ${example_build}
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 --test-command ${example_build}/cdcr_example ${PROJECT_SOURCE_DIR}/examples/paper/fig15a_module1.yaml
                                --set duration=0.5)
set_tests_properties(install.example_cpp PROPERTIES FIXTURES_REQUIRED cdcr_installed TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "nominal: ITAE [0-9.e+-]+ rad s\\^2.*\nsofter: ITAE [0-9.e+-]+ rad s\\^2")

if(CDCR_WITH_PYTHON)
  add_test(NAME install.python
           COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH
                   ${prefix}/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/installed_python.py ${prefix} ${PROJECT_VERSION})
  set_tests_properties(install.python PROPERTIES FIXTURES_REQUIRED cdcr_installed TIMEOUT 120
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
