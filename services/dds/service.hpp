#pragma once
#include <array>
/// ROS 2-style request/reply over plain DDS, as rmw_cyclonedds does it, so that ros2 service
/// call and plain DDS clients both work:
///   - topics rq/<name>Request and rr/<name>Reply, types ..._Request_ / ..._Response_ whose first
///     members are `uint64 guid_; int64 seq_;` (the request header);
///   - a client puts USER_DATA "clientid=<id>;" on its request writer and reply reader (<id>: the
///     participant GUID prefix plus a counter, dotted hex) and sets guid_ to its request writer's
///     instance handle; it keeps only replies with its guid_ (and the seq_ it waits for);
///   - a server echoes guid_/seq_, and before replying waits (up to 100 ms) until a reply reader
///     with the requester's clientid has matched its reply writer, or the first reply to a new
///     client can be lost.
/// Neither side loses a request or reply to a burst (bench/load.sh: 50 clients at once): the
/// topics have no key, so a keep-last history of 10 (ROS 2's services default) would hold the
/// last 10 requests of all clients together, and every client's reader the last 10 replies to
/// anyone. The server's request reader keeps all (up to kRequestsHeld, then the clients' writers
/// hold back and resend), and a client's reply reader only takes in replies with its guid_.

#include <atomic>
#include <chrono>
#include <optional>
#include <set>
#include <string>

#include "services/dds/dds.hpp"

namespace plan3d::dds {

/// The USER_DATA value of an entity a writer or reader `handle` matched (empty if none).
std::string matchedPublicationUserData(dds_entity_t reader, dds_instance_handle_t publication);
/// The participant (GUID prefix and entity id, as discovery gives it) of a writer matched with
/// `reader`: whose sample this is, which no field of the sample can forge. False if unknown.
using ParticipantKey = std::array<uint8_t, 16>;
bool publicationParticipant(dds_entity_t reader, dds_instance_handle_t publication, ParticipantKey* out);
/// The value of key `key` in "k1=v1;k2=v2;" user data ("" if absent).
std::string userDataValue(const std::string& user_data, const std::string& key);
/// The participants with a reader matched to `writer` whose user data has key == value.
std::set<ParticipantKey> readerParticipantsWith(dds_entity_t writer, const std::string& key, const std::string& value);
/// True once a reader whose user data has clientid == `clientid` has matched `writer`.
inline bool readerWithClientIdMatched(dds_entity_t writer, const std::string& clientid) {
  return !readerParticipantsWith(writer, "clientid", clientid).empty();
}
/// A fresh client/service id string for this participant, formatted as rmw_cyclonedds does.
std::string newEndpointId(const Participant& p);

/// Requests a server holds unread at most: a burst beyond it waits in the clients' writers.
constexpr int kRequestsHeld = 64;

template <typename Request, typename Response>
class ServiceServer {
 public:
  ServiceServer(const Participant& p, const std::string& name)
      : id_(newEndpointId(p)),
        request_topic_(p, "rq/" + name + "Request"),
        reply_topic_(p, "rr/" + name + "Reply"),
        request_reader_(p, request_topic_,
                        Qos(Profile::kServicesDefault).keepAll(kRequestsHeld).userData("serviceid=" + id_ + ";")),
        reply_writer_(p, reply_topic_, Qos(Profile::kServicesDefault).userData("serviceid=" + id_ + ";")) {}

  /// Takes pending requests: f(request, publication handle). Returns how many.
  size_t takeRequests(const std::function<void(const Request&, dds_instance_handle_t)>& f, size_t max = 8) {
    return request_reader_.take([&](const Request& r, const dds_sample_info_t& info) { f(r, info.publication_handle); },
                                max);
  }
  bool waitForRequest(std::chrono::milliseconds timeout) const { return request_reader_.waitForData(timeout); }
  /// The participant that wrote a request (`requester`: its publication handle); false if
  /// discovery no longer knows the writer.
  bool requesterParticipant(dds_instance_handle_t requester, ParticipantKey* out) const {
    return publicationParticipant(request_reader_.get(), requester, out);
  }

  /// Sends a reply (its guid_ and seq_ must be the request's). `requester` is the request's
  /// publication handle. Returns false if the client's reply reader never matched.
  bool reply(const Response& r, dds_instance_handle_t requester) {
    const std::string clientid = userDataValue(matchedPublicationUserData(request_reader_.get(), requester), "clientid");
    if (!clientid.empty()) {
      // As rmw_cyclonedds: give the client's reply reader up to 100 ms to match.
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
      while (!readerWithClientIdMatched(reply_writer_.get(), clientid)) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        waitForStatus(reply_writer_.get(), DDS_PUBLICATION_MATCHED_STATUS, std::chrono::milliseconds(5));
      }
    }
    reply_writer_.write(r);
    return true;
  }
  const Reader<Request>& requestReader() const { return request_reader_; }

