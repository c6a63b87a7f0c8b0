# Benchmarks: built, never run as tests. Run build/bin/bench_* by hand (README, "Benchmarks").
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE set_web set_lab benchmark::benchmark)
endforeach()
