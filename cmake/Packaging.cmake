# Installing autochaird and packaging it as a Debian package (deploy/README.md, "Installing the
# package"):
#   cmake --build build --target autochaird    (first: installing builds nothing)
#   cmake --install build --prefix /usr        (DESTDIR=/some/root for a staging root)
#   cd build && cpack -G DEB                    -> build/autochair_<version>_<arch>.deb
# Installed: the server, the browser app, the SQL migrations (for reference: the binary embeds
# them), an example config as a conffile and the systemd unit. Not the tests nor autochair-bench.
# Absolute destinations (/etc) need DESTDIR for a staging install; cpack provides it.

# `cmake --install` and cpack package what is built and never build: without this, cpack's
# "preinstall" step first builds every target, the tests and the bench tool included.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

install(TARGETS autochaird RUNTIME DESTINATION bin COMPONENT server)
# The binary finds the app beside itself: <exe>/../share/autochair/web (server/http/static_site.h).
install(DIRECTORY ${CMAKE_SOURCE_DIR}/web/ DESTINATION share/autochair/web COMPONENT server
        PATTERN "README.md" EXCLUDE
        PATTERN ".*" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/migrations/ DESTINATION share/autochair/migrations
        COMPONENT server FILES_MATCHING PATTERN "*.sql")
install(FILES ${CMAKE_SOURCE_DIR}/deploy/debian/autochaird.json DESTINATION /etc/autochair
        COMPONENT server)
# /usr/lib/systemd/system: the package's units (/etc/systemd/system is the administrator's).
install(FILES ${CMAKE_SOURCE_DIR}/deploy/systemd/autochaird.service
        DESTINATION lib/systemd/system COMPONENT server)
# The technician's guide (setup, calibration, doctor, this package, metrics, logs).
install(FILES ${CMAKE_SOURCE_DIR}/deploy/README.md DESTINATION share/doc/autochair
        COMPONENT server)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME autochair)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "autochair")
set(CPACK_PACKAGE_CONTACT "autochair maintainers <autochair@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "navigation server for self-driving power wheelchairs")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "autochaird reads an RGB-D camera and the wheel encoders, maps a building, and drives a "
       "retrofitted power wheelchair to named places and through doorways; caregivers correct "
       "the floor plan and name destinations in the browser app it serves.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # autochair_<version>_<arch>.deb (no Debian revision)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The shared libraries' packages from dpkg-shlibdeps, plus what the maintainer scripts run.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, init-system-helpers")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_SOURCE_DIR}/deploy/debian/postinst
    ${CMAKE_SOURCE_DIR}/deploy/debian/prerm
    ${CMAKE_SOURCE_DIR}/deploy/debian/postrm
    ${CMAKE_SOURCE_DIR}/deploy/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Only the package; no source tarball (`make package_source` would take the build folder too).
set(CPACK_SOURCE_GENERATOR "")
include(CPack)
