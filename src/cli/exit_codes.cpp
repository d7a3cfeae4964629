// How a command ends: errors as one line and an exit code.
#include "cli/exit_codes.hpp"

#include <cerrno>
#include <cstring>
#include <iostream>
#include <new>

#include "bodyschema/error.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

std::string QuotedCommandLine(int argc, char** argv) {
  std::string line = "bodyschema";
  for (int k = 1; k < argc; ++k) line += std::string(" ") + argv[k];
  return line;
}

int RunReportingErrors(const std::function<int()>& command) {
  int code = 0;
  try {
    code = command();
  } catch (const UsageError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "bodyschema: error: out of memory (under a memory limit such as ulimit -v? "
                 "fewer --threads, --jobs or sensors need less)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 1;
  }
  errno = 0;
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "bodyschema: error: <stdout>: write failed"
              << (errno ? std::string(": ") + std::strerror(errno) : std::string()) << "\n";
    return 1;
  }
  return code;
}

}  // namespace bodyschema::cli
