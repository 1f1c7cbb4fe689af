cmake_minimum_required(VERSION 3.16)
# C is needed by FindHDF5 COMPONENTS C CXX.
project(sfrscc_dem C CXX)

# Layers (the layout is the architecture):
#   src/core      DEM engine: bodies, contact laws, broad phase, integration (no ROS/GL/HDF5)
#   src/analysis  fibre orientation: numbers, tensors per region, virtual inductive test
#   src/io        scenario files (YAML) and HDF5 cast files
#   src/render    OSMesa off-screen images (Fig. 7 ellipses, Fig. 6 fibre view)
#   src/sim       the simulation library: the cast driver (pour, phases, snapshots, restart), the slump test
#   src/apps      the command-line programs and their shared command line
#   src/report    the validation-report generator (a program of its own, not a product library)
#   src/ros       the ROS node: the only code that includes ROS
option(SFRSCC_WITH_ROS "Build the ROS node and messages (catkin)" ON)
option(SFRSCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SFRSCC_BUILD_TESTS "Build the gtest suites" ON)
option(SFRSCC_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; launch_free_scripts/fuzz.sh)" OFF)
option(SFRSCC_TSAN "Build with ThreadSanitizer (clang with LLVM's OpenMP runtime; launch_free_scripts/test.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # No -ffast-math: the engine must stay bit-reproducible and NaN-aware.
  add_compile_options(-O3)
endif()
if(SFRSCC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SFRSCC_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Every layer with coverage for libFuzzer and ASan+UBSan; the harnesses link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SFRSCC_TSAN)
  # ThreadSanitizer sees OpenMP's synchronisation only through LLVM's runtime (libomp) and its
  # OMPT tool libarcher (OMP_TOOL_LIBRARIES, set by test.sh); GCC's libgomp is not instrumented
  # and its barriers read as races.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR SFRSCC_SANITIZE OR SFRSCC_FUZZ)
    message(FATAL_ERROR "SFRSCC_TSAN needs clang (CC=clang CXX=clang++) and neither SFRSCC_SANITIZE nor SFRSCC_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=thread)
endif()
if(SFRSCC_SANITIZE)
  # -g1 (after RelWithDebInfo's -g, so it wins): line tables are all a sanitizer's stack trace
  # needs; full debug information made the compilation about a quarter slower (world_forces.cc
  # under ASan+UBSan: 50 s user with -g, 39 s with -g1).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
# One Bullet precision throughout (headers and libraries): single precision, broad phase only.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
# The command line of every program (src/apps/cli.h); header-only.
find_package(CLI11 REQUIRED)

if(SFRSCC_WITH_ROS)
  find_package(catkin REQUIRED COMPONENTS
    roscpp rosbag std_msgs std_srvs geometry_msgs sensor_msgs visualization_msgs rosgraph_msgs tf2_msgs
    message_generation)
  file(GLOB SFRSCC_MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
  add_message_files(FILES ${SFRSCC_MSG_FILES})
  generate_messages(DEPENDENCIES std_msgs geometry_msgs)
  catkin_package(CATKIN_DEPENDS roscpp rosbag std_msgs std_srvs geometry_msgs sensor_msgs visualization_msgs
                 rosgraph_msgs tf2_msgs message_runtime)
  set(SFRSCC_BIN_DIR ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
  # catkin's layout: programs in lib/sfrscc_dem (where rosrun looks), libraries in lib, data in
  # share/sfrscc_dem (beside the package.xml that catkin_package installs).
  set(SFRSCC_INSTALL_BIN_DIR ${CATKIN_PACKAGE_BIN_DESTINATION})
  set(SFRSCC_INSTALL_LIB_DIR ${CATKIN_PACKAGE_LIB_DESTINATION})
  set(SFRSCC_INSTALL_SHARE_DIR ${CATKIN_PACKAGE_SHARE_DESTINATION})
else()
  set(SFRSCC_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
  include(GNUInstallDirs)
  set(SFRSCC_INSTALL_BIN_DIR ${CMAKE_INSTALL_BINDIR})
  set(SFRSCC_INSTALL_LIB_DIR ${CMAKE_INSTALL_LIBDIR})
  set(SFRSCC_INSTALL_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/${PROJECT_NAME})
  install(FILES package.xml DESTINATION ${SFRSCC_INSTALL_SHARE_DIR})
endif()
# Every program lands in one folder (the devel space's lib/sfrscc_dem with ROS, so rosrun finds it).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${SFRSCC_BIN_DIR})

# Installed programs find the package's shared libraries relative to themselves, wherever the
# prefix is (an install space moved, or installed with DESTDIR); no LD_LIBRARY_PATH needed.
file(RELATIVE_PATH SFRSCC_BIN_TO_LIB /${SFRSCC_INSTALL_BIN_DIR} /${SFRSCC_INSTALL_LIB_DIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${SFRSCC_BIN_TO_LIB};$ORIGIN")

# sfrscc_install(TARGET...): the install rule of each layer's programs and shared libraries
# (static libraries are linked into the programs and not installed: no C++ API is exported).
function(sfrscc_install)
  foreach(t ${ARGN})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      install(TARGETS ${t} RUNTIME DESTINATION ${SFRSCC_INSTALL_BIN_DIR})
    elseif(type STREQUAL "SHARED_LIBRARY")
      install(TARGETS ${t} LIBRARY DESTINATION ${SFRSCC_INSTALL_LIB_DIR})
    endif()
  endforeach()
endfunction()

# Developers may build a subset of the layers (e.g. -DSFRSCC_SKIP_LAYERS="render;apps").
set(SFRSCC_SKIP_LAYERS "" CACHE STRING "Layers not to build (developer option)")
add_subdirectory(src/core)
foreach(layer analysis io render sim apps report)
  if(NOT layer IN_LIST SFRSCC_SKIP_LAYERS)
    add_subdirectory(src/${layer})
  endif()
endforeach()
if(SFRSCC_WITH_ROS)
  add_subdirectory(src/ros)
endif()

# The launch-free scripts, scenarios, rviz configuration and examples, for an installed package:
# lib.sh tells an installed copy (no CMakeLists.txt beside it) from the source tree.
install(PROGRAMS
  launch_free_scripts/cast.sh launch_free_scripts/monitor.sh launch_free_scripts/render.sh
  launch_free_scripts/view.sh launch_free_scripts/pour_commands.sh launch_free_scripts/pour_commands.py
  DESTINATION ${SFRSCC_INSTALL_SHARE_DIR}/launch_free_scripts)
install(FILES launch_free_scripts/lib.sh launch_free_scripts/debian-packages.txt
  DESTINATION ${SFRSCC_INSTALL_SHARE_DIR}/launch_free_scripts)
install(DIRECTORY launch_free_scripts/scenarios/ DESTINATION ${SFRSCC_INSTALL_SHARE_DIR}/launch_free_scripts/scenarios
  FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY launch_free_scripts/rviz/ DESTINATION ${SFRSCC_INSTALL_SHARE_DIR}/launch_free_scripts/rviz
  FILES_MATCHING PATTERN "*.rviz")
install(PROGRAMS docs/examples/read_cast.py DESTINATION ${SFRSCC_INSTALL_SHARE_DIR}/examples)

if(SFRSCC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SFRSCC_BUILD_TESTS OR SFRSCC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
