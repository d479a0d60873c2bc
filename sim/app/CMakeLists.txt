# The `sim` executable: clock and lockstep around the world library.
cleaning_library(sim_app SOURCES clock_loop.cpp DEPS pal_unit pal_simtime)
cleaning_executable(sim SOURCES main.cpp DEPS sim_app)
