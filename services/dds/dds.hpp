#pragma once
/// A small C++ RAII layer over Cyclone DDS's C API (0.10) for idlc-generated C types: owners for
/// participants, topics, readers, writers and waitsets, QoS from named profiles, and every return
/// code checked (a negative dds_return_t throws dds::Error with dds_strretcode's text).
///
/// Thread safety: Cyclone's entities are thread safe; these wrappers add no shared state.

#include <algorithm>
#include <array>
#include <dds/dds.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace plan3d::dds {

class Error : public std::runtime_error {
 public:
  Error(const std::string& what, dds_return_t rc) : std::runtime_error(message(what, rc)), rc_(rc) {}
  dds_return_t code() const { return rc_; }

 private:
  static std::string message(const std::string& what, dds_return_t rc) {
    std::string m = what + ": " + dds_strretcode(rc);
    // On a secured domain (docs/DDS.md, "DDS Security") this is the access-control plugin's answer.
    if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
      m += " (this participant's identity is not granted it by the domain's DDS Security permissions)";
    return m;
  }
  dds_return_t rc_;
};

/// Throws Error unless rc >= 0; returns rc.
inline dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw Error(what, rc);
  return rc;
}

namespace detail {
/// Endpoint lifecycle hooks, defined in ros_graph.cpp: a reader or writer made while a RosNode is
/// open on this thread joins that ROS 2 node, and an entity about to be deleted leaves any
/// node listing it. Both cost nothing measurable when no RosGraph exists.
void endpointCreated(dds_entity_t endpoint, bool is_reader);
void entityDeleting(dds_entity_t entity) noexcept;
}  // namespace detail

/// Owns one DDS entity (deleted with its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = o.e_;
      o.e_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }
  void reset() {
    if (e_ > 0) {
      detail::entityDeleting(e_);
      dds_delete(e_);
    }
    e_ = 0;
  }
  dds_instance_handle_t instanceHandle() const;

 private:
  dds_entity_t e_ = 0;
};

/// Named QoS profiles, as ROS 2 uses them (ROS2_WIRE.md), plus latched for maps and graphs.
enum class Profile {
  kDefault,          ///< reliable, keep last 10, volatile
  kSensorData,       ///< best effort, keep last 5, volatile
  kServicesDefault,  ///< reliable, keep last 10, volatile
  kLatched,          ///< reliable, keep last 1, transient local (late joiners get the last sample)
  kWorkQueue         ///< reliable, keep all, volatile (tasks and results must not be dropped)
};

