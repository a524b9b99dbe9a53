# Installing and packaging (included at the end of the top CMakeLists.txt).
#   cmake --install BUILD --prefix P     P/bin/phong
#                                        P/lib/phong/libphong-oiio.so    (PHONG_INSTALL_MODULEDIR: the
#                                            executable finds it relative to itself, so P can be moved)
#                                        P/share/phong/phong-scene.schema.json
#                                        P/share/doc/phong/               README, docs/, scenes/README.md, examples/
#                                        P/share/man/man1/phong.1         (when help2man is installed)
#                                        P/share/bash-completion/completions/phong
#   cpack -G DEB (in BUILD)              phong_<version>_<arch>.deb, installing under /usr
# Both are tested by tests/install (ctest label `install`).

install(TARGETS phong RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS phong_image_module LIBRARY DESTINATION ${PHONG_INSTALL_MODULEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scenes/phong-scene.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/phong)

# Documentation with its relative links intact (README → docs/…, docs/ → its images), and the
# bundled example scenes with the one mesh the showcase uses.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
install(FILES ${PROJECT_SOURCE_DIR}/scenes/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/scenes)
file(GLOB phong_example_scenes ${PROJECT_SOURCE_DIR}/scenes/0*.json ${PROJECT_SOURCE_DIR}/scenes/showcase.json)
install(FILES ${phong_example_scenes} DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES ${PROJECT_SOURCE_DIR}/scenes/models/torus.obj DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/models)

# The Python package (python/) installs itself into PHONG_INSTALL_PYTHONDIR, set in the top
# CMakeLists.txt (before any add_subdirectory): its files then go into the .deb too.

# ---- man page (help2man) and bash completion, both made from the built phong's --help -------
# Generated at build time from the executable itself, so they cannot drift from its options.
# Without help2man (Debian package help2man, in setup.sh) there is no man page, and the build
# still succeeds.
find_program(HELP2MAN help2man)
set(phong_generated_docs)
if(HELP2MAN)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/phong.1
    COMMAND ${CMAKE_COMMAND} -DPHONG=$<TARGET_FILE:phong> -DHELP2MAN=${HELP2MAN} -DVERSION=${PROJECT_VERSION}
            -DOUTPUT=${PROJECT_BINARY_DIR}/phong.1 -P ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    DEPENDS phong phong_image_module ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
    COMMENT "Generating the man page phong.1 (help2man)" VERBATIM)
  list(APPEND phong_generated_docs ${PROJECT_BINARY_DIR}/phong.1)
  install(FILES ${PROJECT_BINARY_DIR}/phong.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man page (apt-get install help2man)")
endif()
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/phong.bash-completion
  COMMAND ${CMAKE_COMMAND} -DPHONG=$<TARGET_FILE:phong> -DOUTPUT=${PROJECT_BINARY_DIR}/phong.bash-completion
          -P ${PROJECT_SOURCE_DIR}/cmake/bash_completion.cmake
  DEPENDS phong ${PROJECT_SOURCE_DIR}/cmake/bash_completion.cmake
  COMMENT "Generating the bash completion of phong" VERBATIM)
list(APPEND phong_generated_docs ${PROJECT_BINARY_DIR}/phong.bash-completion)
add_custom_target(phong_generated_docs ALL DEPENDS ${phong_generated_docs})
install(FILES ${PROJECT_BINARY_DIR}/phong.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME phong)

# ---- CPack: a Debian package ------------------------------------------------------------------
set(CPACK_PACKAGE_NAME phong)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "exact Phong-model renderer of JSON scenes, validated against POV-Ray 3.7")
set(CPACK_PACKAGE_DESCRIPTION
    "phong renders scenes written in JSON with the classic Phong reflection model, exports them to POV-Ray 3.7 SDL and validates its images against POV-Ray's pixel by pixel.")
set(PHONG_PACKAGE_MAINTAINER "phong maintainers <phong@localhost>" CACHE STRING "The .deb's Maintainer field")
set(CPACK_PACKAGE_CONTACT "${PHONG_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# Depends from the shared libraries the executable and the module link (dpkg-shlibdeps, of
# dpkg-dev): OpenImageIO 2.4's runtime library among them.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Not needed to render: `validate` runs POV-Ray, export-pov's OUT.sh sums passes with oiiotool.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "povray, openimageio-tools")
set(CPACK_GENERATOR DEB)
include(CPack)
