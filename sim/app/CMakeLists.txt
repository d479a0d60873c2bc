# The `sim` executable: clock and lockstep, and the LCM bridge around the world library.
cleaning_library(sim_app SOURCES clock_loop.cpp bridge.cpp DEPS pal_unit pal_simtime sim_world nlohmann_json::nlohmann_json)
cleaning_executable(sim SOURCES main.cpp DEPS sim_app)
