# Fails if a source outside common/dds (and the generated code, which is not in the tree)
# includes a Fast DDS or Fast CDR header. Run: cmake -DSOURCE_DIR=<repo> -P fastdds_includes.cmake
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/common/*.cpp ${SOURCE_DIR}/common/*.hpp ${SOURCE_DIR}/common/*.h
     ${SOURCE_DIR}/services/*.cpp ${SOURCE_DIR}/services/*.hpp ${SOURCE_DIR}/services/*.h
     ${SOURCE_DIR}/client/*.cpp ${SOURCE_DIR}/client/*.hpp ${SOURCE_DIR}/examples/*.cpp
     ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.hpp ${SOURCE_DIR}/tests/*.h)
set(offenders "")
set(checked 0)
foreach(f IN LISTS sources)
  if(f MATCHES "^common/dds/")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS ${SOURCE_DIR}/${f} hits REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](fastdds|fastrtps|fastcdr)/")
  foreach(h IN LISTS hits)
    string(STRIP "${h}" h)
    list(APPEND offenders "${f}: ${h}")
  endforeach()
endforeach()
if(checked LESS 50)
  message(FATAL_ERROR "only ${checked} sources found under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(offenders)
  list(JOIN offenders "\n  " text)
  message(FATAL_ERROR "Fast DDS headers outside common/dds:\n  ${text}")
endif()
message(STATUS "${checked} sources outside common/dds include no Fast DDS header")
