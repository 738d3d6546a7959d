// The regression replay of the fuzz corpora and crashers, in the normal (gcc) build: every file
// under the given folders goes through the same entry function as under libFuzzer.
//   plan3d_fuzz_replay --list
//   plan3d_fuzz_replay [--accept] TARGET DIR...  (non-zero exit naming the first file that fails;
//                                                 --accept: a rejected input fails too, for seeds)
//   plan3d_fuzz_replay --write-seeds DIR    (the seed corpora, from real pipeline outputs)
//   plan3d_fuzz_replay --check-corpora DIR  (every target has a seed corpus DIR/TARGET)
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "seeds.hpp"
#include "targets.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  using namespace plan3d::fuzz;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--accept") {
    setStrict(true);
    args.erase(args.begin());
  }
  if (args.size() == 1 && args[0] == "--list") {
    for (const Target& t : targets()) std::printf("%-22s %s\n", t.name, t.what);
    return 0;
  }
  if (args.size() == 2 && args[0] == "--write-seeds") {
    try {
      writeSeeds(args[1]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "plan3d_fuzz_replay: %s\n", e.what());
      return 1;
    }
    return 0;
  }
  if (args.size() == 2 && args[0] == "--check-corpora") {
    int missing = 0;
    for (const Target& t : targets()) {
      const fs::path dir = fs::path(args[1]) / t.name;
      if (!fs::is_directory(dir) || fs::is_empty(dir)) {
        std::fprintf(stderr, "no seed corpus for %s in %s\n", t.name, dir.string().c_str());
        ++missing;
      }
    }
    return missing ? 1 : 0;
  }
  if (args.size() < 2) {
    std::fprintf(stderr, "usage: plan3d_fuzz_replay --list | TARGET DIR... | --write-seeds DIR\n");
    return 2;
  }
  const Target* target = findTarget(args[0]);
  if (!target) {
    std::fprintf(stderr, "plan3d_fuzz_replay: no target %s (see --list)\n", args[0].c_str());
    return 2;
  }
  std::vector<fs::path> files;
  for (size_t i = 1; i < args.size(); ++i) {
    if (!fs::is_directory(args[i])) {
      std::fprintf(stderr, "plan3d_fuzz_replay: %s is not a folder\n", args[i].c_str());
      return 2;
    }
    for (const auto& e : fs::recursive_directory_iterator(args[i]))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "plan3d_fuzz_replay: no inputs for %s\n", target->name);
    return 1;  // a replay of nothing would pass whatever the parser does
  }
  for (const fs::path& f : files) {
    const std::string bytes = plan3d::readFile(f.string(), "fuzz input");
    try {
      target->run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "FAILED %s on %s: %s\n", target->name, f.string().c_str(), e.what());
      return 1;
    }
  }
  std::printf("%s: %zu inputs replayed\n", target->name, files.size());
  return 0;
}
