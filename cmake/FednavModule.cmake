# Common compile settings and the one-library-per-module helper.

add_library(fednav_options INTERFACE)
target_compile_options(fednav_options INTERFACE -Wall -Wextra -Wpedantic)
if(FEDNAV_WERROR)
  target_compile_options(fednav_options INTERFACE -Werror)
endif()
if(FEDNAV_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # A unity source includes the .cpp files, so GCC takes each for a header and warns about its
  # classes that use the file's anonymous namespace; in a .cpp of its own that is correct. GCC's
  # maybe-uninitialized depends on what gets inlined, and a batch inlines across files: it flags
  # the move of a std::variant whose members all have initialisers.
  target_compile_options(fednav_options INTERFACE -Wno-subobject-linkage -Wno-maybe-uninitialized)
endif()
if(FEDNAV_SANITIZE)
  # Line tables (-g1) are all a sanitizer's stack trace needs, and compile in two thirds of -g's time.
  # UBSan's alignment check doubles the compile time of Eigen-heavy files: the fuzz build keeps it,
  # over the file parsers, the code that could read misaligned data.
  target_compile_options(fednav_options INTERFACE -fsanitize=address,undefined -fno-sanitize=alignment -g1
                                                  -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(fednav_options INTERFACE -fsanitize=address,undefined)
endif()
if(FEDNAV_FUZZ)
  target_compile_options(fednav_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(fednav_options INTERFACE -fsanitize=address,undefined)
endif()

# The headers nearly every file includes, precompiled once (FEDNAV_PRECOMPILE_HEADERS).
set(FEDNAV_PCH_HEADERS <algorithm> <array> <cmath> <cstddef> <cstdint> <functional> <map> <memory> <optional>
                       <string> <unordered_map> <utility> <vector> <Eigen/Core> <Eigen/Geometry>)

# fednav_speed_up(TARGET [NO_UNITY] [PCH_FROM OTHER_TARGET] [HEADERS ...]): the unity build (unless
# NO_UNITY) and the precompiled headers on TARGET, either its own (HEADERS) or reused from
# OTHER_TARGET (same flags).
function(fednav_speed_up target)
  cmake_parse_arguments(ARG "NO_UNITY" "PCH_FROM" "HEADERS" ${ARGN})
  if(FEDNAV_UNITY_BUILD AND NOT ARG_NO_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON)
  endif()
  if(NOT FEDNAV_PRECOMPILE_HEADERS)
    return()
  endif()
  # PCL's targets add -fPIC, and GCC refuses a precompiled header built without it: a target that
  # links PCL directly precompiles its own.
  get_target_property(links ${target} LINK_LIBRARIES)
  if(ARG_PCH_FROM AND NOT "${links}" MATCHES "pcl_")
    target_precompile_headers(${target} REUSE_FROM ${ARG_PCH_FROM})
  elseif(ARG_PCH_FROM)
    get_target_property(headers ${ARG_PCH_FROM} PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${headers})
  else()
    target_precompile_headers(${target} PRIVATE ${ARG_HEADERS})
  endif()
endfunction()

# fednav_module(NAME [PUBLIC deps...] [PRIVATE deps...])
# Builds src/NAME/*.cpp into the static library fednav_NAME with the public headers in include/.
# A module folder that has no sources yet defines no target.
function(fednav_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${name}/*.cpp")
  if(NOT sources)
    return()
  endif()
  add_library(fednav_${name} STATIC ${sources})
  target_include_directories(fednav_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                            PRIVATE "${PROJECT_SOURCE_DIR}/src")
  set(public_deps "")
  foreach(dep IN LISTS ARG_PUBLIC)
    if(NOT dep MATCHES "^fednav_" OR TARGET ${dep})
      list(APPEND public_deps ${dep})
    endif()
  endforeach()
  # The warning and sanitizer flags are the project's own: they reach its targets, not an installed
  # package's users.
  target_link_libraries(fednav_${name} PUBLIC ${public_deps} $<BUILD_INTERFACE:fednav_options> PRIVATE ${ARG_PRIVATE})
  # Installed as fednav::NAME (find_package(fednav), cmake/FednavInstall.cmake).
  set_target_properties(fednav_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(fednav::${name} ALIAS fednav_${name})
  if(name STREQUAL "core")
    fednav_speed_up(fednav_core HEADERS ${FEDNAV_PCH_HEADERS})
  else()
    fednav_speed_up(fednav_${name} PCH_FROM fednav_core)
  endif()
  set_property(GLOBAL APPEND PROPERTY FEDNAV_MODULES fednav_${name})
endfunction()
