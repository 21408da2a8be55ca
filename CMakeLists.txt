cmake_minimum_required(VERSION 3.16)
project(rhizodem CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Tuned for the CPU that builds it (FMA, AVX2…): ~25 % faster contact loop
# (docs/PERFORMANCE.md). Runs stay deterministic for a given build; turn it
# off for a binary that must run on another CPU.
option(RHIZODEM_NATIVE "compile with -march=native" ON)
if(RHIZODEM_NATIVE)
  # GCC 12 reports false "maybe-uninitialized" warnings inside Eigen's AVX-512 code.
  add_compile_options(-march=native -Wno-maybe-uninitialized)
endif()
add_compile_options(-Wall -Wextra)
# The core's Eigen ABI (include/rhizodem/core/eigen_abi.h): Eigen's default on
# x86-64 (16-byte alignment, heap blocks from malloc) whatever the SIMD flags,
# so that a program built with the distribution's default flags can share the
# core's Eigen objects. With -march=native alone, Eigen would allocate them
# with its own 64-byte-aligned allocator (AVX-512) and such a program would
# free them with plain free(). The hot loops work on raw arrays and keep
# -march=native's code; only Eigen's own SIMD packets are off.
add_compile_definitions(EIGEN_DONT_VECTORIZE EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

# ---------------------------------------------------------------------------
# The physics core: ROS-free, links Eigen only (checked below).
add_library(rhizodem_core
  src/core/cell_grid.cpp
  src/core/contact_report.cpp
  src/core/effects.cpp
  src/core/eigen_abi.cpp
  src/core/force_kernels.cpp
  src/core/geometry.cpp
  src/core/growth.cpp
  src/core/growth_limits.cpp
  src/core/growth_rules.cpp
  src/core/lattice.cpp
  src/core/neighbor_list.cpp
  src/core/packing.cpp
  src/core/particles.cpp
  src/core/root.cpp
  src/core/root_coupling.cpp
  src/core/scene.cpp
  src/core/sedimentation.cpp
  src/core/simulation.cpp
  src/core/world.cpp
  src/core/simulation_root.cpp
  src/core/simulation_respa.cpp
  src/core/time_step.cpp
  src/core/energy_ledger.cpp
)
target_include_directories(rhizodem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rhizodem_core PUBLIC Eigen3::Eigen)
set_target_properties(rhizodem_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The pair loops (forces, energy budget) vectorize only if std::sqrt need not set errno (its argument
# is a squared distance, never negative; the values are the same). GCC's
# gather instructions are slower here than the loads they replace (3.4x
# slower pass on the Xeon of docs/PERFORMANCE.md: microcode since the
# "Downfall" fix; AMD's are microcoded too), so the loops load lane by lane (the pair
# pass gathers its inputs by pairs itself: force_kernels.cpp).
# Where the CPU has AVX-512, the force pass's lanes are 8 wide rather than
# GCC's default 4 (its evaluation reads contiguous columns only): the pair part
# of a step 13–15 % faster on that Xeon (perf shares in the README's
# Performance section); no effect on a CPU without AVX-512.
set(RHIZODEM_KERNEL_FLAGS -fno-math-errno)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND RHIZODEM_NATIVE)
  list(APPEND RHIZODEM_KERNEL_FLAGS "-mtune-ctrl=^use_gather_2parts,^use_gather_4parts,^use_gather")
  set(RHIZODEM_WIDE_FLAGS -mprefer-vector-width=512)
endif()
set_source_files_properties(src/core/energy_ledger.cpp
  PROPERTIES COMPILE_OPTIONS "${RHIZODEM_KERNEL_FLAGS}")
# The drift's and the neighbor check's reductions (a sum of v², largest
# distances) vectorize by `omp simd` (no OpenMP runtime, no threads).
set_source_files_properties(src/core/neighbor_list.cpp src/core/simulation.cpp
  PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
set_source_files_properties(src/core/force_kernels.cpp
  PROPERTIES COMPILE_OPTIONS "${RHIZODEM_KERNEL_FLAGS};${RHIZODEM_WIDE_FLAGS}")

# Scene YAML and sample files: ROS-free, core + yaml-cpp.
add_library(rhizodem_io
  src/io/scene_yaml.cpp
  src/io/cpu_time.cpp
  src/io/checkpoint.cpp
  src/io/file_format.cpp
  src/io/sample_file.cpp
  src/io/version.cpp
)
target_include_directories(rhizodem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rhizodem_io PUBLIC rhizodem_core yaml-cpp)
set_target_properties(rhizodem_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Enforce the ROS-free seam: the core and io libraries may link only these.
foreach(tgt rhizodem_core rhizodem_io)
  get_target_property(libs ${tgt} LINK_LIBRARIES)
  foreach(lib ${libs})
    if(NOT lib MATCHES "^(Eigen3::Eigen|yaml-cpp|rhizodem_core)$")
      message(FATAL_ERROR "${tgt} must stay ROS-free but links '${lib}'")
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE core_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/core/* ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*
     ${CMAKE_CURRENT_SOURCE_DIR}/include/rhizodem/core/* ${CMAKE_CURRENT_SOURCE_DIR}/include/rhizodem/io/*)
foreach(f ${core_sources})
  file(STRINGS ${f} ros_includes REGEX "#include *[<\"](ros|rosbag|std_msgs|visualization_msgs|catkin)/")
  if(ros_includes)
    message(FATAL_ERROR "ROS include in the ROS-free core: ${f}: ${ros_includes}")
  endif()
endforeach()
# Public headers reach Eigen only through eigen_abi.h, which checks that the
# including program's Eigen has the core's ABI.
file(GLOB_RECURSE public_headers ${CMAKE_CURRENT_SOURCE_DIR}/include/rhizodem/*.h)
foreach(f ${public_headers})
  file(STRINGS ${f} eigen_includes REGEX "#include *[<\"](Eigen|eigen3)/")
  if(eigen_includes AND NOT f MATCHES "/rhizodem/core/eigen_abi\\.h$")
    message(FATAL_ERROR "${f} includes Eigen directly (${eigen_includes}); include \"rhizodem/core/eigen_abi.h\" instead")
  endif()
endforeach()

# Version string compiled into samples and summaries, refreshed at every build.
set(RHIZODEM_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/rhizodem_version.h)
add_custom_target(rhizodem_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${RHIZODEM_VERSION_HEADER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${RHIZODEM_VERSION_HEADER})
add_dependencies(rhizodem_io rhizodem_version)
target_include_directories(rhizodem_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# ---------------------------------------------------------------------------
# catkin: messages and the package's ROS side.
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs rosgraph_msgs rosbag nodelet pluginlib
  visualization_msgs message_generation)
add_message_files(FILES
  ContactForces.msg
  RootGrowthCommand.msg
  RootGrowthRequest.msg
  ParticleStates.msg
  RootCapForce.msg
  RootState.msg
  RunEnd.msg
  SoilDiagnostics.msg
)
generate_messages(DEPENDENCIES std_msgs)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rhizodem_core rhizodem_io rhizodem_ros rhizodem_nodes rhizodem_nodelets rhizodem_viz
  CATKIN_DEPENDS roscpp std_msgs rosgraph_msgs rosbag nodelet pluginlib visualization_msgs
    message_runtime
  DEPENDS EIGEN3
)

# The ROS side: message conversion (the one seam); the nodes build on it.
add_library(rhizodem_ros src/ros/msg_conversion.cpp)
target_include_directories(rhizodem_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION} ${catkin_INCLUDE_DIRS})
target_link_libraries(rhizodem_ros PUBLIC rhizodem_core ${catkin_LIBRARIES})
add_dependencies(rhizodem_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

# The nodes: one class each (src/ros/*_node.cpp), a thin main each, and the
# same classes as nodelets.
add_library(rhizodem_nodes
  src/ros/experiment_params.cpp
  src/ros/params.cpp
  src/ros/recorder_node.cpp
  src/ros/root_growth_node.cpp
  src/ros/soil_sim_node.cpp
)
target_link_libraries(rhizodem_nodes PUBLIC rhizodem_ros rhizodem_io)
add_library(rhizodem_nodelets src/ros/nodelets.cpp)
target_link_libraries(rhizodem_nodelets rhizodem_nodes)
foreach(node soil_sim root_growth recorder)
  add_executable(${node} src/ros/nodes/${node}_main.cpp)
  target_link_libraries(${node} rhizodem_nodes)
  set_target_properties(${node} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
set_target_properties(rhizodem_core rhizodem_io rhizodem_ros rhizodem_nodes rhizodem_nodelets PROPERTIES
  ARCHIVE_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION})

# The ROS-free batch front end.
add_executable(rhizodem_cli
  src/cli/args.cpp
  src/cli/main.cpp
  src/cli/progress.cpp
  src/cli/commands.cpp
  src/cli/check.cpp
  src/cli/bench_ab.cpp
  src/cli/bench_run.cpp
  src/cli/grow.cpp
  src/cli/snapshots.cpp
)
target_link_libraries(rhizodem_cli rhizodem_io)
set_target_properties(rhizodem_cli PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

include(cmake/viz.cmake)

install(TARGETS rhizodem_core rhizodem_io rhizodem_ros rhizodem_nodes rhizodem_nodelets
  rhizodem_cli soil_sim root_growth recorder
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/rhizodem/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  include(test/tests.cmake)
endif()
