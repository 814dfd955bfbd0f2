# The Docker image's runtime stage without a Docker engine: scripts/stage-runtime.sh copies the
# runtime files into a temporary folder and runtime_stage.test.js runs them as a non-root user.
psplab_node_tests(docker ${CMAKE_CURRENT_SOURCE_DIR})
