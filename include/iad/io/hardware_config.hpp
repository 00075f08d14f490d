#pragma once
/// The config's `hardware:` section: where a real device's sensor and drives are and how their
/// numbers map to the device's axes, for `iadctl run --device hw` (docs/devices.md). Plain
/// values, so that the config reads it whether or not the build has the device part;
/// apps/iadctl turns it into the links' params (device::NetftParams, Cia402DriveParams).

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "iad/core/enum_names.hpp"
#include "iad/core/expected.hpp"
#include "iad/core/types.hpp"
#include "iad/core/validation.hpp"

namespace iad::io {

/// A component of the force sensor's wrench, in its own frame.
enum class WrenchComponent : std::uint8_t { Fx, Fy, Fz, Tx, Ty, Tz };
inline constexpr EnumName<WrenchComponent> kWrenchComponentNames[] = {
    {WrenchComponent::Fx, "fx"}, {WrenchComponent::Fy, "fy"}, {WrenchComponent::Fz, "fz"},
    {WrenchComponent::Tx, "tx"}, {WrenchComponent::Ty, "ty"}, {WrenchComponent::Tz, "tz"}};
constexpr std::span<const EnumName<WrenchComponent>> enum_names(WrenchComponent) noexcept {
  return kWrenchComponentNames;
}

/// The drives' mode of operation: cyclic synchronous torque (the current as target torque), or
/// cyclic synchronous velocity (v_d as target velocity, the current as torque offset) where a
/// drive has no CST.
enum class DriveMode : std::uint8_t { Cst, Csv };
inline constexpr EnumName<DriveMode> kDriveModeNames[] = {{DriveMode::Cst, "cst"},
                                                          {DriveMode::Csv, "csv"}};
constexpr std::span<const EnumName<DriveMode>> enum_names(DriveMode) noexcept {
  return kDriveModeNames;
}

/// A link's address: "SCHEME://HOST:PORT" (UDP) or "SCHEME://INTERFACE" (SocketCAN).
struct LinkAddress {
  std::string scheme;  ///< netft, cia402+udp, cia402+socketcan
  std::string host;    ///< the host, or the CAN interface
  int port{0};         ///< 0 for an interface
};

/// Parses `url` for one of `schemes` (cia402+socketcan takes an interface, the others
/// HOST:PORT). The error says what was expected.
Expected<LinkAddress> parse_link_address(std::string_view url,
                                         std::initializer_list<std::string_view> schemes);

struct HardwareConfig {
  std::string sensor{"netft://192.168.1.1:49152"};    ///< the Net F/T's address (RDT port 49152)
  std::string drives{"cia402+udp://127.0.0.1:5000"};  ///< cia402+udp://H:P, cia402+socketcan://IF
  double counts_per_force{1e6};   ///< the sensor's calibration (its web page: cfgcpf)
  double counts_per_torque{1e6};  ///< (cfgcpt)
  double sensor_rate{1000.0};     ///< [Hz] the sensor's RDT output rate (comrdtrate)
  /// Which wrench component each device axis (x, y, z, theta) reads, its sign, and the angle
  /// of the sensor's x axis from the device's x about z: f = sign * (R(angle) w)[component].
  std::array<WrenchComponent, 4> sensor_axes{WrenchComponent::Fx, WrenchComponent::Fy,
                                             WrenchComponent::Fz, WrenchComponent::Tz};
  Vec<4> sensor_signs{Vec<4>::Ones()};
  double sensor_angle{0.0};                       ///< [rad]
  std::array<int, 4> nodes{1, 2, 3, 4};           ///< the drives' CANopen node ids
  DriveMode drive_mode{DriveMode::Cst};           ///< CST, or CSV as the fallback
  Vec<4> counts_per_unit{Vec<4>::Constant(1e5)};  ///< encoder counts per m (rad)
  Vec<4> rated_torque{Vec<4>::Zero()};  ///< 0x6076 [N, N·m]; 0: K_f I_max of controller.drive
  double bring_up_time{2.0};            ///< [s] for the drives to come up and the sensor to stream
  /// [s] how far the links' stamps (taken when a poll reads a sample) may be from when it was
  /// taken: controller.input.sample_time_jitter for this device, where larger
  double sample_time_jitter{0.004};

  void validate(Validator& v) const;
  /// The 4 x 6 map from the sensor's wrench (Fx Fy Fz Tx Ty Tz) to the device's axes.
  Eigen::Matrix<double, 4, 6> axis_map() const;
};

}  // namespace iad::io
