# Integration test of sfrscc_dem_node: its own rosmaster on a free port, the quick scenario.
sfrscc_add_gtest(ros_node_test
  SOURCES node_test.cc
  LIBS ${catkin_LIBRARIES}
  LABELS ros)
add_dependencies(ros_node_test sfrscc_dem_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
target_include_directories(ros_node_test SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
target_compile_definitions(ros_node_test PRIVATE
  SFRSCC_NODE_EXE="$<TARGET_FILE:sfrscc_dem_node>"
  SFRSCC_QUICK_SCENARIO="${PROJECT_SOURCE_DIR}/launch_free_scripts/scenarios/quick.yaml")
