find_package(GTest REQUIRED)
include(GoogleTest)

# Each layer's tests live in tests/<layer>/ and build into test_<layer> (ctest label `unit`, a
# 120 s limit each) and, for the files named in SET_INTEGRATION_TESTS, test_<layer>_integration
# (label `integration`, 600 s): whole episodes, trials, servers and videos. `ctest -L unit` is the
# quick check; scripts/test.sh runs every label. Files in SET_TEST_SUPPORT hold no tests and go
# into both executables.
set(SET_TEST_SUPPORT malloc_counter leg_odometry_estimator hop_skill)
set(SET_INTEGRATION_TESTS
  test_torch_reference                                                 # estimator: against PyTorch
  estimator_factory_test                                               # robot: the shipped weights drive
  locomotion_test flip_test recover_test skill_chain_test              # policy: whole episodes
  paper_report_test scenario_run_test                                  # lab: suites and trials
  record_test record_cli_test                                          # live: videos
  server_test save_last_route_test record_route_test report_routes_test review_route_test  # web: a live server
  shard_merge_test                                                     # app: sharded evaluations
  extending_test                                                       # extending: whole trials
  set_export_test                                                      # torch: the exported SET in the loop
)
function(set_test_suite name lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  set(unit_sources "")
  set(integration_sources "")
  set(support_sources "")
  foreach(src ${sources})
    get_filename_component(base ${src} NAME_WE)
    if(base IN_LIST SET_TEST_SUPPORT)
      list(APPEND support_sources ${src})
    elseif(base IN_LIST SET_INTEGRATION_TESTS)
      list(APPEND integration_sources ${src})
    else()
      list(APPEND unit_sources ${src})
    endif()
  endforeach()
  foreach(kind unit integration)
    if(${kind}_sources)
      if(kind STREQUAL "unit")
        set(target test_${name})
        set(limit 120)
      else()
        set(target test_${name}_integration)
        set(limit 600)
      endif()
      if(SET_SANITIZE)
        math(EXPR limit "${limit} * 4")  # instrumented code runs some 2-4x slower
      endif()
      # ctest starts the costliest tests first: the integration tests, the lab's (the reduced paper
      # suite, the longest of all) before the others, so that no long test starts last.
      set(cost 1)
      if(kind STREQUAL "integration")
        set(cost 10)
        if(name STREQUAL "lab")
          set(cost 100)
        endif()
      endif()
      add_executable(${target} ${${kind}_sources} ${support_sources})
      target_link_libraries(${target} PRIVATE ${lib} GTest::gtest_main)
      if(SET_SANITIZE)
        # The tests' own code (set-up and checks) unoptimized builds in some 40 % less time; the code
        # under test, the libraries, keeps the sanitizer build's -O1.
        target_compile_options(${target} PRIVATE -O0)
      endif()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${kind} TIMEOUT ${limit} COST ${cost})
    endif()
  endforeach()
endfunction()

set_test_suite(architecture set_common)
set_test_suite(common set_common)
set_test_suite(estimator set_estimator)
set_test_suite(rl set_rl)
# The robot's and the policy's acceptance tests run whole trials through the lab's harness.
set_test_suite(robot set_lab)
set_test_suite(policy set_lab)
set_test_suite(scenario set_lab)
set_test_suite(live set_live)
set_test_suite(lab set_lab)
set_test_suite(web set_web)
set_test_suite(app set_app)
# The worked examples of docs/extending.md: an estimator (and a skill) added from this folder alone.
set_test_suite(extending set_app)
# The torch estimator kind (LibTorch): its own executable, the only tests that link LibTorch.
set_test_suite(torch "set_torch;set_lab")

if(NOT SET_SANITIZE)
  add_subdirectory(bench)
endif()

# The MJCF loads unchanged in Debian's MuJoCo sample tools (compile, save, reload, compare).
find_program(MUJOCO_TESTXML mujoco-testxml REQUIRED)
add_test(NAME Model.SceneLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/scene.xml)
add_test(NAME Model.RobotLoadsInMujocoTestxml COMMAND ${MUJOCO_TESTXML} ${CMAKE_SOURCE_DIR}/assets/cyberdog2.xml)
set_tests_properties(Model.SceneLoadsInMujocoTestxml Model.RobotLoadsInMujocoTestxml PROPERTIES
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PASS_REGULAR_EXPRESSION "Max difference : [0-9.e+-]+"
  FAIL_REGULAR_EXPRESSION "[Ee]rror" LABELS unit)

# The sanitizer build runs the unit and integration labels only: no benchmarks, no e2e tests.
add_dependencies(test_live_integration set-inspector)  # RecordCli runs the binary
if(SET_SANITIZE)
  return()
endif()

# The web inspector end to end, against a real `set-inspector serve` on a free loopback port. Both
# run alone (RUN_SERIAL): they load the machine and would skew the timing checks of other tests.
# Browser: Playwright (playwright-core from npm ci) drives Debian's Chromium; fails if either is missing.
add_test(NAME Web.BrowserEndToEnd
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_e2e.sh $<TARGET_FILE:set-inspector> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/browser-e2e)
set_tests_properties(Web.BrowserEndToEnd PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS e2e)
# The paper suite as 4 shards and a merge job on a real Slurm cluster (munged, slurmctld, slurmd
# started by the test for this host), compared with a local run of the same suite.
add_test(NAME Lab.SlurmEndToEnd
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lab/slurm_e2e.sh $<TARGET_FILE:set-inspector> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/slurm-e2e)
set_tests_properties(Lab.SlurmEndToEnd PROPERTIES TIMEOUT 900 LABELS e2e COST 50)
# The Python module (python/): pytest with Debian's Python, the module from build/python.
add_test(NAME Python.Pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 600 LABELS integration
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SET_INSPECTOR=$<TARGET_FILE:set-inspector>")
# The PyTorch example: collect, train a GRU in PyTorch, export it, evaluate it beside SET and the MLP.
add_test(NAME Torch.PyTorchExampleEndToEnd
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/torch/pytorch_example_e2e.sh $<TARGET_FILE:set-inspector> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/pytorch-e2e)
set_tests_properties(Torch.PyTorchExampleEndToEnd PROPERTIES TIMEOUT 600 LABELS e2e)
# Load: 8 viewers (MJPEG + SSE) and 100 commands/s for SET_LOAD_SECONDS (default 60) s.
add_executable(test_serve_load web/load/serve_load_test.cpp)
target_link_libraries(test_serve_load PRIVATE set_web)
add_dependencies(test_serve_load set-inspector)
add_test(NAME Web.ServeLoad COMMAND test_serve_load $<TARGET_FILE:set-inspector> ${CMAKE_BINARY_DIR})
set_tests_properties(Web.ServeLoad PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS e2e)
