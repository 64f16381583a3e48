// Progress lines on stderr, on a terminal only (never in a pipe, a log or a test).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace dvrdiff::workflow {

// Whether progress is shown: stderr is a terminal.
bool progress_shown() noexcept;

// A tile counter for one render (RenderOptions::progress): "\r<what> 42%" once the render
// has taken over a second, ended by a newline at 100 %. Empty when progress is not shown.
// Thread-safe.
std::function<void(std::size_t, std::size_t)> progress_bar(std::string what);

// A line for one step of a longer job, "<what>" (e.g. "dvrdiff study run: comparison 3 of
// 12: A-B"), on its own line; nothing when progress is not shown.
void progress_line(const std::string& what);

}  // namespace dvrdiff::workflow
