# flo: the controller
control_hz: 100
lockstep_settle_timeout_s: 0.05   # lockstep: longest wait for the drives' answers in a tick
motor_bus:                        # the CANopen master (robots/motor/master)
  wheel_radius: 0.05              # m, as the sim's robot
  wheel_base: 0.34                # m
  odometry_variance_per_metre: 1.0e-4
  max_wheel_velocity: 20.0        # rad/s
