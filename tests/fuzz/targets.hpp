#pragma once
/// The fuzz targets: one entry function per parser that reads outside input (files, DDS samples).
/// The libFuzzer driver (fuzz_main.cpp, clang) and the regression replay (replay_main.cpp, the
/// normal build) call the same functions. An entry returns normally for any input the parser
/// accepts or rejects with InputError (the boundary's contract); anything else (another
/// exception, a failed round trip, a sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plan3d::fuzz {

struct Target {
  const char* name;
  const char* what;  ///< the parser it drives
  void (*run)(const uint8_t* data, size_t size);
};

/// Every target of this build (the DDS ones only with PLAN3D_BUILD_DDS).
const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

/// A finding that is not a crash: a property the parser must keep (e.g. a round trip) broke.
[[noreturn]] void fail(const std::string& target, const std::string& why);

/// Strict mode (the replay's --accept, for the seed corpora): a rejected input is a failure too.
void setStrict(bool strict);
bool strict();

/// The DDS targets (dds_targets.cpp); empty without DDS.
void addDdsTargets(std::vector<Target>& out);

}  // namespace plan3d::fuzz
