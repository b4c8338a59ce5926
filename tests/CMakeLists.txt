find_package(GTest REQUIRED)
add_executable(ddmesh_tests
  test_geometry.cpp
  test_locators.cpp
  test_pipeline.cpp
  test_meshes.cpp
  test_motions.cpp
  test_cli.cpp
  test_remesh.cpp)
target_link_libraries(ddmesh_tests PRIVATE ddmesh_lib GTest::gtest_main)
target_compile_definitions(ddmesh_tests PRIVATE
  DDMESH_EXE="$<TARGET_FILE:ddmesh>"
  DDMESH_USER_MOTION_EXE="$<TARGET_FILE:user_motion>"
  DDMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ddmesh_tests ddmesh user_motion)
if(TARGET ddmesh_vs_openvdb)
  target_compile_definitions(ddmesh_tests PRIVATE
    DDMESH_VS_OPENVDB_EXE="$<TARGET_FILE:ddmesh_vs_openvdb>")
  add_dependencies(ddmesh_tests ddmesh_vs_openvdb)
endif()
include(GoogleTest)
gtest_discover_tests(ddmesh_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
