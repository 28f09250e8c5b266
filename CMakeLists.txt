cmake_minimum_required(VERSION 3.22)
project(softdob VERSION 0.1.0 LANGUAGES CXX)

# softdob: data-driven disturbance observers for soft robots (see README.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the GoogleTest suite" ON)
option(BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(SOFTDOB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOFTDOB_FUZZ "Build the libFuzzer targets (clang; implies ASan + UBSan)" OFF)
# With SOFTDOB_SANITIZE: OFF compiles the tests' own translation units with ASan only (the
# libraries and tools keep ASan + UBSan, and every test still runs their code under both).
# UBSan doubles a test TU's compile time at -O1 (kinematics_test.cc: 24 s with both, 12.5 s
# ASan only, 9 s neither) for checks of harness code and of the header templates a test
# instantiates itself; the sanitizer stage of scripts/test.sh turns it off.
option(SOFTDOB_SANITIZE_TEST_UB "UBSan in the tests' own translation units too" ON)
# OFF: leave out the command-line tools that no test runs (softdob_mujoco_twin; the
# sanitizer stage of scripts/test.sh). Their library code is tested either way.
option(SOFTDOB_UNTESTED_TOOLS "Build the tools no test runs" ON)

if(SOFTDOB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SOFTDOB_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(SOFTDOB_SANITIZE ON)
endif()
if(SOFTDOB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte malloc alignment under ASan (Memory.h checks
  # __SANITIZE_ADDRESS__) and switches to its own offset-header allocator, while Debian's
  # libceres (built without ASan) uses plain malloc: Eigen objects allocated in Ceres and
  # freed in our code (e.g. GradientChecker::ProbeResults) then read outside their block.
  # ASan's malloc is 16-byte aligned too, so keep Eigen on plain malloc, as Ceres is.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# SUNDIALS CVODE: the stiff (BDF) integrator of the simulator; no chosen dependency has one.
find_package(SUNDIALS 6 REQUIRED)
# MuJoCo 2.2 (Debian libmujoco-dev): the independent-physics twin (problems/mujoco_twin.h).
find_package(mujoco 2.2 REQUIRED)

set(SOFTDOB_WARNINGS -Wall -Wextra)

# softdob_add_library(NAME SOURCES... DEPS ...): one library per top-level folder,
# with the alias softdob::NAME and include paths rooted at the repository.
function(softdob_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(softdob_${name} ${ARG_SOURCES})
  add_library(softdob::${name} ALIAS softdob_${name})
  set_target_properties(softdob_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(softdob_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/softdob>)
  target_compile_options(softdob_${name} PRIVATE ${SOFTDOB_WARNINGS})
  target_link_libraries(softdob_${name} PUBLIC ${ARG_DEPS})
  install(TARGETS softdob_${name} EXPORT softdobTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The folder's public headers; those in ${name}/internal/ (implementation details, CLI
  # helpers, Ceres cost functions) are not installed (scripts/test.sh checks the tree).
  file(GLOB _headers RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${name}/*.h)
  foreach(h ${_headers})
    get_filename_component(_dir ${h} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softdob/${_dir})
  endforeach()
endfunction()

# softdob_add_tool(NAME SOURCE DEPS...): a gflags command-line job.
function(softdob_add_tool name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${SOFTDOB_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARGN} gflags glog::glog)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

foreach(module problems learning identification estimation)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The Python module softdob (python/, issue 23), with pybind11 (Debian pybind11-dev): ON when
# pybind11 and a Python 3 with NumPy are found. The interpreter is SOFTDOB_PYTHON_EXECUTABLE,
# by default Debian's /usr/bin/python3 (the one python3-numpy and python3-pytest install
# into; a python3 first on PATH, e.g. pyenv's, may not see them), else python3 on PATH.
if(EXISTS /usr/bin/python3)
  set(_softdob_python /usr/bin/python3)
else()
  find_program(_softdob_python python3)
endif()
set(SOFTDOB_PYTHON_EXECUTABLE "${_softdob_python}" CACHE FILEPATH "Python 3 of the softdob module")
set(_softdob_python_default OFF)
if(SOFTDOB_PYTHON_EXECUTABLE)
  execute_process(COMMAND ${SOFTDOB_PYTHON_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE _softdob_numpy OUTPUT_QUIET ERROR_QUIET)
  set(Python_EXECUTABLE ${SOFTDOB_PYTHON_EXECUTABLE})
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND AND _softdob_numpy EQUAL 0)
    set(_softdob_python_default ON)
  endif()
endif()
option(SOFTDOB_PYTHON "Build the Python module (pybind11)" ${_softdob_python_default})
if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # softdob_add_test(NAME SOURCES... DEPS ...): one GoogleTest binary, registered with ctest.
  function(softdob_add_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE ${SOFTDOB_WARNINGS})
    if(SOFTDOB_SANITIZE AND NOT SOFTDOB_SANITIZE_TEST_UB)
      target_compile_options(${name} PRIVATE -fno-sanitize=undefined)
    endif()
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE SOFTDOB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SOFTDOB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endfunction()
  add_subdirectory(tests)
endif()

if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# SOFTDOB_PYTHON=ON (scripts/test.sh passes it) without pybind11 or NumPy is a configuration
# error, not a build without the module (and without its ctest python_pytest).
if(SOFTDOB_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "SOFTDOB_PYTHON needs pybind11 (Debian pybind11-dev) for "
            "'${SOFTDOB_PYTHON_EXECUTABLE}'; scripts/install_deps.sh installs it")
  endif()
  if(NOT _softdob_numpy EQUAL 0)
    message(FATAL_ERROR "SOFTDOB_PYTHON needs NumPy: '${SOFTDOB_PYTHON_EXECUTABLE} -c \"import numpy\"' "
            "failed (Debian python3-numpy; scripts/install_deps.sh installs it)")
  endif()
  add_subdirectory(python)
endif()

# Exported package: find_package(softdob) then link softdob::estimation.
install(EXPORT softdobTargets NAMESPACE softdob:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softdob)
configure_package_config_file(cmake/softdobConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softdobConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softdob)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softdobConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softdobConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/softdobConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softdob)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softdob)
