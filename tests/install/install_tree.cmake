# cmake -DPREFIX=... -DBUILD_DIR=... [-DCLEAN=dir] [-DPYTHON=interpreter] -P install_tree.cmake
# A fresh PREFIX (a virtual environment of PYTHON when given, seeing the system's packages
# such as numpy), then `cmake --install BUILD_DIR --prefix PREFIX`. CLEAN: a folder to remove
# first (the consumer's build, so that it starts from nothing too).
file(REMOVE_RECURSE ${PREFIX} ${CLEAN})
if(PYTHON)
  execute_process(COMMAND ${PYTHON} -m venv --without-pip --system-site-packages ${PREFIX} COMMAND_ERROR_IS_FATAL ANY)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)
