# Command-line drivers: `spam` runs any scene; the others run one experiment each.
add_executable(spam_driver spam.c)
target_link_libraries(spam_driver PRIVATE spam)
# the driver lives at the top of the build tree, where the README calls it
set_target_properties(spam_driver PROPERTIES OUTPUT_NAME spam RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS spam_driver)
# lattice_stability: shear stability maps of square and triangular lattices (seed section 6.1)
add_executable(lattice_stability lattice_stability.c)
target_link_libraries(lattice_stability PRIVATE spam)
set_target_properties(lattice_stability PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS lattice_stability)
