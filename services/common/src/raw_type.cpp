#include "swarm/dds/raw_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace swarm::dds {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawType::RawType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed) : typed_(std::move(typed)) {
  setName(typed_->getName());
  m_typeSize = typed_->m_typeSize;
  m_isGetKeyDefined = typed_->m_isGetKeyDefined;
}

bool RawType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& s = *static_cast<const RawSample*>(data);
  if (s.cdr.size() < 4 || s.cdr.size() > payload->max_size) return false;
  std::memcpy(payload->data, s.cdr.data(), s.cdr.size());
  payload->length = static_cast<uint32_t>(s.cdr.size());
  // The representation identifier's low byte: 1 little endian, 0 big endian.
  payload->encapsulation = (s.cdr[1] & 1) ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(SerializedPayload_t* payload, void* data) {
  auto& s = *static_cast<RawSample*>(data);
  s.cdr.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  const auto n = static_cast<uint32_t>(static_cast<const RawSample*>(data)->cdr.size());
  return [n] { return n; };
}

bool RawType::getKey(void* data, InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  const auto& s = *static_cast<const RawSample*>(data);
  void* sample = typed_->createData();
  const bool ok = decode_cdr(*typed_, s.cdr.data(), s.cdr.size(), sample) && typed_->getKey(sample, handle, force_md5);
  typed_->deleteData(sample);
  return ok;
}

bool decode_cdr(eprosima::fastdds::dds::TopicDataType& type, const std::uint8_t* bytes, std::size_t size, void* sample) {
  SerializedPayload_t payload;
  // Borrowed, not owned: the payload frees `data` on destruction, so it is handed back first.
  payload.data = const_cast<std::uint8_t*>(bytes);
  payload.length = payload.max_size = static_cast<uint32_t>(size);
  bool ok = false;
  try {
    ok = type.deserialize(&payload, sample);
  } catch (...) {  // fastcdr throws NotEnoughMemoryException on short input
    ok = false;
  }
  payload.data = nullptr;
  return ok;
}

}  // namespace swarm::dds
