cmake_minimum_required(VERSION 3.18)
project(spam VERSION 0.1 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)
# AddressSanitizer and UndefinedBehaviorSanitizer (share/tools/run-sanitized.sh builds into build-asan); off in
# the normal build and test suite
option(SPAM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SPAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(MPI REQUIRED COMPONENTS C)
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's python3, which sees petsc4py")
find_package(Python3 REQUIRED COMPONENTS Interpreter)

file(GLOB_RECURSE SPAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/libspam/src/*.c)
add_library(spam SHARED ${SPAM_SOURCES})
target_include_directories(spam PUBLIC ${CMAKE_SOURCE_DIR}/libspam/include)
target_link_libraries(spam PUBLIC PkgConfig::PETSC PkgConfig::HDF5 MPI::MPI_C m)
set_target_properties(spam PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

install(TARGETS spam)
install(FILES libspam/include/spam.h DESTINATION include)
install(FILES libspam/include/spam/types.h DESTINATION include/spam) # spam.h includes <spam/types.h>

enable_testing()
add_subdirectory(drivers)
add_subdirectory(tests/c)
add_subdirectory(bindings/python)
add_subdirectory(bench)

# The C sources keep .clang-format's style. Only with Debian 12's clang-format 14: other versions format
# differently, and a style check must not fail on a formatter's version.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CLANG_FORMAT)
  execute_process(COMMAND ${CLANG_FORMAT} --version OUTPUT_VARIABLE SPAM_CLANG_FORMAT_VERSION)
  if(SPAM_CLANG_FORMAT_VERSION MATCHES "version 14\\.")
    file(GLOB_RECURSE SPAM_FORMATTED ${CMAKE_SOURCE_DIR}/libspam/*.[ch] ${CMAKE_SOURCE_DIR}/drivers/*.c ${CMAKE_SOURCE_DIR}/tests/c/*.c ${CMAKE_SOURCE_DIR}/bench/*.c ${CMAKE_SOURCE_DIR}/bindings/python/spam/*.[ch])
    add_test(NAME clang_format COMMAND ${CLANG_FORMAT} --dry-run --Werror ${SPAM_FORMATTED})
  endif()
endif()
