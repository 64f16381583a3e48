# model: the data a rendering reads and writes. Volumes, images, sample records and the
# frame (image, records and the counters of one rendering).
dvrdiff_module(model
  SOURCES volume.cpp image.cpp sample_records.cpp frame.cpp
  DEPS dvrdiff::base)
