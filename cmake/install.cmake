# `cmake --install`: headers, the libraries of every built part (exported as iadctl::PART, and
# iadctl::iadctl for all), the iadctl tool, configs/, the plotting script and the Python module;
# find_package(iadctl CONFIG) and pkg-config iadctl find them. Nothing installed refers to the
# source tree.
include(CMakePackageConfigHelpers)

set(IAD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/iadctl)
set(IAD_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/iadctl)
# Debian's layout for /usr/bin/python3: PYTHONPATH=PREFIX/lib/python3/dist-packages
set(IAD_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Python module folder, relative to the prefix")

# the build tree has the install's data layout, linked to the sources: BUILD/share/iadctl
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/iadctl)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/configs ${PROJECT_BINARY_DIR}/share/iadctl/configs SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts/plot_figures.py
     ${PROJECT_BINARY_DIR}/share/iadctl/plot_figures.py SYMBOLIC)

set(iad_installed_parts)
set(iad_pc_libs)
foreach(part core ident sim mujoco io experiments rt device)
  if(TARGET iad_${part})
    set_target_properties(iad_${part} PROPERTIES EXPORT_NAME ${part} OUTPUT_NAME iadctl_${part})
    list(APPEND iad_installed_parts iad_${part})
    list(PREPEND iad_pc_libs -liadctl_${part})
  endif()
endforeach()

# iadctl::iadctl: every built part
add_library(iad_all INTERFACE)
set_target_properties(iad_all PROPERTIES EXPORT_NAME iadctl)
target_link_libraries(iad_all INTERFACE ${iad_installed_parts})
add_library(iadctl::iadctl ALIAS iad_all)

install(TARGETS ${iad_installed_parts} iad_all EXPORT iadctlTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/iad DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN web EXCLUDE)  # the web part is the tool's own, not installed
install(EXPORT iadctlTargets NAMESPACE iadctl:: DESTINATION ${IAD_INSTALL_CMAKEDIR})

set(IAD_HAVE_MUJOCO_PART OFF)
if(TARGET iad_mujoco)
  set(IAD_HAVE_MUJOCO_PART ON)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/iadctlConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/iadctlConfig.cmake
                              INSTALL_DESTINATION ${IAD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/iadctlConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/iadctlConfig.cmake ${PROJECT_BINARY_DIR}/iadctlConfigVersion.cmake
        DESTINATION ${IAD_INSTALL_CMAKEDIR})

# pkg-config: static libraries, so the dependencies' flags are in Libs
list(JOIN iad_pc_libs " " IAD_PC_LIBS)
set(IAD_PC_PRIVATE "-lyaml-cpp -lpthread")
if(TARGET iad_mujoco)
  string(APPEND IAD_PC_PRIVATE " -lmujoco")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/iadctl.pc.in ${PROJECT_BINARY_DIR}/iadctl.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/iadctl.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs DESTINATION ${IAD_INSTALL_DATADIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_figures.py DESTINATION ${IAD_INSTALL_DATADIR})
if(TARGET iadctl)
  install(TARGETS iadctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
