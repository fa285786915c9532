# The arm camera (ROS camera_info YAML, read by robobk.vision.camera.load_camera and the
# Drake plant's RgbdSensor, which renders with exactly these numbers; `robobk calibrate
# intrinsics|handeye` writes this format).  Schema and ranges: robobk/vision/camera.py
# (CAMERA_RANGES: 320x240..1920x1080, horizontal field of view 74..120 deg, fy/fx within 5 %,
# principal point within 10 % of the centre, plumb_bob k1,k2,p1,p2,k3 within +-1,1,.05,.05,1).
#
# The module (docs/vision.md, "The camera"): a UVC USB 2.0 board on the OmniVision OV5640
# (1/4", 2592 x 1944 active pixels of 1.4 um: 3.629 x 2.722 mm) with an M12 x 0.5 lens holder,
# and a 1.8 mm F2.0 low-distortion (rectilinear) M12 lens for 1/4" sensors, IR-cut.  In its
# 640 x 480 mode the sensor scales its whole array down (one output pixel = 5.67 um), so
# fx = fy = 1.8 mm / 5.67 um = 317.5 px, 90.5 deg across (at 0.1 m it sees 202 mm: a 150 mm
# face fits; 0.5 m: the 63 mm eye spacing is 40 px).  Fixed focus, set once at 0.19 m and the
# lens locked: the hyperfocal distance of f 1.8 mm at F2.0 for a 1.5-pixel blur, so 0.1 m to
# infinity is sharp within 1.5 px (1 px: 0.11-0.56 m).  Distortion: 0, the lens's design
# value (a rectilinear lens, TV distortion under 1 % as sold); a calibration replaces these
# numbers with the measured ones, which the detectors undistort and the simulation renders.
# mount: the optical frame (x right, y down, z forward) in the forearm's DH frame 3, computed
# from Camera_Link in robobk.urdf (an eye-in-hand calibration replaces it).
image_width: 640
image_height: 480
camera_name: arm_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [317.5, 0.0, 319.5, 0.0, 317.5, 239.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [317.5, 0.0, 319.5, 0.0, 0.0, 317.5, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
mount:
  parent: dh3
  translation: [-0.00441, -0.044098, 0.0122]
  quaternion_xyzw: [0.50522143, -0.49472346, 0.50522143, 0.49472346]
