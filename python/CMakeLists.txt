# The Python module `graspx` (docs/python.md): pybind11 bindings of the
# use-case library, one function per command, returning the command's --json
# document. Built when pybind11 is found (Debian: pybind11-dev), for Debian's
# /usr/bin/python3 unless Python_EXECUTABLE says otherwise.
option(GRASPX_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(NOT GRASPX_BUILD_PYTHON)
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the graspx module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "graspx: pybind11 not found, the Python module is not built "
                 "(install pybind11-dev: scripts/setup.sh)")
  return()
endif()
message(STATUS "graspx: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation. LTO compiles the bindings a second
# time in a serial link step (lto-wrapper warned of it in every build), and
# there is little to gain: the module only converts and forwards to the
# shared graspx libraries.
pybind11_add_module(graspx_python MODULE NO_EXTRAS ${python_sources})
target_link_libraries(graspx_python PRIVATE graspx::experience nlohmann_json::nlohmann_json)
target_compile_options(graspx_python PRIVATE ${GRASPX_WARNINGS})
target_compile_definitions(graspx_python PRIVATE GRASPX_VERSION="${PROJECT_VERSION}")
# The build tree's module is build/python/graspx.<abi>.so: PYTHONPATH=build/python.
set_target_properties(graspx_python PROPERTIES
  OUTPUT_NAME graspx
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

# Installed to <prefix>/lib/pythonX.Y/site-packages (the layout of pip
# --prefix; PYTHONPATH=<prefix>/lib/pythonX.Y/site-packages), finding the
# graspx libraries in <prefix>/<libdir> through its RPATH.
set(GRASPX_INSTALL_PYTHONDIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "where the Python module is installed, relative to the prefix")
file(RELATIVE_PATH _graspx_py_to_lib "/${GRASPX_INSTALL_PYTHONDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(graspx_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_graspx_py_to_lib}")
install(TARGETS graspx_python LIBRARY DESTINATION ${GRASPX_INSTALL_PYTHONDIR})

if(GRASPX_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest"
                  RESULT_VARIABLE _graspx_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_graspx_no_pytest)
    message(WARNING "graspx: ${Python_EXECUTABLE} has no pytest (python3-pytest): "
                    "the Python tests are not run")
    return()
  endif()
  add_test(NAME python_graspx
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --graspx-module-dir=$<TARGET_FILE_DIR:graspx_python>
                   --graspx-exe=$<TARGET_FILE:graspx>
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_graspx PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:graspx_python>;GRASPX_EXE=$<TARGET_FILE:graspx>"
    TIMEOUT 600)
endif()
