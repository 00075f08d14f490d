# the links to real devices (docs/devices.md): protocol codecs without I/O first
add_library(iad_device netft_rdt.cpp netft_client.cpp cia402.cpp cia402_pdo.cpp cia402_drives.cpp can_transport.cpp udp_socket.cpp
  hardware_device.cpp)
add_library(iad::device ALIAS iad_device)
target_link_libraries(iad_device PUBLIC iad::core PRIVATE $<BUILD_INTERFACE:iad_options>)
target_compile_features(iad_device PUBLIC cxx_std_20)
