cleaning_test(sim_world_test
  SOURCES
    test_scenario.cpp
    test_actors.cpp
    test_physics.cpp
    test_contacts.cpp
    test_sensors.cpp
    test_tools.cpp
    test_camera.cpp
    test_map.cpp
    test_determinism.cpp
    test_flo_meter.cpp
  DEPS sim_world
  LABEL unit
  TIMEOUT 300)
