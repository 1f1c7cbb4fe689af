# Run at every build (cmake -P, from the sfrscc_revision target of src/io/CMakeLists.txt): writes
# the git commit of the source tree into a header for the cast files' program_version, so that a
# cast can be traced to the code that computed it. The header is rewritten only when the commit
# (or its dirty state) changed, so an unchanged tree recompiles nothing.
# Inputs: SOURCE_DIR (the project), OUTPUT (the header).
set(revision "unknown (not a git checkout)")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE described RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND NOT described STREQUAL "")
    set(revision "${described}")
  endif()
endif()
set(content "// Generated at build time by src/io/revision.cmake; do not edit.\n#pragma once\n#define SFRSCC_GIT_REVISION \"${revision}\"\n")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUTPUT}" "${content}")
endif()
