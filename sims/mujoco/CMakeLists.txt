# MuJoCo backend: zmpctl_mujoco.so (Debian 12: libmujoco-dev 2.2). MuJoCo's C headers stay
# inside this folder.
if(NOT ZMPCTL_MUJOCO_FOUND)
  message(STATUS "zmpctl: MuJoCo not found (or ZMPCTL_WITH_MUJOCO=OFF): skipping the mujoco backend")
  return()
endif()

zmpctl_add_plugin(mujoco KIND backend
  SOURCES
    mujoco_backend.cpp
    mujoco_drives.cpp
    mujoco_guard.cpp
    mujoco_mjcf.cpp
    mujoco_params.cpp
    mujoco_plugin.cpp
  LIBS mujoco::mujoco zmpctl_sim_common)
