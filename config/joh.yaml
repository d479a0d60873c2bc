# joh parameters
control_hz: 100
