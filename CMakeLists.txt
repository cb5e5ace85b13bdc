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
# libFuzzer programs build/fuzz_* (clang only; implies URPLAN_SANITIZE): tools/fuzz.sh runs them.
option(URPLAN_FUZZ "Build the libFuzzer targets (clang; implies URPLAN_SANITIZE)" OFF)
# ThreadSanitizer (clang or gcc), for the threaded benchmark and checker tests (tools/sanitize.sh).
option(URPLAN_TSAN "Build with ThreadSanitizer" OFF)
if(URPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "URPLAN_FUZZ needs clang (CXX=clang++; Debian's clang and libclang-rt-14-dev)")
  endif()
  set(URPLAN_SANITIZE ON)
  # Coverage instrumentation only where the fuzz targets reach: the layer libraries (the parsers and what
  # they call) and the targets themselves. It costs about half again the compile time of a file,
  # and the CLI, renderer and test files need none of it.
  set(URPLAN_FUZZ_FLAGS -fsanitize=fuzzer-no-link)
endif()
if(URPLAN_TSAN)
  if(URPLAN_SANITIZE)
    message(FATAL_ERROR "URPLAN_TSAN and URPLAN_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(URPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Code for this machine's CPU (-march=native: AVX, FMA where it has them): the checker's pair
# loops then take four doubles at a time instead of two (src/collision/segment_pairs.h). Off by
# default, so that a build runs on any x86-64; such a build runs only on CPUs like the one that
# built it.
option(URPLAN_NATIVE "Build for this machine's CPU (-march=native)" OFF)
if(URPLAN_NATIVE)
  add_compile_options(-march=native)
endif()

# --- MuJoCo 2.2.2 -------------------------------------------------------------------------------
# Debian's mujocoConfig.cmake points at /usr/include/libqhull_r/, which libmujoco-dev does not
# install, so the header and library are found directly and wrapped in a target of our own.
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
# SHA-256 for the export header, the verification stamp and the model cache's keys (libmd-dev's
# libmd: a few kilobytes to load, where libcrypto costs a command ~2.4 ms of start-up).
find_path(MD_INCLUDE_DIR sha2.h)
find_library(MD_LIBRARY NAMES md)
if(NOT MD_INCLUDE_DIR OR NOT MD_LIBRARY)
  message(FATAL_ERROR "libmd not found: install Debian's libmd-dev (tools/install_deps.sh)")
endif()
# The model cache's MAC (keyed BLAKE2b) and the user's cache key: libsodium (libsodium-dev).
find_path(SODIUM_INCLUDE_DIR sodium.h)
find_library(SODIUM_LIBRARY NAMES sodium)
if(NOT SODIUM_INCLUDE_DIR OR NOT SODIUM_LIBRARY)
  message(FATAL_ERROR "libsodium not found: install Debian's libsodium-dev (tools/install_deps.sh)")
endif()
# Reading URDF (scene new --robot X.urdf): urdfdom (liburdfdom-dev), which includes TinyXML's
# header.
find_path(URDFDOM_INCLUDE_DIR urdf_parser/urdf_parser.h)
find_library(URDFDOM_LIBRARY NAMES urdfdom_model)
find_path(TINYXML_INCLUDE_DIR tinyxml.h)
if(NOT URDFDOM_INCLUDE_DIR OR NOT URDFDOM_LIBRARY OR NOT TINYXML_INCLUDE_DIR)
  message(FATAL_ERROR "urdfdom not found: install Debian's liburdfdom-dev (tools/install_deps.sh)")
endif()
# Reading MoveIt's planning scenes and requests (YAML): yaml-cpp (libyaml-cpp-dev).
find_path(YAMLCPP_INCLUDE_DIR yaml-cpp/yaml.h)
find_library(YAMLCPP_LIBRARY NAMES yaml-cpp)
if(NOT YAMLCPP_INCLUDE_DIR OR NOT YAMLCPP_LIBRARY)
  message(FATAL_ERROR "yaml-cpp not found: install Debian's libyaml-cpp-dev (tools/install_deps.sh)")
endif()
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
# Warnings as errors (CI: .ci/run sets URPLAN_WERROR=ON for tools/run_seed.sh's gcc build and
# tools/sanitize.sh's clang builds). On
# the project's own targets, not the Python module: pybind11 builds it
# with -flto, and GCC's LTO link would turn its own notes into errors.
option(URPLAN_WERROR "Treat compiler warnings as errors in urplan's own code" OFF)
set(URPLAN_WERROR_FLAGS "")
if(URPLAN_WERROR)
  set(URPLAN_WERROR_FLAGS -Werror)
endif()

# Python bindings (python/, the module urplan): pybind11 against Debian's Python. /usr/bin/python3
# is preferred when it exists: it is the interpreter that has Debian's numpy and pytest, while a
# python3 earlier on PATH (pyenv, a venv) may have neither. -DPython_EXECUTABLE=... overrides.
# Off under the sanitizers: an instrumented module cannot be loaded by an uninstrumented python3.
set(_urplan_python_default OFF)
set(_urplan_python_why "")
if(URPLAN_SANITIZE OR URPLAN_TSAN)
  set(_urplan_python_why "a sanitizer build (python3 cannot load an instrumented module)")
else()
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the bindings")
  endif()
  find_package(Python 3.7 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND)
    set(_urplan_python_why "no Python development files (install python3-dev)")
  elseif(NOT pybind11_FOUND)
    set(_urplan_python_why "pybind11 not found (install pybind11-dev)")
  else()
    set(_urplan_python_default ON)
  endif()
endif()
option(URPLAN_PYTHON "Build the Python module urplan (pybind11)" ${_urplan_python_default})
if(URPLAN_PYTHON AND NOT _urplan_python_default)
  message(FATAL_ERROR "URPLAN_PYTHON=ON, but: ${_urplan_python_why}; tools/install_deps.sh "
                      "installs pybind11-dev python3-dev python3-numpy python3-pytest")
endif()
if(URPLAN_PYTHON)
  message(STATUS "Python: module urplan for ${Python_EXECUTABLE} (${Python_VERSION}), "
                 "pybind11 ${pybind11_VERSION}: ${CMAKE_BINARY_DIR}/python/urplan")
elseif(_urplan_python_default)
  message(STATUS "Python: bindings off (URPLAN_PYTHON=OFF)")
else()
  message(STATUS "Python: bindings off: ${_urplan_python_why}")
endif()

# --- the libraries: one per layer ----------------------------------------------------------------
# Bottom to top (docs/DESIGN.md): each folder is a static library that links only the layers below
# it, so an include that points up fails to link as well as tools/check_layers.py.
#   core -> platform -> model -> kinematics, collision -> certify -> planning (planners/)
#   -> io, edit -> render -> app -> cli/, python/
set(URPLAN_LAYER_LIBRARIES "")
function(urplan_layer name folder)
  file(GLOB _sources CONFIGURE_DEPENDS ${folder}/*.cc)
  add_library(urplan_${name} STATIC ${_sources})
  target_include_directories(urplan_${name} PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
  target_link_libraries(urplan_${name} PUBLIC ${ARGN})
  target_compile_options(urplan_${name} PRIVATE ${URPLAN_WERROR_FLAGS})
  set(URPLAN_LAYER_LIBRARIES ${URPLAN_LAYER_LIBRARIES} urplan_${name} PARENT_SCOPE)
endfunction()
urplan_layer(core src/core urplan_mujoco Eigen3::Eigen)
# The one version (project() above), for `urplan --version` and Python's urplan.__version__.
target_compile_definitions(urplan_core PUBLIC URPLAN_VERSION="${PROJECT_VERSION}")
urplan_layer(platform src/platform urplan_core "${MD_LIBRARY}" Threads::Threads)
target_include_directories(urplan_platform SYSTEM PRIVATE "${MD_INCLUDE_DIR}")
urplan_layer(model src/model urplan_platform nlohmann_json::nlohmann_json "${TINYXML2_LIBRARY}"
             "${SODIUM_LIBRARY}" "${YAMLCPP_LIBRARY}")
# The model cache (src/model/model_cache.cc) reads MJCF for the files a model is made of; a
# problem may be a MoveIt request (src/model/moveit_request.cc, YAML).
target_include_directories(urplan_model SYSTEM PRIVATE "${TINYXML2_INCLUDE_DIR}" "${SODIUM_INCLUDE_DIR}"
                           "${YAMLCPP_INCLUDE_DIR}")
urplan_layer(kinematics src/kinematics urplan_model)
urplan_layer(collision src/collision urplan_model)
# The pair loops of the checker's hot path (explicit vector types): -O3 measured ~10 % faster than
# -O2 on them; -fno-math-errno lets the std::sqrt of targets without SSE2 be an instruction (its
# arguments are sums of squares: no errno to set).
set_source_files_properties(src/collision/segment_pairs.cc PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
urplan_layer(certify src/certify urplan_kinematics urplan_collision)
urplan_layer(planning planners urplan_certify)
# ompl_planner.cc (the entries, and the loader of OMPL's code) with OMPL, ompl_none.cc without.
# OMPL's code itself, ompl_search.cc, is not in the layer's library: it is the module
# liburplan_ompl.so that the urplan command loads for an ompl:* planner only (OMPL and its Boost
# libraries cost ~5 ms of start-up), and it is linked straight into the Python module and the tests.
include(GNUInstallDirs)
get_target_property(_planning_sources urplan_planning SOURCES)
list(FILTER _planning_sources EXCLUDE REGEX "ompl_search\\.cc$")
if(URPLAN_HAVE_OMPL)
  list(FILTER _planning_sources EXCLUDE REGEX "ompl_none\\.cc$")
  target_compile_definitions(urplan_planning PUBLIC URPLAN_HAVE_OMPL=1)
  target_compile_definitions(urplan_planning PRIVATE
    URPLAN_OMPL_MODULE_NAME="liburplan_ompl.so"
    URPLAN_OMPL_MODULE_RELATIVE="${CMAKE_INSTALL_LIBDIR}/urplan"
    URPLAN_OMPL_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/urplan/liburplan_ompl.so")
  target_link_libraries(urplan_planning PRIVATE ${CMAKE_DL_LIBS})
  add_library(urplan_ompl_objects OBJECT planners/ompl_search.cc)
  set_target_properties(urplan_ompl_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(urplan_ompl_objects SYSTEM PRIVATE "${OMPL_INCLUDE_DIR}")
  target_link_libraries(urplan_ompl_objects PRIVATE urplan_planning)
  target_compile_options(urplan_ompl_objects PRIVATE ${URPLAN_WERROR_FLAGS})
  # Its urplan symbols come from the program that loads it (cmake/urplan_exports.list).
  add_library(urplan_ompl MODULE $<TARGET_OBJECTS:urplan_ompl_objects>)
  target_link_libraries(urplan_ompl PRIVATE "${OMPL_LIBRARY}")
  set_target_properties(urplan_ompl PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
else()
  list(FILTER _planning_sources EXCLUDE REGEX "ompl_planner\\.cc$")
endif()
set_property(TARGET urplan_planning PROPERTY SOURCES ${_planning_sources})
target_include_directories(urplan_planning SYSTEM PRIVATE "${NANOFLANN_INCLUDE_DIR}")
urplan_layer(io src/io urplan_planning)
find_library(CONSOLE_BRIDGE_LIBRARY NAMES console_bridge)  # urdfdom's messages (libconsole-bridge-dev)
if(NOT CONSOLE_BRIDGE_LIBRARY)
  message(FATAL_ERROR "console_bridge not found: install Debian's libconsole-bridge-dev (tools/install_deps.sh)")
endif()
# Convex pieces of collision meshes (urplan model decompose): Qhull's reentrant library
# (libqhull-dev).
find_path(QHULL_INCLUDE_DIR libqhull_r/qhull_ra.h)
find_library(QHULL_LIBRARY NAMES qhull_r)
if(NOT QHULL_INCLUDE_DIR OR NOT QHULL_LIBRARY)
  message(FATAL_ERROR "Qhull not found: install Debian's libqhull-dev (tools/install_deps.sh)")
endif()
urplan_layer(edit src/edit urplan_model "${TINYXML2_LIBRARY}" "${URDFDOM_LIBRARY}" "${CONSOLE_BRIDGE_LIBRARY}"
             "${QHULL_LIBRARY}")
target_include_directories(urplan_edit SYSTEM PRIVATE "${QHULL_INCLUDE_DIR}")
target_include_directories(urplan_edit SYSTEM PRIVATE "${URDFDOM_INCLUDE_DIR}" "${TINYXML_INCLUDE_DIR}")
target_include_directories(urplan_edit SYSTEM PRIVATE "${TINYXML2_INCLUDE_DIR}")
if(URPLAN_RENDER)
  # EGL is loaded when a context is first made (src/render/egl_context.cc), not linked: the
  # commands that do not render do not pay its start-up. Its headers are still needed.
  urplan_layer(render src/render urplan_io PNG::PNG ${CMAKE_DL_LIBS})
  target_include_directories(urplan_render SYSTEM PRIVATE
    $<TARGET_PROPERTY:OpenGL::EGL,INTERFACE_INCLUDE_DIRECTORIES>
    $<TARGET_PROPERTY:OpenGL::OpenGL,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(urplan_render PUBLIC URPLAN_HAVE_RENDER=1)
  urplan_layer(app src/app urplan_io urplan_edit urplan_render "${YAMLCPP_LIBRARY}")
else()
  urplan_layer(app src/app urplan_io urplan_edit "${YAMLCPP_LIBRARY}")
endif()
target_include_directories(urplan_app SYSTEM PRIVATE "${YAMLCPP_INCLUDE_DIR}")
# Everything a front end or a test links.
add_library(urplan_library INTERFACE)
target_link_libraries(urplan_library INTERFACE urplan_app)
foreach(library ${URPLAN_LAYER_LIBRARIES})
  if(NOT library STREQUAL "urplan_render")
    # Coverage instrumentation only where the fuzz targets reach (the parsers and what they call).
    target_compile_options(${library} PRIVATE ${URPLAN_FUZZ_FLAGS})
  endif()
endforeach()
# The Python module links these static libraries into a shared object: position-independent code.
# -fno-semantic-interposition keeps -fPIC from stopping inlining and direct calls between the
# library's own functions (nothing interposes them: they are linked statically, and hidden in
# the module), so that the CLI runs at the speed of a build without the module.
if(URPLAN_PYTHON)
  foreach(library ${URPLAN_LAYER_LIBRARIES})
    set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_compile_options(${library} PRIVATE -fno-semantic-interposition)
    endif()
  endforeach()
endif()

# --- the command line ----------------------------------------------------------------------------
file(GLOB URPLAN_TOOL_SOURCES CONFIGURE_DEPENDS cli/*.cc)
set(URPLAN_RENDER_TOOLS cli/cmd_play.cc cli/cmd_bench_play.cc)
list(TRANSFORM URPLAN_RENDER_TOOLS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
if(NOT URPLAN_RENDER)
  list(REMOVE_ITEM URPLAN_TOOL_SOURCES ${URPLAN_RENDER_TOOLS})
endif()
add_executable(urplan ${URPLAN_TOOL_SOURCES})
target_link_libraries(urplan PRIVATE urplan_library CLI11::CLI11)
target_compile_options(urplan PRIVATE ${URPLAN_WERROR_FLAGS})
if(URPLAN_HAVE_OMPL)
  # The module binds to the program's urplan symbols, and to those only (cmake/urplan_exports.list).
  target_link_options(urplan PRIVATE
    "-Wl,--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/cmake/urplan_exports.list")
  set_property(TARGET urplan APPEND PROPERTY LINK_DEPENDS
    "${CMAKE_CURRENT_SOURCE_DIR}/cmake/urplan_exports.list")
  add_dependencies(urplan urplan_ompl)
endif()

# --- the Python module ---------------------------------------------------------------------------
# build/python/urplan/: the compiled _urplan and a copy of __init__.py, so that build/python on
# sys.path (tools/run_seed.sh writes a urplan.pth for it) makes `import urplan` work.
if(URPLAN_PYTHON)
  set(URPLAN_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/urplan")
  # The bindings, one file per area (python/module/bindings.h: what they share).
  pybind11_add_module(_urplan MODULE
    python/module/module.cc python/module/convert.cc python/module/errors.cc
    python/module/scene.cc python/module/planning.cc python/module/verify_export.cc
    python/module/tasks.cc python/module/render.cc python/module/bench.cc)
  target_link_libraries(_urplan PRIVATE urplan_library)
  if(URPLAN_HAVE_OMPL)
    target_sources(_urplan PRIVATE $<TARGET_OBJECTS:urplan_ompl_objects>)
    target_link_libraries(_urplan PRIVATE "${OMPL_LIBRARY}")
  endif()
  # The libraries' symbols stay inside the module (no clash with another module's Eigen or
  # MuJoCo wrappers), which also lets the linker bind their calls directly.
  target_link_options(_urplan PRIVATE -Wl,--exclude-libs,ALL)
  set_target_properties(_urplan PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${URPLAN_PYTHON_DIR}")
  add_custom_command(
    TARGET _urplan POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/__init__.py" "${URPLAN_PYTHON_DIR}/__init__.py")
  # The copy follows edits of __init__.py without a rebuild of the module.
  # The example models ship inside the package (urplan.data): mjcf/ as it is in the repository.
  add_custom_target(urplan_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/__init__.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/__init__.pyi"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/data.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/distributed.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/py.typed" "${URPLAN_PYTHON_DIR}/"
    COMMAND ${CMAKE_COMMAND} -E copy_directory "${CMAKE_CURRENT_SOURCE_DIR}/mjcf"
            "${URPLAN_PYTHON_DIR}/mjcf"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/__init__.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/__init__.pyi"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/data.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/distributed.py"
            "${CMAKE_CURRENT_SOURCE_DIR}/python/urplan/py.typed")
  add_dependencies(urplan_python_files _urplan)
endif()

# --- tests ---------------------------------------------------------------------------------------
if(URPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB URPLAN_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cc)
  set(URPLAN_RENDER_TESTS tests/render_test.cc tests/play_test.cc tests/user_arms_render_test.cc
    tests/task_play_test.cc tests/moveit_e2e_render_test.cc)
  list(TRANSFORM URPLAN_RENDER_TESTS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  if(NOT URPLAN_RENDER)
    list(REMOVE_ITEM URPLAN_TEST_SOURCES ${URPLAN_RENDER_TESTS})
  endif()
  add_executable(urplan_tests ${URPLAN_TEST_SOURCES})
  target_link_libraries(urplan_tests PRIVATE urplan_library GTest::gmock GTest::gtest GTest::gtest_main)
  if(URPLAN_HAVE_OMPL)
    target_sources(urplan_tests PRIVATE $<TARGET_OBJECTS:urplan_ompl_objects>)
    target_link_libraries(urplan_tests PRIVATE "${OMPL_LIBRARY}")
  endif()
  target_compile_options(urplan_tests PRIVATE ${URPLAN_WERROR_FLAGS})
  # The external headers most test files include, parsed once for all of them (clang: the
  # sanitizer build): the test files are about 40 % of its compile time, and their CPU time fell
  # from 475 s to 362 s. Not with GCC 12: from a precompiled header its system headers' warnings
  # are no longer silenced (a false -Warray-bounds in std::string's operator+, an error under
  # URPLAN_WERROR).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_precompile_headers(urplan_tests PRIVATE <gtest/gtest.h> <gmock/gmock.h>
      <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry> <mujoco/mujoco.h> <algorithm> <cmath>
      <filesystem> <fstream> <functional> <map> <memory> <optional> <random> <set> <sstream>
      <string> <vector>)
  endif()
  target_compile_definitions(urplan_tests PRIVATE
    URPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    URPLAN_BINARY="$<TARGET_FILE:urplan>")
  add_dependencies(urplan_tests urplan)
  if(URPLAN_SANITIZE OR URPLAN_TSAN)
    target_compile_definitions(urplan_tests PRIVATE URPLAN_SANITIZED=1)
  endif()
  # The tests' compiled models go to the build folder, not the user's cache (src/model/model_cache.h).
  set(URPLAN_TEST_CACHE_DIR "${CMAKE_BINARY_DIR}/test_model_cache")
  gtest_discover_tests(urplan_tests DISCOVERY_TIMEOUT 600
                       PROPERTIES ENVIRONMENT "URPLAN_CACHE_DIR=${URPLAN_TEST_CACHE_DIR}")
  # The layers: no include points up (tools/check_layers.py).
  add_test(NAME layers.includes_point_down
           COMMAND "${CMAKE_COMMAND}" -E env python3 "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py"
                   "${CMAKE_CURRENT_SOURCE_DIR}")
  if(URPLAN_PYTHON)
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest, numpy"
                    RESULT_VARIABLE _urplan_pytest_missing OUTPUT_QUIET ERROR_QUIET)
    if(_urplan_pytest_missing)
      message(STATUS "Python: no pytest or numpy for ${Python_EXECUTABLE}: the python.* tests "
                     "are left out (install python3-pytest python3-numpy)")
    endif()
  endif()
  if(URPLAN_PYTHON AND NOT _urplan_pytest_missing)
    # One ctest per pytest file (python.test_scene, ...): they run in parallel under ctest -j.
    file(GLOB URPLAN_PYTEST_FILES CONFIGURE_DEPENDS python/tests/test_*.py)
    foreach(test_file ${URPLAN_PYTEST_FILES})
      get_filename_component(test_name "${test_file}" NAME_WE)
      add_test(NAME python.${test_name}
               COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
               WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
      set_tests_properties(python.${test_name} PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;URPLAN_BINARY=$<TARGET_FILE:urplan>;URPLAN_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;URPLAN_CACHE_DIR=${URPLAN_TEST_CACHE_DIR}"
        TIMEOUT 1500)
    endforeach()
    # test_typing installs the package with pip, whose build step runs `cmake --build` for the
    # module: in a tree edited since its last build that relinks _urplan.so while the other
    # python.* tests import it (they then fail at import). It runs alone.
    if(TARGET python.test_typing OR EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/python/tests/test_typing.py")
      set_tests_properties(python.test_typing PROPERTIES RUN_SERIAL TRUE)
    endif()
  endif()
endif()

if(URPLAN_FUZZ)
  foreach(target problem trajectory urscript obstacles scene rtde secondary)
    add_executable(fuzz_${target} tests/fuzz/fuzz_${target}.cc)
    target_link_libraries(fuzz_${target} PRIVATE urplan_library)
    target_compile_options(fuzz_${target} PRIVATE ${URPLAN_FUZZ_FLAGS})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${target} PRIVATE URPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
endif()

# --- installing: the CLI, the libraries and their headers as a CMake package, the Python module ----
# Headers install under include/urplan/LAYER/ and are included as <urplan/LAYER/NAME.h>: the tree's
# "src/..." includes are rewritten on the way (cmake/install_headers.cmake), so that a consumer
# never sees the source layout. find_package(urplan) then gives urplan::library (everything) and
# urplan::LAYER for each layer.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(URPLAN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/urplan")
foreach(library ${URPLAN_LAYER_LIBRARIES})
  target_include_directories(${library} INTERFACE "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  string(REPLACE "urplan_" "" _layer_name "${library}")
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${_layer_name})
endforeach()
set_target_properties(urplan_library PROPERTIES EXPORT_NAME library)
set_target_properties(urplan_mujoco PROPERTIES EXPORT_NAME mujoco)
install(TARGETS ${URPLAN_LAYER_LIBRARIES} urplan_library urplan_mujoco EXPORT urplanTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(EXPORT urplanTargets NAMESPACE urplan:: DESTINATION "${URPLAN_INSTALL_CMAKEDIR}")
configure_package_config_file(cmake/urplanConfig.cmake.in "${CMAKE_BINARY_DIR}/urplanConfig.cmake"
                              INSTALL_DESTINATION "${URPLAN_INSTALL_CMAKEDIR}")
write_basic_package_version_file("${CMAKE_BINARY_DIR}/urplanConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/urplanConfig.cmake" "${CMAKE_BINARY_DIR}/urplanConfigVersion.cmake"
        DESTINATION "${URPLAN_INSTALL_CMAKEDIR}")
install(CODE "set(URPLAN_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")
              set(URPLAN_HEADER_DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_INCLUDEDIR}/urplan\")")
install(SCRIPT cmake/install_headers.cmake)
install(TARGETS urplan RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
if(URPLAN_HAVE_OMPL)
  install(TARGETS urplan_ompl LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/urplan")
endif()
if(URPLAN_PYTHON)
  # The module where Debian's python3 looks for packages of the prefix (dist-packages).
  set(URPLAN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/urplan"
      CACHE STRING "Where `cmake --install` puts the Python package urplan (relative to the prefix)")
  install(TARGETS _urplan LIBRARY DESTINATION "${URPLAN_PYTHON_INSTALL_DIR}")
  install(FILES python/urplan/__init__.py python/urplan/__init__.pyi python/urplan/data.py
    python/urplan/distributed.py
                python/urplan/py.typed DESTINATION "${URPLAN_PYTHON_INSTALL_DIR}")
  # The example models (urplan.data), as the wheel ships them.
  install(DIRECTORY mjcf/ DESTINATION "${URPLAN_PYTHON_INSTALL_DIR}/mjcf")
endif()
