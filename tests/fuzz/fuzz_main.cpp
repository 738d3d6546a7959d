// libFuzzer driver (clang, -fsanitize=fuzzer): one binary for all targets, chosen with
// --target=NAME (libFuzzer ignores flags that start with "--"). See tools/fuzz.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "targets.hpp"

namespace {
const plan3d::fuzz::Target* target = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  std::string name;
  for (int i = 1; i < *argc; ++i) {
    if (std::strncmp((*argv)[i], "--target=", 9) == 0) name = (*argv)[i] + 9;
    if (std::strcmp((*argv)[i], "--list") == 0) {
      for (const auto& t : plan3d::fuzz::targets()) std::printf("%-22s %s\n", t.name, t.what);
      std::exit(0);
    }
  }
  target = plan3d::fuzz::findTarget(name);
  if (!target) {
    std::fprintf(stderr, "plan3d_fuzz: --target=NAME, one of:\n");
    for (const auto& t : plan3d::fuzz::targets()) std::fprintf(stderr, "  %-22s %s\n", t.name, t.what);
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  target->run(data, size);  // an escaping exception aborts: libFuzzer records the input
  return 0;
}
