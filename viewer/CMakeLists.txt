# The 3D viewer's page script: viewer/src/*.js and the parts of three.js it uses (npm
# packages in viewer/node_modules, installed by scripts/install-deps.sh) bundled by esbuild
# into ${CDCR_PYTHON_DIR}/cdcr/viewer.js, which `cdcr view` inlines into every HTML file.
find_program(CDCR_NODE NAMES node nodejs)
set(viewer_modules ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
if(CDCR_NODE AND EXISTS ${viewer_modules}/three/package.json AND EXISTS ${viewer_modules}/esbuild/package.json)
  file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  set(bundle ${CDCR_PYTHON_DIR}/cdcr/viewer.js)
  add_custom_command(OUTPUT ${bundle}
    COMMAND ${CDCR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${bundle}
    DEPENDS ${viewer_sources} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "The viewer's page script (esbuild: viewer/src and three.js)"
    VERBATIM)
  add_custom_target(cdcr_viewer_bundle ALL DEPENDS ${bundle})
  set(CDCR_WITH_VIEWER ON PARENT_SCOPE)
  set(CDCR_NODE ${CDCR_NODE} PARENT_SCOPE)
else()
  message(WARNING "cdcr: no node or no viewer/node_modules (scripts/install-deps.sh installs them): `cdcr view` is not built")
  set(CDCR_WITH_VIEWER OFF PARENT_SCOPE)
endif()
