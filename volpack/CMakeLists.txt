# volpack: VolPack's shear-warp renderer driven from a spec (optional: libvolpack1-dev).
dvrdiff_module(volpack SOURCES volpack.cpp DEPS dvrdiff::pipeline VolPack::VolPack)
target_compile_definitions(dvrdiff_volpack INTERFACE DVRDIFF_HAVE_VOLPACK=1)
