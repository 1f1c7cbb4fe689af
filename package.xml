<?xml version="1.0"?>
<package format="3">
  <name>sfrscc_dem</name>
  <version>0.1.0</version>
  <description>
    Discrete Element Method simulation of casting steel-fibre-reinforced self-compacting
    concrete (SFRSCC): two-phase concrete elements, 131-sphere hooked-end steel fibres, the
    150 mm cube formwork, orientation analysis, HDF5 cast files, an OSMesa renderer and a ROS
    node that publishes the cast live (an off-screen visual digital twin).
  </description>
  <maintainer email="sfrscc-dem@example.org">sfrscc_dem developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>bullet</build_depend>
  <build_depend>hdf5</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <build_depend>libpng-dev</build_depend>
  <build_depend>libfreetype-dev</build_depend>
  <build_depend>libosmesa6-dev</build_depend>
  <build_depend>gtest</build_depend>

  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>fonts-dejavu-core</exec_depend>
</package>
