# dvrdiff_module(NAME SOURCES ... DEPS ...): one library target per top-level folder,
# with the alias dvrdiff::NAME and includes resolved from the repository root.
#
# Each module is also installed and exported: the library, its public headers (every
# NAME/*.hpp except the internal *_impl.hpp, keeping the NAME/x.hpp layout under
# include/dvrdiff/) and an entry in the export set dvrdiffTargets as dvrdiff::NAME.
# cmake/DvrdiffPackage.cmake writes the package files from the modules listed in the
# global property DVRDIFF_MODULES.
include(GNUInstallDirs)

# Installed headers live in include/dvrdiff/<module>/, so that #include "specs/spec.hpp"
# resolves the same way in the build tree and against an installed package.
set(DVRDIFF_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dvrdiff)

function(dvrdiff_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  set(target dvrdiff_${name})
  if(M_SOURCES)
    add_library(${target} ${M_SOURCES})
    set(scope PUBLIC)
    # The warning flags are this build's own business: never part of the export.
    target_link_libraries(${target} PUBLIC ${M_DEPS} PRIVATE $<BUILD_INTERFACE:dvrdiff_warnings>)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
    target_link_libraries(${target} INTERFACE ${M_DEPS})
  endif()
  # The headers are C++20; whoever links a module compiles as C++20 at least.
  target_compile_features(${target} ${scope} cxx_std_20)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${DVRDIFF_INCLUDE_ROOT}>
    $<INSTALL_INTERFACE:${DVRDIFF_INSTALL_INCLUDEDIR}>)

  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  list(FILTER headers EXCLUDE REGEX "_impl\\.hpp$")
  if(headers)
    target_sources(${target} ${scope}
      FILE_SET HEADERS BASE_DIRS ${DVRDIFF_INCLUDE_ROOT} FILES ${headers})
  endif()

  # A sanitized build's static libraries need the sanitizer runtimes wherever they are
  # linked, so an installed sanitized package says so itself.
  if(DVRDIFF_SANITIZE)
    target_link_options(${target} INTERFACE
      $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()

  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT dvrdiffTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    FILE_SET HEADERS DESTINATION ${DVRDIFF_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY DVRDIFF_MODULES ${name})
  add_library(dvrdiff::${name} ALIAS ${target})
endfunction()
