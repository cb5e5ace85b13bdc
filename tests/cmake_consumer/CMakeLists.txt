# A program built against the installed urplan package (tools/consumer_test.sh, run by .ci/run):
# cmake -S tests/cmake_consumer -B B -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(urplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(urplan 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE urplan::library)
