# One folder per module; each module's tests are owned by its folder's CMakeLists.txt.
foreach(module problems learning identification estimation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(SOFTDOB_FUZZ)
  add_subdirectory(fuzz)
endif()
