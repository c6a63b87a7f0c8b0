# The subcommands as a library (tests/app checks their flags) and the binary that dispatches to them.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(set_app STATIC ${APP_SOURCES})
target_link_libraries(set_app PUBLIC set_web set_lab)
add_executable(set-inspector main.cpp)
target_link_libraries(set-inspector PRIVATE set_app set_torch)
