# The simulated world: scenario, robot and plant assembly into MuJoCo, offscreen rendering, sensor
# noise and ground truth. The only module that sees MuJoCo and OSMesa.
nbv_add_library(nbv_sim
  SOURCES
    plant_generator.cc
    pepper_mesh.cc
    scenario.cc
    world.cc
    gl_context.cc
    renderer.cc
    sensor_noise.cc
    rgbd_sensor.cc
    robot_collision.cc
    execution.cc
  PUBLIC_DEPS nbv_common nbv_geometry nbv_config nbv_perception nbv_motion
  # OSMesa first: the gl* functions must resolve to OSMesa's, before any other libGL loads.
  PRIVATE_DEPS PkgConfig::OSMESA mujoco::mujoco)
