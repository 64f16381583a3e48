# data: test-volume generators and volume file readers/writers.
dvrdiff_module(data
  SOURCES generators.cpp samples.cpp inflate.cpp raw.cpp den.cpp nrrd_header.cpp nrrd.cpp nifti.cpp
    metaimage.cpp xml_scan.cpp vti.cpp volume_file.cpp
  DEPS dvrdiff::specs ZLIB::ZLIB)
