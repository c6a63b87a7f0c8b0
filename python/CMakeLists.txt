# `import set_inspector` (pybind11, Debian's pybind11-dev): built into build/python/, so that
# PYTHONPATH=build/python /usr/bin/python3 finds it. docs/python.md.
# Not in the sanitizer build: Python would have to preload the sanitizer runtime to load it.
if(SET_SANITIZE)
  return()
endif()
# Debian's Python (its numpy and python3-torch): a python3 found first on PATH may lack them.
set(PYTHON_EXECUTABLE /usr/bin/python3)
find_package(pybind11 REQUIRED)
pybind11_add_module(set_inspector NO_EXTRAS set_inspector_module.cpp)
target_link_libraries(set_inspector PRIVATE set_lab set_torch)
set_target_properties(set_inspector PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
