# iadctl: one file per command (cmd_*.cpp), each registering itself (see command.hpp).
include(${PROJECT_SOURCE_DIR}/cmake/iadctl_commands.cmake)
file(GLOB IADCTL_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
set(IADCTL_SOURCES main.cpp)
foreach(file ${IADCTL_COMMANDS})
  get_filename_component(name ${file} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" name ${name})
  iadctl_command_available(${name} ok)
  if(ok)
    list(APPEND IADCTL_SOURCES ${file})
  endif()
endforeach()
add_executable(iadctl ${IADCTL_SOURCES})
target_link_libraries(iadctl PRIVATE ${IAD_BUILT_LIBS} CLI11::CLI11 iad_options)
if(TARGET iad_mujoco)
  target_compile_definitions(iadctl PRIVATE IAD_HAVE_MUJOCO)
endif()
if(TARGET iad_device)
  target_compile_definitions(iadctl PRIVATE IAD_HAVE_DEVICE)
endif()
# serve's page, embedded: regenerated when a file of web/ changes
if(IADCTL_SOURCES MATCHES "cmd_serve.cpp")
  file(GLOB IADCTL_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
  string(REPLACE ";" "|" iadctl_web_list "${IADCTL_WEB_FILES}")  # one argument
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp
            -DNAMESPACE=iadctl -DFILES=${iadctl_web_list}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
    DEPENDS ${IADCTL_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
    COMMENT "embedding the page of iadctl serve" VERBATIM)
  target_sources(iadctl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
  target_include_directories(iadctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
