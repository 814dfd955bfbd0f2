# psplab_app: everything the `psplab` binary does besides main(): JSON, files, CLI commands.
file(GLOB PSPLAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PSPLAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(psplab_app STATIC ${PSPLAB_APP_SOURCES})
target_include_directories(psplab_app PUBLIC ${PROJECT_SOURCE_DIR})
# MuJoCo (Debian's libmujoco-dev) for the dynamics cross-check. Found by hand: the package's CMake
# config names /usr/include/libqhull_r, which no package of Debian 12 installs.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
target_include_directories(psplab_app SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(psplab_app PRIVATE PSPLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(psplab_app PUBLIC psplab_engine nlohmann_json::nlohmann_json Threads::Threads ${MUJOCO_LIBRARY}
                      PRIVATE psplab_warnings)

add_executable(psplab main.cpp)
target_link_libraries(psplab PRIVATE psplab_app psplab_warnings)
