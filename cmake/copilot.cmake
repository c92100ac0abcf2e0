# Project-wide helpers: warnings, sanitizers and the one-line library/executable/test declarations.

set(COPILOT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wconversion -Wsign-conversion -Wnull-dereference
    -Wformat=2 -Werror)
# GCC 12 reports false -Wrestrict errors inside libstdc++'s std::string at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND COPILOT_WARNINGS -Wno-restrict)
endif()

if(COPILOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Applies the project's warning set (errors) to one of its own targets.
function(copilot_defaults target)
  target_compile_options(${target} PRIVATE ${COPILOT_WARNINGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# copilot_library(<name> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# One library per source folder; include paths are rooted at the project root
# (#include "stack/core/pose.h").
function(copilot_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  copilot_defaults(${name})
endfunction()

# copilot_executable(<name> SOURCES ... DEPS ...): a thin main() over libraries.
function(copilot_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  copilot_defaults(${name})
endfunction()
