# The sim-time platform: the sim's clock over LCM and the lockstep protocol.
cleaning_library(pal_simtime
  SOURCES lockstep.cpp
  DEPS pal_core pal_lcm lcmtypes)
