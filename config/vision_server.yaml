# vision_server parameters (paper section 2.2). Relative paths are relative to this file.
robot: joh                      # frames from CAMERA_JOH, model from CAMERA_MODEL_JOH
isa: best                       # SAD kernels: best, scalar, sse2, avx2
max_templates: 20000            # over all clients

free_space:
  calibration: vision/free_space_joh.yaml   # written by scripts/calibrate-vision
  min_texture: 3.0              # grey levels: flatter cells are not carpet (bare carpet: >= 3.5), at the calibration's light
  noise_texture: 2.4            # grey levels at any light: the camera's noise alone gives a flat wall 1.6-2.1; with the
                                # lights at 0.6, min_texture fell to 1.8 and the walls counted as textured (bare carpet
                                # then: >= 2.1, 1% below 2.7)
  # threshold: 1.3              # overrides the calibration's

litter:                         # the interest operator over the normalised grid
  sigma_cells: 1.0
  min_strength: 0.25
  max_radius_cells: 3
  crossing_fraction: 0.1        # the crossing is where the response falls to this fraction of the peak's
  min_carpet_around: 0.6        # cells two and three away from a pile: at least this fraction free floor (not Flo's top)
  pale_ratio: 2.0               # the colour test: litter's pixels are this much brighter than the floor ahead (0: the
                                # mean grey around a candidate in min_intensity..max_intensity instead, which passed
                                # pale walls' bases and missed small piles, the circle being mostly carpet)
  min_pale_pixels: 4            # ...and an object has at least this many of them within its crossing radius
  dark_ratio: 0.35              # ...and no more than max_dark_pixels darker than this times the floor: Flo's marker
  max_dark_pixels: 4            # (pale in a black border) was taken for litter 2 m off; carpet's darkest ~0.55
  max_range_m: 4.0
  max_candidates: 10
  flat_neutral: true            # flat cells (walls, furniture faces) count as carpet for the operator: their low values
                                # kept piles near the horizon or by a wall from closing their zero crossing (pipeline.cpp)

flo:                            # tracking Flo's marker (on its top)
  marker: {length_m: 0.36, width_m: 0.30, height_m: 0.33}
  template_size: 8
  search_radius: 8               # px: the least search around a template's prediction ...
  max_search_radius: 24         # ... and the most, as far as the prediction's 4 sigma reach: Joh's fastest turn
                                # (1 rad/s) moves the marker ~9 px a frame
  initial_velocity_px: 10.0     # std of the marker's image velocity when tracking starts (px per frame)
  patch_m: 0.05
  lost_after_frames: 5
  max_rms_px: 2.5
  max_guess_distance_m: 0.8
  body_max_std: 6.0             # a candidate needs Flo's body side below the marker, one flat face (grey std
                                # 1.3-2.6 at 1-2.4 m); chair[1]'s seat, taken for Flo in team runs, has carpet and legs under it (10.2)
  pattern_max_range_m: 1.8       # the marker's pattern (Flo's front and left) orders its corners this near; farther
                                # the guess does (Flo sideways at 2-2.5 m was read the wrong way)
  pattern_check_frames: 10      # while tracking, the pattern is read this often and a track turned by 90/180 deg set right
  find_anywhere: false          # look for Flo in every frame without a track request

calibration:                    # --calibrate mode
  cols: 16
  rows: 12
  template_size: 16
  magnification: 1
  search_radius: 2
  carpet_templates: 4
  frames: 40
  every: 3
  degree: 4
  sigmas: 4.0
