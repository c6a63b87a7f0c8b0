# Estimators behind one interface. Eigen and nlohmann-json only: no MuJoCo here.
file(GLOB_RECURSE ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(set_estimator STATIC ${ESTIMATOR_SOURCES})
target_include_directories(set_estimator PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_estimator PUBLIC set_common Eigen3::Eigen)
target_compile_options(set_estimator PRIVATE -O3 -march=x86-64-v2)
# The one file with AVX2 + FMA code (kernels_avx2.h): dispatched at run time, so the library
# itself stays x86-64-v2 and runs on any x86-64 CPU of the last fifteen years.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/set/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
