# Writes OUT (a header defining RHIZODEM_VERSION) from `git describe` of SRC,
# only when it changed, so that every build stamps the code it was built from.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE v OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT v)
  set(v "unknown")
endif()
set(text "#define RHIZODEM_VERSION \"0.1.0+${v}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
