# Which library parts each iadctl command needs; a command (and its CLI test) whose parts are
# not built (IAD_PARTS) is left out. Used by apps/iadctl and tests/apps.
set(IADCTL_NEEDS_identify ident io)
set(IADCTL_NEEDS_simulate sim io)
set(IADCTL_NEEDS_reproduce experiments)
set(IADCTL_NEEDS_run rt sim io)
set(IADCTL_NEEDS_demo experiments io)
set(IADCTL_NEEDS_check_config io)
set(IADCTL_NEEDS_replay io)
set(IADCTL_NEEDS_emulate device io sim)
set(IADCTL_NEEDS_serve rt sim io web)

# iadctl_command_available(NAME OUT): OUT is TRUE when every part NAME needs is built
function(iadctl_command_available name out)
  set(ok TRUE)
  foreach(part ${IADCTL_NEEDS_${name}})
    if(NOT TARGET iad_${part})
      set(ok FALSE)
    endif()
  endforeach()
  set(${out} ${ok} PARENT_SCOPE)
endfunction()

# the libraries of every built part
set(IAD_BUILT_LIBS iad::core)
foreach(part ident sim mujoco io experiments rt device web)
  if(TARGET iad_${part})
    list(APPEND IAD_BUILT_LIBS iad::${part})
  endif()
endforeach()