 private:
  std::string id_;
  Topic<Request> request_topic_;
  Topic<Response> reply_topic_;
  Reader<Request> request_reader_;
  Writer<Response> reply_writer_;
};

/// Request sequence numbers are unique per process, as in rmw_cyclonedds.
int64_t nextRequestSequence();

template <typename Request, typename Response>
class ServiceClient {
 public:
  ServiceClient(const Participant& p, const std::string& name)
      : id_(newEndpointId(p)),
        request_topic_(p, "rq/" + name + "Request"),
        reply_topic_(p, "rr/" + name + "Reply"),
        request_writer_(p, request_topic_, Qos(Profile::kServicesDefault).userData("clientid=" + id_ + ";")),
        // Only this client's replies, every one until taken: it has asked for each of them.
        reply_reader_(p, onlyRepliesTo(reply_topic_, request_writer_.instanceHandle()),
                      Qos(Profile::kServicesDefault).keepAll(0).userData("clientid=" + id_ + ";")),
        guid_(request_writer_.instanceHandle()) {}

  /// Waits until a server's request reader and reply writer have matched.
  bool waitForService(std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (!request_writer_.waitForMatch(1, timeout)) return false;
    return reply_reader_.waitForMatch(1, std::chrono::duration_cast<std::chrono::milliseconds>(
                                              deadline - std::chrono::steady_clock::now()));
  }
  /// True while a server's request reader and reply writer are both matched: false once
  /// discovery has lost them (a server that exited, or was killed: its participant's lease,
  /// Cyclone's Discovery/LeaseDuration, 10 s by default, ran out).
  bool serviceMatched() const { return request_writer_.matched() > 0 && reply_reader_.matched() > 0; }
  /// Sends a request (guid_ and seq_ are filled in); returns its seq_.
  int64_t send(Request& r) {
    r.guid_ = guid_;
    r.seq_ = nextRequestSequence();
    request_writer_.write(r);
    return r.seq_;
  }
  /// Waits for the reply to seq_; f(reply) is called with it. Replies of this client to its other
  /// requests are dropped (with several requests out at once, use takeReplies). False on timeout.
  bool waitForReply(int64_t seq, std::chrono::milliseconds timeout, const std::function<void(const Response&)>& f) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool got = false;
    while (!got) {
      reply_reader_.take([&](const Response& r, const dds_sample_info_t&) {
        if (r.guid_ == guid_ && r.seq_ == seq) {
          f(r);
          got = true;
        }
      });
      if (got) break;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      reply_reader_.waitForData(left);
    }
    return true;
  }
  /// Waits up to `timeout` for replies, then calls f(reply) for each one to this client (any
  /// seq_): for a client with several requests out at once. Returns how many.
  size_t takeReplies(std::chrono::milliseconds timeout, const std::function<void(const Response&)>& f) {
    if (!reply_reader_.waitForData(timeout)) return 0;
    size_t n = 0;
    reply_reader_.take(
        [&](const Response& r, const dds_sample_info_t&) {
          if (r.guid_ != guid_) return;
          f(r);
          ++n;
        });
    return n;
  }
  uint64_t guid() const { return guid_; }

 private:
  // A filter on this client's own topic entity, set before its reader is made (as Cyclone
  // requires): others' replies never enter the reader's history. The guid is the argument.
  static bool isReplyTo(const void* sample, void* guid) {
    return static_cast<const Response*>(sample)->guid_ == static_cast<uint64_t>(reinterpret_cast<uintptr_t>(guid));
  }
  static const Topic<Response>& onlyRepliesTo(const Topic<Response>& t, uint64_t guid) {
    static_assert(sizeof(uintptr_t) >= sizeof(uint64_t), "the guid travels as the filter's pointer argument");
    check(dds_set_topic_filter_and_arg(t.get(), &ServiceClient::isReplyTo,
                                       reinterpret_cast<void*>(static_cast<uintptr_t>(guid))),
          "reply filter");
    return t;
  }
  std::string id_;
  Topic<Request> request_topic_;
  Topic<Response> reply_topic_;
  Writer<Request> request_writer_;
  Reader<Response> reply_reader_;
  uint64_t guid_;
};

}  // namespace plan3d::dds
