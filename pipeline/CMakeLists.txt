# pipeline: the per-sample stages both engines share. The Plan (a spec resolved for a
# volume), the camera, classification, shading, compositing, pre-integration and the
# volume sampler.
dvrdiff_module(pipeline
  SOURCES plan.cpp camera.cpp classify.cpp shading.cpp composite.cpp preintegrate.cpp
          volume_sampler.cpp
  DEPS dvrdiff::filters TBB::tbb)
