# The CANopen codec shared by the drive nodes and the master: frame in, message out, and back.
cleaning_library(canopen
  SOURCES cob_id.cpp frame_check.cpp nmt.cpp sync.cpp heartbeat.cpp emcy.cpp sdo_abort.cpp sdo.cpp
          pdo.cpp cia402.cpp
  DEPS fmt::fmt)
