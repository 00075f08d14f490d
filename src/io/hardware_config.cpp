#include "iad/io/hardware_config.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>

namespace iad::io {

Expected<LinkAddress> parse_link_address(std::string_view url,
                                         std::initializer_list<std::string_view> schemes) {
  std::string expected;
  for (std::string_view s : schemes) {
    if (!expected.empty()) expected += " or ";
    expected += std::string(s) + (s == "cia402+socketcan" ? "://INTERFACE" : "://HOST:PORT");
  }
  const auto bad = [&](const std::string& why) {
    std::string m(1, '\'');
    m.append(url).append("': ").append(why).append(" (expected ").append(expected).append(")");
    return unexpected(ErrorCode::InvalidArgument, m);
  };
  const auto sep = url.find("://");
  if (sep == std::string_view::npos) return bad("no scheme");
  LinkAddress a;
  a.scheme = std::string(url.substr(0, sep));
  bool known = false;
  for (std::string_view s : schemes)
    known = known || a.scheme == s;
  if (!known) return bad("unknown scheme '" + a.scheme + "'");
  const std::string_view rest = url.substr(sep + 3);
  if (a.scheme == "cia402+socketcan") {
    if (rest.empty() || rest.size() >= 16 || rest.find_first_of(":/ ") != std::string_view::npos)
      return bad("not an interface name");
    a.host = std::string(rest);
    return a;
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0) return bad("no host or no port");
  a.host = std::string(rest.substr(0, colon));
  const std::string port(rest.substr(colon + 1));
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 1 || p > 65535) return bad("a port outside 1..65535");
  a.port = static_cast<int>(p);
  return a;
}

void HardwareConfig::validate(Validator& v) const {
  if (auto a = parse_link_address(sensor, {"netft"}); !a) v.fail("sensor", a.error().message);
  if (auto a = parse_link_address(drives, {"cia402+udp", "cia402+socketcan"}); !a)
    v.fail("drives", a.error().message);
  v.positive("counts_per_force", counts_per_force);
  v.positive("counts_per_torque", counts_per_torque);
  v.in_range("sensor_rate", sensor_rate, 1.0, 100000.0);
  for (int i = 0; i < 4; ++i) {
    if (sensor_signs[i] != 1.0 && sensor_signs[i] != -1.0)
      v.fail(Validator::indexed("sensor_signs", i), "must be 1 or -1");
  }
  v.in_range("sensor_angle", sensor_angle, -std::numbers::pi, std::numbers::pi);
  for (std::size_t i = 0; i < 4; ++i) {
    if (nodes[i] < 1 || nodes[i] > 127)
      v.fail(Validator::indexed("nodes", static_cast<int>(i)), "must be in [1, 127]");
    for (std::size_t j = 0; j < i; ++j) {
      if (nodes[i] == nodes[j])
        v.fail(Validator::indexed("nodes", static_cast<int>(i)), "must differ from the others");
    }
  }
  v.positive("counts_per_unit", counts_per_unit);
  for (int i = 0; i < 4; ++i) {
    if (!(rated_torque[i] >= 0.0) || !std::isfinite(rated_torque[i]))
      v.fail(Validator::indexed("rated_torque", i), "must be >= 0 (0: K_f I_max)");
  }
  v.in_range("bring_up_time", bring_up_time, 0.1, 60.0);
  v.in_range("sample_time_jitter", sample_time_jitter, 0.0, 1.0);
}

Eigen::Matrix<double, 4, 6> HardwareConfig::axis_map() const {
  // the sensor's frame turned by `angle` about z into the device's: forces and torques alike
  const double c = std::cos(sensor_angle), s = std::sin(sensor_angle);
  Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Identity();
  r.block<2, 2>(0, 0) << c, -s, s, c;
  r.block<2, 2>(3, 3) << c, -s, s, c;
  Eigen::Matrix<double, 4, 6> pick = Eigen::Matrix<double, 4, 6>::Zero();
  for (int i = 0; i < 4; ++i)
    pick(i, static_cast<int>(sensor_axes[static_cast<std::size_t>(i)])) = sensor_signs[i];
  return pick * r;
}

}  // namespace iad::io
