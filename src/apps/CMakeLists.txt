# Command-line programs.
add_executable(sfrscc_cast sfrscc_cast.cc)
target_link_libraries(sfrscc_cast PRIVATE sfrscc_core)
