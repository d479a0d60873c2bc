# The operator's live view (the UNIX host's GUI).
cleaning_library(unix_host_gui SOURCES view.cpp DEPS sim_world lcmtypes fmt::fmt ${OpenCV_LIBS})
cleaning_executable(live_view SOURCES main.cpp DEPS unix_host_gui pal_unit opencv_highgui)
