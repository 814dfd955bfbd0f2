# psplab_engine: the robot model, controllers, trajectories and closed-loop simulation.
# No I/O, threads or JSON here (see README). Sources are picked up by glob so that adding a
# file needs no edit here; CONFIGURE_DEPENDS makes the build notice new files.
file(GLOB_RECURSE PSPLAB_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(psplab_engine STATIC ${PSPLAB_ENGINE_SOURCES})
target_include_directories(psplab_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(psplab_engine PUBLIC Eigen3::Eigen PRIVATE psplab_warnings)
