# The Python module `shadelab` (pybind11, Debian's python3), its pytest suite
# and its install. Built when pybind11, Python 3 and numpy are found; without
# them the tests skip with a message.
#
# The interpreter is pinned to Debian's own /usr/bin/python3: the python3
# first on PATH may be another one (pyenv, a venv) without numpy, and only
# Debian's packages are reachable.
set(SHADELAB_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for and tested with")
set(Python_EXECUTABLE ${SHADELAB_PYTHON})
find_package(Python 3 COMPONENTS Interpreter Development.Module OPTIONAL_COMPONENTS NumPy)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()

set(SHADELAB_PYTHON_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tests)
file(GLOB SHADELAB_PYTHON_TESTS CONFIGURE_DEPENDS ${SHADELAB_PYTHON_TESTS_DIR}/test_*.py)

set(missing "")
if(NOT Python_FOUND)
  set(missing "Python 3 with headers at ${SHADELAB_PYTHON} (apt install python3-dev)")
elseif(NOT pybind11_FOUND)
  set(missing "pybind11 (apt install pybind11-dev)")
elseif(NOT Python_NumPy_FOUND)
  set(missing "numpy for ${SHADELAB_PYTHON} (apt install python3-numpy)")
endif()
if(NOT missing STREQUAL "")
  message(STATUS "Python module not built: ${missing} not found; its tests will skip")
  add_test(NAME Python.skipped COMMAND sh -c "echo 'SKIPPED: the Python module was not built: ${missing} not found at configure time'; exit 77")
  set_tests_properties(Python.skipped PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()
message(STATUS "Python module: for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

# The static layers go into a shared object: they need position-independent
# code. -fno-semantic-interposition keeps GCC inlining and calling within the
# library as it does for the default PIE build (without it, -fPIC assumes any
# non-static function may be replaced at load time).
foreach(t ${SHADELAB_LAYERS})
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${t} PRIVATE -fno-semantic-interposition)
endforeach()

# Build tree layout = install layout: build/python/shadelab/{__init__.py,_core*.so},
# so PYTHONPATH=build/python imports it.
set(SHADELAB_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/shadelab)
# NO_EXTRAS: no LTO (it only slows the build; the hot code is in the static core).
pybind11_add_module(shadelab_python NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/frame.cpp
  src/mesh.cpp
  src/render.cpp
  src/diff.cpp
  src/gen.cpp
  src/models.cpp
)
set_target_properties(shadelab_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SHADELAB_PYTHON_PACKAGE_DIR})
target_link_libraries(shadelab_python PRIVATE shadelab::core shadelab_flags)
# Like the CLI, a front end: it may read the build facts of src/pipeline/build_info.h.
target_include_directories(shadelab_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
configure_file(shadelab/__init__.py ${SHADELAB_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# Install where Debian's python3 looks: /usr/lib/python3/dist-packages for the
# /usr prefix, <prefix>/lib/python3.X/dist-packages otherwise (on sys.path for
# /usr/local, the default prefix; and for /usr too, as `--install --prefix /usr`
# gives). Recomputed at each configure, so a new CMAKE_INSTALL_PREFIX is followed.
set(SHADELAB_PYTHON_INSTALL_DIR "" CACHE PATH
    "Where `cmake --install` puts the shadelab package, relative to the prefix (empty: Debian's dist-packages for the prefix)")
if(SHADELAB_PYTHON_INSTALL_DIR)
  set(python_install_dir ${SHADELAB_PYTHON_INSTALL_DIR})
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_install_dir lib/python3/dist-packages)
else()
  set(python_install_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
install(TARGETS shadelab_python LIBRARY DESTINATION ${python_install_dir}/shadelab)
install(FILES shadelab/__init__.py DESTINATION ${python_install_dir}/shadelab)

if(NOT SHADELAB_BUILD_TESTS)
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET ERROR_QUIET)
if(no_pytest)
  message(STATUS "pytest not found for ${Python_EXECUTABLE} (apt install python3-pytest): the Python tests will skip")
  add_test(NAME Python.skipped COMMAND sh -c "echo 'SKIPPED: pytest not found for ${Python_EXECUTABLE} at configure time (apt install python3-pytest)'; exit 77")
  set_tests_properties(Python.skipped PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()
# One ctest entry per test file; -p no:cacheprovider keeps .pytest_cache out of the source tree.
foreach(test_file ${SHADELAB_PYTHON_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME Python.${name}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SHADELAB_CLI=$<TARGET_FILE:shadelab>;SHADELAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;SHADELAB_TEST_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/plugins")
endforeach()
# The installed package imports from its install folder.
set(install_check ${CMAKE_CURRENT_BINARY_DIR}/install-check)
add_test(NAME Python.InstalledModuleImports
  COMMAND sh -c "rm -rf '${install_check}' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${install_check}' >/dev/null && \
    cd / && PYTHONPATH='${install_check}/${python_install_dir}' '${Python_EXECUTABLE}' -c \
    \"import shadelab; f = shadelab.render(image={'width': 8, 'height': 6}); assert f.color.shape == (6, 8, 3); assert shadelab.__file__.startswith('${install_check}'), shadelab.__file__\"")
