# graspx_add_library(<folder> DEPS <targets...> [SYSTEM_INCLUDES <dirs...>])
# One library per code folder: sources are <folder>/src/*.cpp, public headers
# <folder>/include/graspx/<folder>/*.h. Globbed with CONFIGURE_DEPENDS so a new
# file is picked up by the next build.
function(graspx_add_library folder)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS;SYSTEM_INCLUDES" ${ARGN})
  set(target graspx_${folder})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE ${GRASPX_WARNINGS})
    if(ARG_SYSTEM_INCLUDES)
      target_include_directories(${target} SYSTEM PUBLIC ${ARG_SYSTEM_INCLUDES})
    endif()
    target_compile_definitions(${target} PRIVATE
      GRASPX_SOURCE_DATA_DIR="${GRASPX_SOURCE_DATA_DIR}"
      GRASPX_VERSION="${PROJECT_VERSION}")
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    if(ARG_SYSTEM_INCLUDES)
      target_include_directories(${target} SYSTEM INTERFACE ${ARG_SYSTEM_INCLUDES})
    endif()
  endif()
  add_library(graspx::${folder} ALIAS ${target})
endfunction()
