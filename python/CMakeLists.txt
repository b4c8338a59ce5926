# The Python module `ddmesh`: build/python/ddmesh.*.so, imported with PYTHONPATH=build/python.
pybind11_add_module(ddmesh_python NO_EXTRAS ddmesh_module.cpp)  # NO_EXTRAS: no LTO (quick links)
set_target_properties(ddmesh_python PROPERTIES OUTPUT_NAME ddmesh
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(ddmesh_python PRIVATE -Wall -Wextra)
target_link_libraries(ddmesh_python PRIVATE ddmesh_lib)

# `cmake --install` puts it where /usr/bin/python3 imports it: sysconfig's platlib (Debian:
# /usr/local/lib/python3.N/dist-packages), relative to the install prefix when under it.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE)
cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${site}" NORMALIZE under_prefix)
if(under_prefix)
  cmake_path(RELATIVE_PATH site BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX})
endif()
set(DDMESH_PYTHON_INSTALL_DIR ${site} CACHE STRING "where `cmake --install` puts the Python module")
install(TARGETS ddmesh_python LIBRARY DESTINATION ${DDMESH_PYTHON_INSTALL_DIR})

# The Python tests, run by pytest from /usr/bin/python3 (Debian's python3-pytest).
if(DDMESH_TESTS)
  add_test(NAME Python.Tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.Tests PROPERTIES
    LABELS quick TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};DDMESH_EXE=$<TARGET_FILE:ddmesh>;DDMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# `pip install .` for another interpreter's venv, offline (python/tests/pip_install.sh): a
# second configure and build of the module, so a long test.
if(DDMESH_TESTS)
  add_test(NAME Python.PipInstall
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:ddmesh>)
  set_tests_properties(Python.PipInstall PROPERTIES LABELS long TIMEOUT 1800)
endif()
