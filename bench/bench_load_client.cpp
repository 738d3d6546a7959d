// One client of the load bench (bench/load.sh, issue 17): sends its plan requests to the planner
// all at once, then records for each the outcome (ok, busy, or the error) and the latency from
// its send to its reply. A request kind is a small real plan or one malformed way; each
// malformed kind names the field its error must name.
//
//   bench_load_client --client NAME --requests KIND[,KIND...] --out FILE.jsonl
//       [--ready FILE --go FILE] [--leave clean|abrupt] [--timeout S] [--wait-service S]
//   bench_load_client --list                  # the kinds
//
// --ready/--go: once the service has matched, create FILE (ready), then send only when the go
// file exists, so that every client of the bench sends at the same moment.
// --leave: send, write the file (outcome "abandoned"), and leave before any reply: clean (the
// participant is deleted, discovery says so at once) or abrupt (_exit: the planner sees the
// client's lease expire).
// Exit status: 0 when every request got a reply of its kind's expected outcome (or --leave),
// 1 otherwise, 2 for bad arguments. The planner is found on ROS_DOMAIN_ID.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/files.hpp"
#include "io/json_io.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/service.hpp"
#include "services/dds/types.hpp"
#include "services/requests.hpp"
#include "tests/dds/small_request.hpp"

using namespace plan3d;
using namespace std::chrono_literals;
using Request = plan3d_msgs_srv_dds__Plan_Request_;
using Response = plan3d_msgs_srv_dds__Plan_Response_;
using Clock = std::chrono::steady_clock;

namespace {

struct Kind {
  const char* name;
  /// What the error must contain; nullptr: a real request, whose reply must be ok (or busy).
  const char* error;
  std::function<void(services::PlanRequestOptions&)> change;
  std::function<void(Request&)> raw;  // for what the options cannot express
};

void replaceString(char*& field, const std::string& value) {
  dds_string_free(field);
  field = dds::dupString(value);
}

const std::vector<Kind>& kinds() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<Kind> all = {
      {"small", nullptr, {}, {}},
      {"nan_budget", "request.budget", [=](auto& a) { a.plan.budget.value = nan; }, {}},
      {"nan_start", "request.start", [=](auto& a) { a.plan.home_m = Vec3(nan, 0, 0); }, {}},
      {"unknown_scene", "builtin:castle", [](auto& a) { a.prepare.site.scene = "builtin:castle"; }, {}},
      // The planner runs with --data-dir: a mesh named by a request must be in it.
      {"scene_outside", "request.scene = ../../../etc/passwd: is not in the data folder",
       [](auto& a) { a.prepare.site.scene = "../../../etc/passwd"; }, {}},
      {"map_outside", "request.map_file",
       [](auto& a) {
         a.map_source = services::MapSource::kFile;
         a.map_file = "../outside.ot";
       },
       {}},
      // The default camera (600 x 450) on 100000 candidates and 1000 m: 2.7e13 > 2e13 (--max-cost).
      {"over_cost", "request.cost",
       [](auto& a) {
         a.prepare.scan.camera = CameraSettings{};
         a.prepare.graph.candidates.max_count = 100000;
         a.plan.budget.value = 1000;
       },
       {}},
      {"unknown_method", "request.method = teleport", [](auto& a) { a.plan.method = "teleport"; }, {}},
      {"bad_json", "request.options", {}, [](Request& r) { replaceString(r.options_, "{\"plan\": [1, "); }},
      {"huge_options", "request.options = 2097152 bytes",
       {}, [](Request& r) { replaceString(r.options_, std::string(2 << 20, ' ')); }},
      {"huge_scene_name", "request.scene", [](auto& a) { a.prepare.site.scene = std::string(100000, 'x'); }, {}},
      {"many_zones", "request.no_fly",
       [](auto& a) { a.prepare.site.no_fly.assign(5000, Region::fromBox(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)))); }, {}},
      {"many_flown", "request.flown = 100001 views",
       [](auto& a) { a.plan.flown.assign(100001, ViewPose{Vec3(1, 2, 3), 0, 0}); }, {}},
  };
  return all;
}

