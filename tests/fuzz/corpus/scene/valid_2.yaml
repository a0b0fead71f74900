# spline through waypoints, equidistant camera, cpu_planar renderer
camera: {width: 64, height: 48, intrinsics: [50, 50, 32, 24], distortion_model: equidistant,
         distortion: [0.01, 0, 0, 0]}
renderer: {backend: cpu_planar}
meshes:
  - {mesh: assets/plane.obj, texture: "procedural:poster:2", pose: {position: [1, 0, 0], rotation_rpy_deg: [0, -90, 0]}}
trajectory:
  type: spline
  frame: body
  waypoints:
    - {t_s: 0, position: [0, 0, 0]}
    - {t_s: 0.5, position: [0, 0.1, 0], rotation_rpy_deg: [1, 2, 3]}
    - {t_s: 1.0, position: [0, 0.2, 0.1], look_at: [1, 0, 0]}
  fit: {knot_dt_s: 0.05}
