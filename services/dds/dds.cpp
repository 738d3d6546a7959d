#include "services/dds/dds.hpp"

#include <cstdlib>

namespace plan3d::dds {

dds_instance_handle_t Entity::instanceHandle() const {
  dds_instance_handle_t h = 0;
  check(dds_get_instance_handle(e_, &h), "get instance handle");
  return h;
}

Qos::Qos(Profile p) : q_(dds_create_qos()) {
  switch (p) {
    case Profile::kDefault:
    case Profile::kServicesDefault:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 10);
      dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
      break;
    case Profile::kSensorData:
      dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 5);
      dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
      break;
    case Profile::kLatched:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      // What a transient-local writer keeps for late joiners.
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      break;
    case Profile::kWorkQueue:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_history(q_, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
      break;
  }
}

Qos& Qos::history(int depth) {
  dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::keepAll(int max_samples) {
  dds_qset_history(q_, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q_, max_samples > 0 ? max_samples : DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                           DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::userData(const std::string& data) {
  dds_qset_userdata(q_, data.data(), data.size());
  return *this;
}

dds_domainid_t domainFromEnvironment() {
  const char* v = std::getenv("ROS_DOMAIN_ID");
  if (!v || !*v) return DDS_DOMAIN_DEFAULT;
  char* end = nullptr;
  const long id = std::strtol(v, &end, 10);
  // Cyclone maps domain d to UDP ports 7400 + 250 d + ...: 232 is the last that fits.
  if (*end != '\0' || id < 0 || id > 232)
    throw std::invalid_argument("ROS_DOMAIN_ID: '" + std::string(v) + "' must be an integer within [0, 232]");
  return static_cast<dds_domainid_t>(id);
}

namespace {
dds_entity_t createParticipant(dds_domainid_t domain) {
  // As rmw_cyclonedds: the ROS 2 enclave in the participant's user data.
  const dds_domainid_t id = domain == DDS_DOMAIN_DEFAULT ? domainFromEnvironment() : domain;
  dds_qos_t* qos = dds_create_qos();
  const std::string user_data = "enclave=/;";
  dds_qset_userdata(qos, user_data.data(), user_data.size());
  const dds_entity_t p = dds_create_participant(id, qos, nullptr);
  dds_delete_qos(qos);
  return check(p, "create participant");
}
}  // namespace

Participant::Participant(dds_domainid_t domain) : Entity(createParticipant(domain)) {}

bool waitForStatus(dds_entity_t entity, uint32_t status_mask, std::chrono::milliseconds timeout) {
  // An entity attached to a waitset triggers it through its own status condition.
  const dds_entity_t ws = check(dds_create_waitset(dds_get_participant(entity)), "create waitset");
  check(dds_set_status_mask(entity, status_mask), "status mask");
  dds_return_t rc = dds_waitset_attach(ws, entity, entity);
  if (rc < 0) {
    dds_delete(ws);
    throw Error("waitset attach", rc);
  }
  dds_attach_t triggered[1];
  rc = dds_waitset_wait(ws, triggered, 1, DDS_MSECS(timeout.count()));
  dds_delete(ws);
  check(rc, "waitset wait");
  return rc > 0;
}

char* dupString(const std::string& s) { return dds_string_dup(s.c_str()); }

}  // namespace plan3d::dds
