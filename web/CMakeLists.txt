# The HTTP server (cpp-httplib) over the live layer's session.
file(GLOB_RECURSE WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(set_web STATIC ${WEB_SOURCES})
target_include_directories(set_web PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_web PUBLIC set_live PkgConfig::HTTPLIB)
