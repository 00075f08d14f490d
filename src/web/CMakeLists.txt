# `iadctl serve`'s web side (docs/serve.md): the page's messages, and the HTTP and WebSocket server on
# civetweb (Debian's libcivetweb-dev). Not installed: a part of the iadctl tool.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h)
find_library(CIVETWEB_LIBRARY civetweb)
if(NOT CIVETWEB_INCLUDE_DIR OR NOT CIVETWEB_LIBRARY)
  message(WARNING "civetweb not found (libcivetweb-dev): iadctl serve is left out")
  return()
endif()
add_library(iad_web message.cpp server.cpp)
add_library(iad::web ALIAS iad_web)
target_include_directories(iad_web SYSTEM PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(iad_web PUBLIC iad::core iad::sim iad::rt iad::io ${CIVETWEB_LIBRARY} PRIVATE
                      $<BUILD_INTERFACE:iad_options>)
target_compile_features(iad_web PUBLIC cxx_std_20)
