# pal_can: the CAN bus behind one interface (SocketCAN, python-can's UDP multicast bus).
cleaning_library(pal_can
  SOURCES bus.cpp bits.cpp filter.cpp hex.cpp io.cpp socketcan_bus.cpp text.cpp
          udpmc_bus.cpp udpmc_codec.cpp url.cpp
  DEPS fmt::fmt)

cleaning_add_subdirectories()
