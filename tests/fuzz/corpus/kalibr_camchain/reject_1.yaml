cam0:
  camera_model: pinhole
  intrinsics: [200, 199, 132]
  resolution: [240, 180]
