# drive_node parameters
control_hz: 100
