# Estimators behind one interface. Eigen and nlohmann-json only: no MuJoCo here.
file(GLOB_RECURSE ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ESTIMATOR_SOURCES EXCLUDE REGEX "/estimator/torch/")
add_library(set_estimator STATIC ${ESTIMATOR_SOURCES})
target_include_directories(set_estimator PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_estimator PUBLIC set_common Eigen3::Eigen)
target_compile_options(set_estimator PRIVATE -O3 -march=x86-64-v2)
# The one file with AVX2 + FMA code (kernels_avx2.h): dispatched at run time, so the library
# itself stays x86-64-v2 and runs on any x86-64 CPU of the last fifteen years.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/nn/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")

# The torch kind: TorchScript modules run through LibTorch (Debian's libtorch-dev), a target of its
# own so that only the programs that offer the kind (set-inspector, its tests) link LibTorch.
add_library(set_torch STATIC ${CMAKE_CURRENT_SOURCE_DIR}/torch/torch_contract.cpp
                             ${CMAKE_CURRENT_SOURCE_DIR}/torch/torch_estimator.cpp)
target_include_directories(set_torch PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_torch PUBLIC set_estimator ${TORCH_LIBRARIES})
