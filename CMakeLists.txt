cmake_minimum_required(VERSION 3.22)
project(ddmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Position-independent static layers, so that the Python module (python/) can link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
find_program(CCACHE ccache)
if(CCACHE)
  # Paths relative to the source tree, so that another clone (CI's) hits the same cache.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                  CCACHE_NOHASHDIR=1 ${CCACHE})
endif()

option(DDMESH_TESTS "Build the tests" ON)
# Sanitizers for every target, e.g. -DDDMESH_SANITIZE=address,undefined (scripts/sanitize.sh).
set(DDMESH_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list, empty for none")
if(DDMESH_SANITIZE)
  add_compile_options(-fsanitize=${DDMESH_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DDMESH_SANITIZE})
endif()

find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
include(CGAL_TBB_support)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)

# The built-in scenes, compiled in from examples/scenes/*.json.
file(GLOB DDMESH_SCENE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/scenes/*.json)
set(DDMESH_SCENES_CPP ${PROJECT_BINARY_DIR}/generated/builtin_scenes.cpp)
add_custom_command(
  OUTPUT ${DDMESH_SCENES_CPP}
  COMMAND ${CMAKE_COMMAND} -DSCENES_DIR=${PROJECT_SOURCE_DIR}/examples/scenes
          -DOUT=${DDMESH_SCENES_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/builtin_scenes.cmake
  DEPENDS ${DDMESH_SCENE_FILES} ${PROJECT_SOURCE_DIR}/cmake/builtin_scenes.cmake
  COMMENT "Embedding the built-in scenes")

# The version of this build (src/ddmesh/core/version.hpp), its commit read at every build.
set(DDMESH_VERSION_CPP ${PROJECT_BINARY_DIR}/generated/version.cpp)
add_custom_target(ddmesh_version_file
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${DDMESH_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${DDMESH_VERSION_CPP}
  COMMENT "Reading the version and commit")

# The library in layers, each a static library over the one below it; CGAL, TBB, OpenMP and
# libpng are private to the layers whose files use them (no public header includes them).
# DDMESH_ASSERT (src/ddmesh/core/assert.hpp) checks the library's invariants in Debug builds,
# and in any build with this option (scripts/sanitize.sh, tsan.sh and fuzz.sh set it).
# (Every target, so that an inline function of a header is the same in each.)
option(DDMESH_ASSERTIONS "DDMESH_ASSERT in every build type" OFF)
if(DDMESH_ASSERTIONS)
  add_compile_definitions(DDMESH_ASSERTIONS)
endif()
function(ddmesh_layer name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC src)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# OpenVDB (Debian's libopenvdb-dev, scripts/setup.sh --bench): VDB files in and out
# (src/ddmesh/io/vdb.cpp), and `bench enright` and `bench zalesak` run it beside ddmesh.
# (Debian's FindOpenVDB.cmake insists on boost_iostreams' CMake files: found by hand instead.)
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OPENVDB_LIBRARY openvdb)
# OpenVDB's half-float tables (its mesher's headers use them) come from Imath.
find_library(IMATH_LIBRARY NAMES Imath-3_1 Imath)
if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND IMATH_LIBRARY)
  set(DDMESH_OPENVDB ON)
  set(DDMESH_LEVEL_SET_CPP bench/openvdb_advection.cpp)
  set(DDMESH_VDB_CPP src/ddmesh/io/vdb.cpp)
  message(STATUS "OpenVDB found: VDB files in and out")
else()
  set(DDMESH_OPENVDB OFF)
  set(DDMESH_LEVEL_SET_CPP bench/openvdb_absent.cpp)
  set(DDMESH_VDB_CPP src/ddmesh/io/vdb_absent.cpp)
  message(STATUS "OpenVDB not found: no VDB files (scripts/setup.sh --bench installs it)")
endif()

# The layers, bottom up, each a folder of src/ddmesh (docs/architecture.md draws them):
#   core     vocabulary types (points, meshes, errors) and every geometric predicate
#   io       file formats, atomic writes, JSON input and checkpoints
#   remesh   the Delaunay tetrahedralization: rebuilt, or updated where it changed
#   locate   the point locators and the relabel step
#   shapes   solids: analytic, CSG, and meshes by their winding number
#   scene    a scene read from JSON, and its air lattice
#   surface  the material surface, its statistics, repair and fidelity
#   motion   the motions a scene names
#   sampling frame 0's sampling and the resampling of every frame
#   frame    the Simulation: one frame's stages
#   run      a run into an output folder, what `ddmesh run` does
ddmesh_layer(ddmesh_core
  src/ddmesh/core/geometry.cpp
  src/ddmesh/core/memory.cpp
  ${DDMESH_VERSION_CPP})
add_dependencies(ddmesh_core ddmesh_version_file)
target_link_libraries(ddmesh_core PRIVATE CGAL::CGAL)

ddmesh_layer(ddmesh_io
  src/ddmesh/io/atomic_file.cpp
  src/ddmesh/io/checkpoint.cpp
  src/ddmesh/io/json_reader.cpp
  src/ddmesh/io/mesh_file.cpp
  src/ddmesh/io/ply.cpp
  src/ddmesh/io/png.cpp
  src/ddmesh/io/vtu.cpp
  ${DDMESH_VDB_CPP})
target_link_libraries(ddmesh_io PUBLIC ddmesh_core nlohmann_json::nlohmann_json
                      PRIVATE CGAL::CGAL PNG::PNG)
if(DDMESH_OPENVDB)
  target_include_directories(ddmesh_io PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(ddmesh_io PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)
endif()

ddmesh_layer(ddmesh_remesh
  src/ddmesh/remesh/bowyer_watson.cpp
  src/ddmesh/remesh/canonical.cpp
  src/ddmesh/remesh/delaunay.cpp
  src/ddmesh/remesh/local_update.cpp
  src/ddmesh/remesh/splice.cpp)
target_link_libraries(ddmesh_remesh PUBLIC ddmesh_core
                      PRIVATE CGAL::CGAL CGAL::TBB_support OpenMP::OpenMP_CXX)

ddmesh_layer(ddmesh_locate
  src/ddmesh/locate/brute_force.cpp
  src/ddmesh/locate/cgal_hierarchy.cpp
  src/ddmesh/locate/compact_grid.cpp
  src/ddmesh/locate/fast_grid.cpp
  src/ddmesh/locate/locator.cpp
  src/ddmesh/locate/material_regions.cpp
  src/ddmesh/locate/region_grid.cpp
  src/ddmesh/locate/relabel.cpp
  src/ddmesh/locate/walk.cpp)
target_link_libraries(ddmesh_locate PUBLIC ddmesh_core PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)

ddmesh_layer(ddmesh_shapes
  src/ddmesh/shapes/mesh_solid.cpp
  src/ddmesh/shapes/solid.cpp
  src/ddmesh/shapes/winding_number.cpp)
target_link_libraries(ddmesh_shapes PUBLIC ddmesh_io PRIVATE CGAL::CGAL)

ddmesh_layer(ddmesh_scene
  src/ddmesh/scene/air_lattice.cpp
  src/ddmesh/scene/scene.cpp
  ${DDMESH_SCENES_CPP})
target_compile_definitions(ddmesh_scene PRIVATE
                           DDMESH_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
target_link_libraries(ddmesh_scene PUBLIC ddmesh_shapes)

ddmesh_layer(ddmesh_surface
  src/ddmesh/surface/curvature.cpp
  src/ddmesh/surface/extraction.cpp
  src/ddmesh/surface/faithfulness.cpp
  src/ddmesh/surface/fans.cpp
  src/ddmesh/surface/fidelity.cpp
  src/ddmesh/surface/repair.cpp
  src/ddmesh/surface/statistics.cpp)
target_link_libraries(ddmesh_surface PUBLIC ddmesh_scene PRIVATE OpenMP::OpenMP_CXX)

ddmesh_layer(ddmesh_motion
  src/ddmesh/motion/collision.cpp
  src/ddmesh/motion/motion.cpp
  src/ddmesh/motion/rigid.cpp
  src/ddmesh/motion/vdb_velocity.cpp
  src/ddmesh/motion/velocity_field.cpp
  src/ddmesh/motion/weathering.cpp)
target_link_libraries(ddmesh_motion PUBLIC ddmesh_surface PRIVATE OpenMP::OpenMP_CXX)

ddmesh_layer(ddmesh_sampling
  src/ddmesh/sampling/delaunay_refinement.cpp
  src/ddmesh/sampling/resample.cpp
  src/ddmesh/sampling/sampling.cpp)
target_link_libraries(ddmesh_sampling PUBLIC ddmesh_motion ddmesh_locate
                      PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)

ddmesh_layer(ddmesh_frame src/ddmesh/frame/simulation.cpp)
target_link_libraries(ddmesh_frame PUBLIC ddmesh_sampling ddmesh_remesh)

ddmesh_layer(ddmesh_run
  src/ddmesh/run/diagnosis.cpp
  src/ddmesh/run/frame_writers.cpp
  src/ddmesh/run/output_folder.cpp
  src/ddmesh/run/run.cpp)
target_link_libraries(ddmesh_run PUBLIC ddmesh_frame)

# All of it, for programs that use the library.
add_library(ddmesh_lib INTERFACE)
target_link_libraries(ddmesh_lib INTERFACE ddmesh_run)

# The benchmarks behind `ddmesh bench`; `bench enright` and `bench zalesak` run OpenVDB beside
# ddmesh when Debian's libopenvdb-dev is installed (scripts/setup.sh --bench).
add_library(ddmesh_bench STATIC bench/air.cpp bench/side_by_side.cpp bench/inside_test.cpp
                                bench/fidelity.cpp bench/collision.cpp ${DDMESH_LEVEL_SET_CPP})
target_include_directories(ddmesh_bench PUBLIC bench)
target_link_libraries(ddmesh_bench PRIVATE ddmesh_lib CGAL::CGAL)
if(DDMESH_OPENVDB)
  target_include_directories(ddmesh_bench PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(ddmesh_bench PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)
endif()

# The programs' heap setting (apps/heap.hpp), not the library's.
add_library(ddmesh_heap STATIC apps/heap.cpp)
target_include_directories(ddmesh_heap PUBLIC apps)

add_executable(ddmesh apps/ddmesh.cpp apps/blender_bridge.cpp)
target_link_libraries(ddmesh PRIVATE ddmesh_lib ddmesh_bench ddmesh_heap CLI11::CLI11)
# `ddmesh blender` runs scripts/blender_import.py: installed into share/ddmesh next to the
# program, or from this source tree (the build tree's program).
target_compile_definitions(ddmesh PRIVATE
                           DDMESH_BLENDER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/blender_import.py")
include(GNUInstallDirs)
install(TARGETS ddmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES scripts/blender_import.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ddmesh)

# A program that brings its own motion (examples/user_motion.cpp).
add_executable(user_motion examples/user_motion.cpp)
set_target_properties(user_motion PROPERTIES RUNTIME_OUTPUT_DIRECTORY examples)
target_link_libraries(user_motion PRIVATE ddmesh_lib)

# ddmesh versus OpenVDB's mean-curvature flow on the weathering cube, built when Debian's
# libopenvdb-dev is installed (scripts/setup.sh --bench).
if(DDMESH_OPENVDB)
  add_executable(ddmesh_vs_openvdb bench/vs_openvdb.cpp)
  target_include_directories(ddmesh_vs_openvdb PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(ddmesh_vs_openvdb PRIVATE ddmesh_lib ddmesh_heap ${OPENVDB_LIBRARY} TBB::tbb
                                                  CLI11::CLI11)
  message(STATUS "OpenVDB found: building ddmesh_vs_openvdb")
else()
  message(STATUS "OpenVDB not found: no ddmesh_vs_openvdb (scripts/setup.sh --bench installs it)")
endif()

# libFuzzer targets (scripts/fuzz.sh): configure with clang++ and -DDDMESH_FUZZ=ON.
option(DDMESH_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(DDMESH_FUZZ)
  foreach(target fuzz_scene fuzz_mesh)
    add_executable(${target} fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE ddmesh_lib)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(DDMESH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python module `ddmesh` (python/), built when Debian's pybind11 is found, against Debian's
# /usr/bin/python3 (scripts/setup.sh installs both), or the interpreter `pip install .` runs.
# Another interpreter's (pip install's, setup.py) with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG)
if(DDMESH_SANITIZE)
  # /usr/bin/python3 cannot load a module built with sanitizers (their runtime must come first).
  message(STATUS "sanitizers: no Python module")
elseif(Python_FOUND AND pybind11_FOUND)
  add_subdirectory(python)
  message(STATUS "pybind11 found: building the Python module ddmesh")
else()
  message(STATUS "pybind11 not found: no Python module (scripts/setup.sh installs it)")
endif()
