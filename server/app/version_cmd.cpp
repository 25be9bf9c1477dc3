// g2u version: prints the software version (also recorded with every session).
#include <cstdio>

#include "app/commands.hpp"

namespace g2u::app {

int run_version(const Args& args) {
  if (!args.empty() && args[0] != "--help") {
    std::fprintf(stderr, "g2u version: takes no arguments\n");
    return kExitUsage;
  }
  std::printf("g2u %s\n", G2U_VERSION);
  return kExitOk;
}

}  // namespace g2u::app
