# The Python package spam (cffi, API mode), built into ${CMAKE_BINARY_DIR}/python/spam so that
#   PYTHONPATH=${CMAKE_BINARY_DIR}/python /usr/bin/python3 -c "import spam"
# works from the build tree. The extension carries libspam's directory as its rpath.
set(SPAM_PY_SRC ${CMAKE_CURRENT_SOURCE_DIR}/spam)
set(SPAM_PY_OUT ${CMAKE_BINARY_DIR}/python)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"
                OUTPUT_VARIABLE SPAM_PY_EXT_SUFFIX OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(SPAM_PY_EXT ${SPAM_PY_OUT}/spam/_spam_cffi${SPAM_PY_EXT_SUFFIX})

# the runtime modules; the builder and the flat C layer are compiled into the extension
file(GLOB SPAM_PY_MODULES CONFIGURE_DEPENDS ${SPAM_PY_SRC}/*.py)
list(FILTER SPAM_PY_MODULES EXCLUDE REGEX "/_build\\.py$")

add_custom_command(
  OUTPUT ${SPAM_PY_EXT}
  COMMAND ${CMAKE_COMMAND} -E env
          SPAM_INCLUDE_DIR=${CMAKE_SOURCE_DIR}/libspam/include
          SPAM_LIBRARY_DIR=$<TARGET_FILE_DIR:spam>
          ${Python3_EXECUTABLE} ${SPAM_PY_SRC}/_build.py --outdir ${SPAM_PY_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SPAM_PY_OUT}/spam
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SPAM_PY_MODULES} ${SPAM_PY_OUT}/spam/
  # depending on the target re-runs this when libspam is relinked
  DEPENDS spam ${SPAM_PY_SRC}/_build.py ${SPAM_PY_SRC}/_shim.h ${SPAM_PY_SRC}/_shim.c ${SPAM_PY_MODULES}
          ${CMAKE_SOURCE_DIR}/libspam/include/spam.h
  COMMENT "Building the Python package spam in ${SPAM_PY_OUT}"
  VERBATIM)
add_custom_target(spam_python ALL DEPENDS ${SPAM_PY_EXT})
# the source tree, where spam.Simulation(scene=NAME) finds share/scenes/NAME.opts
file(WRITE ${SPAM_PY_OUT}/spam/_paths.py "# written by CMake\nSOURCE_DIR = r\"${CMAKE_SOURCE_DIR}\"\n")

# pytest over tests/python, against the package in the build tree, one ctest entry per test file (ctest runs
# them side by side; a file that starts mpiexec takes two processors). No cache in the source tree.
file(GLOB SPAM_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
foreach(file ${SPAM_PYTEST_FILES})
  get_filename_component(stem ${file} NAME_WE)
  string(REGEX REPLACE "^test_" "" stem ${stem})
  file(READ ${file} body)
  string(REGEX MATCH "MPIEXEC|mpiexec|nproc=" uses_mpi "${body}")
  set(procs 1)
  if(uses_mpi)
    set(procs 2)
  endif()
  add_test(NAME pytest_${stem}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(pytest_${stem} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SPAM_PY_OUT};SPAM_SOURCE_DIR=${CMAKE_SOURCE_DIR};SPAM_DRIVER=$<TARGET_FILE:spam_driver>;SPAM_MPIEXEC=${MPIEXEC_EXECUTABLE};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;PYTHONDONTWRITEBYTECODE=1;SPAM_VIEWER_VENV=${CMAKE_BINARY_DIR}/viewer-venv"
    PROCESSORS ${procs}
    TIMEOUT 600)
endforeach()
