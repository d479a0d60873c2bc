# flo parameters
control_hz: 100
