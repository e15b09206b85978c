# Build, install and export rules shared by every graspx library.
#
#   graspx_add_library(<folder> DEPS <targets...> [PRIVATE_DEPS <targets...>]
#                      [SYSTEM_INCLUDES <dirs...>])
#
# One library per code folder: sources are <folder>/src/*.cpp, public headers
# <folder>/include/graspx/<folder>/*.h, built-in data <folder>/models/.
# Sources are globbed with CONFIGURE_DEPENDS so a new file is picked up by the
# next build. The library is a shared library graspx_<folder> (an INTERFACE
# library when it has no sources), aliased graspx::<folder>, installed with
# its headers and models and exported as graspx::<folder> in the graspx
# package (docs/package.md). Shared, so that a program built against an
# installed prefix finds the models relative to the library it loaded
# (core/data_dir.h) and the private dependencies (FCL, Bullet, assimp, ...)
# stay out of the consumers' link lines.
#
# DEPS are public (the library's headers or inline code need them), and every
# external one must be listed in graspx_external_package below so that
# graspxConfig.cmake can find it again (find_dependency). PRIVATE_DEPS and
# SYSTEM_INCLUDES are the implementation's only.
#
#   graspx_add_umbrella()   (once, after every library)
#
# adds graspx::graspx, which links every library, and writes the package
# files (graspxConfig.cmake, graspxConfigVersion.cmake, graspxTargets.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GRASPX_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/graspx")
# Built-in models: <prefix>/share/graspx/<folder>/models, the same layout as
# the source tree's <folder>/models (core/data_dir.h).
set(GRASPX_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/graspx")

# Installed programs and libraries find the libraries beside them, wherever
# the prefix is moved.
file(RELATIVE_PATH _graspx_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_graspx_bin_to_lib}")

# find_dependency() arguments of the external packages whose targets may be
# public DEPS, by the target's namespace (or name): those that public headers
# use (nlohmann_json: for the JSON documents of the use-case library). Add a
# package here only when a public header needs it.
function(graspx_external_package dep out)
  string(REGEX REPLACE "::.*" "" ns "${dep}")
  set(known_Eigen3 "Eigen3 NO_MODULE")
  set(known_nlohmann_json "nlohmann_json")
  set(known_Threads "Threads")
  if(NOT DEFINED known_${ns})
    message(FATAL_ERROR "graspx_add_library: public dependency '${dep}' has no entry in "
                        "graspx_external_package (cmake/graspx.cmake): add the package that "
                        "provides it, so that the installed graspxConfig.cmake finds it")
  endif()
  set(${out} "${known_${ns}}" PARENT_SCOPE)
endfunction()

function(graspx_add_library folder)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS;SYSTEM_INCLUDES" ${ARGN})
  set(target graspx_${folder})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(sources)
    add_library(${target} SHARED ${sources})
    target_include_directories(${target}
      PUBLIC $<BUILD_INTERFACE:${include_dir}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE ${GRASPX_WARNINGS})
    if(ARG_SYSTEM_INCLUDES)
      target_include_directories(${target} SYSTEM PRIVATE ${ARG_SYSTEM_INCLUDES})
    endif()
    target_compile_definitions(${target} PRIVATE GRASPX_VERSION="${PROJECT_VERSION}")
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${include_dir}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    if(ARG_SYSTEM_INCLUDES)
      message(FATAL_ERROR "graspx_add_library(${folder}): SYSTEM_INCLUDES need sources")
    endif()
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder})
  add_library(graspx::${folder} ALIAS ${target})

  foreach(dep IN LISTS ARG_DEPS)
    if(NOT dep MATCHES "^graspx::")
      graspx_external_package(${dep} package)
      set_property(GLOBAL APPEND PROPERTY GRASPX_FIND_DEPENDENCIES "${package}")
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY GRASPX_LIBRARIES ${target})

  install(TARGETS ${target} EXPORT graspxTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(EXISTS ${include_dir})
    install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/models)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/models DESTINATION ${GRASPX_INSTALL_DATADIR}/${folder}
      PATTERN "*.py" EXCLUDE)
  endif()
endfunction()

function(graspx_add_umbrella)
  get_property(libraries GLOBAL PROPERTY GRASPX_LIBRARIES)
  add_library(graspx_graspx INTERFACE)
  target_link_libraries(graspx_graspx INTERFACE ${libraries})
  set_target_properties(graspx_graspx PROPERTIES EXPORT_NAME graspx)
  add_library(graspx::graspx ALIAS graspx_graspx)
  install(TARGETS graspx_graspx EXPORT graspxTargets)

  get_property(packages GLOBAL PROPERTY GRASPX_FIND_DEPENDENCIES)
  list(REMOVE_DUPLICATES packages)
  set(GRASPX_FIND_DEPENDENCY_LINES "")
  foreach(package IN LISTS packages)
    string(APPEND GRASPX_FIND_DEPENDENCY_LINES "find_dependency(${package})\n")
  endforeach()

  install(EXPORT graspxTargets NAMESPACE graspx:: DESTINATION ${GRASPX_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/graspxConfig.cmake.in
    ${PROJECT_BINARY_DIR}/graspxConfig.cmake INSTALL_DESTINATION ${GRASPX_INSTALL_CMAKEDIR}
    PATH_VARS CMAKE_INSTALL_BINDIR GRASPX_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspxConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/graspxConfig.cmake
                ${PROJECT_BINARY_DIR}/graspxConfigVersion.cmake
          DESTINATION ${GRASPX_INSTALL_CMAKEDIR})
endfunction()
