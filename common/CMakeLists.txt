# Lowest layer: config reading, seeds, paths, threads, queues, progress bars, provenance, lists.
# No MuJoCo, no Eigen.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(set_common STATIC ${COMMON_SOURCES})
target_include_directories(set_common PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_common PUBLIC nlohmann_json::nlohmann_json)
find_package(Threads REQUIRED)
target_link_libraries(set_common PUBLIC Threads::Threads)
