#include "cli/commands.hpp"

#include <string>
#include <string_view>

#include "base/error.hpp"

namespace dvrdiff::cli {

std::string exit_code_help() {
  std::string text = "Exit codes:\n";
  for (const ExitCodeInfo& e : kExitCodes) {
    std::string code = std::to_string(static_cast<int>(e.code));
    code.resize(5, ' ');
    std::string_view meaning = e.meaning;
    text += "  " + code;
    for (std::size_t nl; (nl = meaning.find('\n')) != std::string_view::npos; meaning.remove_prefix(nl + 1))
      text += std::string(meaning.substr(0, nl)) + "\n       ";
    text += std::string(meaning) + "\n";
  }
  return text + "Errors go to stderr as one line, \"dvrdiff COMMAND: FILE-OR-KEY: problem\".";
}

void set_examples(CLI::App* command, std::initializer_list<std::string> examples) {
  std::string text = "Examples:\n";
  for (const std::string& e : examples) text += "  " + e + "\n";
  command->footer(text + "\n" + exit_code_help());
}

}  // namespace dvrdiff::cli
