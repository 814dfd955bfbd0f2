# psplab_app: everything the `psplab` binary does besides main(): JSON, files, CLI commands,
# the live session (live/) and the HTTP/WebSocket server (net/; Boost.Beast is header-only,
# compiled only in net/http_server.cpp and net/ws_session.cpp).
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB PSPLAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# the live session (simulation thread, commands, ring buffers): server/live/
file(GLOB PSPLAB_LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/live/*.cpp)
list(APPEND PSPLAB_APP_SOURCES ${PSPLAB_LIVE_SOURCES})
file(GLOB PSPLAB_NET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net/*.cpp)
list(REMOVE_ITEM PSPLAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The OpenAPI document (net/openapi.json) compiled in as a string; editing the JSON re-runs CMake.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/net/openapi.json PSPLAB_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net/openapi.json)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/net/openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)
add_library(psplab_app STATIC ${PSPLAB_APP_SOURCES} ${PSPLAB_NET_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
target_include_directories(psplab_app PUBLIC ${PROJECT_SOURCE_DIR})
# MuJoCo (Debian's libmujoco-dev) for the dynamics cross-check. Found by hand: the package's CMake
# config names /usr/include/libqhull_r, which no package of Debian 12 installs.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
target_include_directories(psplab_app SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(psplab_app PRIVATE PSPLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(psplab_app PUBLIC psplab_engine nlohmann_json::nlohmann_json Boost::headers Threads::Threads ${MUJOCO_LIBRARY}
                      PRIVATE psplab_warnings)
# The repository's web/ folder, the default of `psplab serve --web` when the binary is not in a build tree.
target_compile_definitions(psplab_app PRIVATE PSPLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(psplab main.cpp)
target_link_libraries(psplab PRIVATE psplab_app psplab_warnings)
