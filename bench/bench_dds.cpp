// DDS benchmark (issue 6), measured in one run:
//  1. plan request round trip beyond compute, client and planning service in separate processes
//     (and, for comparison, in one process): refused requests (transport + validation only) and
//     real small plans (round trip minus the service's own compute time); the same two processes
//     again with DDS Security (docs/DDS.md, "DDS Security": the planner's and an operator's
//     identity after the network configuration in CYCLONEDDS_URI), side by side;
//  2. occupancy updates on the largest shared scene (Munich): the initial scan's depth images are
//     published as sensor_msgs Image + CameraInfo + PoseStamped to a mapping service in another
//     process; every OccupancyUpdate and the latched Octomap are received and their wire size
//     (CDR bytes) measured.
//
//   CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml build/bin/bench_dds
//       [--requests N] [--plans N] [--scene FILE|builtin:NAME] [--image-period S] [--domain D]
//       [--security DIR] [--parts roundtrip,updates]
// --security: a station made by tools/make-security (default: a new one in the build folder).
#include <dds/ddsi/ddsi_serdata.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "bench/shared_scene.hpp"
#include "core/timer.hpp"
#include "tests/dds/small_request.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/service.hpp"
#include "pipeline/job.hpp"
#include "services/mapping.hpp"
#include "services/planner.hpp"
#include "services/requests.hpp"

using namespace plan3d;
using namespace std::chrono_literals;

namespace {

using Request = plan3d_msgs_srv_dds__Plan_Request_;
using Response = plan3d_msgs_srv_dds__Plan_Response_;

std::atomic<bool> g_stop{false};
extern "C" void onTerm(int) { g_stop = true; }

/// Runs f() in a child process (before the parent has any DDS entity); returns its pid.
template <typename F>
pid_t spawn(F&& f) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGTERM, onTerm);
    try {
      f();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  return pid;
}
void stopChild(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

struct RoundTrips {
  std::vector<double> refused_ms, plan_overhead_ms, plan_compute_s;
};

RoundTrips measureRoundTrips(const dds::Participant& p, int requests, int plans) {
  dds::ServiceClient<Request, Response> client(p, dds::topics::kPlanService);
  if (!client.waitForService(30s)) throw std::runtime_error("no planning service within 30 s");
  RoundTrips out;
  auto once = [&](const services::PlanRequestOptions& a, bool expect_ok) {
    dds::Owned<Request> req;
    services::toRequest(a, req);
    Stopwatch w;
    const int64_t seq = client.send(*req);
    double compute_s = 0;
    bool ok = false;
    if (!client.waitForReply(seq, 600s, [&](const Response& r) {
          compute_s = r.compute_s_;
          ok = r.ok_;
        }))
      throw std::runtime_error("no reply");
    if (ok != expect_ok) throw std::runtime_error("unexpected reply status");
    return std::make_pair(w.seconds(), compute_s);
  };
  services::PlanRequestOptions bad = test::smallRequest();
  bad.plan.budget.value = -1;
  once(bad, false);  // warm-up: the first reply to a new client waits for its reader to match
  for (int i = 0; i < requests; ++i) out.refused_ms.push_back(1000 * once(bad, false).first);
  for (int i = 0; i < plans; ++i) {
    const auto [rt, compute] = once(test::smallRequest(), true);
    out.plan_overhead_ms.push_back(1000 * (rt - compute));
    out.plan_compute_s.push_back(compute);
  }
  return out;
}

void printRoundTrips(const char* where, const RoundTrips& r) {
  std::printf("  %-22s refused request: median %.2f ms, p95 %.2f ms (%zu calls)\n", where,
              percentile(r.refused_ms, 0.5), percentile(r.refused_ms, 0.95), r.refused_ms.size());
  if (!r.plan_overhead_ms.empty())
    std::printf("  %-22s plan: overhead beyond compute median %.2f ms, max %.2f ms (compute %.2f s median, %zu plans)\n",
                where, percentile(r.plan_overhead_ms, 0.5), percentile(r.plan_overhead_ms, 1.0),
                percentile(r.plan_compute_s, 0.5), r.plan_overhead_ms.size());
}

std::string defaultScene() { return bench::largestSharedScene(); }

/// The 1-minute load average (/proc/loadavg), or -1: the machine is shared, so say how busy it was.
double loadAverage() {
  double load = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1;
    std::fclose(f);
  }
  return load;
}

