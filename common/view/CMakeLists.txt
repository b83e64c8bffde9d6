# The live view: a Foxglove WebSocket server (Boost.Beast, header-only from libboost-dev) fed
# from ftwire's DDS topics, and the web page it can serve (web/, three.js from npm at build time).
ftwire_add_library(view
  SOURCES src/foxglove_protocol.cpp src/foxglove_server.cpp src/scene_json.cpp src/live_view.cpp
  DEPS ftwire::dds nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads)
target_include_directories(ftwire_view PRIVATE ${CMAKE_BINARY_DIR}/generated)
ftwire_tsan_fence_warning(ftwire_view)  # Boost.Asio's fences under TSan (cmake/FtwireHelpers.cmake)

# The page, beside the binaries as it is installed (bin/../share/ftwire/web): index.html and
# view.js from web/, three.js (and its OrbitControls) from npm into vendor/ at build time.
set(FTWIRE_WEB_DIR ${CMAKE_BINARY_DIR}/share/ftwire/web CACHE INTERNAL "the live-view page in the build tree")
set(_web ${CMAKE_CURRENT_SOURCE_DIR}/web)
ftwire_npm_packages(_stamp PACKAGE_JSON ${_web}/package.json NPM_DIR ${CMAKE_BINARY_DIR}/npm/web
  OUT ${FTWIRE_WEB_DIR}/vendor
  FILES "three/build/three.module.js@three.module.js,three/examples/jsm/controls/OrbitControls.js@addons/controls/OrbitControls.js"
  COMMENT "three.js for the live-view page")
add_custom_command(OUTPUT ${FTWIRE_WEB_DIR}/index.html ${FTWIRE_WEB_DIR}/view.js
  COMMAND ${CMAKE_COMMAND} -E copy ${_web}/index.html ${_web}/view.js ${FTWIRE_WEB_DIR}/
  DEPENDS ${_web}/index.html ${_web}/view.js)
add_custom_target(ftwire_view_web ALL
  DEPENDS ${_stamp} ${FTWIRE_WEB_DIR}/index.html ${FTWIRE_WEB_DIR}/view.js)
install(DIRECTORY ${FTWIRE_WEB_DIR}/ DESTINATION share/ftwire/web PATTERN "npm.stamp" EXCLUDE)
