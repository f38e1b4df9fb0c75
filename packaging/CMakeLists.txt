set(CPACK_PACKAGE_NAME "rendervox")
set(CPACK_PACKAGE_VENDOR "RenderVox")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Hybrid volume and surface ray casting for medical images")
set(CPACK_PACKAGE_DESCRIPTION "RenderVox renders a patient's CT or MRI (DICOM series, NIfTI, MetaImage) together with \
triangle meshes (prostheses, instruments, beams) in one hybrid ray caster. The rendervox application opens, \
classifies and explores the scene progressively and exports images (PNG, DICOM Secondary Capture); the rvx \
command line renders the same scenes.")
set(CPACK_PACKAGE_CONTACT "RenderVox developers <dev@rendervox.invalid>")
set(CPACK_GENERATOR "TGZ;DEB")
# Library dependencies from the installed executables (dpkg-shlibdeps); the Qt platform plugins
# are loaded at run time, so no executable names them. The Embree peer is a bench module that is
# never installed, so Embree is not a dependency.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
# mricron-data: the Colin27 templates of the paper scene and the examples; dicom3tools: dciodvfy for
# checking exported Secondary Captures; libqt6svg6: Qt's SVG icon engine, for the window icon.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "mricron-data, dicom3tools, libqt6svg6")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Installed executables without symbols (a RelWithDebInfo rvx is ~10x its stripped size).
set(CPACK_STRIP_FILES ON)
install(FILES rendervox.desktop DESTINATION share/applications)
install(FILES rendervox-mime.xml DESTINATION share/mime/packages RENAME rendervox.xml)
install(FILES rendervox.svg DESTINATION share/icons/hicolor/scalable/apps)
include(CPack)
