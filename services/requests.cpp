#include "services/requests.hpp"

#include <cmath>

#include "core/error.hpp"
#include "dds/convert.hpp"

namespace plan3d::services {

PlanRequestOptions fromRequest(const plan3d_msgs_srv_dds__Plan_Request_& r) {
  PlanRequestOptions o;
  SiteOptions& site = o.prepare.site;
  site.scene = dds::str(r.scene_);
  if (site.scene.empty()) site.scene = "builtin:house";
  // Large strings are surely not scene names: refuse before touching the file system.
  if (site.scene.size() > 4096) throw InputError("request.scene", toText(site.scene.size()) + " characters", "too long");
  if (r.has_roi_) site.roi = dds::fromMsg(r.roi_, "request.roi");
  if (r.no_fly_._length > 1000)
    throw InputError("request.no_fly", toText(r.no_fly_._length) + " zones", "at most 1000 zones");
  for (uint32_t i = 0; i < r.no_fly_._length; ++i)
    site.no_fly.push_back(dds::fromMsg(r.no_fly_._buffer[i], "request.no_fly[" + toText(i) + "]"));
  if (r.has_flight_box_) {
    Box3 b(dds::fromMsg(r.flight_min_), dds::fromMsg(r.flight_max_));
    b.check("request.flight_box");
    site.flight_bounds = b;
  }
  requireFinite(r.min_altitude_m_, "request.min_altitude_m");
  if (r.min_altitude_m_ >= 0) site.min_altitude_m = r.min_altitude_m_;

  const std::string kind = dds::str(r.budget_kind_);
  if (kind != "" && kind != "distance" && kind != "time")
    throw InputError("request.budget_kind", kind, "must be distance or time");
  o.plan.budget = {kind == "time" ? Budget::Kind::kTime : Budget::Kind::kDistance, r.budget_};
  if (!std::isfinite(r.budget_)) throw InputError("request.budget", toText(r.budget_), "must be a finite number");
  if (!(r.budget_ > 0)) throw InputError("request.budget", toText(r.budget_), "must be greater than 0");
  if (r.budget_ > 1e6) throw InputError("request.budget", toText(r.budget_), "at most 1e6 (m or s)");
  o.plan.method = dds::str(r.method_).empty() ? "recursive" : dds::str(r.method_);
  if (r.has_start_) {
    const Vec3 s = dds::fromMsg(r.start_);
    if (!s.allFinite()) throw InputError("request.start", "non-finite", "must be finite");
    o.plan.home_m = s;
  }
  requireFinite(r.deadline_s_, "request.deadline_s");
  requireNonNegative(r.deadline_s_, "request.deadline_s");
  o.deadline_s = r.deadline_s_;
  o.plan.time_limit_s = r.deadline_s_;

  if (r.max_candidates_ > 100000)
    throw InputError("request.max_candidates", toText(r.max_candidates_), "at most 100000");
  if (r.max_candidates_ > 0) o.prepare.graph.candidates.max_count = static_cast<int>(r.max_candidates_);
  if (r.seed_ > 0) {
    o.prepare.graph.candidates.seed = r.seed_;
    o.prepare.graph.graph.seed = r.seed_;
  }
  if (r.initial_views_ > 10000) throw InputError("request.initial_views", toText(r.initial_views_), "at most 10000");
  if (r.initial_views_ > 0) o.prepare.scan.views = static_cast<int>(r.initial_views_);
  if (r.width_ || r.height_ || r.focal_px_ != 0) {
    if (r.width_ == 0 || r.height_ == 0 || r.width_ > 4096 || r.height_ > 4096)
      throw InputError("request.width", toText(r.width_) + "x" + toText(r.height_),
                       "width and height must both be within [1, 4096]");
    requirePositive(r.focal_px_, "request.focal_px");
    o.prepare.scan.camera = CameraIntrinsics::make(static_cast<int>(r.width_), static_cast<int>(r.height_), r.focal_px_);
  }
  o.prepare.graph.scoring.camera = o.prepare.scan.camera;
  o.prepare.scan.check();
  o.prepare.graph.check();
  o.plan.check();
  return o;
}

void toRequest(const CallArgs& a, dds::Owned<plan3d_msgs_srv_dds__Plan_Request_>& out) {
  out->scene_ = dds::dupString(a.scene);
  out->has_roi_ = a.roi.has_value();
  if (a.roi) dds::toMsg(Region::fromBox(*a.roi), &out->roi_);
  dds::allocSequence<dds_sequence_plan3d_msgs_msg_dds__Region_, plan3d_msgs_msg_dds__Region_>(out->no_fly_,
                                                                                               a.no_fly.size());
  for (size_t i = 0; i < a.no_fly.size(); ++i) dds::toMsg(Region::fromBox(a.no_fly[i]), &out->no_fly_._buffer[i]);
  out->has_flight_box_ = a.flight_box.has_value();
  if (a.flight_box) {
    dds::toMsg(a.flight_box->min_m, &out->flight_min_);
    dds::toMsg(a.flight_box->max_m, &out->flight_max_);
  }
  out->min_altitude_m_ = a.min_altitude_m;
  out->budget_kind_ = dds::dupString(a.budget_kind);
  out->budget_ = a.budget;
  out->method_ = dds::dupString(a.method);
  out->has_start_ = a.start.has_value();
  if (a.start) dds::toMsg(*a.start, &out->start_);
  out->deadline_s_ = a.deadline_s;
  out->max_candidates_ = a.max_candidates;
  out->seed_ = a.seed;
  out->initial_views_ = a.initial_views;
  out->width_ = a.width;
  out->height_ = a.height;
  out->focal_px_ = a.focal_px;
}

}  // namespace plan3d::services
