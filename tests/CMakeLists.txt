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
set_test_suite(video set_web)
set_test_suite(evaluation set_engine)

add_subdirectory(bench)

# The MJCF loads unchanged in Debian's MuJoCo sample tools (compile, save, reload, compare).
find_program(MUJOCO_TESTXML mujoco-testxml REQUIRED)
add_test(NAME Model.SceneLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/scene.xml)
add_test(NAME Model.RobotLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/cyberdog2.xml)
set_tests_properties(Model.SceneLoadsInMujocoTestxml Model.RobotLoadsInMujocoTestxml PROPERTIES
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PASS_REGULAR_EXPRESSION "Max difference : [0-9.e+-]+"
  FAIL_REGULAR_EXPRESSION "[Ee]rror")

# The web inspector end to end, against a real `set-inspector serve` on a free loopback port. Both
# run alone (RUN_SERIAL): they load the machine and would skew the timing checks of other tests.
# Browser: Playwright (playwright-core from npm ci) drives Debian's Chromium; fails if either is missing.
add_test(NAME Web.BrowserEndToEnd
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_e2e.sh $<TARGET_FILE:set-inspector> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/browser-e2e)
set_tests_properties(Web.BrowserEndToEnd PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# Load: 8 viewers (MJPEG + SSE) and 100 commands/s for SET_LOAD_SECONDS (default 60) s.
add_executable(test_serve_load web/load/serve_load_test.cpp)
target_link_libraries(test_serve_load PRIVATE set_web)
add_dependencies(test_serve_load set-inspector)
add_test(NAME Web.ServeLoad COMMAND test_serve_load $<TARGET_FILE:set-inspector> ${CMAKE_BINARY_DIR})
set_tests_properties(Web.ServeLoad PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
