cameras:
- camera:
    image_height: 180
    image_width: 240
    type: pinhole
    intrinsics: {cols: 1, rows: 4, data: [199.3, 199.7, 133.7, 113.9]}
    distortion: {type: radial-tangential, parameters: {cols: 1, rows: 4, data: [-0.38, 0.19, -0.001, -0.0005]}}
  T_B_C: {cols: 4, rows: 4, data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.034, 0, 0, 0, 1]}
