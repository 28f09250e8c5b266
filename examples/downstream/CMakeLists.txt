# A downstream project using an installed softdob through find_package (configured, built
# and run by scripts/test.sh against a fresh install).
cmake_minimum_required(VERSION 3.22)
project(softdob_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(softdob REQUIRED)
add_executable(downstream_demo main.cc)
target_link_libraries(downstream_demo PRIVATE softdob::estimation)
