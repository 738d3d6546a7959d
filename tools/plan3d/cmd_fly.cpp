// plan3d fly: a simulated drone. It flies the initial pattern or a plan over the true mesh and
// publishes each image as a camera driver (or a ROS 2 bag replay) would: sensor_msgs/Image
// (32FC1), sensor_msgs/CameraInfo and geometry_msgs/PoseStamped with one stamp, on
// rt/plan3d/depth/{image,camera_info,pose}. The services cannot tell it from a real drone.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "io/plan_json.hpp"
#include "pipeline/flight.hpp"
#include "services/dds/convert.hpp"
#include "services/dds/service.hpp"
#include "services/dds/types.hpp"

namespace plan3d::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// The flight's own settings (the scene, the pattern and the camera are SiteOptions' and
/// ScanOptions').
struct FlyOptions {
  static constexpr double kDroneRate_hz = 1.0;  ///< one image a second, as a survey drone takes them
  std::string plan_file;
  double rate_hz = kDroneRate_hz;
  double match_timeout_s = 30.0;
  double wait_integrated_s = 0.0;
  int max_ahead = 8;  ///< below the mapping service's reader depth (keep last 10)
  FlightNoise noise;
  std::string json_file;
  void check() const {
    requireInRange(rate_hz, 0.0, 1000.0, "rate_hz");
    requireInRange(match_timeout_s, 0.001, 1e6, "match_timeout_s");
    requireInRange(wait_integrated_s, 0.0, 1e6, "wait_integrated_s");
    if (max_ahead < 0 || max_ahead > 1000)
      throw InputError("max_ahead", toText(max_ahead), "must be within [0, 1000]");
    noise.check();
  }
  template <class V>
  void fields(V&& v) {
    v(Field{"plan_file", "plan", "fly this plan (plan.json): its capture and matching views, in order"},
      plan_file);
    v(Field{"rate_hz", "rate-hz",
            "images per second, and the flight clock's (0: as fast as possible, stamps 1 s apart)"},
      rate_hz);
    v(Field{"match_timeout_s", "match-timeout",
            "seconds to wait for the mapping service's readers before the first image"},
      match_timeout_s);
    v(Field{"wait_integrated_s", "wait-integrated",
            "then wait up to this long (s) until the mapping service reports every image integrated "
            "(its rt/plan3d/occupancy_updates and latched rt/plan3d/octomap/sequence); 0: do not wait"},
      wait_integrated_s);
    v(Field{"max_ahead", "max-ahead",
            "with --wait-integrated: at most this many images beyond those the mapping service reports "
            "integrated (its readers keep the last 10; 0: no limit)"},
      max_ahead);
    v(Field{"noise", "", "noise"}, noise);
    v(Field{"json_file", "json", "JSON summary to write"}, json_file);
  }
};

struct FlyArgs {
  SiteOptions site;
  ScanOptions scan;
  FlyOptions fly;
};

std::chrono::milliseconds millis(double s) {
  return std::chrono::milliseconds(static_cast<int64_t>(s * 1000));
}

/// A plan made for another scene or camera is still flown (a drone flies what it is given), but said.
void warnIfPlannedOtherwise(const Json& plan_json, const FlyArgs& a) {
  if (!plan_json.contains("options") || !plan_json["options"].contains("prepare")) return;
  const Json& prepare = plan_json["options"]["prepare"];
  if (prepare.contains("site") && prepare["site"].contains("scene") &&
      prepare["site"]["scene"] != a.site.scene)
    std::fprintf(stderr, "fly: warning: the plan was made for scene %s, flying over %s\n",
                 prepare["site"]["scene"].dump().c_str(), a.site.scene.c_str());
  if (prepare.contains("scan") && prepare["scan"].contains("camera") &&
      prepare["scan"]["camera"] != optionsToJson(a.scan.camera))
    std::fprintf(stderr, "fly: warning: the plan was made with camera %s, flying with %s\n",
                 prepare["scan"]["camera"].dump().c_str(), optionsToJson(a.scan.camera).dump().c_str());
}

