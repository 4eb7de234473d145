# The Python module `cdcr`: a compiled extension `_cdcr` (pybind11, thin bindings of the
# library) and the pure-Python package python/cdcr/ (figures, 3D drawing), both assembled
# in ${CMAKE_BINARY_DIR}/python/cdcr so that PYTHONPATH=build/python imports it.
#
# Debian's interpreter, not whatever `python3` comes first on PATH: numpy, matplotlib and
# pytest are installed for /usr/bin/python3 (scripts/install-deps.sh).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(CDCR_PYTHON_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(pkg_dir ${CMAKE_BINARY_DIR}/python/cdcr)

# Docstrings have one source: the /// comments of the public headers, extracted at build
# time into cdcr_docstrings.hpp (macros CDCR_DOC_<Name> and CDCR_DOC_<Struct>_<field>).
file(GLOB_RECURSE cdcr_public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/cdcr/*.hpp)
set(doc_header ${CMAKE_CURRENT_BINARY_DIR}/generated/cdcr_docstrings.hpp)
add_custom_command(
  OUTPUT ${doc_header}
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_docstrings.py ${doc_header} ${cdcr_public_headers}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_docstrings.py ${cdcr_public_headers}
  COMMENT "Docstrings of the Python module from the headers' doc comments"
  VERBATIM)

pybind11_add_module(_cdcr
  src/module.cpp
  src/helpers.cpp
  src/bind_model.cpp
  src/bind_kinematics.cpp
  src/bind_dynamics.cpp
  src/bind_simulation.cpp
  src/bind_control.cpp
  src/bind_statics.cpp
  src/bind_trajectory.cpp
  src/bind_plant.cpp
  src/bind_campaign.cpp
  ${doc_header})
target_include_directories(_cdcr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(_cdcr PRIVATE cdcr_core cdcr_io)
# cdcr._tuning: the tuning bindings on their own, so that `import cdcr` does not load pagmo2
# and TBB (tens of milliseconds and MiB) until cdcr.tune or cdcr.evaluate_candidate runs.
pybind11_add_module(_tuning src/tuning_module.cpp src/bind_tuning.cpp src/bind_campaign.cpp src/helpers.cpp)
target_include_directories(_tuning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(_tuning PRIVATE cdcr_tuning)
set_target_properties(_tuning PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})
add_dependencies(_tuning _cdcr)  # after _cdcr, which generates the docstrings header
if(CDCR_UNITY_BUILD)
  set_target_properties(_cdcr PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${CDCR_UNITY_BATCH})
endif()
set_target_properties(_cdcr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})

# The pure-Python part, copied next to the extension (re-copied when a file changes).
file(GLOB cdcr_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cdcr/*.py)
set(py_outputs)
foreach(src ${cdcr_py_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${pkg_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${pkg_dir}/${name}
    DEPENDS ${src} VERBATIM)
  list(APPEND py_outputs ${pkg_dir}/${name})
endforeach()
add_custom_target(cdcr_python_files ALL DEPENDS ${py_outputs})
add_dependencies(_cdcr cdcr_python_files)
# `python` builds everything the package needs.
add_custom_target(python DEPENDS _cdcr _tuning cdcr_python_files)

# `cmake --install`: the package (the extension, the Python files and the viewer's script) into the interpreter's
# site directory under the installation prefix, found at install time so that
# `cmake --install build --prefix P` follows P (cmake/python_site_dir.py: Debian's
# /usr/local/lib/python3.X/dist-packages for /usr/local, <P>/lib/python3.X/site-packages
# for a virtual environment or ~/.local); CDCR_PYTHON_INSTALL_DIR overrides it.
set(CDCR_PYTHON_INSTALL_DIR "" CACHE PATH "Folder that receives the Python package cdcr/ on install (default: the site directory under the prefix)")
install(CODE "
  set(site \"${CDCR_PYTHON_INSTALL_DIR}\")
  if(NOT site)
    execute_process(COMMAND \"${Python_EXECUTABLE}\" \"${PROJECT_SOURCE_DIR}/cmake/python_site_dir.py\" \"\${CMAKE_INSTALL_PREFIX}\"
                    OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  elseif(NOT IS_ABSOLUTE \"\${site}\")
    set(site \"\${CMAKE_INSTALL_PREFIX}/\${site}\")
  endif()
  file(INSTALL DESTINATION \"\${site}/cdcr\" TYPE FILE FILES ${cdcr_py_sources})
  file(INSTALL DESTINATION \"\${site}/cdcr\" TYPE SHARED_LIBRARY FILES \"$<TARGET_FILE:_cdcr>\" \"$<TARGET_FILE:_tuning>\")
  if(EXISTS \"${pkg_dir}/viewer.js\")   # the viewer's page script, when this build made it
    file(INSTALL DESTINATION \"\${site}/cdcr\" TYPE FILE FILES \"${pkg_dir}/viewer.js\")
  endif()
")
