#pragma once
// A topic's samples as the bytes on the wire: the CDR that the writer's type support serialised,
// its 4-byte encapsulation header included. The recorder takes samples this way (they go into the
// recording untouched) and replay and echo publish and decode them; the type keeps the name of the
// generated type it stands for, so it matches that type's writers and readers, and asks the
// generated type support for the key of a keyed sample.

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace swarm::dds {

struct RawSample {
  std::vector<std::uint8_t> cdr;
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> typed_;
};

// Decodes CDR bytes (with their encapsulation header) with a generated type support. False when
// they do not decode.
bool decode_cdr(eprosima::fastdds::dds::TopicDataType& type, const std::uint8_t* bytes, std::size_t size, void* sample);

// A sample's CDR as a Fast DDS writer puts it on the wire (encapsulation header included), by the
// topic's generated type support.
template <class T>
std::vector<std::uint8_t> encode_cdr(const T&, const typename T::Type& sample) {
  typename T::TypeSupport support;
  auto* data = const_cast<typename T::Type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(data)());
  support.serialize(data, &payload);
  return {payload.data, payload.data + payload.length};
}

}  // namespace swarm::dds
