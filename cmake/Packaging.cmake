# CPack: `cpack -G DEB` in the build folder makes traverse_<version>_amd64.deb, which installs
# /usr/bin/traverse, the desktop entry and the icon. Dependencies are computed by dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME "traverse")
set(CPACK_PACKAGE_VENDOR "Traverse developers")
set(CPACK_PACKAGE_CONTACT "Traverse developers <traverse@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Indoor mobile-mapping and surveying suite")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR "DEB")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
include(CPack)
