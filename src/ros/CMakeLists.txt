# The ROS node: the only code that includes ROS (interfaces.md "ROS interface of the node").
add_executable(sfrscc_dem_node sfrscc_dem_node.cc)
add_dependencies(sfrscc_dem_node ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_include_directories(sfrscc_dem_node SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(sfrscc_dem_node PRIVATE sfrscc_cast_lib ${catkin_LIBRARIES} OpenMP::OpenMP_CXX)
