install(FILES traverse.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES icons/traverse.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
