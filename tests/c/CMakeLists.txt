# C tests: each program asserts its own figures and exits non-zero on failure.
set(SPAM_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)
set(SPAM_SCENES ${CMAKE_SOURCE_DIR}/share/scenes)

function(spam_c_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE spam)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/libspam/src)
endfunction()

function(spam_add_test testname ranks exe)
  add_test(NAME ${testname} COMMAND ${SPAM_MPIEXEC} -n ${ranks} $<TARGET_FILE:${exe}> ${ARGN})
  set_tests_properties(${testname} PROPERTIES ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1" PROCESSORS ${ranks})
endfunction()