/// A new station's security material (tools/make-security) in the build folder.
std::string makeStation() {
  const std::filesystem::path dir = std::filesystem::path(PLAN3D_BINARY_DIR) / "bench_out" / "security";
  std::filesystem::remove_all(dir);
  const std::string command = std::string(PLAN3D_SOURCE_DIR) + "/tools/make-security " + dir.string() +
                              " --station bench >/dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  return dir.string();
}

/// CYCLONEDDS_URI for `identity` of the station in dir: its security after the network settings.
std::string securedUri(const std::string& base, const std::string& dir, const std::string& identity) {
  return (base.empty() ? "" : base + ",") + "file://" + dir + "/" + identity + "/cyclonedds.xml";
}

/// The CDR size of a taken sample, and the sample itself.
template <typename T>
size_t takeWithSize(const dds::Reader<T>& r, dds::Owned<T>* sample) {
  ddsi_serdata* d[1] = {nullptr};
  dds_sample_info_t info[1];
  if (dds_takecdr(r.get(), d, 1, info, DDS_ANY_STATE) != 1) return 0;
  const size_t size = ddsi_serdata_size(d[0]);
  const bool valid = info[0].valid_data && ddsi_serdata_to_sample(d[0], &**sample, nullptr, nullptr);
  ddsi_serdata_unref(d[0]);
  return valid ? size : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int requests = 200, plans = 5;
  double image_period_s = 0.5;
  std::string scene, security_dir, parts = "roundtrip,updates";
  int domain = 60;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
      return argv[++i];
    };
    if (a == "--requests") requests = std::stoi(next());
    else if (a == "--plans") plans = std::stoi(next());
    else if (a == "--scene") scene = next();
    else if (a == "--image-period") image_period_s = std::stod(next());
    else if (a == "--domain") domain = std::stoi(next());
    else if (a == "--security") security_dir = next();
    else if (a == "--parts") parts = next();
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const bool run_roundtrip = parts.find("roundtrip") != std::string::npos;
  const bool run_updates = parts.find("updates") != std::string::npos;
  if (!run_roundtrip && !run_updates)
    throw std::invalid_argument("--parts: '" + parts + "' names neither roundtrip nor updates");
  if (scene.empty() && run_updates) scene = defaultScene();
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const std::string base_uri = uri ? uri : "";
  std::printf("bench_dds: domain %d, CYCLONEDDS_URI=%s, %u hardware threads, load average %.2f\n", domain,
              uri ? uri : "(Cyclone default)", std::thread::hardware_concurrency(), loadAverage());

  // ---------------------------------------------------------------- 1. request round trip
  if (run_roundtrip) {
    if (security_dir.empty()) security_dir = makeStation();
    const int secured_domain = domain + 10;
    std::printf("plan request round trip (plan3d/plan); secured: station %s, domain %d\n",
                security_dir.c_str(), secured_domain);
    {
      // Both servers start before this process has any DDS entity. Each domain reads CYCLONEDDS_URI
      // when it is created, so the secured ones get the identity's security configuration.
      const pid_t server = spawn([&] {
        const dds::Participant p(domain);
        services::StatusPublisher status(p, "planner");
        services::PlannerService s(p, status, services::PlannerOptions::localScoring());
        s.run(g_stop);
      });
      const pid_t secured_server = spawn([&] {
        setenv("CYCLONEDDS_URI", securedUri(base_uri, security_dir, "planner").c_str(), 1);
        const dds::Participant p(secured_domain);
        services::StatusPublisher status(p, "planner");
        services::PlannerService s(p, status, services::PlannerOptions::localScoring());
        s.run(g_stop);
      });
      RoundTrips two, secured;
      {
        const dds::Participant p(domain);
        two = measureRoundTrips(p, requests, plans);
      }
      {
        // A plain participant would not find the secured planner (measureRoundTrips would throw).
        setenv("CYCLONEDDS_URI", securedUri(base_uri, security_dir, "operator").c_str(), 1);
        const dds::Participant p(secured_domain);
        secured = measureRoundTrips(p, requests, plans);
      }
      if (uri) setenv("CYCLONEDDS_URI", base_uri.c_str(), 1);
      else unsetenv("CYCLONEDDS_URI");
      stopChild(server);
      stopChild(secured_server);
      printRoundTrips("two processes:", two);
      printRoundTrips("two, DDS Security:", secured);
      std::printf("  DDS Security costs: refused request %+.2f ms median (x%.2f), plan overhead %+.2f ms "
                  "median\n",
                  percentile(secured.refused_ms, 0.5) - percentile(two.refused_ms, 0.5),
                  percentile(secured.refused_ms, 0.5) / std::max(1e-9, percentile(two.refused_ms, 0.5)),
                  percentile(secured.plan_overhead_ms, 0.5) - percentile(two.plan_overhead_ms, 0.5));
    }
    {
      const dds::Participant server_side(domain + 1);
      services::StatusPublisher status(server_side, "planner");
      services::PlannerService s(server_side, status, services::PlannerOptions::localScoring());
      std::atomic<bool> stop{false};
      std::thread t([&] { s.run(stop); });
      RoundTrips one;
      {
        const dds::Participant p(domain + 1);
        one = measureRoundTrips(p, requests, 0);
      }
      stop = true;
      t.join();
      printRoundTrips("one process:", one);
    }
    std::printf("  goal: overhead under 5 ms on loopback; load average now %.2f\n", loadAverage());
  }
  if (!run_updates) return 0;

  // ------------------------------------------------------------ 2. occupancy updates
  Job job = loadJob([&] {
    SiteOptions o;
    o.scene = scene;
    return o;
  }());
  ScanOptions so;
  Stopwatch render;
  const InitialScan scan = runInitialScan(job, so);
  MapParams base;
  base.resolution_m = autoResolution(job);  // as the pipeline does (0.4 m on Munich)
  const MapParams params = mapParamsFor(job, scan, base, true);
  std::printf("occupancy updates: %s, %zu initial images %dx%d (rendered in %.1f s), map %.2f m voxels, "
              "one image every %.2f s\n",
              std::filesystem::path(scene).filename().c_str(), scan.images.size(), so.camera.width_px,
              so.camera.height_px, render.seconds(), params.resolution_m, image_period_s);
  const pid_t mapper = spawn([&] {
    const dds::Participant p(domain + 2);
    services::StatusPublisher status(p, "mapping");
    services::MappingOptions o;
    o.map = params;
    services::MappingService s(p, status, o);
    s.run(g_stop);
  });
  {
    const dds::Participant p(domain + 2);
    const dds::Topic<sensor_msgs_msg_dds__Image_> image_topic(p, dds::topics::kDepthImage);
    const dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic(p, dds::topics::kDepthCameraInfo);
    const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic(p, dds::topics::kDepthPose);
    const dds::Topic<plan3d_msgs_msg_dds__OccupancyUpdate_> update_topic(p, dds::topics::kOccupancyUpdates);
    const dds::Topic<octomap_msgs_msg_dds__Octomap_> map_topic(p, dds::topics::kOctomap);
    const dds::Writer<sensor_msgs_msg_dds__Image_> images(p, image_topic, dds::Qos());
    const dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos(p, info_topic, dds::Qos());
    const dds::Writer<geometry_msgs_msg_dds__PoseStamped_> poses(p, pose_topic, dds::Qos());
    const dds::Reader<plan3d_msgs_msg_dds__OccupancyUpdate_> updates(p, update_topic, dds::Qos().history(100));
    const dds::Reader<octomap_msgs_msg_dds__Octomap_> maps(p, map_topic, dds::Qos(dds::Profile::kLatched));
    if (!images.waitForMatch(1, 30s) || !infos.waitForMatch(1, 30s) || !poses.waitForMatch(1, 30s) ||
        !updates.waitForMatch(1, 30s))
      throw std::runtime_error("mapping service not matched within 30 s");

    struct Received {
      double at_s;
      size_t bytes, voxels, scans;
    };
    std::vector<Received> received;
    std::vector<size_t> map_bytes;
    Stopwatch clock;
    size_t image_bytes = 0;
    auto drain = [&] {
      for (;;) {
        dds::Owned<plan3d_msgs_msg_dds__OccupancyUpdate_> u;
        const size_t b = takeWithSize(updates, &u);
        if (!b) break;
        received.push_back({clock.seconds(), b, u->voxels_, u->scans_});
      }
      for (;;) {
        dds::Owned<octomap_msgs_msg_dds__Octomap_> m;
        const size_t b = takeWithSize(maps, &m);
        if (!b) break;
        map_bytes.push_back(b);
      }
    };
    for (size_t i = 0; i < scan.images.size(); ++i) {
      const auto due = std::chrono::duration<double>(image_period_s * static_cast<double>(i));
      while (clock.seconds() < due.count()) {
        drain();
        updates.waitForData(std::chrono::milliseconds(10));
      }
      dds::Owned<sensor_msgs_msg_dds__Image_> im;
      dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
      dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
      dds::toMsgs(scan.images[i], &*im, &*info, &*pose);
      // A distinct stamp per image: the service pairs the three parts by stamp.
      for (auto* h : {&im->header_, &info->header_, &pose->header_}) {
        h->stamp_.sec_ = static_cast<int32_t>(1000 + i);
        h->stamp_.nanosec_ = 0;
      }
      image_bytes += im->data_._length;
      images.write(*im);
      infos.write(*info);
      poses.write(*pose);
    }
    const double published_s = clock.seconds();
    // Until an update covers every image and the final map has come.
    while ((received.empty() || received.back().scans < scan.images.size()) && clock.seconds() < published_s + 300) {
      drain();
      updates.waitForData(100ms);
    }
    const double last_update_s = received.empty() ? 0 : received.back().at_s;
    while (clock.seconds() < last_update_s + 10) {  // the idle map publish follows within a period
      drain();
      if (!map_bytes.empty() && clock.seconds() > last_update_s + 2) break;
      maps.waitForData(100ms);
    }
    stopChild(mapper);

    size_t total_bytes = 0, total_voxels = 0, max_bytes = 0, nonempty = 0;
    for (const auto& r : received) {
      total_bytes += r.bytes;
      total_voxels += r.voxels;
      max_bytes = std::max(max_bytes, r.bytes);
      nonempty += r.voxels > 0;
    }
    const double span_s = received.size() > 1 ? received.back().at_s - received.front().at_s : 0;
    std::printf("  %zu images published in %.1f s (%.1f MB of depth); %zu updates received (%zu non-empty) over %.1f s "
                "(%.2f Hz, bounded by the 1 s publish period)\n",
                scan.images.size(), published_s, image_bytes / 1e6, received.size(), nonempty, span_s,
                span_s > 0 ? (received.size() - 1) / span_s : 0.0);
    std::printf("  updates: %zu changed voxels, %.2f MB in all; mean %.1f kB, max %.1f kB per update; %.2f bytes per "
                "voxel; %.1f kB/s\n",
                total_voxels, total_bytes / 1e6, nonempty ? total_bytes / 1e3 / nonempty : 0.0, max_bytes / 1e3,
                total_voxels ? static_cast<double>(total_bytes) / total_voxels : 0.0,
                span_s > 0 ? total_bytes / 1e3 / span_s : 0.0);
    if (!map_bytes.empty())
      std::printf("  whole-map octomap messages: %zu, last %.2f MB (full-form OcTree, log-odds per node); updates in "
                  "all = %.2fx one whole map\n",
                  map_bytes.size(), map_bytes.back() / 1e6, static_cast<double>(total_bytes) / map_bytes.back());
    std::printf("  last image to last update: %.1f s (the service integrates as images arrive)\n",
                last_update_s - published_s);
  }
  return 0;
}
