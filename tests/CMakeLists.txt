find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per library folder: tests/<lib>/*.cpp -> test_<lib>.
function(set_test_suite name lib)
  file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(SOURCES)
    add_executable(test_${name} ${SOURCES})
    target_link_libraries(test_${name} PRIVATE ${lib} GTest::gtest_main)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

set_test_suite(common set_common)
set_test_suite(estimator set_estimator)
set_test_suite(engine set_engine)
set_test_suite(policy set_engine)
set_test_suite(web set_web)

add_subdirectory(bench)

# The MJCF loads unchanged in Debian's MuJoCo sample tools (compile, save, reload, compare).
find_program(MUJOCO_TESTXML mujoco-testxml REQUIRED)
add_test(NAME Model.SceneLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/scene.xml)
add_test(NAME Model.RobotLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/cyberdog2.xml)
set_tests_properties(Model.SceneLoadsInMujocoTestxml Model.RobotLoadsInMujocoTestxml PROPERTIES
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PASS_REGULAR_EXPRESSION "Max difference : [0-9.e+-]+"
  FAIL_REGULAR_EXPRESSION "[Ee]rror")
