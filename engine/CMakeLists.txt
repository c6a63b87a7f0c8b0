# The engine in layers, one target each (docs/architecture.md):
#   set_robot (robot/ and policy/) -> set_scenario -> set_live | set_lab
# Each links what it uses; a layer never includes one above it (tests/architecture holds this).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# The off-screen renderer's libraries. libEGL is deliberately not linked: MuJoCo's GL loader
# would pick EGL over OSMesa.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

function(set_engine_layer target)
  file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS ${ARGN})
  add_library(${target} STATIC ${SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

# The simulated robot and its policy: MuJoCo, Eigen, the estimators.
set_engine_layer(set_robot ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/policy/*.cpp)
target_link_libraries(set_robot PUBLIC set_rl set_estimator set_common mujoco_lib Eigen3::Eigen)

# The one scenario model: requests, scenarios, templates, the applier and the player.
set_engine_layer(set_scenario ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
target_link_libraries(set_scenario PUBLIC set_robot)

# The live side: the session, off-screen rendering, video encoding (OSMesa, libturbojpeg, Cairo).
set_engine_layer(set_live ${CMAKE_CURRENT_SOURCE_DIR}/live/*.cpp)
target_link_libraries(set_live PUBLIC set_scenario PkgConfig::OSMESA PkgConfig::TURBOJPEG PkgConfig::CAIRO)

# The lab: datasets, training runs, evaluation suites and their report, tuning (Cairo for figures).
set_engine_layer(set_lab ${CMAKE_CURRENT_SOURCE_DIR}/lab/*.cpp)
target_link_libraries(set_lab PUBLIC set_scenario PRIVATE PkgConfig::CAIRO)
