# One folder per module; each module's tests are owned by its folder's CMakeLists.txt.
foreach(module problems learning identification estimation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(SOFTDOB_FUZZ)
  add_subdirectory(fuzz)
endif()
add_test(NAME softdob_citations_test COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_citations.py --strict ${PROJECT_SOURCE_DIR})
# The project's rule: no function longer than 150 lines, tests and benchmarks included
# (scripts/function_lengths.py lists the longest and exits 1 past the limit).
add_test(NAME softdob_function_length_test
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --limit=150 ${PROJECT_SOURCE_DIR})
