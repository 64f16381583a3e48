#include "cli/commands.hpp"

namespace dvrdiff::cli {

std::string exit_code_help() {
  return "Exit codes:\n"
         "  0    success\n"
         "  1    dvrdiff compare: a --fail-above bound was exceeded\n"
         "  2    usage error or invalid spec (message names the key path)\n"
         "  3    input or data error: unreadable or invalid file, unwritable output,\n"
         "       an output folder that dvrdiff did not write\n"
         "  4    internal error\n"
         "  130  interrupted (SIGINT/SIGTERM); no partial output file or folder is left\n"
         "Errors go to stderr as one line, \"dvrdiff COMMAND: FILE-OR-KEY: problem\".";
}

void set_examples(CLI::App* command, std::initializer_list<std::string> examples) {
  std::string text = "Examples:\n";
  for (const std::string& e : examples) text += "  " + e + "\n";
  command->footer(text + "\n" + exit_code_help());
}

}  // namespace dvrdiff::cli
