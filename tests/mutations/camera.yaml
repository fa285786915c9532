mutations:
  - id: camera-hfov-range-unchecked
    mechanism: a camera file whose lens cannot see the face whole at 0.1 m (the seed's 6 mm lens, 25 deg) is refused when loaded
    file: robobk/vision/camera.py
    find: |
        if not lo <= cam.hfov_deg <= hi:
    replace: |
        if False:
    kills:
      - "tests/robobk/test_vision_camera_file.py::test_a_camera_file_outside_its_ranges_is_refused_naming_expected_and_found[the seed's 6 mm lens]"
  - id: camera-render-ignores-the-lens
    mechanism: the simulated camera renders the camera file's lens distortion
    file: robobk/plants/drake.py
    find: |
            image = self.cam.distort(np.array(img.data[:, :, :3], copy=True))
    replace: |
            image = np.array(img.data[:, :, :3], copy=True)
    kills:
      - tests/robobk/test_vision_camera_file.py::test_a_lens_distortion_is_rendered_and_undone_the_same_way
  - id: camera-frames-not-undistorted
    mechanism: the detectors read a distorted lens's frame through the pinhole model only after undistorting it
    file: robobk/vision/pipeline.py
    find: |
            self._pixels = (frame, self.camera.undistort(frame.image))
    replace: |
            self._pixels = (frame, frame.image)
    kills:
      - tests/robobk/test_vision_camera_file.py::test_a_lens_distortion_is_rendered_and_undone_the_same_way
