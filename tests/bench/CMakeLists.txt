# Benchmarks: built, never run as tests. Run build/bin/bench_* by hand (docs/benchmarks.md).
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE set_web set_lab benchmark::benchmark)
endforeach()
# The torch kind's tick, with the allocations of each (malloc interposed).
target_sources(bench_torch_kind PRIVATE ${CMAKE_SOURCE_DIR}/tests/estimator/malloc_counter.cpp)
target_link_libraries(bench_torch_kind PRIVATE set_torch)
