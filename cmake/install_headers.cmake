# Installs the layers' headers as include/urplan/LAYER/NAME.h, their "src/LAYER/..." and
# "planners/..." includes rewritten to "urplan/LAYER/..." and "urplan/planning/...".
# Run by `cmake --install` (CMakeLists.txt sets URPLAN_SOURCE_DIR and URPLAN_HEADER_DESTINATION).
file(GLOB _headers RELATIVE "${URPLAN_SOURCE_DIR}" "${URPLAN_SOURCE_DIR}/src/*/*.h"
     "${URPLAN_SOURCE_DIR}/planners/*.h")
foreach(header ${_headers})
  string(REGEX REPLACE "^src/" "" _target "${header}")
  string(REGEX REPLACE "^planners/" "planning/" _target "${_target}")
  file(READ "${URPLAN_SOURCE_DIR}/${header}" _text)
  string(REGEX REPLACE "#include \"src/" "#include \"urplan/" _text "${_text}")
  string(REGEX REPLACE "#include \"planners/" "#include \"urplan/planning/" _text "${_text}")
  set(_destination "${URPLAN_HEADER_DESTINATION}/${_target}")
  message(STATUS "Installing: ${_destination}")
  file(WRITE "${_destination}" "${_text}")
endforeach()
