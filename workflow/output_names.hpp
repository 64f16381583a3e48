// Output names that say what is written to them: `render -o x.png` must not write an
// OpenEXR file called x.png.
#pragma once

#include <string>

namespace dvrdiff::workflow {

// Throws a Usage error "FLAG PATH: WHAT (expected a name ending in EXTENSION)" unless `path`
// is empty, ends in `extension` (".exr"; any case), or is a special file that exists
// (/dev/null, a FIFO), which takes whatever is written to it.
void check_output_extension(const std::string& flag, const std::string& path, const char* extension,
                            const std::string& what);

// Creates the missing folders above `path` (as compare -o, study run -o and study accuracy -o
// create theirs), once there is something to write. Only when `path`'s folder does not exist
// at all: a parent that is a file is left to the writer, whose message names it. Throws an
// Output error "PATH: cannot create its folder F: reason".
void make_parent_folders(const std::string& path);

}  // namespace dvrdiff::workflow
