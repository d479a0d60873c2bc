# drive_node: one robot's CiA 402 drives (nodes 1, 2, 3)
update_hz: 1000                 # wall or sim (not lockstep): drive timers and ramps
lockstep_sync_timeout_s: 0.05   # lockstep: longest wait for the master's SYNC in a tick
