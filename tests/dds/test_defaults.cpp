// Every default exists once, in its options struct: the command line shows it, plan.json records
// it, and a DDS plan request carries it unchanged. This test reads the defaults from the structs
// and finds them in all three.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/options_json.hpp"
#include "services/requests.hpp"

using namespace plan3d;
namespace fs = std::filesystem;

namespace {

const std::string kPlan3d = std::string(PLAN3D_BINARY_DIR) + "/bin/plan3d";

std::string runCommand(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), p)) out.append(buf, n);
  REQUIRE(pclose(p) == 0);
  return out;
}

// Each field with a flag and a shown default: its --help line shows that default.
struct HelpChecker {
  const std::string& help;
  size_t checked = 0;
  template <class M>
  void operator()(const Field& f, const M& m) {
    if constexpr (HasFields<M>::value) {
      visitFields(m, *this);
    } else if constexpr (std::is_arithmetic_v<M> || std::is_enum_v<M> || std::is_same_v<M, std::string>) {
      if (f.flag[0] == '\0' || std::is_same_v<M, bool>) return;  // flags of bools show no value
      std::string shown;
      if constexpr (std::is_enum_v<M>) {
        shown = enumName(m);
      } else if constexpr (std::is_same_v<M, std::string>) {
        shown = m;
      } else {
        shown = toText(m);
      }
      const std::string flag = std::string("--") + f.flag + " ";
      const size_t at = help.find(flag);
      INFO(flag << "default " << shown);
      REQUIRE(at != std::string::npos);
      const std::string line = help.substr(at, help.find('\n', at) - at);
      INFO(line);
      if (!shown.empty()) CHECK((line + " ").find("=" + shown + " ") != std::string::npos);
      ++checked;
    }
  }
};

}  // namespace

TEST_CASE("the defaults of the option structs are those of --help, plan.json and a DDS request", "[cli][dds]") {
  const PrepareOptions prepare;
  const PlanJobOptions plan;

  // --help shows each default as the struct has it.
  const std::string help = runCommand(kPlan3d + " plan --help");
  HelpChecker check{help};
  visitFields(prepare, check);
  visitFields(plan, check);
  CHECK(check.checked > 30);

  // plan.json records the options planned with: the struct defaults, but for what was given.
  const fs::path d = fs::path(PLAN3D_BINARY_DIR) / "test_out" / "defaults";
  fs::remove_all(d);
  fs::create_directories(d);
  runCommand(kPlan3d + " plan --views 6 --width 120 --height 90 --focal 69 --candidates 300 --out " +
             (d / "plan.json").string() + " > " + (d / "plan.log").string() + " 2>&1");
  std::ifstream in(d / "plan.json");
  const Json pj = Json::parse(in);
  CHECK(pj.at("options").at("plan") == optionsToJson(plan));
  PrepareOptions given;
  given.scan.views = 6;
  given.scan.camera = {120, 90, 69};
  given.graph.candidates.max_count = 300;
  CHECK(pj.at("options").at("prepare") == optionsToJson(given));

  // A DDS request made from the defaults arrives as the defaults.
  services::PlanRequestOptions request;
  dds::Owned<plan3d_msgs_srv_dds__Plan_Request_> r;
  services::toRequest(request, r);
  const services::PlanRequestOptions back = services::fromRequest(*r);
  CHECK(optionsToJson(back.prepare) == optionsToJson(prepare));
  CHECK(optionsToJson(back.plan) == optionsToJson(plan));
}
