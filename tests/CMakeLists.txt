find_package(GTest REQUIRED)
add_executable(ddmesh_tests
  test_geometry.cpp
  test_locators.cpp
  test_pipeline.cpp
  test_meshes.cpp
  test_motions.cpp
  test_cli.cpp
  test_frames.cpp
  exact_oracle.cpp
  test_remesh.cpp
  test_bowyer_watson.cpp
  test_blender.cpp
  test_fidelity.cpp
  test_graded_air.cpp
  test_vdb.cpp)
# CGAL for the exact oracle (exact_oracle.cpp), whatever ddmesh_lib exposes.
target_link_libraries(ddmesh_tests PRIVATE ddmesh_lib CGAL::CGAL GTest::gtest_main OpenMP::OpenMP_CXX)
target_compile_definitions(ddmesh_tests PRIVATE
  DDMESH_EXE="$<TARGET_FILE:ddmesh>"
  DDMESH_USER_MOTION_EXE="$<TARGET_FILE:user_motion>"
  DDMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ddmesh_tests ddmesh user_motion)
if(DDMESH_OPENVDB)
  target_compile_definitions(ddmesh_tests PRIVATE DDMESH_HAVE_OPENVDB)
  # test_vdb.cpp writes and reads VDB files with OpenVDB itself.
  target_include_directories(ddmesh_tests PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(ddmesh_tests PRIVATE ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb)
endif()
if(TARGET ddmesh_vs_openvdb)
  target_compile_definitions(ddmesh_tests PRIVATE
    DDMESH_VS_OPENVDB_EXE="$<TARGET_FILE:ddmesh_vs_openvdb>")
  add_dependencies(ddmesh_tests ddmesh_vs_openvdb)
endif()
include(GoogleTest)
# Every test is a ctest test labeled `quick` or `long`: the long ones took over about 2 s
# each (measured on 2 cores, with the data of scripts/setup.sh --data). A developer runs the
# quick ones with `ctest --test-dir build -L quick -j 2`, in seconds, and everything with
# `ctest --test-dir build -j 2`. A new test is quick unless its name is added here.
set(DDMESH_LONG_TESTS
  Soak.AThousandFramesOfWeatheringStayBounded
  RegionGrid.LabelsMatchBruteForceWhereMaterialsFormRegions
  Meshes.TheCowAtOnePercentIsAClosedManifoldWithTheTunnelItsMeshEncloses
  Meshes.DelaunayRefinementKeepsTheRotorsThinBladesAtOnePercent
  Meshes.CgalSampleMeshesKeepGenusAndVolumeAtOnePercentSpacing
  Meshes.AThinPartThatBreaksIsReported
  Cli.ReportScriptPlotsBenchmarksAndRuns
  Cli.AKilledRunResumesToTheSameFrames
  Collision.TwoSpheresOfOneMaterialMergeAndSplit
  Locators.MatchTheExactOracleOnRandomMesh
  LocalUpdate.BuiltinScenesMakeTheFramesOfAFullRebuild
  FidelityBench.ZalesakKeepsTheSlottedSphereThroughATurn
  CollisionBench.TwoSpheresFollowTheExactShapeOfTheirMotion
  Scene.EveryBuiltinSceneRunsItsFirstFrames)
list(JOIN DDMESH_LONG_TESTS ":" long_tests)
# ctest runs two tests at a time on 2 cores, each with 2 threads: OpenMP workers that spin
# while they wait starve the other process (and CGAL's TBB workers in the same one; the soak
# and the local update tests took 3-7x their time alone). Passive waiting, for the tests only.
set(test_environment "OMP_WAIT_POLICY=passive")
gtest_discover_tests(ddmesh_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${long_tests}"
  PROPERTIES TIMEOUT 600 LABELS long ENVIRONMENT "${test_environment}")
gtest_discover_tests(ddmesh_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${long_tests}"
  PROPERTIES TIMEOUT 600 LABELS quick ENVIRONMENT "${test_environment}")

# scripts/report.py: docs/results/results.md and README's headline are the regeneration of the
# committed JSON, and a figure edited by hand there is detected (scripts/tests, pytest).
add_test(NAME Report.Tests
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/scripts/tests)
set_tests_properties(Report.Tests PROPERTIES LABELS quick TIMEOUT 120
                     ENVIRONMENT "DDMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The folders of src/ddmesh are the layers of CMakeLists.txt, and no file includes a layer that
# its own does not link (scripts/check_layers.py).
add_test(NAME Layout.FoldersAreTheLayers
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Layout.FoldersAreTheLayers PROPERTIES LABELS quick TIMEOUT 60)
