# sim: the simulated laboratory (the world itself is in config/scenarios/).
tick_hz: 100            # lockstep tick = the robots' control period
start_timeout_s: 30     # lockstep: how long to wait for the participants
camera: true            # render Joh's camera (CAMERA_JOH) at the model's fps
rates:                  # publication rates, Hz of sim time
  whiskers_hz: 100
  sonar_hz: 10
  bump_hz: 100
  truth_hz: 20
  litter_hz: 2
  metrics_hz: 2
  camera_model_hz: 1
