# psplab_app: everything the `psplab` binary does besides main(): JSON, files, CLI commands.
file(GLOB PSPLAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# the live session (simulation thread, commands, ring buffers): server/live/
file(GLOB PSPLAB_LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/live/*.cpp)
list(APPEND PSPLAB_APP_SOURCES ${PSPLAB_LIVE_SOURCES})
find_package(Threads REQUIRED)
list(REMOVE_ITEM PSPLAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(psplab_app STATIC ${PSPLAB_APP_SOURCES})
target_include_directories(psplab_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(psplab_app PUBLIC psplab_engine nlohmann_json::nlohmann_json Threads::Threads PRIVATE psplab_warnings)

add_executable(psplab main.cpp)
target_link_libraries(psplab PRIVATE psplab_app psplab_warnings)