/// The mapping service's scan count (field scans_), from one participant's samples only: its
/// rt/plan3d/occupancy_updates (a few per second) and its latched rt/plan3d/octomap/sequence
/// (with each map). The latched one also reaches a reader its writer matches late: an update
/// written before the service had discovered this reader never arrives, a map's sequence does.
class IntegrationWatch {
 public:
  IntegrationWatch(const dds::Participant& p, const dds::ParticipantKey& mapping)
      : mapping_(mapping),
        update_topic_(p, dds::topics::kOccupancyUpdates),
        sequence_topic_(p, dds::topics::kOctomapSequence),
        updates_(p, update_topic_, dds::Qos(dds::Profile::kDefault)),
        sequences_(p, sequence_topic_, dds::Qos(dds::Profile::kLatched)) {}
  /// Before the flight: waits for the service's latched map sequence (it publishes one at start)
  /// and takes the scans it and any update since report as the baseline. False on timeout.
  bool waitBaseline(Clock::time_point deadline) {
    if (!waitUntil(deadline, [&] { return seen_sequence_; })) return false;
    baseline_ = latest_;
    return true;
  }
  /// Reads what arrived: the baseline rises with it until the first image is sent.
  void beforeFirstImage() {
    read();
    baseline_ = latest_;
  }
  uint32_t baseline() const { return baseline_; }
  uint32_t latest() const { return latest_; }
  /// The stamp (s) of the sample that first reported latest(): the mapping service's clock.
  double latestStamp() const { return latest_stamp_s_; }
  size_t integrated() const { return latest_ - baseline_; }
  /// Reads samples until `done()` holds or the deadline passes; false on timeout.
  template <class Done>
  bool waitUntil(Clock::time_point deadline, Done done) {
    while (true) {
      read();
      if (done()) return true;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) return false;
      updates_.waitForData(std::min(left, std::chrono::milliseconds(100)));
    }
  }

 private:
  void read() {
    auto from = [&](dds_entity_t reader, const dds_sample_info_t& info) {
      dds::ParticipantKey k;
      return dds::publicationParticipant(reader, info.publication_handle, &k) && k == mapping_;
    };
    auto note = [&](const plan3d_msgs_msg_dds__OccupancyUpdate_& u) {
      if (u.scans_ > latest_ || latest_stamp_s_ == 0) {
        latest_ = std::max(latest_, u.scans_);
        latest_stamp_s_ = u.header_.stamp_.sec_ + 1e-9 * u.header_.stamp_.nanosec_;
      }
    };
    updates_.take([&](const plan3d_msgs_msg_dds__OccupancyUpdate_& u, const dds_sample_info_t& info) {
      if (from(updates_.get(), info)) note(u);
    });
    sequences_.take([&](const plan3d_msgs_msg_dds__OccupancyUpdate_& u, const dds_sample_info_t& info) {
      if (!from(sequences_.get(), info)) return;
      seen_sequence_ = true;
      note(u);
    });
  }

  dds::ParticipantKey mapping_;
  dds::Topic<plan3d_msgs_msg_dds__OccupancyUpdate_> update_topic_, sequence_topic_;
  dds::Reader<plan3d_msgs_msg_dds__OccupancyUpdate_> updates_, sequences_;
  bool seen_sequence_ = false;
  uint32_t baseline_ = 0, latest_ = 0;
  double latest_stamp_s_ = 0;
};

/// Waits until one participant's mapping readers (USER_DATA plan3d=mapping) have matched all of
/// `writers`: a sample written before its reader matched is not delivered, and the planner
/// reads the pose too, so "some reader of each topic" is not enough. Returns that participant.
dds::ParticipantKey waitForMappingReaders(const std::vector<std::pair<dds_entity_t, const char*>>& writers,
                                          Clock::time_point deadline, double timeout_s) {
  auto mappingReaders = [](dds_entity_t writer) {
    return dds::readerParticipantsWith(writer, dds::topics::kUserDataRoleKey, dds::topics::kMappingRole);
  };
  while (true) {
    std::set<dds::ParticipantKey> all = mappingReaders(writers.front().first);
    for (size_t k = 1; k < writers.size(); ++k) {
      const std::set<dds::ParticipantKey> here = mappingReaders(writers[k].first);
      std::set<dds::ParticipantKey> both;
      std::set_intersection(all.begin(), all.end(), here.begin(), here.end(), std::inserter(both, both.end()));
      all = std::move(both);
    }
    if (!all.empty()) return *all.begin();
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      std::string missing;
      for (const auto& w : writers)
        if (mappingReaders(w.first).empty())
          missing += std::string(missing.empty() ? "" : ", ") + w.second;
      throw std::runtime_error("no mapping service reading " +
                               (missing.empty() ? std::string("all of its topics in one participant") : missing) +
                               " within " + toText(timeout_s) +
                               " s (--match-timeout): is plan3d serve mapping running on this domain "
                               "(the same ROS_DOMAIN_ID and CYCLONEDDS_URI)?");
    }
    dds::waitForStatus(writers.front().first, DDS_PUBLICATION_MATCHED_STATUS, std::min(left, std::chrono::milliseconds(100)));
  }
}

