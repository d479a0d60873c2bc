# vision_server parameters
control_hz: 100
