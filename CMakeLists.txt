cmake_minimum_required(VERSION 3.25)
project(set_inspector LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The libraries also link into the Python module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)

# -DSET_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test.sh builds it into
# build-sanitize/ and runs the unit and integration labels there). Any report fails the test.
option(SET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SET_SANITIZE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O1")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The binary finds assets/, configs/ and web/static/ here unless --root says otherwise.
add_compile_definitions(SET_SOURCE_ROOT="${CMAKE_SOURCE_DIR}")

# Debian's mujocoConfig.cmake names include folders of -dev packages MuJoCo's headers never use
# (qhull, lodepng), so we find the library and headers directly.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(mujoco_lib INTERFACE)
target_link_libraries(mujoco_lib INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(mujoco_lib INTERFACE ${MUJOCO_INCLUDE_DIR})
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
# LibTorch (Debian's libtorch-dev): the torch estimator kind, estimator/torch/.
find_package(Torch REQUIRED)

enable_testing()

add_subdirectory(common)
add_subdirectory(estimator)
add_subdirectory(rl)
add_subdirectory(engine)
add_subdirectory(web)
add_subdirectory(app)
add_subdirectory(python)
add_subdirectory(tests)
