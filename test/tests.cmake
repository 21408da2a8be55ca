# Unit tests of the ROS-free core (gtest). Included from CMakeLists.txt.
set(RHIZODEM_TESTS
  test_checkpoint
  test_contact_law
  test_contact_report
  test_effects
  test_energy
  test_file_format
  test_growth_limits
  test_growth_rules
  test_hard_cases
  test_neighbor_list
  test_packing
  test_pair_pass
  test_removal_checkpoint
  test_respa
  test_root
  test_root_contact
  test_root_effects
  test_root_stability
  test_sample_file
  test_scene_yaml
  test_shipped_scenes
  test_sedimentation
  test_step_stability
  test_steps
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

# Python tests: every test/py/test_*.py file is one suite, run by
# test/py/junit_runner.py (JUnit XML for catkin_test_results) with Debian's
# python, scripts/ on sys.path, and the built CLI in RHIZODEM_CLI.
file(GLOB RHIZODEM_PYTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/py/test_*.py)
foreach(py ${RHIZODEM_PYTESTS})
  get_filename_component(name ${py} NAME_WE)
  set(result ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${name}.xml)
  catkin_run_tests_target("pytest" ${name} "pytest-${name}.xml"
    COMMAND "env PATH=/usr/bin:/bin:/usr/sbin:/sbin:/usr/local/bin RHIZODEM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} RHIZODEM_CLI=$<TARGET_FILE:rhizodem_cli> RHIZODEM_DEVEL_LIB=${CATKIN_DEVEL_PREFIX}/lib /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/py/junit_runner.py ${py} ${result}"
    DEPENDENCIES rhizodem_cli soil_sim root_growth recorder rhizodem_nodelets markers)
endforeach()
