# What the arm camera's detectors do (robobk.vision.params.VisionParams; docs/vision.md).
vision:
  face:
    detector: mesh            # mesh: BlazeFace + 468-point face mesh; haar: OpenCV's cascade
    blazeface: back           # BlazeFace model: back (256 px input), short (128), full (192 px)
    tile_px: 400              # also search 400 px tiles (faces from 40 px wide); 0: whole frame only
    search_every: 5           # tracking: the whole frame is searched for new faces every 5th frame
    tile_every: 5             # tracking: ... and its tiles every 5th search (25th frame)
    min_score: 0.5            # BlazeFace box score
    min_mesh_score: 0.5       # face-mesh face score
    nms_iou: 0.3
    mouth_open_ratio: 0.10    # inner-lip gap / mouth width above which the mouth is open (the
                              # face textures read closed 0.02-0.075, open 0.13-0.21, frontal
                              # and from the X4 detect pose)
    eye_distance_m: 0.063     # nominal distance between the eye centres (pinhole distance)
    face_width_m: 0.15        # nominal face-box width (the Haar detector's distance)
    roi_scale: 1.5            # face-mesh crop: this many face boxes across
    track: true               # crop the next frame around the last mesh (skips BlazeFace)
  track:
    confirm_frames: 3         # consecutive plausible detections before a face counts
    max_jump_px: 80.0         # a mouth that moved more than this between frames is rejected
    min_distance_m: 0.05      # nearer or farther estimates are rejected
    max_distance_m: 1.5
    lost_s: 0.5               # a confirmed face survives gaps this long
  target:                     # which face is the person (robobk.vision.target)
    seat_radius_m: 0.08       # a face whose mouth is this near the scene's person::mouth
    match_m: 0.06             # the person, once held: within this of the last placement
    margin_px: 40.0           # the person is expected in view this far inside the image
    shape_tol: 0.07           # the person's face shape (robobk.vision.target.face_shape), held
                              # from the search on: a face whose shape differs more is not the
                              # person (a picture over the face reads 15-19 % off)
    view_shape_tol: 0.12      # ... in a placement view (the person's own face: up to 9 % off)
    shape_follow: 0.3         # each new frame's share of the followed shape
  food:
    min_saturation: 70        # HSV saturation (0-255): food against a white or grey bowl
    min_fraction: 0.05        # food pixels / bowl-region pixels for "food present"
    rim_margin: 0.9           # fraction of the bowl's inner radius searched
    bowl_radius_m: 0.059      # the bowl's inner radius (its centre: scenario.yaml's frames.bowl)
  stale_s: 1.0                # camera frames not advancing (time or pixels) this long: camera_lost
