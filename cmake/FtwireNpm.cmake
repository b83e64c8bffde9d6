# cmake -P script: `npm install` of a package.json into NPM_DIR (at build time; the npm registry
# is reachable in CI), then copies FILES (paths relative to NPM_DIR/node_modules, "src@dest" pairs separated by commas
# with dest relative to OUT) and writes STAMP. When npm is missing or fails the build goes on:
# STAMP says "missing: <reason>" and whatever needs the packages skips with that reason.
# Delete NPM_DIR to fetch again.
file(MAKE_DIRECTORY ${NPM_DIR})
configure_file(${PACKAGE_JSON} ${NPM_DIR}/package.json COPYONLY)
set(reason "")
if(NOT NPM OR NOT EXISTS "${NPM}")
  set(reason "npm not found (install Debian's npm, see deploy/install-deps.sh)")
else()
  execute_process(COMMAND ${NPM} install --no-audit --no-fund --loglevel=error --no-package-lock
                  WORKING_DIRECTORY ${NPM_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 600)
  if(NOT rc EQUAL 0)
    string(STRIP "${err}" err)
    string(REGEX REPLACE "\n.*" "" err "${err}")
    set(reason "npm install failed in ${NPM_DIR}: ${err}")
  endif()
endif()
if(reason STREQUAL "")
  string(REPLACE "," ";" FILES "${FILES}")  # pairs separated by commas
  foreach(pair ${FILES})
    string(REPLACE "@" ";" parts "${pair}")
    list(GET parts 0 src)
    list(GET parts 1 dest)
    if(NOT EXISTS ${NPM_DIR}/node_modules/${src})
      set(reason "npm package file ${src} not found in ${NPM_DIR}/node_modules")
      break()
    endif()
    configure_file(${NPM_DIR}/node_modules/${src} ${OUT}/${dest} COPYONLY)
  endforeach()
endif()
if(reason STREQUAL "")
  file(WRITE ${STAMP} "ok\n")
else()
  message(WARNING "${reason}")
  file(WRITE ${STAMP} "missing: ${reason}\n")
endif()
