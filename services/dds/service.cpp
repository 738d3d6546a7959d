#include "services/dds/service.hpp"

#include <cstring>
#include <iomanip>
#include <sstream>
#include <vector>

namespace plan3d::dds {

namespace {
std::string userDataOf(const dds_builtintopic_endpoint_t* ep) {
  if (ep == nullptr || ep->qos == nullptr) return "";
  void* value = nullptr;
  size_t size = 0;
  if (!dds_qget_userdata(ep->qos, &value, &size) || value == nullptr) return "";
  std::string s(static_cast<const char*>(value), size);
  dds_free(value);
  return s;
}
}  // namespace

std::string matchedPublicationUserData(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  const std::string s = userDataOf(ep);
  if (ep) dds_builtintopic_free_endpoint(ep);
  return s;
}

bool publicationParticipant(dds_entity_t reader, dds_instance_handle_t publication, ParticipantKey* out) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return false;
  static_assert(sizeof(ep->participant_key.v) == sizeof(ParticipantKey));
  std::memcpy(out->data(), ep->participant_key.v, out->size());
  dds_builtintopic_free_endpoint(ep);
  return true;
}

std::string userDataValue(const std::string& user_data, const std::string& key) {
  std::stringstream in(user_data);
  std::string item;
  while (std::getline(in, item, ';')) {
    const size_t eq = item.find('=');
    if (eq != std::string::npos && item.substr(0, eq) == key) return item.substr(eq + 1);
  }
  return "";
}

std::set<ParticipantKey> readerParticipantsWith(dds_entity_t writer, const std::string& key, const std::string& value) {
  std::vector<dds_instance_handle_t> handles(64);
  dds_return_t n = check(dds_get_matched_subscriptions(writer, handles.data(), handles.size()), "matched subscriptions");
  if (static_cast<size_t>(n) > handles.size()) {  // more readers than room: ask again with room for all
    handles.resize(static_cast<size_t>(n) + 16);
    n = check(dds_get_matched_subscriptions(writer, handles.data(), handles.size()), "matched subscriptions");
  }
  std::set<ParticipantKey> out;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, static_cast<dds_return_t>(handles.size())); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, handles[i]);
    if (ep == nullptr) continue;  // unmatched since
    if (userDataValue(userDataOf(ep), key) == value) {
      ParticipantKey k;
      static_assert(sizeof(ep->participant_key.v) == sizeof(ParticipantKey));
      std::memcpy(k.data(), ep->participant_key.v, k.size());
      out.insert(k);
    }
    dds_builtintopic_free_endpoint(ep);
  }
  return out;
}

std::string newEndpointId(const Participant& p) {
  static std::atomic<uint32_t> counter{0};
  dds_guid_t guid;
  check(dds_get_guid(p.get(), &guid), "get participant guid");
  uint8_t id[16];
  std::memcpy(id, guid.v, 12);
  const uint32_t c = ++counter;
  for (int i = 0; i < 4; ++i) id[12 + i] = static_cast<uint8_t>(c >> (24 - 8 * i));  // big-endian
  // rmw_cyclonedds prints lowercase hex joined by '.', the first byte padded to 2 with a space.
  std::ostringstream os;
  os << std::hex << std::setw(2) << static_cast<int>(id[0]);
  for (int i = 1; i < 16; ++i) os << "." << static_cast<int>(id[i]);
  return os.str();
}

int64_t nextRequestSequence() {
  static std::atomic<int64_t> seq{0};
  return ++seq;
}

}  // namespace plan3d::dds
