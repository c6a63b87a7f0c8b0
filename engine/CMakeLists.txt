# The simulated robot and its policy. MuJoCo, Eigen, estimator/ interfaces.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(set_engine STATIC ${ENGINE_SOURCES})
target_include_directories(set_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_engine PUBLIC set_estimator mujoco_lib Eigen3::Eigen)
# The evaluation report's PNG figures (engine/evaluation/plots.cpp).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(set_engine PRIVATE PkgConfig::CAIRO)
