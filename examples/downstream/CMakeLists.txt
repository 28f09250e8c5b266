# A downstream project using an installed softdob through find_package (configured, built
# and run by scripts/test.sh against a fresh install). It also compiles one translation
# unit that includes every installed header, so a public header that needs an uninstalled
# (internal/) one fails here, and it refuses an install tree that contains internal headers.
cmake_minimum_required(VERSION 3.22)
project(softdob_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(softdob REQUIRED)

get_target_property(_softdob_include softdob::estimation INTERFACE_INCLUDE_DIRECTORIES)
list(GET _softdob_include 0 _softdob_include)
file(GLOB_RECURSE _headers RELATIVE ${_softdob_include} ${_softdob_include}/*.h)
if(NOT _headers)
  message(FATAL_ERROR "no softdob headers under ${_softdob_include}")
endif()
set(_all "// Generated: every installed softdob header.\n")
foreach(h ${_headers})
  if(h MATCHES "(^|/)internal/")
    message(FATAL_ERROR "installed tree contains an internal header: ${h}")
  endif()
  string(APPEND _all "#include \"${h}\"\n")
endforeach()
list(LENGTH _headers _count)
message(STATUS "downstream: ${_count} installed softdob headers, none internal")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cc "${_all}")

add_executable(downstream_demo main.cc ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cc)
target_link_libraries(downstream_demo PRIVATE softdob::estimation softdob::identification)
