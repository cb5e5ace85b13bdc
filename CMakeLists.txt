cmake_minimum_required(VERSION 3.25)
project(urplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(URPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for the whole build (cmake -DURPLAN_SANITIZE=ON).
option(URPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(URPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- MuJoCo 2.2.2 -------------------------------------------------------------------------------
# Debian's mujocoConfig.cmake points at /usr/include/libqhull_r/, which is not installed, so the
# header and library are found directly and wrapped in a target of our own.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY NAMES mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "MuJoCo not found: install Debian's libmujoco-dev (tools/install_deps.sh)")
endif()
file(STRINGS "${MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" _mj_version_line REGEX "#define mjVERSION_HEADER")
string(REGEX MATCH "[0-9]+" MUJOCO_VERSION_HEADER "${_mj_version_line}")
if(MUJOCO_VERSION_HEADER LESS 220 OR NOT MUJOCO_VERSION_HEADER LESS 230)
  message(FATAL_ERROR "MuJoCo ${MUJOCO_VERSION_HEADER} found; urplan is built for MuJoCo 2.2 (Debian libmujoco-dev 2.2.2)")
endif()
add_library(urplan_mujoco INTERFACE)
target_include_directories(urplan_mujoco SYSTEM INTERFACE "${MUJOCO_INCLUDE_DIR}")
target_link_libraries(urplan_mujoco INTERFACE "${MUJOCO_LIBRARY}")
message(STATUS "MuJoCo: ${MUJOCO_LIBRARY} (header version ${MUJOCO_VERSION_HEADER})")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
if(NOT NANOFLANN_INCLUDE_DIR)
  message(FATAL_ERROR "nanoflann not found: install Debian's libnanoflann-dev (tools/install_deps.sh)")
endif()
find_package(Threads REQUIRED)
# SHA-256 for the export header and the verification stamp (libssl-dev's libcrypto).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# OMPL (optional): its planners side by side with ours. Debian's OMPL CMake config lists Boost
# libraries that are not installed, so the header and library are found directly.
find_path(OMPL_INCLUDE_DIR ompl/geometric/SimpleSetup.h PATH_SUFFIXES ompl-1.5 ompl)
find_library(OMPL_LIBRARY NAMES ompl)
if(OMPL_INCLUDE_DIR AND OMPL_LIBRARY)
  set(URPLAN_HAVE_OMPL ON)
  message(STATUS "OMPL: ${OMPL_LIBRARY} (planners ompl:RRTConnect, ompl:RRT, ompl:RRTstar, ompl:BITstar)")
else()
  set(URPLAN_HAVE_OMPL OFF)
  message(STATUS "OMPL: not found (install libompl-dev for the ompl:* planners)")
endif()
# Reading MJCF for scene editing: tinyxml2, the library MuJoCo itself parses MJCF with.
find_path(TINYXML2_INCLUDE_DIR tinyxml2.h)
find_library(TINYXML2_LIBRARY NAMES tinyxml2)
if(NOT TINYXML2_INCLUDE_DIR OR NOT TINYXML2_LIBRARY)
  message(FATAL_ERROR "tinyxml2 not found: install Debian's libtinyxml2-dev (tools/install_deps.sh)")
endif()

# Headless rendering (urplan play): EGL + desktop OpenGL (Mesa's surfaceless platform on a CPU),
# libpng for frames. Optional: -DURPLAN_RENDER=OFF builds everything else.
option(URPLAN_RENDER "Build playback with EGL rendering (urplan play)" ON)
if(URPLAN_RENDER)
  find_package(OpenGL COMPONENTS EGL OpenGL)
  find_package(PNG)
  if(NOT OpenGL_EGL_FOUND OR NOT OpenGL_OpenGL_FOUND OR NOT PNG_FOUND)
    message(FATAL_ERROR "Rendering needs EGL, OpenGL and libpng: install libegl-dev libgl-dev "
                        "libegl-mesa0 libpng-dev (tools/install_deps.sh), or configure with "
                        "-DURPLAN_RENDER=OFF to build without urplan play")
  endif()
  message(STATUS "Rendering: EGL ${OPENGL_egl_LIBRARY}, PNG ${PNG_LIBRARIES}")
else()
  message(STATUS "Rendering: off (URPLAN_RENDER=OFF): urplan play is not built")
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()

# --- the library ---------------------------------------------------------------------------------
set(URPLAN_RENDER_SOURCES src/egl_context.cc src/renderer.cc src/png_io.cc src/frame_sink.cc
                          src/playback.cc)
list(TRANSFORM URPLAN_RENDER_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
file(GLOB URPLAN_SOURCES CONFIGURE_DEPENDS src/*.cc planners/*.cc)
list(REMOVE_ITEM URPLAN_SOURCES ${URPLAN_RENDER_SOURCES})
if(URPLAN_HAVE_OMPL)
  list(REMOVE_ITEM URPLAN_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/planners/ompl_none.cc")
else()
  list(REMOVE_ITEM URPLAN_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/planners/ompl_planner.cc")
endif()
add_library(urplan_core STATIC ${URPLAN_SOURCES})
target_include_directories(urplan_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(urplan_core SYSTEM PRIVATE "${NANOFLANN_INCLUDE_DIR}")
target_link_libraries(urplan_core PUBLIC urplan_mujoco Eigen3::Eigen nlohmann_json::nlohmann_json
                                         Threads::Threads OpenSSL::Crypto "${TINYXML2_LIBRARY}")
target_include_directories(urplan_core SYSTEM PRIVATE "${TINYXML2_INCLUDE_DIR}")
if(URPLAN_HAVE_OMPL)
  target_include_directories(urplan_core SYSTEM PRIVATE "${OMPL_INCLUDE_DIR}")
  target_link_libraries(urplan_core PRIVATE "${OMPL_LIBRARY}")
  target_compile_definitions(urplan_core PUBLIC URPLAN_HAVE_OMPL=1)
endif()

if(URPLAN_RENDER)
  add_library(urplan_render STATIC ${URPLAN_RENDER_SOURCES})
  target_link_libraries(urplan_render PUBLIC urplan_core OpenGL::EGL OpenGL::OpenGL PNG::PNG)
  target_compile_definitions(urplan_render PUBLIC URPLAN_HAVE_RENDER=1)
endif()

# --- the command line ----------------------------------------------------------------------------
file(GLOB URPLAN_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cc)
set(URPLAN_RENDER_TOOLS tools/cmd_play.cc tools/cmd_bench_play.cc)
list(TRANSFORM URPLAN_RENDER_TOOLS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
if(NOT URPLAN_RENDER)
  list(REMOVE_ITEM URPLAN_TOOL_SOURCES ${URPLAN_RENDER_TOOLS})
endif()
add_executable(urplan ${URPLAN_TOOL_SOURCES})
target_link_libraries(urplan PRIVATE urplan_core CLI11::CLI11)
if(URPLAN_RENDER)
  target_link_libraries(urplan PRIVATE urplan_render)
endif()

# --- tests ---------------------------------------------------------------------------------------
if(URPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB URPLAN_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cc)
  set(URPLAN_RENDER_TESTS tests/render_test.cc tests/play_test.cc)
  list(TRANSFORM URPLAN_RENDER_TESTS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  if(NOT URPLAN_RENDER)
    list(REMOVE_ITEM URPLAN_TEST_SOURCES ${URPLAN_RENDER_TESTS})
  endif()
  add_executable(urplan_tests ${URPLAN_TEST_SOURCES})
  target_link_libraries(urplan_tests PRIVATE urplan_core GTest::gmock GTest::gtest GTest::gtest_main)
  if(URPLAN_RENDER)
    target_link_libraries(urplan_tests PRIVATE urplan_render)
  endif()
  target_compile_definitions(urplan_tests PRIVATE
    URPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    URPLAN_BINARY="$<TARGET_FILE:urplan>")
  add_dependencies(urplan_tests urplan)
  gtest_discover_tests(urplan_tests DISCOVERY_TIMEOUT 60)
endif()
