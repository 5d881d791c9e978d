# The Debian package as a technician gets it: cpack builds autochair_<version>_<arch>.deb from
# the built autochaird (cmake/Packaging.cmake); the test checks its control data, files and
# systemd unit, and runs the installed binary under a fake service manager (label package).
add_test(NAME package.deb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 240)
