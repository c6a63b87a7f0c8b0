file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(set-inspector ${APP_SOURCES})
target_link_libraries(set-inspector PRIVATE set_web set_lab)
