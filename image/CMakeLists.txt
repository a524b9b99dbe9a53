# Image files and comparisons through OpenImageIO (linked PRIVATE: no OIIO type crosses this
# library's API). phong_image is the implementation, linked by tests and tools; the phong
# executable instead links phong_image_deferred, which loads the same functions from the
# module libphong-oiio.so on a background thread (image_library.h says why).
add_library(phong_image image_io.cpp compare.cpp)
target_link_libraries(phong_image PUBLIC phong_renderer phong_warnings PRIVATE PkgConfig::OpenImageIO)
set_target_properties(phong_image PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(phong_image_module MODULE image_module.cpp)
set_target_properties(phong_image_module PROPERTIES OUTPUT_NAME phong-oiio
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
# Only phong_image_functions is exported; every other call inside the module binds inside it.
target_link_libraries(phong_image_module PRIVATE phong_image phong_warnings
  -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined)

add_library(phong_image_deferred deferred_image_io.cpp)
target_link_libraries(phong_image_deferred PUBLIC phong_renderer phong_warnings PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
# Where the installed executable finds the module, relative to its own folder (image_library.h):
# bin/ → lib/phong/ by default, so a moved prefix still works.
file(RELATIVE_PATH phong_module_from_bindir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${PHONG_INSTALL_MODULEDIR})
target_compile_definitions(phong_image_deferred PRIVATE PHONG_MODULE_FROM_BINDIR="${phong_module_from_bindir}"
  PHONG_INSTALL_MODULEDIR="${PHONG_INSTALL_MODULEDIR}")
add_dependencies(phong_image_deferred phong_image_module)
