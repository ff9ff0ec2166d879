# Common compile settings and the one-library-per-module helper.

add_library(fednav_options INTERFACE)
target_compile_options(fednav_options INTERFACE -Wall -Wextra -Wpedantic)
if(FEDNAV_WERROR)
  target_compile_options(fednav_options INTERFACE -Werror)
endif()
if(FEDNAV_SANITIZE)
  target_compile_options(fednav_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(fednav_options INTERFACE -fsanitize=address,undefined)
endif()
if(FEDNAV_FUZZ)
  target_compile_options(fednav_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(fednav_options INTERFACE -fsanitize=address,undefined)
endif()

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
  set_property(GLOBAL APPEND PROPERTY FEDNAV_MODULES fednav_${name})
endfunction()
