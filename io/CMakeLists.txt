# io: OpenEXR (flat and deep), PNG, file inspection for `dvrdiff info`.
dvrdiff_module(io
  SOURCES exr_common.cpp exr_header_scan.cpp exr.cpp deep_exr.cpp png.cpp inspect.cpp
  DEPS dvrdiff::model OpenEXR::OpenEXR Imath::Imath PNG::PNG)
