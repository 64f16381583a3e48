# FindVolPack: Lacroute's shear-warp volume renderer (Debian: libvolpack1-dev), which ships
# no CMake package of its own. Defines VolPack_FOUND and the imported target VolPack::VolPack.
find_path(VolPack_INCLUDE_DIR volpack.h)
find_library(VolPack_LIBRARY volpack)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(VolPack REQUIRED_VARS VolPack_LIBRARY VolPack_INCLUDE_DIR)
if(VolPack_FOUND AND NOT TARGET VolPack::VolPack)
  add_library(VolPack::VolPack UNKNOWN IMPORTED)
  set_target_properties(VolPack::VolPack PROPERTIES
    IMPORTED_LOCATION "${VolPack_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${VolPack_INCLUDE_DIR}")
  find_library(VolPack_M_LIBRARY m)
  if(VolPack_M_LIBRARY)
    set_property(TARGET VolPack::VolPack APPEND PROPERTY INTERFACE_LINK_LIBRARIES "${VolPack_M_LIBRARY}")
  endif()
endif()
mark_as_advanced(VolPack_INCLUDE_DIR VolPack_LIBRARY VolPack_M_LIBRARY)
