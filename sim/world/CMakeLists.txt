add_subdirectory(camera)

# The simulated laboratory as a library (no LCM): ODE bodies, sensors, tools, litter,
# people, doors, lighting, truth and metrics. The `sim` executable drives it.
# MRPT is found here rather than in cmake/Dependencies.cmake only because this folder
# is the only user so far (SE(2) poses and portable seeded random numbers).

cleaning_library(sim_world
  SOURCES
    yaml_reader.cpp
    scenario.cpp
    floor_plan.cpp
    robot_body.cpp
    actors.cpp
    give_way.cpp
    litter.cpp
    world.cpp
    world_actors.cpp
    world_sensors.cpp
    world_camera.cpp
    map_render.cpp
    flo_meter.cpp
  DEPS sim_camera PkgConfig::ODE yaml-cpp Eigen3::Eigen ${OpenCV_LIBS}
       mrpt::poses mrpt::random)
