# The Python module softdob (issue 23): softdob/__init__.py (pure Python) over the compiled
# softdob._core (pybind11). In the build tree the package is build/python/softdob
# (PYTHONPATH=build/python); installed, it goes to lib/python3/dist-packages/softdob under
# the prefix (SOFTDOB_PYTHON_INSTALL_DIR), beside the C++ package.
pybind11_add_module(softdob_python_core NO_EXTRAS  # no LTO: a slow serial link for no measured gain
  src/module.cc
  src/bind_problems.cc
  src/bind_estimation.cc
  src/bind_learning.cc
  src/bind_identification.cc)
set_target_properties(softdob_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/softdob)
target_include_directories(softdob_python_core PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(softdob_python_core PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(softdob_python_core PRIVATE softdob::estimation softdob::identification
                      softdob::learning softdob::problems glog::glog)

file(GLOB _softdob_py RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/softdob ${CMAKE_CURRENT_SOURCE_DIR}/softdob/*.py)
foreach(f ${_softdob_py})
  configure_file(softdob/${f} ${CMAKE_CURRENT_BINARY_DIR}/softdob/${f} COPYONLY)
endforeach()

set(SOFTDOB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the Python package softdob is installed, relative to the prefix")
install(TARGETS softdob_python_core LIBRARY DESTINATION ${SOFTDOB_PYTHON_INSTALL_DIR}/softdob)
foreach(f ${_softdob_py})
  install(FILES softdob/${f} DESTINATION ${SOFTDOB_PYTHON_INSTALL_DIR}/softdob)
endforeach()

if(BUILD_TESTING)
  # The pytest suite (python/tests), with the build tree's package and CLIs.
  add_test(NAME python_pytest
           COMMAND ${SOFTDOB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SOFTDOB_SOURCE_DIR=${PROJECT_SOURCE_DIR};SOFTDOB_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()
