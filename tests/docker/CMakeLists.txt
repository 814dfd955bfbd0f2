# The Docker image's runtime stage without a Docker engine: scripts/stage-runtime.sh copies the
# runtime files into a temporary folder and the test runs them as a non-root user (node --test).
find_program(PSPLAB_NODE node)
if(PSPLAB_NODE)
  add_test(NAME docker.runtime_stage COMMAND ${PSPLAB_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/runtime_stage.test.js
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
else()
  add_test(NAME docker.runtime_stage COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(docker.runtime_stage PROPERTIES TIMEOUT 300 ENVIRONMENT "PSPLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
