# sim: the simulated laboratory (see config/scenarios/ for the world itself).
tick_hz: 100            # lockstep tick = the robots' control period
start_timeout_s: 30     # lockstep: how long to wait for the participants
