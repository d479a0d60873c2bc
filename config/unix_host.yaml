# unix_host parameters
control_hz: 100
