dvrdiff_test(data SOURCES generators_test.cpp nrrd_test.cpp nrrd_teem_test.cpp readers_test.cpp
  samples_test.cpp nifti_test.cpp metaimage_test.cpp vti_test.cpp volume_writers.cpp
  DEPS dvrdiff::data ZLIB::ZLIB)

# Files written by independent tools (nibabel, VTK, teem-unu) from VolPack's brainsmall.den
# render bit for bit as the .den does. Run with Debian's python3, whatever python3 is on
# PATH, since the modules are Debian's (python3-nibabel, python3-vtk9); a test skips (77)
# when its module, program or the volume is missing.
find_program(DVRDIFF_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DVRDIFF_DEBIAN_PYTHON)
  foreach(writer nibabel vtk unu)
    add_test(NAME IndependentWriters.${writer}
      COMMAND ${DVRDIFF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/independent_writers.py
              --writer ${writer} --dvrdiff $<TARGET_FILE:dvrdiff>)
    set_tests_properties(IndependentWriters.${writer} PROPERTIES
      LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
endif()
