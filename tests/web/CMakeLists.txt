# Browser tests of the dashboard: one ctest test per tests/web/*.test.js (node --test), each file
# with its own `psplab serve` and a headless Debian chromium (scripts/install-deps.sh
# --with-browser; npm packages by scripts/npm-ci.sh tests/api tests/web). One chromium at a time
# (RESOURCE_LOCK) so that the tests stay calm on a 2-core machine. Screenshots: build/test-artifacts/web/.
find_program(PSPLAB_NODE node)
file(GLOB PSPLAB_WEB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.test.js)
foreach(file ${PSPLAB_WEB_TESTS})
  get_filename_component(name ${file} NAME)
  string(REGEX REPLACE "\\.test\\.js$" "" name ${name})
  if(PSPLAB_NODE)
    add_test(NAME web.${name} COMMAND ${PSPLAB_NODE} --test ${file} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  else()  # fail loudly rather than skip: scripts/install-deps.sh installs Node.js
    add_test(NAME web.${name} COMMAND ${CMAKE_COMMAND} -E false)
  endif()
  set_tests_properties(web.${name} PROPERTIES TIMEOUT 600 RESOURCE_LOCK chromium
    ENVIRONMENT "PSPLAB_BINARY=$<TARGET_FILE:psplab>;PSPLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
