# The HTTP server (cpp-httplib) and, linked here because only the server and its tests and
# benchmarks use them, the off-screen renderer's libraries (engine/render/: OSMesa, libturbojpeg).
# libEGL is deliberately not linked: MuJoCo's GL loader would pick EGL over OSMesa.
file(GLOB_RECURSE WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_library(set_web STATIC ${WEB_SOURCES})
target_include_directories(set_web PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_web PUBLIC set_engine PkgConfig::HTTPLIB PkgConfig::OSMESA PkgConfig::TURBOJPEG)
