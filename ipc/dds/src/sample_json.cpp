#include "bikesim/dds/sample_json.hpp"

namespace bikesim::dds {

nlohmann::json pose_json(const std::string& rig_id, const Pose& p) {
  return {{"rig_id", rig_id},
          {"stamp_ns", p.stamp_ns()},
          {"cycle", p.cycle()},
          {"x_m", p.x_m()},
          {"y_m", p.y_m()},
          {"pitch_rad", p.pitch_rad()},
          {"yaw_rad", p.yaw_rad()},
          {"roll_rad", p.roll_rad()},
          {"steer_rad", p.steer_rad()},
          {"rear_wheel_angle_rad", p.rear_wheel_angle_rad()},
          {"speed_mps", p.speed_mps()}};
}

nlohmann::json status_json_without_latency(const std::string& rig_id, const Status& s) {
  return {{"rig_id", rig_id},
          {"stamp_ns", s.stamp_ns()},
          {"state", s.state()},
          {"state_name", s.state_name().to_string()},
          {"fault_code", s.fault_code()},
          {"fault_text", s.fault_text().to_string()},
          {"speed_mps", s.speed_mps()},
          {"cycles", s.cycles()},
          {"overruns", s.overruns()},
          {"uptime_s", s.uptime_s()}};
}

}  // namespace bikesim::dds
