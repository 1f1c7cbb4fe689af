# layer io: scenario files (YAML, yaml-cpp) and HDF5 cast files (HDF5 C API) with their XDMF
# sidecar. No ROS, no GL, and no dependency on src/core: the apps layer maps io::Scenario onto
# the engine's parameters.
add_library(sfrscc_io
  scenario.cc
  cast_file.cc
)
target_include_directories(sfrscc_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
# FindHDF5 (CMake >= 3.19) provides the imported targets hdf5::hdf5 / hdf5::hdf5_cpp; the cast
# file uses the C API only.
target_link_libraries(sfrscc_io PUBLIC yaml-cpp PRIVATE hdf5::hdf5)

# The version written into every cast file (root attribute program_version) is the package's.
file(READ ${PROJECT_SOURCE_DIR}/package.xml SFRSCC_PACKAGE_XML)
string(REGEX MATCH "<version>([^<]+)</version>" _ "${SFRSCC_PACKAGE_XML}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/package.xml)
set_source_files_properties(cast_file.cc PROPERTIES
  COMPILE_DEFINITIONS "SFRSCC_PROGRAM_VERSION=\"${PROJECT_NAME} ${CMAKE_MATCH_1}\"")
