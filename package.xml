<?xml version="1.0"?>
<package format="3">
  <name>rhizodem</name>
  <version>0.1.0</version>
  <description>
    Grain-scale discrete-element simulation of a plant root growing through a 2D granular
    soil, and the forces on its root cap. A ROS-free DEM core with thin ROS adapters.
  </description>
  <maintainer email="rhizodem@example.org">rhizodem developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>rosbag</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>visualization_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <!-- Debian splits visualization_msgs into C++ (libvisualization-msgs-dev) and Python
       (python3-visualization-msgs); the markers rostest imports the Python side. The
       Debian packages the front end installs: scripts/deb_packages.txt. -->
  <test_depend>python3-visualization-msgs</test_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
