# The radio links and the relay of the UNIX host (pure logic on a caller's clock).
cleaning_library(unix_host_radio SOURCES link.cpp relay.cpp DEPS pal_core lcmtypes)
