# Estimators behind one interface. Eigen and nlohmann-json only: no MuJoCo here.
file(GLOB_RECURSE ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(set_estimator STATIC ${ESTIMATOR_SOURCES})
target_include_directories(set_estimator PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_estimator PUBLIC set_common Eigen3::Eigen)
target_compile_options(set_estimator PRIVATE -O3 -march=x86-64-v2)
