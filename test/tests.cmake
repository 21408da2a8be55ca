# Unit tests of the ROS-free core (gtest). Included from CMakeLists.txt.
set(RHIZODEM_TESTS
  test_contact_law
  test_effects
  test_growth_rules
  test_neighbor_list
  test_packing
  test_root
  test_root_contact
  test_root_effects
  test_root_stability
  test_sample_file
  test_scene_yaml
  test_sedimentation
  test_time_step
)
foreach(t ${RHIZODEM_TESTS})
  catkin_add_gtest(${t} test/${t}.cpp test/test_main.cpp)
  target_link_libraries(${t} rhizodem_io)
  target_compile_definitions(${t} PRIVATE RHIZODEM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()

# Core <-> message conversion (the ROS side).
catkin_add_gtest(test_msg_conversion test/test_msg_conversion.cpp test/test_main.cpp)
target_link_libraries(test_msg_conversion rhizodem_ros rhizodem_io)

# Every launch file parses and names existing packages/nodes/args (a required
# arg, such as replay.launch's bag, may stay unset).
find_package(roslaunch REQUIRED)
roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

# The node graph (rostest): rates, the bag, batch equality, bad parameters,
# SIGINT and SIGKILL (test/graph_checks.py).
find_package(rostest REQUIRED)
add_rostest(test/graph_rates.test DEPENDENCIES soil_sim root_growth recorder rhizodem_nodelets)
add_rostest(test/graph_run.test DEPENDENCIES soil_sim root_growth recorder rhizodem_nodelets rhizodem_cli)
