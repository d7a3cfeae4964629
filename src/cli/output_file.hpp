// Output files of the commands: a path, or "-" for standard output.
#ifndef BODYSCHEMA_SRC_CLI_OUTPUT_FILE_HPP_
#define BODYSCHEMA_SRC_CLI_OUTPUT_FILE_HPP_

#include <fstream>
#include <iostream>
#include <string>

#include "bodyschema/error.hpp"

namespace bodyschema::cli {

// std::cout for "-", else `file` opened on `path`; InputError if it cannot be.
inline std::ostream* OpenOutput(const std::string& path, std::ofstream* file) {
  if (path == "-") return &std::cout;
  file->open(path, std::ios::binary);
  if (!*file) throw InputError(path, 0, 0, "cannot write file");
  return file;
}

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_OUTPUT_FILE_HPP_
