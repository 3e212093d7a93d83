# The installed package works for another code: install gouge into a private
# prefix, then configure, build and run a small consumer that does
# find_package(gouge) and links gouge::kernel.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DGOUGE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS "integration" TIMEOUT 300)
