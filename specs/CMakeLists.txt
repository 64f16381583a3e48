# specs: what a rendering is asked to be. The spec and its volume source, parsing, emitting,
# validation, the generated reference, reads of partial specs, and the presets.
dvrdiff_module(specs
  SOURCES volume_spec.cpp spec.cpp spec_keys.cpp spec_parse.cpp spec_emit.cpp spec_reads.cpp spec_reference.cpp presets.cpp preset_tables.cpp
  DEPS dvrdiff::model)
