# The rviz side (included from CMakeLists.txt after the batch front end):
# markers built from the node graph's messages, the `markers` node and its test.
add_library(rhizodem_viz
  src/ros/marker_builder.cpp
  src/ros/marker_node.cpp
)
target_include_directories(rhizodem_viz PUBLIC ${visualization_msgs_INCLUDE_DIRS})
target_link_libraries(rhizodem_viz PUBLIC rhizodem_nodes ${visualization_msgs_LIBRARIES})
add_dependencies(rhizodem_viz ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
set_target_properties(rhizodem_viz PROPERTIES
  ARCHIVE_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION})

add_executable(markers src/ros/markers_main.cpp)
target_link_libraries(markers rhizodem_viz)
set_target_properties(markers PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS rhizodem_viz markers
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_markers test/test_markers.cpp test/test_main.cpp)
  target_link_libraries(test_markers rhizodem_viz)
  # The node end to end: messages in, MarkerArray out.
  find_package(rostest REQUIRED)
  add_rostest(test/markers_node.test DEPENDENCIES markers)
endif()
