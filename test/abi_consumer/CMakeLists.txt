# A program outside the rhizodem package that uses its core as another catkin
# package or program would: its own CMake project, found through catkin's
# config of the package (find_package(rhizodem), devel or install space), and
# none of rhizodem's compile options or definitions (-march=native, the Eigen
# definitions): it gets the flags it is given, the distribution's default ones
# in test/py/test_abi_consumer.py (dpkg-buildflags).
#
#   cmake -S test/abi_consumer -B /tmp/c -DCMAKE_PREFIX_PATH=.ws/devel \
#         -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="$(dpkg-buildflags --get CXXFLAGS)"
cmake_minimum_required(VERSION 3.16)
project(rhizodem_abi_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rhizodem REQUIRED)  # rhizodem_INCLUDE_DIRS (with Eigen's), rhizodem_LIBRARIES

add_executable(abi_consumer abi_consumer.cpp)
target_include_directories(abi_consumer PRIVATE ${rhizodem_INCLUDE_DIRS})
target_link_libraries(abi_consumer ${rhizodem_LIBRARIES})