const Kind& kindNamed(const std::string& name) {
  for (const Kind& k : kinds())
    if (name == k.name) return k;
  throw std::invalid_argument("--requests: unknown kind '" + name + "' (--list shows them)");
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t from = 0;
  while (from <= s.size()) {
    const size_t comma = s.find(',', from);
    const std::string item = s.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

struct Sent {
  const Kind* kind;
  int64_t seq = 0;
  Clock::time_point at;
  std::string outcome = "missing";  // ok, busy, error, missing, abandoned
  std::string error;
  double latency_s = -1, compute_s = -1;
  bool expected = false;
};

// A real request must be planned or refused for load; a malformed one refused, naming its field.
bool asExpected(const Sent& s) {
  if (s.outcome == "busy") return true;
  if (!s.kind->error) return s.outcome == "ok";
  return s.outcome == "error" && s.error.find(s.kind->error) != std::string::npos;
}

}  // namespace

int main(int argc, char** argv) {
  std::string name = "client", requests, out, ready, go, leave;
  double timeout_s = 1800, wait_service_s = 300;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
        return argv[++i];
      };
      if (a == "--client") name = next();
      else if (a == "--requests") requests = next();
      else if (a == "--out") out = next();
      else if (a == "--ready") ready = next();
      else if (a == "--go") go = next();
      else if (a == "--leave") leave = next();
      else if (a == "--timeout") timeout_s = std::stod(next());
      else if (a == "--wait-service") wait_service_s = std::stod(next());
      else if (a == "--list") {
        for (const Kind& k : kinds()) std::printf("%-16s %s\n", k.name, k.error ? k.error : "(a real plan)");
        return 0;
      } else {
        throw std::invalid_argument("unknown option " + a);
      }
    }
    if (out.empty() || requests.empty()) throw std::invalid_argument("--out and --requests are required");
    if (!leave.empty() && leave != "clean" && leave != "abrupt")
      throw std::invalid_argument("--leave: '" + leave + "' is neither clean nor abrupt");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_load_client: %s\n", e.what());
    return 2;
  }

  std::vector<Sent> sent;
  std::vector<dds::Owned<Request>> messages(splitList(requests).size());
  for (const std::string& k : splitList(requests)) {
    Sent s;
    s.kind = &kindNamed(k);
    sent.push_back(s);
  }
  // Every request is made before the go: sending is then only the writes.
  for (size_t i = 0; i < sent.size(); ++i) {
    services::PlanRequestOptions a = test::smallRequest();
    if (sent[i].kind->change) sent[i].kind->change(a);
    services::toRequest(a, messages[i]);
    if (sent[i].kind->raw) sent[i].kind->raw(*messages[i]);
  }

  auto save = [&] {
    writeFileAtomic(out, [&](std::ostream& o) {
      for (size_t i = 0; i < sent.size(); ++i) {
        const Sent& s = sent[i];
        o << Json{{"client", name},          {"index", i},          {"kind", s.kind->name},
                  {"outcome", s.outcome},    {"error", s.error.substr(0, 300)},
                  {"latency_s", s.latency_s}, {"compute_s", s.compute_s}, {"expected", s.expected}}
                 .dump()
          << "\n";
      }
    });
  };

  const dds::Participant p;
  dds::ServiceClient<Request, Response> client(p, dds::topics::kPlanService);
  if (!client.waitForService(std::chrono::milliseconds(static_cast<int64_t>(wait_service_s * 1000)))) {
    std::fprintf(stderr, "bench_load_client %s: no planning service within %g s\n", name.c_str(), wait_service_s);
    save();  // every request "missing"
    return 1;
  }
  if (!ready.empty()) writeFileAtomic(ready, [](std::ostream&) {});
  if (!go.empty())
    while (!std::filesystem::exists(go)) std::this_thread::sleep_for(5ms);

  std::map<int64_t, size_t> by_seq;
  for (size_t i = 0; i < sent.size(); ++i) {
    sent[i].at = Clock::now();
    sent[i].seq = client.send(*messages[i]);
    by_seq[sent[i].seq] = i;
  }
  if (!leave.empty()) {
    for (Sent& s : sent) s.outcome = "abandoned";
    save();
    std::this_thread::sleep_for(100ms);  // the requests are out (written synchronously; a margin)
    if (leave == "abrupt") _exit(0);
    return 0;
  }

  size_t answered = 0;
  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  while (answered < sent.size() && Clock::now() < deadline) {
    client.takeReplies(500ms, [&](const Response& r) {
      const auto at = by_seq.find(r.seq_);
      if (at == by_seq.end()) return;
      Sent& s = sent[at->second];
      if (s.outcome != "missing") return;  // a duplicate
      s.latency_s = std::chrono::duration<double>(Clock::now() - s.at).count();
      s.compute_s = r.compute_s_;
      s.error = dds::str(r.error_);
      s.outcome = r.ok_ ? "ok" : s.error.rfind("busy:", 0) == 0 ? "busy" : "error";
      ++answered;
    });
  }
  bool all = true;
  for (Sent& s : sent) {
    s.expected = asExpected(s);
    if (!s.expected) {
      all = false;
      std::fprintf(stderr, "bench_load_client %s: %s request (seq %lld): %s%s%s\n", name.c_str(), s.kind->name,
                   static_cast<long long>(s.seq), s.outcome.c_str(), s.error.empty() ? "" : ": ",
                   s.error.substr(0, 300).c_str());
    }
  }
  save();
  return all ? 0 : 1;
}
