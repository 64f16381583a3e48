# fuzz: libFuzzer targets (DVRDIFF_BUILD_FUZZ, clang only).
