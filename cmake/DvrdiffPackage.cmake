# The installed CMake package: dvrdiffConfig.cmake, dvrdiffConfigVersion.cmake and the
# exported targets dvrdiff::<module> (every dvrdiff_module()) and dvrdiff::dvrdiff (all of
# them), so that another project does
#
#   find_package(dvrdiff 0.1 REQUIRED)
#   target_link_libraries(study PRIVATE dvrdiff::footprints)
#
# Included once from the top-level CMakeLists.txt, after every module and dvrdiff_all exist.
include(CMakePackageConfigHelpers)

set(DVRDIFF_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dvrdiff)

# The packages the exported targets link against, as dvrdiffConfig.cmake finds them again
# (find_dependency), and the imported targets each provides. A module that links an
# imported target missing here would install a package that cannot be used, so configuring
# warns about it (add the package here and to cmake/dvrdiffConfig.cmake.in).
set(DVRDIFF_EXPORTED_DEPENDENCY_TARGETS
  glm::glm embree OpenEXR::OpenEXR Imath::Imath TBB::tbb PNG::PNG ZLIB::ZLIB
  nlohmann_json::nlohmann_json Threads::Threads VolPack::VolPack)

get_property(DVRDIFF_MODULES GLOBAL PROPERTY DVRDIFF_MODULES)
foreach(module IN LISTS DVRDIFF_MODULES)
  get_target_property(deps dvrdiff_${module} INTERFACE_LINK_LIBRARIES)
  if(NOT deps)
    continue()
  endif()
  foreach(dep IN LISTS deps)
    if(dep MATCHES "^\\$<" OR NOT TARGET ${dep})
      continue()  # build-only generator expressions and plain library names
    endif()
    get_target_property(imported ${dep} IMPORTED)
    if(imported AND NOT dep IN_LIST DVRDIFF_EXPORTED_DEPENDENCY_TARGETS)
      message(AUTHOR_WARNING
        "dvrdiff::${module} links ${dep}, which the installed dvrdiff package does not "
        "find for its users: add its package to cmake/dvrdiffConfig.cmake.in and "
        "DVRDIFF_EXPORTED_DEPENDENCY_TARGETS in cmake/DvrdiffPackage.cmake.")
    endif()
  endforeach()
endforeach()

# dvrdiff::dvrdiff: every module at once.
set_target_properties(dvrdiff_all PROPERTIES EXPORT_NAME dvrdiff)
install(TARGETS dvrdiff_all EXPORT dvrdiffTargets)

# The generated base/version.hpp installs beside the other base headers. (Not through
# dvrdiff_base's file set: a build tree inside the source tree would nest its base dirs.)
install(FILES ${PROJECT_BINARY_DIR}/generated/base/version.hpp
  DESTINATION ${DVRDIFF_INSTALL_INCLUDEDIR}/base)

install(EXPORT dvrdiffTargets
  NAMESPACE dvrdiff::
  DESTINATION ${DVRDIFF_INSTALL_CMAKEDIR})

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/dvrdiffConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/dvrdiffConfig.cmake
  INSTALL_DESTINATION ${DVRDIFF_INSTALL_CMAKEDIR})

# Compatibility. Semantic versioning promises nothing between 0.y releases ("anything MAY
# change at any time"), so while the major version is 0 a minor release counts as a
# breaking one: find_package(dvrdiff 0.1) accepts 0.1.z only (SameMinorVersion). From 1.0
# on, the usual SameMajorVersion: 1.y accepts any 1.y' with y' >= y.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(DVRDIFF_VERSION_COMPATIBILITY SameMinorVersion)
else()
  set(DVRDIFF_VERSION_COMPATIBILITY SameMajorVersion)
endif()
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/package/dvrdiffConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY ${DVRDIFF_VERSION_COMPATIBILITY})

install(FILES
  ${PROJECT_SOURCE_DIR}/cmake/FindVolPack.cmake
  ${PROJECT_BINARY_DIR}/package/dvrdiffConfig.cmake
  ${PROJECT_BINARY_DIR}/package/dvrdiffConfigVersion.cmake
  DESTINATION ${DVRDIFF_INSTALL_CMAKEDIR})

# The command itself, and the documents a user of the package reads.
install(TARGETS dvrdiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
  FILES_MATCHING PATTERN "*.md")