void run(const FlyArgs& a) {
  // Everything is checked before the first DDS call.
  a.fly.check();
  a.scan.check();
  std::vector<ViewPose> views;
  std::string source;
  std::optional<Json> plan_json;
  if (!a.fly.plan_file.empty()) {
    plan_json = parseJson(readFile(a.fly.plan_file, "plan"), a.fly.plan_file);
    const Plan plan = planFromJson(*plan_json, a.fly.plan_file);
    views = planImageViews(plan);
    if (views.empty())
      throw InputError("plan", a.fly.plan_file, "has no capture or matching viewpoints to fly");
    source = "plan " + a.fly.plan_file + " (" + toText(plan.captures()) + " capture, " +
             toText(views.size() - plan.captures()) + " matching views)";
  }
  const Job job = loadJob(a.site);
  if (plan_json) {
    warnIfPlannedOtherwise(*plan_json, a);
  } else {
    std::string pattern;
    views = initialPatternViews(job, a.scan, &pattern);
    source = "pattern " + pattern;
  }
  const SimulatedCamera camera(job.scene.mesh, a.scan.camera.intrinsics(), a.fly.noise);
  const bool wait = a.fly.wait_integrated_s > 0;
  if (!wait && a.fly.rate_hz == 0 && views.size() > 10)
    std::fprintf(
        stderr,
        "fly: warning: --rate-hz 0 without --wait-integrated: a mapping service slower than this flight "
        "keeps only the last 10 images it has not read yet (add --wait-integrated to be paced by it)\n");

  const dds::Participant p;
  const dds::Topic<sensor_msgs_msg_dds__Image_> image_topic(p, dds::topics::kDepthImage);
  const dds::Topic<sensor_msgs_msg_dds__CameraInfo_> info_topic(p, dds::topics::kDepthCameraInfo);
  const dds::Topic<geometry_msgs_msg_dds__PoseStamped_> pose_topic(p, dds::topics::kDepthPose);
  const dds::Qos qos(dds::Profile::kDefault);  // what the mapping service reads with (and ROS's default)
  const dds::Writer<sensor_msgs_msg_dds__Image_> images(p, image_topic, qos);
  const dds::Writer<sensor_msgs_msg_dds__CameraInfo_> infos(p, info_topic, qos);
  const dds::Writer<geometry_msgs_msg_dds__PoseStamped_> poses(p, pose_topic, qos);
  const auto match_deadline = Clock::now() + millis(a.fly.match_timeout_s);
  const dds::ParticipantKey mapping =
      waitForMappingReaders({{images.get(), dds::topics::kDepthImage},
                             {infos.get(), dds::topics::kDepthCameraInfo},
                             {poses.get(), dds::topics::kDepthPose}},
                            match_deadline, a.fly.match_timeout_s);
  std::optional<IntegrationWatch> watch;
  if (wait) {
    watch.emplace(p, mapping);
    if (!watch->waitBaseline(match_deadline))
      throw std::runtime_error(std::string("no map from the mapping service on ") + dds::topics::kOctomapSequence +
                               " within " + toText(a.fly.match_timeout_s) +
                               " s (--match-timeout): --wait-integrated reads its scan count there");
  }
  say("fly: " + toText(views.size()) + " images (" + source + ") over " + job.scene.name + ", " +
      toText(a.scan.camera.width_px) + "x" + toText(a.scan.camera.height_px) + " px, " +
      (a.fly.rate_hz > 0 ? toText(a.fly.rate_hz) + " Hz" : std::string("as fast as possible")));

  // The flight clock: starts now, one period per image (the rate's, or a drone's when replaying).
  const dds::Time start = dds::now();
  const int64_t start_ns = int64_t(start.sec_) * 1000000000 + start.nanosec_;
  const double period_s = 1.0 / (a.fly.rate_hz > 0 ? a.fly.rate_hz : FlyOptions::kDroneRate_hz);
  const auto wall_start = Clock::now();
  const auto wait_for = millis(a.fly.wait_integrated_s);
  double render_s = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    Stopwatch r;
    const PosedDepth image = camera.capture(views[i], i);
    render_s += r.seconds();
    if (watch && i > 0) {
      // Keep within max_ahead images of those reported integrated.
      const size_t ahead = a.fly.max_ahead > 0 ? static_cast<size_t>(a.fly.max_ahead) : views.size();
      if (!watch->waitUntil(Clock::now() + wait_for, [&] { return i - std::min(i, watch->integrated()) < ahead; }))
        throw std::runtime_error("the mapping service reported " + toText(watch->integrated()) + " of the " +
                                 toText(i) + " images sent integrated within " +
                                 toText(a.fly.wait_integrated_s) + " s (--wait-integrated)");
    }
    if (a.fly.rate_hz > 0)
      std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(i / a.fly.rate_hz)));
    dds::Owned<sensor_msgs_msg_dds__Image_> im;
    dds::Owned<sensor_msgs_msg_dds__CameraInfo_> info;
    dds::Owned<geometry_msgs_msg_dds__PoseStamped_> pose;
    dds::toMsgs(image, &*im, &*info, &*pose);
    const int64_t ns = start_ns + static_cast<int64_t>(std::llround(i * period_s * 1e9));
    const dds::Time stamp{static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)};
    im->header_.stamp_ = info->header_.stamp_ = pose->header_.stamp_ = stamp;
    if (watch && i == 0) watch->beforeFirstImage();  // what the service reported before the flight
    images.write(*im);
    infos.write(*info);
    poses.write(*pose);
    const Vec3 at = image.world_from_camera.translation();
    char line[256];
    std::snprintf(line, sizeof(line), "image %zu/%zu: stamp %d.%09u, reported at %.2f,%.2f,%.2f", i + 1,
                  views.size(), stamp.sec_, stamp.nanosec_, at.x(), at.y(), at.z());
    say(line);
  }
  const double publish_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  // Reliable delivery: every reader has the images before this process may exit.
  for (dds_entity_t w : {images.get(), infos.get(), poses.get()})
    if (dds_wait_for_acks(w, DDS_SECS(30)) != DDS_RETCODE_OK)
      std::fprintf(stderr, "fly: warning: not every reader acknowledged the images within 30 s\n");

  Json j;
  j["scene"] = job.scene.name;
  j["source"] = source;
  j["images"] = views.size();
  j["publish_s"] = publish_s;
  j["images_per_s"] = publish_s > 0 ? views.size() / publish_s : 0.0;
  j["render_s"] = render_s;
  j["first_stamp_s"] = start_ns * 1e-9;
  j["period_s"] = period_s;
  std::string integrated;
  if (watch) {
    Stopwatch w;
    const bool all =
        watch->waitUntil(Clock::now() + wait_for, [&] { return watch->integrated() >= views.size(); });
    j["scans_before"] = watch->baseline();
    j["scans_after"] = watch->latest();
    j["integrated"] = watch->integrated();
    j["integration_wait_s"] = w.seconds();
    // A map published at or after this stamp holds the whole flight (echo octomap --since).
    j["integrated_stamp_s"] = watch->latestStamp();
    if (!all) {
      if (!a.fly.json_file.empty()) writeJsonFile(a.fly.json_file, j);
      throw std::runtime_error("the mapping service reported " + toText(watch->integrated()) + " of " +
                               toText(views.size()) + " images integrated within " +
                               toText(a.fly.wait_integrated_s) + " s (--wait-integrated)");
    }
    char text[256];
    std::snprintf(
        text, sizeof(text),
        "; the mapping service integrated %zu (scans %u -> %u), %.2f s after the last (update stamped %.9f)",
        watch->integrated(), watch->baseline(), watch->latest(), w.seconds(), watch->latestStamp());
    integrated = text;
  }
  if (!a.fly.json_file.empty()) writeJsonFile(a.fly.json_file, j);
  char line[256];
  std::snprintf(line, sizeof(line), "fly: published %zu images in %.2f s (%.1f images/s; rendering %.2f s)",
                views.size(), publish_s, j["images_per_s"].get<double>(), render_s);
  say(std::string(line) + integrated);
}

}  // namespace

void addFlyCommand(CLI::App& app) {
  auto a = std::make_shared<FlyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fly",
      "A simulated drone: fly the initial pattern or a plan over the scene and publish its depth images, "
      "camera info and poses (rt/plan3d/depth/*) as a real one would");
  bindFields(*cmd, a->site, {"scene", "mesh", "site_file", "roi"});
  bindFields(*cmd, a->scan, {"pattern", "views", "radius_m", "altitude_m", "extent_m", "camera"});
  bindFields(*cmd, a->fly);
  CLI::Option* plan = cmd->get_option("--plan");
  for (const char* f : {"--pattern", "--views", "--radius", "--altitude", "--extent"}) plan->excludes(f);
  cmd->callback([a] { run(*a); });
}

}  // namespace plan3d::cli
