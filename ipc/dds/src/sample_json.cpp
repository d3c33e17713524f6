#include "bikesim/dds/sample_json.hpp"

#include <cstddef>
#include <type_traits>
#include <utility>

namespace bikesim::dds {
namespace {

template <typename T>
T json_value(const T& v) {
  return v;
}
template <std::size_t N>
std::string json_value(const eprosima::fastrtps::fixed_string<N>& s) {
  return s.to_string();
}

// The type a field list names is the one written, so that the bridge's schema declares what is sent.
template <typename Declared, typename Written>
constexpr bool declared_as_written = std::is_same_v<Declared, std::decay_t<Written>>;

#define BIKESIM_CHECK_FIELD_TYPE(Sample, type, name)                                                   \
  static_assert(declared_as_written<type, decltype(json_value(std::declval<const Sample&>().name()))>, \
                #name " is not written as " #type);
#define BIKESIM_CHECK_POSE_FIELD(type, name) BIKESIM_CHECK_FIELD_TYPE(Pose, type, name)
#define BIKESIM_CHECK_STATUS_FIELD(type, name) BIKESIM_CHECK_FIELD_TYPE(Status, type, name)
BIKESIM_POSE_JSON_FIELDS(BIKESIM_CHECK_POSE_FIELD)
BIKESIM_STATUS_JSON_FIELDS(BIKESIM_CHECK_STATUS_FIELD)
BIKESIM_STATUS_WAKE_LATENCY_FIELDS(BIKESIM_CHECK_STATUS_FIELD)
#undef BIKESIM_CHECK_STATUS_FIELD
#undef BIKESIM_CHECK_POSE_FIELD
#undef BIKESIM_CHECK_FIELD_TYPE

}  // namespace

// A listed field of `sample` into `j`, under its name.
#define BIKESIM_JSON_FIELD(type, name) j[#name] = json_value(sample.name());

nlohmann::json pose_json(const std::string& rig_id, const Pose& sample) {
  nlohmann::json j{{"rig_id", rig_id}};
  BIKESIM_POSE_JSON_FIELDS(BIKESIM_JSON_FIELD)
  return j;
}

nlohmann::json status_json_without_latency(const std::string& rig_id, const Status& sample) {
  nlohmann::json j{{"rig_id", rig_id}};
  BIKESIM_STATUS_JSON_FIELDS(BIKESIM_JSON_FIELD)
  return j;
}

#undef BIKESIM_JSON_FIELD

}  // namespace bikesim::dds