/// Owns a dds_qos_t.
class Qos {
 public:
  explicit Qos(Profile p = Profile::kDefault);
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos& history(int depth);
  /// Keep every sample until taken, at most `max_samples` (0: no limit). A reliable reader
  /// that is full holds back the writers' samples (they resend them) rather than dropping any.
  Qos& keepAll(int max_samples);
  Qos& userData(const std::string& data);
  const dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

/// The domain id from ROS_DOMAIN_ID (as ROS 2 nodes take it), else DDS_DOMAIN_DEFAULT (the
/// id in the CYCLONEDDS_URI configuration, or 0). Throws std::invalid_argument for a bad value.
dds_domainid_t domainFromEnvironment();

/// A domain participant. The network settings come from CYCLONEDDS_URI (see
/// deploy/cyclonedds/*.xml), the domain from ROS_DOMAIN_ID or that file; nothing
/// network-related is hard-coded. Its USER_DATA is "enclave=/;", as an rmw_cyclonedds
/// participant's (ROS 2's default security enclave; ros2 node list --include-enclaves shows it).
class Participant : public Entity {
 public:
  explicit Participant(dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
};

/// idlc-generated C types and their topic descriptors: specialise with PLAN3D_DDS_TYPE.
template <typename T>
struct TypeTraits;
#define PLAN3D_DDS_TYPE(T)                                            \
  template <>                                                         \
  struct TypeTraits<T> {                                              \
    static const dds_topic_descriptor_t* descriptor() { return &T##_desc; } \
  }

template <typename T>
class Topic : public Entity {
 public:
  Topic(const Participant& p, const std::string& name)
      : Entity(check(dds_create_topic(p.get(), TypeTraits<T>::descriptor(), name.c_str(), nullptr, nullptr),
                     ("create topic " + name).c_str())),
        name_(name) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

/// Owns the heap contents (strings, sequences) of a C sample; frees them with the descriptor.
template <typename T>
class Owned {
 public:
  Owned() { std::memset(&sample_, 0, sizeof(T)); }
  ~Owned() { dds_sample_free(&sample_, TypeTraits<T>::descriptor(), DDS_FREE_CONTENTS); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  T* operator->() { return &sample_; }
  T& operator*() { return sample_; }
  const T& operator*() const { return sample_; }

 private:
  T sample_;
};

template <typename T>
class Writer : public Entity {
 public:
  Writer(const Participant& p, const Topic<T>& t, const Qos& qos)
      : Entity(check(dds_create_writer(p.get(), t.get(), qos.get(), nullptr),
                     ("create writer on " + t.name()).c_str())) {
    check(dds_set_status_mask(get(), DDS_PUBLICATION_MATCHED_STATUS), "writer status mask");
    detail::endpointCreated(get(), false);
  }
  void write(const T& sample) const { check(dds_write(get(), &sample), "write"); }
  size_t matched() const {
    dds_publication_matched_status_t s;
    check(dds_get_publication_matched_status(get(), &s), "publication matched status");
    return s.current_count;
  }
  /// Waits until at least n readers have matched (never a sleep loop on data: on DDS status).
  bool waitForMatch(size_t n, std::chrono::milliseconds timeout) const;
};

template <typename T>
class Reader : public Entity {
 public:
  static constexpr size_t kMaxTake = 64;
  Reader(const Participant& p, const Topic<T>& t, const Qos& qos)
      : Entity(check(dds_create_reader(p.get(), t.get(), qos.get(), nullptr),
                     ("create reader on " + t.name()).c_str())) {
    check(dds_set_status_mask(get(), DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_DATA_AVAILABLE_STATUS), "reader status mask");
    detail::endpointCreated(get(), true);
  }
  /// Takes up to `max` samples (at most kMaxTake), calling f(sample, info) for each valid one;
  /// returns their count.
  size_t take(const std::function<void(const T&, const dds_sample_info_t&)>& f, size_t max = 16) const {
    // Cyclone lends samples from a buffer cached on the reader, as large as the largest take so
    // far, and puts a pointer to each of its samples into `buf`, however few this take asks
    // for: `buf` must hold that many (takes of 64 and then 16 overflowed a buffer of 16).
    max = std::min(max, kMaxTake);
    std::array<void*, kMaxTake> buf{};
    std::vector<dds_sample_info_t> info(max);
    const dds_return_t n = check(dds_take(get(), buf.data(), info.data(), max, static_cast<uint32_t>(max)), "take");
    size_t valid = 0;
    try {
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        ++valid;
        f(*static_cast<const T*>(buf[i]), info[i]);
      }
    } catch (...) {
      dds_return_loan(get(), buf.data(), n);
      throw;
    }
    dds_return_loan(get(), buf.data(), n);
    return valid;
  }
  size_t matched() const {
    dds_subscription_matched_status_t s;
    check(dds_get_subscription_matched_status(get(), &s), "subscription matched status");
    return s.current_count;
  }
  bool waitForMatch(size_t n, std::chrono::milliseconds timeout) const;
  /// Waits until data is available (or the timeout); true if there is some.
  bool waitForData(std::chrono::milliseconds timeout) const;
};

/// Blocks on DDS conditions: a waitset over one entity's status.
bool waitForStatus(dds_entity_t entity, uint32_t status_mask, std::chrono::milliseconds timeout);

template <typename T>
bool Writer<T>::waitForMatch(size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < n) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    waitForStatus(get(), DDS_PUBLICATION_MATCHED_STATUS, left);
  }
  return true;
}

template <typename T>
bool Reader<T>::waitForMatch(size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < n) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    waitForStatus(get(), DDS_SUBSCRIPTION_MATCHED_STATUS, left);
  }
  return true;
}

template <typename T>
bool Reader<T>::waitForData(std::chrono::milliseconds timeout) const {
  return waitForStatus(get(), DDS_DATA_AVAILABLE_STATUS, timeout);
}

/// Text helpers for C samples.
char* dupString(const std::string& s);  ///< dds_string_dup; freed with the sample
inline std::string str(const char* s) { return s ? std::string(s) : std::string(); }

/// Allocates a C sequence buffer of n elements (zeroed), freed with the sample.
template <typename Seq, typename E>
void allocSequence(Seq& seq, size_t n) {
  seq._maximum = seq._length = static_cast<uint32_t>(n);
  seq._buffer = n ? static_cast<E*>(dds_alloc(n * sizeof(E))) : nullptr;
  if (n) std::memset(seq._buffer, 0, n * sizeof(E));
  seq._release = true;
}

}  // namespace plan3d::dds
