// The `slurry` command: runs Lua studies.
#include <omp.h>

#include <cstring>
#include <iostream>
#include <string>

#include "slurry_revision.hpp"
#include "options.hpp"
#include "study.hpp"

namespace {

const char* kUsage = R"(slurry - SPH suspensions of rigid non-spherical particles, driven by Lua studies

Usage:
  slurry run SCRIPT.lua [name=value ...] [--out DIR] [--quiet] [--threads N]
  slurry run SCRIPT.lua [name=value ...] --resume CHECKPOINT
  slurry run SCRIPT.lua --help      list the script's parameters
  slurry --help | --version
  slurry --options-doc              print the option reference (docs/options.md)

  name=value     override a parameter the script declares with param(name, default, text)
  --out DIR      folder for everything the run writes (default out/<script name>/);
                 it always receives summary.json
  --quiet        no progress or log lines on stderr
  --threads N    OpenMP threads (default: OMP_NUM_THREADS or all cores)
  --resume FILE  continue from a checkpoint written by sim:run{checkpoint = {...}}: the
                 script is re-executed with the same parameters and the checkpointed
                 run continues where it stopped (bit-identical to an uninterrupted run)

Exit code 0 on success, 1 when the study fails, 2 on a usage error,
128 + signal number when SIGINT/SIGTERM stopped it (after a final checkpoint).
)";

int usage_error(const std::string& message) {
  std::cerr << "slurry: " << message << "\n(see slurry --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (command == "--version") {
    std::cout << "slurry " << SLURRY_VERSION << " (git " << SLURRY_GIT_REVISION << ")\n";
    return 0;
  }
  if (command == "--options-doc") {
    std::cout << slurry::lua::options_markdown();
    return 0;
  }
  if (command != "run") return usage_error("unknown command '" + command + "'");

  slurry::lua::StudyOptions options;
  for (int k = 2; k < argc; ++k) {
    std::string arg = argv[k];
    if (arg == "--help" || arg == "-h") {
      options.help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      options.quiet = true;
    } else if (arg == "--out" || arg == "--threads" || arg == "--resume") {
      if (k + 1 >= argc) return usage_error(arg + " needs a value");
      std::string value = argv[++k];
      if (arg == "--out") {
        options.out_dir = value;
      } else if (arg == "--resume") {
        options.resume = value;
      } else {
        char* end = nullptr;
        long n = std::strtol(value.c_str(), &end, 10);
        if (*end != '\0' || n < 1 || n > 1024) return usage_error("--threads needs a positive integer, got '" + value + "'");
        omp_set_num_threads(static_cast<int>(n));
      }
    } else if (arg.rfind("--", 0) == 0) {
      return usage_error("unknown option '" + arg + "'");
    } else if (auto eq = arg.find('='); eq != std::string::npos) {
      std::string name = arg.substr(0, eq);
      if (name.empty()) return usage_error("'" + arg + "': a parameter needs a name before '='");
      if (options.overrides.count(name)) return usage_error("parameter '" + name + "' given twice");
      options.overrides[name] = arg.substr(eq + 1);
      options.override_order.push_back(name);
    } else if (options.script.empty()) {
      options.script = arg;
    } else {
      return usage_error("unexpected argument '" + arg + "' (parameters are given as name=value)");
    }
  }
  if (options.script.empty()) return usage_error("run: no script given");
  try {
    slurry::lua::Study study(options);
    return study.run();
  } catch (const std::exception& e) {
    std::cerr << "slurry: " << e.what() << "\n";
    return 1;
  }
}
