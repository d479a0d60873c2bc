# The LCM node: typed subscriptions with lambdas, decode-error accounting.
cleaning_library(pal_lcm
  SOURCES node.cpp
  DEPS pal_core lcmtypes PkgConfig::LCM)
